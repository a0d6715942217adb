"""`cgakin hand-eye --urdf ... IMAGES...` (cpp/apps/cli/hand_eye_images.cpp) on MuJoCo images of
a UR5 with a camera on its tool (cgakin.sim_mujoco.hand_eye): the URDF is written here from UR's
DH table (the model MuJoCo's arm is built from), the joint readings are the rendered views', and
the camera mount X is the scene's truth; with the intrinsics given and with the intrinsics
calibrated from the same images; the pose file is the one `cgakin touch --mount-file` reads.
MuJoCo is required: this file fails without it."""
from __future__ import annotations

import os
import subprocess

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import cgakin.vision as vis  # noqa: E402
from cgakin.ik import UrArm  # noqa: E402
from cgakin.sim_mujoco import hand_eye as he  # noqa: E402
from test_cli import CALIB, SAMPLES, cli_path, run_json  # noqa: E402
from test_hand_eye import rot_err, trans_err  # noqa: E402


def _ur5_dh_urdf(path):
    """A URDF whose link i is UR's standard DH frame i (joint i+1's origin = Tz(d_i) Tx(a_i) Rx(alpha_i))."""
    p = UrArm.preset("ur5").parameters
    a, d = [0, p["a2"], p["a3"], 0, 0, 0], [p["d1"], 0, 0, p["d4"], p["d5"], p["d6"]]
    alpha = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]
    out = ['<?xml version="1.0"?>', '<robot name="ur5_dh">', '<link name="base"/>']
    for i in range(6):
        org = 'xyz="0 0 0" rpy="0 0 0"' if i == 0 else f'xyz="{a[i - 1]!r} 0 {d[i - 1]!r}" rpy="{alpha[i - 1]!r} 0 0"'
        out += [f'<link name="l{i + 1}"/>', f'<joint name="j{i + 1}" type="revolute"><parent link="{"base" if i == 0 else f"l{i}"}"/>'
                f'<child link="l{i + 1}"/><origin {org}/><axis xyz="0 0 1"/>'
                '<limit lower="-6.3" upper="6.3" effort="1" velocity="1"/></joint>']
    out += ['<link name="tool"/>', f'<joint name="jt" type="fixed"><parent link="l6"/><child link="tool"/>'
            f'<origin xyz="0 0 {d[5]!r}" rpy="0 0 0"/></joint>', "</robot>"]
    path.write_text("\n".join(out) + "\n")
    return path


@pytest.fixture(scope="module")
def views(tmp_path_factory):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = he.calibration_views(12, seed=4, images=True)
    root = tmp_path_factory.mktemp("hand_eye_images")
    names = []
    for k, g in enumerate(d["images"]):
        names.append(root / f"view{k:02d}.png")
        plt.imsave(names[-1], g, cmap="gray", vmin=0, vmax=255)
    (root / "joints.csv").write_text("q1,q2,q3,q4,q5,q6\n" + "\n".join(",".join(f"{v:.17g}" for v in q) for q in d["q"]))
    vis.save_camera(d["camera"], str(root / "camera.yml"))  # a camera without distortion: five zeros
    back = vis.load_camera(str(root / "camera.yml"))
    np.testing.assert_array_equal(back.K, d["camera"].K)
    return d, root, names, _ur5_dh_urdf(root / "ur5_dh.urdf")


@pytest.mark.parametrize("given", [True, False])
def test_images_give_the_mount_and_touch_reads_the_pose_file(views, tmp_path, given):
    d, root, names, urdf = views
    arm = UrArm.preset("ur5")
    np.testing.assert_allclose(arm.fk(d["q"][0]), d["robot"][0], atol=1e-12)
    extra = ["--intrinsics", root / "camera.yml"] if given else []
    out = run_json("hand-eye", "--urdf", urdf, "--tip", "tool", "--joints", root / "joints.csv", "--board", "9x6",
                   "--square", he.SQUARE, "-o", tmp_path / "X.yml", "--annotate", tmp_path, *extra, *names)
    assert out["ok"] and out["views"] == 12 and out["setup"] == "eye_in_hand"
    X = np.array(out["X"]).reshape(4, 4)
    # the board's first corner is at board_points()[0]: the CLI's board frame differs by a fixed
    # offset of the board only (Y), never X
    tol_r, tol_t = (3e-4, 2e-4) if given else (3e-3, 5e-4)  # measured: 6e-5 rad, 0.04 mm; 1.3e-3 rad, 0.06 mm
    assert rot_err(X, d["X"]) < tol_r and trans_err(X, d["X"]) < tol_t, (rot_err(X, d["X"]), trans_err(X, d["X"]))
    assert out["reprojection_rms"] < (0.2 if given else 0.3)
    assert len(list(tmp_path.glob("hand_eye_view*.png"))) == 12
    # the pose file: R and t as `cgakin touch --mount-file` reads them (exit 0 or 1, never 2)
    if (SAMPLES / "left11.jpg").exists():
        p = subprocess.run([cli_path(), "touch", "--calib", str(CALIB), str(SAMPLES / "left11.jpg"),
                            str(SAMPLES / "right11.jpg"), "--mount-file", str(tmp_path / "X.yml"), "--json"],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode in (0, 1), p.stderr
    else:
        pytest.fail("OpenCV's sample pairs are missing (make data)")


def test_bad_input_exits_2(views, tmp_path):
    d, root, names, urdf = views
    base = ["hand-eye", "--urdf", urdf, "--tip", "tool", "--board", "9x6", "--square", "0.03"]
    short = tmp_path / "short.csv"
    short.write_text("0,0,0,0,0\n")
    for args, words in [((*base, "--joints", short, *names[:1]), "expected 6 joint angles"),
                        ((*base, "--joints", root / "joints.csv", *names[:3]), "12 joint readings for 3 images"),
                        ((*base[:-2], "--square", "-1", "--joints", root / "joints.csv", *names), "--square")]:
        p = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=120)
        assert p.returncode == 2 and words in p.stderr, (p.returncode, p.stderr)
