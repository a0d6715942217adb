"""`cgakin hand-eye` (cpp/apps/cli/hand_eye.cpp): its --json against the library's own
cgakin.vision.hand_eye on the same poses and against the synthetic X; a degenerate motion
set exits 1 with the motion to add; bad input exits 2 naming the file and line."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.vision as vis
from test_cli import run, run_json  # the binary's lookup; not test_cli's sample-data fixture
from test_hand_eye import _chain, _rot, make_data, rot_err, trans_err


def _write(path, poses, header=True):
    lines = (["# r00,r01,...,r33 (row-major 4x4)"] if header else []) + [
        ",".join(f"{v:.17g}" for v in T.ravel()) for T in poses]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("setup", ["eye_in_hand", "eye_to_hand"])
def test_json_equals_the_library_and_the_truth(tmp_path, setup):
    X, Y, robot, camera = make_data(np.random.default_rng(21), 10, setup, 1.0, 1e-3, 1e-4)
    out = run_json("hand-eye", "--robot", _write(tmp_path / "robot.csv", robot),
                   "--camera", _write(tmp_path / "camera.csv", camera, header=False), "--setup", setup)
    lib = vis.hand_eye(robot, camera, setup)
    assert out["ok"] and out["status"] == "ok" and out["views"] == 10 and out["motions"] == 45
    np.testing.assert_allclose(np.reshape(out["X"], (4, 4)), lib.X, atol=1e-12)
    np.testing.assert_allclose(np.reshape(out["Y"], (4, 4)), lib.Y, atol=1e-12)
    assert rot_err(np.reshape(out["X"], (4, 4)), X) < 5e-3 and trans_err(np.reshape(out["X"], (4, 4)), X) < 5e-3
    assert out["rotation_rms"] == pytest.approx(lib.rotation_rms, rel=1e-9)


def test_text_table_and_no_refine(tmp_path):
    _, _, robot, camera = make_data(np.random.default_rng(22), 6)
    r, c = _write(tmp_path / "r.csv", robot), _write(tmp_path / "c.csv", camera)
    text = run("hand-eye", "--robot", r, "--camera", c).stdout
    assert "X = tool_T_camera" in text and "check passed" in text
    out = run_json("hand-eye", "--robot", r, "--camera", c, "--no-refine")
    np.testing.assert_allclose(np.reshape(out["X"], (4, 4)), np.reshape(out["X_linear"], (4, 4)), atol=0)


def test_parallel_axes_exit_1_naming_the_motion(tmp_path):
    robot, camera = _chain([_rot([0, 0, 0.3 * i - 0.7]) for i in range(6)], np.random.default_rng(23))
    p = run("hand-eye", "--robot", _write(tmp_path / "r.csv", robot), "--camera", _write(tmp_path / "c.csv", camera),
            code=1)
    assert "parallel_axes" in p.stdout and "add a motion" in p.stdout and "CHECK FAILED" in p.stdout


def test_bad_input_exits_2_naming_the_file(tmp_path):
    _, _, robot, camera = make_data(np.random.default_rng(24), 4)
    r, c = _write(tmp_path / "r.csv", robot), _write(tmp_path / "c.csv", camera)
    short = tmp_path / "short.csv"
    short.write_text("1,0,0,0,0,1,0,0,0,0,1,0\n")
    scaled = _write(tmp_path / "scaled.csv", [2 * np.eye(4)] * 4)
    cases = [
        (["--robot", tmp_path / "none.csv", "--camera", c], "none.csv: no such robot pose file"),
        (["--robot", short, "--camera", c], "short.csv:1: expected 16 numbers"),
        (["--robot", scaled, "--camera", c], "robot[0]"),
        (["--robot", r, "--camera", _write(tmp_path / "three.csv", camera[:3])], "as many camera poses"),
        (["--robot", r, "--camera", c, "--setup", "sideways"], "--setup"),
        (["--robot", r], "--camera"),
    ]
    for argv, words in cases:
        p = run("hand-eye", *argv, code=2)
        assert words in p.stderr, (argv, p.stderr)
