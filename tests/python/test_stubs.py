"""The committed type stubs python/cgakin/_core.pyi describe the extension as built (`make stubs`)."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_stubs_are_up_to_date(tmp_path):
    exe = shutil.which("pybind11-stubgen") or str(Path(sys.executable).with_name("pybind11-stubgen"))
    if not Path(exe).exists():
        pytest.fail("pybind11-stubgen is missing: it is in requirements-dev.txt (make test installs it)")
    subprocess.run([exe, "cgakin._core", "-o", str(tmp_path)], check=True, capture_output=True)
    produced = (tmp_path / "cgakin" / "_core.pyi").read_text()
    committed = (ROOT / "python/cgakin/_core.pyi").read_text()
    assert produced == committed, "python/cgakin/_core.pyi is stale: run `make stubs`"


def test_package_ships_py_typed_and_stubs():
    import cgakin

    pkg = Path(cgakin.__file__).parent
    assert (pkg / "py.typed").exists()
    assert (pkg / "_core.pyi").exists()
