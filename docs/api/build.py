"""Build the documentation site (make docs): docs/api/build.py BUILD_DIR OUT_DIR.

Writes the Sphinx sources into OUT_DIR/src, then runs sphinx-build into OUT_DIR/html
with warnings as errors:

- the landing page, docs/index.md, with the site's table of contents appended;
- the guide: the hand-written pages docs/*.md in the order of GUIDE (a page missing
  from GUIDE stops the build, so that none is left out silently), then the errata
  (docs/paper-errata.md, docs/errata/*.md), with docs/figures for their images;
- the API reference, one page per layer under api/ (autodoc of the Python module, i.e.
  the compiled module's docstrings, plus the committed type stubs
  python/cgakin/_core/*.pyi and the C++ headers' leading comments);
- the figures of the experiments found under build/experiments.

The package must be importable (make docs puts BUILD_DIR/python first on PYTHONPATH;
BUILD_DIR itself is not read).
"""
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

# The guide, in reading order: every docs/*.md page but the landing page index.md.
# paper-errata comes last; docs/errata/*.md, if any, follow it.
GUIDE = [
    "getting-started", "conventions", "algebra", "geometry", "kinematics", "ik", "arms", "vision", "hand-eye",
    "control", "servo", "manipulation", "workspace", "mujoco", "experiments", "cli", "cpp",
    "reliability", "benchmarks", "build", "design", "paper-errata",
]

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


def guide_pages():
    """The guide's pages as (docname, source path), in reading order.

    Every docs/*.md page but index.md must be listed in GUIDE and linked from index.md's
    list of pages; a listed page that does not exist (yet) is left out with a note."""
    present = {p.stem: p for p in DOCS.glob("*.md") if p.stem != "index"}
    unlisted = sorted(set(present) - set(GUIDE))
    if unlisted:
        sys.exit(f"docs/api/build.py: docs/{', docs/'.join(n + '.md' for n in unlisted)} "
                 "not in the guide's order: add each to GUIDE in docs/api/build.py")
    absent = [n for n in GUIDE if n not in present]
    if absent:
        print("docs/api/build.py: not written yet, left out: " + ", ".join(f"docs/{n}.md" for n in absent))
    pages = [(n, present[n]) for n in GUIDE if n in present]
    landing = (DOCS / "index.md").read_text()
    unlinked = [n for n, _ in pages if f"]({n}.md)" not in landing]
    if unlinked:
        sys.exit("docs/api/build.py: docs/index.md lists no link to "
                 + ", ".join(f"{n}.md" for n in unlinked) + ": add a line for each to its list of pages")
    pages += [(f"errata/{p.stem}", p) for p in sorted((DOCS / "errata").glob("*.md"))]
    return pages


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
                 f".. literalinclude:: /stubs/{stub}", "   :language: python", ""]
    if headers:
        text += ["C++ headers", "-" * 11, ""]
        for name, comment in header_comments(headers):
            text += [f"``{name}``", "", "::", ""] + ["   " + line for line in comment.splitlines()] + [""]
    return "\n".join(text)


def figures_page():
    exp = ROOT / "build" / "experiments"
    pngs = sorted(exp.rglob("*.png")) if exp.exists() else []
    text = ["Figures of the experiments", "=" * 26, ""]
    if not pngs:
        text += ["No figures yet: run ``make demo`` (or ``python -m cgakin.experiments``) first.", ""]
    for p in pngs:
        rel = p.relative_to(exp).as_posix()
        text += [f"``{rel}``", "", f".. image:: /experiment-figures/{rel}", "   :width: 90%", ""]
    return "\n".join(text), pngs


def toctree(caption, entries, maxdepth):
    """A hidden MyST toctree: the landing page lists the pages itself, the sidebar shows the tree."""
    return ["", "```{toctree}", ":hidden:", f":caption: {caption}", f":maxdepth: {maxdepth}", ""] + entries + ["```"]


def main(build_dir, out_dir):
    start = time.monotonic()
    out = Path(out_dir).resolve()
    src = out / "src"
    for d in (src, out / "html"):  # no page of an earlier build is left behind
        shutil.rmtree(d, ignore_errors=True)
    src.mkdir(parents=True)
    shutil.copy(Path(__file__).with_name("conf.py"), src / "conf.py")
    shutil.copytree(ROOT / "python" / "cgakin" / "_core", src / "stubs",
                    ignore=shutil.ignore_patterns("*.so", "*.pyd", "__pycache__"))
    if (DOCS / "figures").exists():  # the guide's images, linked as figures/NAME.png
        shutil.copytree(DOCS / "figures", src / "figures")

    guide = guide_pages()
    for name, path in guide:
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, src / f"{name}.md")

    (src / "api").mkdir()
    for page, module, stub, headers, title in LAYERS:
        (src / "api" / f"{page}.rst").write_text(layer_page(page, module, stub, headers, title))

    fig_text, pngs = figures_page()
    (src / "figures.rst").write_text(fig_text)
    for p in pngs:
        dest = src / "experiment-figures" / p.relative_to(ROOT / "build" / "experiments")
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(p, dest)

    index = (DOCS / "index.md").read_text().rstrip("\n").splitlines()
    index += toctree("Guide", [name for name, _ in guide], 2)
    index += toctree("API reference", [f"api/{page}" for page, *_ in LAYERS], 2)
    index += toctree("Figures", ["figures"], 1)
    (src / "index.md").write_text("\n".join(index) + "\n")

    # -E: a fresh environment, so that -W sees every page's warnings on every run;
    # --keep-going: all warnings are reported before the build fails.
    cmd = [sys.executable, "-m", "sphinx", "-q", "-E", "-W", "--keep-going", "-b", "html",
           str(src), str(out / "html")]
    if subprocess.run(cmd).returncode != 0:
        sys.exit("docs/api/build.py: sphinx-build reported warnings (above); the site is not clean")
    print(f"Documentation: {out / 'html' / 'index.html'} ({time.monotonic() - start:.0f} s)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
