"""The visual-servoing scene of the UR5 in MuJoCo (cgakin.sim_mujoco.servo_ur5) and its features:
the dots found in rendered images against the projection of the dots' true centres, their order,
the PnP pose against the scene's, the camera on tool0 against the URDF chain's kinematics, and
the free camera's scene on our renderer at two scales (m and mm).  MuJoCo is required: this file
fails without it."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.sim import servo_features as sf  # noqa: E402
from cgakin.sim import servo_loop as sl  # noqa: E402
from cgakin.sim_mujoco import servo_ur5 as su  # noqa: E402

CENTROID_PX = 0.25  # stated: the dots' centroids from the projected true centres (perspective bias of a disc included)


@pytest.fixture(scope="module")
def sim():
    return su.ServoUr5Sim()


@pytest.fixture(scope="module")
def starts(sim):
    return su.random_starts(sim, 10, seed=0)


def _true_pose(cam, T_world_target):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = np.asarray(cam.R), np.asarray(cam.t).ravel()
    return T @ T_world_target


def test_the_camera_on_tool0_is_the_urdf_chain_tip_times_the_mount(sim, starts):
    # MuJoCo's kinematics of the generated bodies against Chain.fk of the URDF and the mount
    for q in [sim.q_desired, *starts]:
        sim.reset(q)
        cam = sim.camera()
        T_wc = np.asarray(sim.chain.fk(q)) @ sim.scene.mount
        assert np.allclose(np.asarray(cam.R), T_wc[:3, :3].T, atol=1e-9)
        assert np.allclose(np.asarray(cam.center).ravel(), T_wc[:3, 3], atol=1e-9)
    # the desired joints put the camera at the desired pose, standoff m in front of the plate
    sim.reset(sim.q_desired)
    T = _true_pose(sim.camera(), sim.target_pose())
    assert np.allclose(T, sim.scene.desired_target_in_camera, atol=1e-9)
    assert T[2, 3] == pytest.approx(sim.scene.standoff, abs=1e-9)


def test_the_dots_are_found_in_order_within_a_quarter_pixel_of_their_true_centres(sim, starts):
    worst = 0.0
    for q in [sim.q_desired, *starts]:
        sim.reset(q)
        cam = sim.camera()
        uv, vis = sf.DotTracker(sim.target).update(sim.render())
        assert vis.all()
        truth = cam.project(sim.target.points_in(sim.target_pose()))
        err = np.linalg.norm(uv - truth, axis=1)
        # in the target's order: each found dot is nearest its own true centre, far from the others
        others = np.linalg.norm(uv[:, None] - truth[None], axis=2) + np.diag(np.full(4, np.inf))
        assert np.all(others.min(axis=1) > 20.0)
        worst = max(worst, err.max())
    assert worst < CENTROID_PX


def test_the_pnp_pose_of_the_dots_matches_the_scene(sim, starts):
    for q in starts[:5]:
        sim.reset(q)
        cam = sim.camera()
        uv, vis = sf.DotTracker(sim.target).update(sim.render())
        T = sf.dot_pose(cam, sim.target, uv, vis)
        truth = _true_pose(cam, sim.target_pose())
        assert np.linalg.norm(T[:3, 3] - truth[:3, 3]) < 2e-3                      # m, at 0.3-0.45 m
        assert np.arccos(np.clip((np.trace(T[:3, :3].T @ truth[:3, :3]) - 1) / 2, -1, 1)) < 0.01   # rad
        # the depths the CURRENT interaction gets: the dots' z in that pose
        assert np.abs(sim.target.points_in(T)[:, 2] - sim.target.points_in(truth)[:, 2]).max() < 2e-3


def test_the_tracker_keeps_the_order_while_the_target_moves_and_reports_lost_dots(sim):
    path = sl.circle_path(sim.scene.target_pose, 0.04, 2.0)
    sim.path = path
    try:
        tr = sf.DotTracker(sim.target)
        sim.reset(sim.q_desired)
        for k in range(40):                       # a quarter turn in 20 steps, 2 mm per step
            sim.t = 0.02 * k
            sim.reset(sim.q_desired, sim.t)
            uv, vis = tr.update(sim.render())
            truth = sim.camera().project(sim.target.points_in(sim.target_pose()))
            assert vis.all() and np.linalg.norm(uv - truth, axis=1).max() < CENTROID_PX
        # the plate far to the side: no dot found, the tracker says so
        sim.path = lambda t: sim.scene.target_pose @ sl.twist_pose([0.6, 0, 0, 0, 0, 0])
        sim.reset(sim.q_desired)
        uv, vis = tr.update(sim.render())
        assert not vis.any() and np.isnan(uv).all()
    finally:
        sim.path = lambda t, T=sim.scene.target_pose.copy(): T
        sim.reset(sim.q_desired)


def test_random_starts_are_reproducible_reachable_and_keep_the_dots_inside(sim, starts):
    again = su.random_starts(sim, 10, seed=0)
    assert np.array_equal(starts, again)
    assert not np.allclose(starts, su.random_starts(sim, 10, seed=1))
    W, H = sim.scene.camera.image_size
    for q in starts:
        sim.reset(q)
        uv = sim.camera().project(sim.target.points_in(sim.target_pose()))
        assert np.all((uv > 12) & (uv < np.array([W, H]) - 13))
        assert np.abs(q - sim.q_desired).max() < 1.0                               # the branch of the desired joints


@pytest.mark.parametrize("unit", [1.0, 1000.0])
def test_the_free_camera_scene_finds_the_dots_at_both_scales(unit):
    # the same scene in m and in mm: the same image, the same dots, the PnP pose in that unit
    t = sf.DotTarget(centres=sf.DotTarget().centres * unit, radii=sf.DotTarget().radii * unit,
                     plate_half=0.09 * unit)
    sim = sl.FreeCameraSim(sl.scaled_camera(1.0), target=t, noise_sigma=0.0, blur_sigma=0.5)
    rng = np.random.default_rng(4)
    for _ in range(6):
        T = sl.twist_pose(np.r_[rng.uniform(-0.03, 0.03, 2) * unit, -0.35 * unit, 0, 0, 0]) @ \
            sl.twist_pose(np.r_[0, 0, 0, rng.uniform(-0.2, 0.2, 3)])
        sim.reset(T)
        cam = sim.camera()
        uv, vis = sf.DotTracker(t).update(sim.render())
        truth = cam.project(t.points_in(np.eye(4)))
        assert vis.all() and np.linalg.norm(uv - truth, axis=1).max() < CENTROID_PX
        P = sf.dot_pose(cam, t, uv, vis)
        assert np.linalg.norm(P[:3, 3] - _true_pose(cam, np.eye(4))[:3, 3]) < 2e-3 * unit


def test_find_dots_on_a_drawn_image_and_its_bad_input():
    # two discs drawn at known sub-pixel centres with anti-aliased rims (area coverage by 8x8
    # supersampling): the weighted centroids within 0.05 px; a blob on the border is dropped
    H, W, s = 60, 80, 8
    yy, xx = np.mgrid[0:H * s, 0:W * s]
    u, v = (xx + 0.5) / s - 0.5, (yy + 0.5) / s - 0.5
    ink = ((u - 20.3) ** 2 + (v - 30.7) ** 2 < 6.0 ** 2) | ((u - 55.55) ** 2 + (v - 20.2) ** 2 < 4.0 ** 2) | \
          ((u - 0.0) ** 2 + (v - 50.0) ** 2 < 5.0 ** 2)
    cover = ink.reshape(H, s, W, s).mean(axis=(1, 3))
    img = (220 - 200 * cover).round().astype(np.uint8)
    c, a = sf.find_dots(img)
    assert len(c) == 2 and a[0] > a[1]
    assert np.linalg.norm(c[0] - [20.3, 30.7]) < 0.05 and np.linalg.norm(c[1] - [55.55, 20.2]) < 0.05
    assert len(sf.find_dots(np.full((10, 10), 200, np.uint8))[0]) == 0
    with pytest.raises(ValueError, match="grey"):
        sf.find_dots(np.zeros((3, 3, 3), np.uint8))
    with pytest.raises(ValueError, match="threshold"):
        sf.find_dots(img, threshold=0)
