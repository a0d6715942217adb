"""`pip install .` ships the `cgakin` tool: build the wheel, install it into a fresh
virtual env (no other package), and run that env's bin/cgakin.

Slow (a second, separate build of the whole library inside the wheel build), so it is
marked `install`, deselected by default (pyproject addopts) and run by `make test-install`
(which .ci/run calls after `make test`).
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.install
def test_pip_installed_cgakin_runs_from_a_clean_venv(tmp_path):
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}")
    env.pop("PYTHONPATH", None)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-build-isolation", "--no-deps",
                    "-w", str(tmp_path / "wheel"), str(ROOT)], check=True, env=env, timeout=3600)
    wheel = next((tmp_path / "wheel").glob("cgakin-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run(["python3", "-m", "venv", str(venv)], check=True, env=env)
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "--no-deps", "--no-index", str(wheel)],
                   check=True, env=env)
    tool = venv / "bin" / "cgakin"
    assert tool.is_file(), "pip install . did not put cgakin into the environment's bin/"
    assert list((venv / "lib").glob("python3*/site-packages/cgakin/_core*.so")), "the extension is missing"
    clean = {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": str(tmp_path)}
    p = subprocess.run([str(tool), "ik", "--arm5", "0.2", "0.3", "0.1", "--json"], capture_output=True, text=True,
                       env=clean, timeout=60)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["ok"] and out["reach"] != "unreachable" and max(b["fk_error"] for b in out["branches"]) <= 1e-9
    p = subprocess.run(["cgakin", "ik", "--arm5", "x", "0", "0"], capture_output=True, text=True, env=clean)
    assert p.returncode == 2 and "--arm5: expected a number, got 'x'" in p.stderr
