"""The committed type stubs of the extension (python/cgakin/_core/*.pyi) describe it as built (`make stubs`)."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _stub_files(base):
    """{relative path: text} of the stubs of cgakin._core below base/cgakin."""
    pkg = Path(base) / "cgakin"
    files = sorted(pkg.glob("_core.pyi")) + sorted(pkg.glob("_core/**/*.pyi"))
    return {str(p.relative_to(pkg)): p.read_text() for p in files}


def test_stubs_are_up_to_date(tmp_path):
    exe = shutil.which("pybind11-stubgen") or str(Path(sys.executable).with_name("pybind11-stubgen"))
    if not Path(exe).exists():
        pytest.fail("pybind11-stubgen is missing: it is in requirements-dev.txt (make test installs it)")
    subprocess.run([exe, "cgakin._core", "-o", str(tmp_path)], check=True, capture_output=True)
    produced, committed = _stub_files(tmp_path), _stub_files(ROOT / "python")
    assert produced, "pybind11-stubgen wrote no stubs"
    assert sorted(produced) == sorted(committed), "stub files differ: run `make stubs`"
    for name, text in produced.items():
        assert text == committed[name], f"python/cgakin/{name} is stale: run `make stubs`"


def test_package_ships_py_typed_and_stubs():
    import cgakin

    pkg = Path(cgakin.__file__).parent
    assert (pkg / "py.typed").exists()
    assert (pkg / "_core.pyi").exists() or (pkg / "_core" / "__init__.pyi").exists()
    # the stub folder must not shadow the compiled extension
    assert cgakin._core.__file__.endswith(".so")
