"""Build the HTML API reference (make docs): docs/api/build.py BUILD_DIR OUT_DIR.

Writes the Sphinx sources into OUT_DIR/src -- one page per layer (autodoc of the
Python module, i.e. the compiled module's docstrings, plus the committed type stubs
python/cgakin/_core/*.pyi and the C++ headers' leading comments), the README (the
tour), the errata (docs/paper-errata.md, docs/errata/*.md) and the experiments'
figures found under build/experiments -- then runs sphinx-build into OUT_DIR/html.
The package must be importable (make docs puts BUILD_DIR/python first on PYTHONPATH).
"""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# (page, Python module, stub file, C++ header folder, title)
LAYERS = [
    ("algebra", "cgakin", "__init__.pyi", "algebra", "Algebra: multivectors and motors of G(4,1)"),
    ("geometry", "cgakin.geometry", "__init__.pyi", "geometry", "Geometry: entities, incidence, versors"),
    ("kinematics", "cgakin.kinematics", "__init__.pyi", "kinematics", "Kinematics: chains, URDF, Jacobians"),
    ("ik", "cgakin.ik", "__init__.pyi", "ik", "Inverse kinematics: the 5-DOF arm and the pan-tilt unit"),
    ("vision", "cgakin.vision", "vision.pyi", "vision", "Vision: cameras, calibration, triangulation, tracking"),
    ("control", "cgakin.control", "control.pyi", "control", "Control: visual servoing and grasping"),
    ("manipulation", "cgakin.manipulation", "manipulation.pyi", None, "Manipulation tasks (section 8)"),
    ("sim", "cgakin.sim", None, None, "Simulation: closed loops on rendered images"),
    ("experiments", "cgakin.experiments", None, None, "Experiments"),
]


def header_comments(folder):
    """Each public header's leading // comment block, as (name, text)."""
    out = []
    for h in sorted((ROOT / "cpp" / "include" / "cgakin" / folder).glob("*.hpp")):
        lines = []
        for line in h.read_text().splitlines():
            if not line.startswith("//"):
                break
            lines.append(line[2:].removeprefix(" "))
        out.append((f"cgakin/{folder}/{h.name}", "\n".join(lines) or "(no leading comment)"))
    return out


# The top level re-exports every layer: its page shows only the algebra's names, one
# directive each (a :members: list on the module would be widened by the default
# members option of conf.py, documenting every layer's names twice).
ALGEBRA = ["Multivector", "up", "down", "exp", "log_motor", "apply", "allclose", "scalar", "blade_name", "blade_index"]
_DIRECTIVE = {"Multivector": "autoclass", "scalar": "autodata"}


def layer_page(page, module, stub, headers, title):
    if module == "cgakin":
        text = [title, "=" * len(title), "", f".. automodule:: {module}", "   :no-members:", ""]
        for name in ALGEBRA:
            text += [f".. {_DIRECTIVE.get(name, 'autofunction')}:: {module}.{name}", ""]
    else:
        text = [title, "=" * len(title), "", f".. automodule:: {module}", "   :members:", "   :imported-members:", ""]
    if stub and (ROOT / "python" / "cgakin" / "_core" / stub).exists():
        text += ["Type stubs of the compiled module", "-" * 33, "",
                 f".. literalinclude:: stubs/{stub}", "   :language: python", ""]
    if headers:
        text += ["C++ headers", "-" * 11, ""]
        for name, comment in header_comments(headers):
            text += [f"``{name}``", "", "::", ""] + ["   " + line for line in comment.splitlines()] + [""]
    return "\n".join(text)


def figures_page(build_dir):
    pngs = sorted((ROOT / "build" / "experiments").rglob("*.png")) if (ROOT / "build" / "experiments").exists() else []
    text = ["Figures of the experiments", "=" * 26, ""]
    if not pngs:
        text += ["No figures yet: run ``make demo`` (or ``python -m cgakin.experiments``) first.", ""]
    for p in pngs:
        rel = p.relative_to(ROOT / "build" / "experiments")
        text += [f"``{rel}``", "", f".. image:: figures/{rel}", "   :width: 90%", ""]
    return "\n".join(text), pngs


def main(build_dir, out_dir):
    out = Path(out_dir).resolve()
    src = out / "src"
    shutil.rmtree(src, ignore_errors=True)
    (src / "errata").mkdir(parents=True)
    shutil.copy(Path(__file__).with_name("conf.py"), src / "conf.py")
    shutil.copytree(ROOT / "python" / "cgakin" / "_core", src / "stubs")
    if (ROOT / "docs" / "figures").exists():  # the README's images (relative links)
        shutil.copytree(ROOT / "docs" / "figures", src / "docs" / "figures")
    for page, module, stub, headers, title in LAYERS:
        (src / f"{page}.rst").write_text(layer_page(page, module, stub, headers, title))
    # The README (the tour); its relative links point into the repository.
    (src / "readme.md").write_text((ROOT / "README.md").read_text())
    errata = [("paper-errata", ROOT / "docs" / "paper-errata.md")]
    errata += [(f"errata/{p.stem}", p) for p in sorted((ROOT / "docs" / "errata").glob("*.md"))]
    for name, path in errata:
        shutil.copy(path, src / f"{name}.md")
    fig_text, pngs = figures_page(build_dir)
    (src / "figures.rst").write_text(fig_text)
    for p in pngs:
        dest = src / "figures" / p.relative_to(ROOT / "build" / "experiments")
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(p, dest)
    index = ["cgakin API reference", "====================", "",
             "Robot kinematics, stereo vision and visual control in conformal geometric algebra G(4,1).", "",
             ".. toctree::", "   :maxdepth: 1", "   :caption: Guide", "", "   readme", "   figures", "",
             ".. toctree::", "   :maxdepth: 2", "   :caption: Layers", ""]
    index += [f"   {page}" for page, *_ in LAYERS]
    index += ["", ".. toctree::", "   :maxdepth: 1", "   :caption: Errata", ""] + [f"   {n}" for n, _ in errata]
    (src / "index.rst").write_text("\n".join(index) + "\n")
    cmd = [sys.executable, "-m", "sphinx", "-q", "-b", "html", str(src), str(out / "html")]
    subprocess.run(cmd, check=True)
    print(f"API reference: {out / 'html' / 'index.html'}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
