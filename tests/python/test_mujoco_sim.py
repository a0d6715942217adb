"""MujocoSim, the MuJoCo backend of the simulator interface.

Truths: cgakin's head model (PanTilt.fk and the baseline, through the head's
``rig(q)``) against the cameras MuJoCo renders from; the images MuJoCo renders
against the ground truth the simulator reports (the ball's centroid against
``truth()['uv_left'/'uv_right']``); the target path against ``truth()['target']``;
first-order servo dynamics written as formulas (a velocity servo of gain kv on a
joint of inertia I reaches its commanded rate with time constant I/kv) against
MuJoCo's integration.  MuJoCo is required: this file fails without it.
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.control import StereoHead  # noqa: E402
from cgakin.sim import Circle, Simulator, StaticPoint  # noqa: E402
from cgakin.sim_mujoco import MujocoSim, SceneConfig, default_camera  # noqa: E402
from cgakin.sim_mujoco.frames import yaw_pose  # noqa: E402

SMALL = (320, 240)


@pytest.fixture(scope="module")
def sim():
    s = MujocoSim(config=SceneConfig(camera=default_camera(SMALL, f=300.0)))
    yield s
    s.close()


def test_render_gives_two_grey_images(sim):
    sim.reset()
    left, right = sim.render()
    for img in (left, right):
        assert img.dtype == np.uint8 and img.shape == (SMALL[1], SMALL[0])
        assert img.std() > 5  # a scene, not a blank buffer
    assert np.abs(left.astype(int) - right.astype(int)).mean() > 1  # two viewpoints


def test_rig_equals_the_head_model_at_every_state():
    T = yaw_pose(0.6, (0.1, 0.05, -0.2))
    s = MujocoSim(config=SceneConfig(camera=default_camera(SMALL, f=300.0), world_from_head=T, arm=None))
    assert isinstance(s.head, StereoHead) and isinstance(s, Simulator)
    rng = np.random.default_rng(4)
    for _ in range(20):
        s.reset(q_head=rng.uniform([-2.0, -1.2], [2.0, 1.2]))
        ref, got = s.head.rig(s.q_head), s.rig()
        for a, b in ((ref.left, got.left), (ref.right, got.right)):
            np.testing.assert_allclose(b.R, a.R, atol=1e-13)
            np.testing.assert_allclose(b.t, a.t, atol=1e-13)
            np.testing.assert_array_equal(b.K, a.K)
        assert abs(got.baseline - s.config.baseline) < 1e-14
    s.close()


def _ball_centroid(sim, img_pair):
    """Centroid of the ball in each image: the coverage (I - bg) / (255 - bg) against the scene without it."""
    d = sim.data
    saved = d.mocap_pos[sim._target_mocap].copy()
    d.mocap_pos[sim._target_mocap] = [0.0, -10.0, 0.0]
    mujoco.mj_forward(sim.model, d)
    bg = sim.render()
    d.mocap_pos[sim._target_mocap] = saved
    mujoco.mj_forward(sim.model, d)
    out = []
    for img, b in zip(img_pair, bg):
        img, b = img.astype(float), b.astype(float)
        w = np.clip((img - b) / np.maximum(255.0 - b, 1.0), 0.0, 1.0)
        vv, uu = np.mgrid[0:w.shape[0], 0:w.shape[1]]
        out.append(np.array([(w * uu).sum(), (w * vv).sum()]) / w.sum())
    return out


def test_truth_matches_the_rendered_ball():
    cfg = SceneConfig(camera=default_camera(SMALL, f=300.0), arm=None)
    s = MujocoSim(target=Circle((0.02, 0.40, 0.9), 0.12, 3.0), config=cfg)
    s.model.mat_emission[s.model.material("target").id] = 1.0  # uniformly white, for the coverage
    rng = np.random.default_rng(9)
    worst = 0.0
    s.reset(q_head=[0.0, 0.05])
    for k in range(12):
        s.step(rng.uniform(-0.3, 0.3, 2), dt=0.1)
        tr = s.truth()
        assert tr["visible"].all()
        np.testing.assert_allclose(tr["target"], s.target.position(s.t), atol=1e-12)
        for c, uv in zip(_ball_centroid(s, s.render()), (tr["uv_left"], tr["uv_right"])):
            worst = max(worst, np.hypot(*(c - uv)))
    print(f"\nworst |ball centroid - truth uv| {worst:.3f} px")
    assert worst < 0.5
    s.close()


def test_visible_is_false_behind_the_head_and_behind_the_wall():
    s = MujocoSim(target=StaticPoint((0.0, 0.35, 1.0)), config=SceneConfig(camera=default_camera(SMALL, f=300.0),
                                                                            arm=None))
    assert s.truth()["visible"].tolist() == [True, True]
    s.target = StaticPoint((0.0, 0.35, -1.0))  # behind the cameras
    s.reset()
    tr = s.truth()
    assert tr["visible"].tolist() == [False, False] and np.all(np.isnan(tr["uv_left"]))
    s.target = StaticPoint((0.0, 0.40, 2.6))  # inside the images, behind the wall at z = 2.2
    s.reset()
    tr = s.truth()
    assert np.all(np.abs(tr["uv_left"] - [160, 120]) < 100) and tr["visible"].tolist() == [False, False]
    s.close()


def test_step_advances_time_exactly_and_moves_the_target(sim):
    path = Circle((0.0, 0.35, 1.0), 0.1, 2.0)
    sim.target = path
    sim.reset(t=0.25)
    for _ in range(7):
        sim.step([0.0, 0.0], dt=1.0 / 30.0)  # not a multiple of the 2 ms timestep
    assert abs(sim.t - (0.25 + 7 / 30.0)) < 1e-12
    np.testing.assert_allclose(sim.truth()["target"], path.position(sim.t), atol=1e-12)
    sim.target = StaticPoint(sim.config.ball_start)


def _servo_inertia(sim, joint):
    """Inertia about the joint seen by its servo: MuJoCo's joint-space mass matrix diagonal (incl. armature)."""
    m, d = sim.model, sim.data
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)  # MuJoCo 4.x signature (m, d, dst)
    dof = m.joint(joint).dofadr[0]
    return M[dof, dof]


