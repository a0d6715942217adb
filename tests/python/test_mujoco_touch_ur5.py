"""Section 8.1 on a UR5 in MuJoCo (cgakin.sim_mujoco.touch_ur5): a stereo rig calibrated on
rendered boards held by the tool, the left camera's eye-to-hand calibration, the ball's centroids
triangulated into the base frame, and the UR5 touching it.  Truths: the scene's geometry (the
cameras' poses and intrinsics, the board's mount on the tool, the ball's centre) and MuJoCo's own
kinematics of the tool body.  MuJoCo is required: this file fails without it."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.sim_mujoco import touch_ur5 as tu  # noqa: E402

TOUCH_MM = 2.0  # the stated distance of the tool from the true point


@pytest.fixture(scope="module")
def pipeline():
    return tu.run(views=12, seed=0)


def _angle(R1, R2):
    return np.arccos(np.clip((np.trace(R1.T @ R2) - 1) / 2, -1, 1))


def test_the_rig_calibrated_on_rendered_boards_matches_the_scene(pipeline):
    r, truth = pipeline["rig"], pipeline["sim"].scene
    rig, K = r["rig"], np.asarray(truth.camera.K)
    assert len(r["calibration"].used) == 12 and r["rms_px"] < 0.1
    for cam in (rig.left, rig.right):
        assert np.abs(np.asarray(cam.K) - K).max() < 2.0                       # px of f, cx, cy
    assert abs(rig.baseline - truth.baseline) < 2e-4                           # m
    # the right camera's pose in the left one's frame, from the scene's two camera poses
    L, R = truth.camera_poses()
    rel = np.linalg.inv(R) @ L
    assert _angle(np.asarray(rig.R), rel[:3, :3]) < 3e-3                       # rad
    assert np.linalg.norm(np.asarray(rig.T) - rel[:3, 3]) < 1e-3               # m


def test_eye_to_hand_gives_the_left_camera_in_the_base_frame(pipeline):
    h, truth = pipeline["hand_eye"], pipeline["sim"].scene
    r = h["result"]
    assert r.ok, r.message
    assert r.reprojection_rms < 0.1                                            # px
    L = truth.camera_poses()[0]                                                # base_T_left, as built
    assert _angle(r.X[:3, :3], L[:3, :3]) < 3e-3 and np.linalg.norm(r.X[:3, 3] - L[:3, 3]) < 2e-3
    assert np.linalg.norm(r.Y[:3, 3] - truth.board_mount[:3, 3]) < 1e-3        # the board on the tool


def test_the_ball_is_triangulated_and_touched_within_two_millimetres(pipeline):
    sim = pipeline["sim"]
    true_rig = sim.scene.rig
    assert len(pipeline["touches"]) == 3
    for t in pipeline["touches"]:
        tri, touch, ball = t["triangulation"], t["touch"], t["ball"]
        assert tri["found"] and tri["status"] == 0
        # the centroids against the true cameras' projection of the ball's centre (0.25 px: mask
        # centroids of an aliased sphere, tests/python/test_mujoco_cameras.py)
        assert np.linalg.norm(np.asarray(tri["uv_left"]) - true_rig.left.project(ball[None])[0]) < 0.25
        assert np.linalg.norm(np.asarray(tri["uv_right"]) - true_rig.right.project(ball[None])[0]) < 0.25
        assert np.linalg.norm(tri["point"] - ball) < TOUCH_MM * 1e-3
        assert touch["chosen"] >= 0 and touch["reach"] == "finite"
        # MuJoCo's tool body at the end of the path: at the target it was sent to, near the truth
        sim.set_q(touch["task"].path.q[-1])
        tool = sim.tool_position()
        assert np.linalg.norm(tool - tri["point"]) < 1e-9
        assert np.linalg.norm(tool - ball) < TOUCH_MM * 1e-3
        assert touch["distance_m"] == pytest.approx(np.linalg.norm(tool - ball), abs=1e-12)
        # the path starts at the start and moves the joints by small steps
        assert np.allclose(touch["task"].path.q[0], sim.q_start)
        assert np.abs(np.diff(touch["task"].path.q, axis=0)).max() < 0.3


def test_the_ur5_from_its_urdf_touches_the_ball_too():
    from test_kinematics import _erd_path

    path = _erd_path("ur_description/urdf/ur5_robot.urdf")
    assert path is not None, "example-robot-data's UR5 not found (pip install example-robot-data)"
    ball = np.array([0.42, -0.06, 0.012])
    res = tu.run(views=10, seed=3, balls=[ball], arm=tu.urdf_arm(path))
    assert type(res["sim"].arm).__name__ == "ChainIk" and res["hand_eye"]["result"].ok
    t = res["touches"][0]["touch"]
    assert t["chosen"] >= 0 and np.linalg.norm(t["tool_path"][-1] - ball) < TOUCH_MM * 1e-3
    # MuJoCo's tool body is the URDF's ee_link: its pose is the chain's fk at every waypoint
    sim = res["sim"]
    for q in t["task"].path.q[::5]:
        sim.set_q(q)
        assert np.allclose(np.array(sim.data.xmat[sim.tool_id]).reshape(3, 3), sim.arm.fk(q)[:3, :3], atol=1e-9)
        assert np.linalg.norm(sim.tool_position() - sim.arm.fk(q)[:3, 3]) < 1e-9


def test_a_ball_off_the_table_edge_is_not_seen_and_bad_input_is_refused():
    sim = tu.TouchSim()
    sim.place_ball((3.0, 3.0, 0.012))                                           # outside both views
    res = tu.triangulate_ball(sim, sim.scene.rig, np.eye(4))
    assert not res["found"]
    with pytest.raises(ValueError, match="ball"):
        sim.place_ball((0.4, np.nan, 0.0))
    with pytest.raises(ValueError, match="views"):
        tu.run(views=2)


def test_the_experiment_writes_its_figures_and_numbers(tmp_path):
    import json

    from cgakin.experiments import main

    assert main(["touch", "--robot", "ur5", "--views", "8", "--out", str(tmp_path)]) == 0
    for name in ("touch_ur5_images.png", "touch_ur5_errors.png", "touch_ur5_path.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    out = json.loads((tmp_path / "results.json").read_text())
    assert out["robot"] == "ur5" and out["ur5"]["hand_eye"]["status"] == "ok" and out["ur5"]["views"] == 8
    for b in out["ur5"]["balls"]:
        assert b["touch_distance_m"] < 5e-3 and b["reach"] == "finite"
    assert main(["touch", "--robot", "ur5", "--views", "2", "--out", str(tmp_path)]) == 2