def test_velocity_servo_follows_the_commanded_rate(sim):
    sim.reset(q_head=[0.0, 0.0])
    pan = sim.info.head.joints[0]
    act = sim.config.head_actuation
    h = sim.timestep
    tau = _servo_inertia(sim, pan) / (act.kv + act.damping)
    rate = 0.5  # below the torque limit: kv * rate < max_force
    assert act.kv * rate < act.max_force
    qd = []
    for _ in range(40):
        sim.step([rate, 0.0], dt=h)
        qd.append(sim.qdot_head[0])
    qd = np.array(qd)
    # I qdd = kv (u - qd) - b qd, integrated implicitly (MuJoCo's implicitfast keeps the servo's
    # and the damping's velocity derivatives): qd_n = s (1 - (1 + h/tau)^-n), s = u kv / (kv + b)
    steady = rate * act.kv / (act.kv + act.damping)
    n = np.arange(1, 41)
    expected = steady * (1 - (1 + h / tau) ** -n)
    err = np.abs(qd - expected).max()
    print(f"\npan servo: tau = {tau * 1e3:.2f} ms, worst |qd - implicit first order| {err:.2e} rad/s")
    assert err < 1e-7  # what is left: the tilt joint's coupling (Coriolis, M off-diagonal), ~1e-9
    assert tau < 0.02  # the head follows a 50 Hz loop within a frame
    k = int(np.ceil(5 * tau / h))
    assert abs(qd[k] - steady) < 0.02 * rate


def test_rates_saturate_and_limits_hold(sim):
    sim.reset(q_head=[0.0, 1.3])
    vmax = sim.config.head_actuation.max_rate
    for _ in range(30):
        sim.step([10.0 * vmax, 10.0 * vmax], dt=0.02)
        assert abs(sim.qdot_head[0]) <= vmax * 1.0001
    assert abs(sim.qdot_head[0] - vmax) < 0.01 * vmax
    upper_tilt = sim.model.joint(sim.info.head.joints[1]).range[1]
    assert sim.q_head[1] <= upper_tilt + 0.01  # soft joint limit: within 0.01 rad


def test_zero_rates_hold_the_pose_with_gravity():
    s = MujocoSim(config=SceneConfig(camera=default_camera(SMALL, f=300.0)), arm_q=[0.5, 0.6, 0.8, -0.4, 0.7])
    s.reset(q_head=[0.3, 0.4])
    arm_qadr = [s.model.joint(n).qposadr[0] for n in s.info.arm.joints]
    q_arm0, q_head0 = s.data.qpos[arm_qadr].copy(), s.q_head
    for _ in range(50):
        s.step([0.0, 0.0])  # one second
    assert np.abs(s.data.qpos[arm_qadr] - q_arm0).max() < 1e-6
    assert np.abs(s.q_head - q_head0).max() < 1e-6
    s.close()


def test_bad_input_is_a_clear_error(sim):
    with pytest.raises(ValueError, match="head_rates"):
        sim.step([0.1, 0.2, 0.3], dt=0.02)
    with pytest.raises(ValueError, match="finite"):
        sim.step([np.nan, 0.0], dt=0.02)
    with pytest.raises(ValueError, match="dt"):
        sim.step([0.0, 0.0], dt=-0.01)
    with pytest.raises(ValueError, match="q_head"):
        sim.reset(q_head=[0.1])
    with pytest.raises(ValueError, match="frame_rate"):
        MujocoSim(config=SceneConfig(camera=default_camera(SMALL)), frame_rate=0.0)
    with pytest.raises(ValueError, match="target"):
        sim.target = lambda t: np.zeros(3)


def test_arm_rates_move_the_gripper_as_arm5_fk_says():
    s = MujocoSim(config=SceneConfig(camera=default_camera(SMALL, f=300.0)))
    arm, T_world_arm = s.config.arm, s.config.world_from_arm
    s.reset(q_arm=[0.2, 0.3, 0.5, 0.0, 0.4])
    rates = np.array([0.5, -0.4, 0.6, 1.0, -0.8])
    q0 = s.q_arm
    for _ in range(25):  # 0.5 s at 50 Hz
        s.step([0.0, 0.0], arm_rates=rates)
    tr = s.truth()
    # the gripper frame MuJoCo reports is Arm5.fk at MuJoCo's joint state, placed by world_from_arm
    np.testing.assert_allclose(tr["gripper"], T_world_arm @ arm.fk(tr["q_arm"]), atol=1e-12)
    # the servos followed the rates (their ~4 ms lag and the start from rest cost < 2 %)
    np.testing.assert_allclose(tr["q_arm"] - q0, rates * 0.5, rtol=0.02)
    with pytest.raises(ValueError, match="arm_rates"):
        s.step([0.0, 0.0], arm_rates=[0.1, 0.2])
    s.close()
    s = MujocoSim(config=SceneConfig(camera=default_camera(SMALL), arm=None))
    assert s.q_arm is None and "gripper" not in s.truth()
    with pytest.raises(ValueError, match="no arm"):
        s.step([0.0, 0.0], arm_rates=np.zeros(5))
    s.close()


def test_box_face_corners_are_found_where_the_truth_projects_them():
    """The grasp box's checker: each well-seen face's centre X-corner is found by
    cgakin's corner detector within 0.25 px of the projection of the true face centre."""
    from cgakin.vision import detect_corners

    s = MujocoSim()  # 640 x 480
    adr = s.model.joint("box_free").qposadr[0]
    rng = np.random.default_rng(0)
    worst, n = 0.0, 0
    for _ in range(6):
        s.reset(q_head=[-0.19 + rng.uniform(-0.1, 0.1), 0.37 + rng.uniform(-0.05, 0.05)])
        a = rng.uniform(0.0, np.pi / 2)  # the box turned about the vertical
        s.data.qpos[adr + 3:adr + 7] = [np.cos(a / 2), 0.0, np.sin(a / 2), 0.0]
        mujoco.mj_forward(s.model, s.data)
        left, _ = s.render()
        B, h, cam = s.truth()["box"], s.config.box_half, s.rig().left
        corners = detect_corners(left, max_corners=300, quality=0.01, min_distance=4)
        for k in range(3):
            for sign in (-1.0, 1.0):
                normal = sign * B[:3, k]
                centre = B[:3, 3] + h * normal
                view = centre - cam.center
                if -(normal @ view) / np.linalg.norm(view) > 0.7:  # faces seen within 45 deg
                    p = cam.project(centre[None])[0]
                    worst = max(worst, np.linalg.norm(corners - p, axis=1).min())
                    n += 1
    print(f"\n{n} face centres: worst distance to a detected corner {worst:.3f} px")
    assert n >= 6
    assert worst < 0.25
    s.close()


def test_rate_limit_and_sensor_noise_options():
    cfg = SceneConfig(camera=default_camera(SMALL, f=300.0), arm=None)
    s = MujocoSim(config=cfg, rate_limit=(1.0, 0.5), noise_sigma=2.0, seed=3)
    np.testing.assert_array_equal(s.rate_limit, [1.0, 0.5])
    for _ in range(10):
        s.step([5.0, -5.0], dt=0.02)
    act = cfg.head_actuation  # steady state of the servo against the joint friction: u kv / (kv + b)
    np.testing.assert_allclose(s.qdot_head, np.array([1.0, -0.5]) * act.kv / (act.kv + act.damping), rtol=1e-3)  # + pan-tilt coupling
    clean = MujocoSim(config=cfg)
    s.reset()
    noisy, _ = s.render()
    ref = clean.render_rgb()[0] @ np.array([0.299, 0.587, 0.114])  # the grey before rounding
    d = noisy.astype(float) - ref
    inner = (ref > 10) & (ref < 245)  # away from the clipping at 0 and 255
    # Gaussian noise of 2 grey levels, then rounding to integers (variance + 1/12)
    assert abs(d[inner].std() - np.sqrt(4.0 + 1.0 / 12.0)) < 0.05 and abs(d[inner].mean()) < 0.03
    with pytest.raises(ValueError, match="rate_limit"):
        MujocoSim(config=cfg, rate_limit=(1.0, -1.0))
    s.close()
    clean.close()
