"""The grasp loop of section 10 on images rendered by the StereoRenderer.

Truths: the simulator's ground truth -- the box's true corners (so the true grasping
circle, built by numpy: the circumcentre of the base corners, lifted halfway to the top
along the base normal) and the true gripper pose (Arm5.fk at the simulator's joints) --
against the loop, which sees only the images.  The markers' rendered centroids against
the projections of the Arm5.fk-carried markers.

Bounds: from 6 random starts (fixed seeds; 2 more with every length in millimetres) the loop converges (two consecutive steps
with the measured circles within 1.5 mm and 0.02 rad) within 30 steps; the TRUE errors
then are <= 4 mm (centre distance) and <= 0.04 rad (axis angle: the three base corners
are 5 cm apart, a 0.1 mm triangulation error tilts their plane by ~0.01 rad, and the
silhouette corners' sub-pixel bias adds a few hundredths), and never diverge: the true
distance never rises more than 5 mm above its start and ends below 5 % of it.
"""
import numpy as np
import pytest

from cgakin import manipulation as mp
from cgakin import vision
from cgakin.control import StereoHead
from cgakin.sim import GraspLoop, GraspSim
from cgakin.sim.grasp_loop import grasp_corner_indices, marker_centroids, measure
from cgakin.sim.grasp_sim import MARKERS_IN_TOOL, box_corners, yaw_pose

Q_HEAD = [-0.19, 0.37]
Q_START = np.array([0.3, 0.6, 1.2, 0.0, 0.8])
MAX_STEPS = 30
TOL_TRUE_DISTANCE, TOL_TRUE_ANGLE = 4e-3, 0.04


def make_sim():
    return GraspSim(StereoHead())  # 640 x 480, f = 600 px


def make_loop(sim, prior_error=(0.003, -0.002, 0.03), **kw):
    dx, dz, dyaw = prior_error  # a coarse object model, not the truth
    return GraspLoop(sim, sim.arm, sim.world_from_arm, sim.box_half, sim.box_pose @ yaw_pose((dx, 0, dz), dyaw), **kw)


def true_grasping_circle(C, idx):
    """Centre and axis by numpy: circumcentre of x1..x3, normal towards the base, lifted by h/2."""
    x1, x2, x3, x4 = C[idx]
    a, b = x2 - x1, x3 - x1
    n = np.cross(a, b)
    n /= np.linalg.norm(n)
    M = np.array([a, b, n])
    cc = x1 + np.linalg.solve(M, [a @ a / 2, b @ b / 2, 0.0])
    h = (x4 - x1) @ n
    n_axis = -np.sign(h) * n  # from the top corner towards the base
    return cc + 0.5 * h * n, n_axis


def test_markers_move_with_arm5_fk():
    sim = make_sim()
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(4):
        q = Q_START + rng.uniform(-0.3, 0.3, 5)
        sim.reset(q_head=Q_HEAD, q_arm=q)
        G = sim.world_from_arm @ sim.arm.fk(q)  # independent: the arm's FK, not the sim's markers()
        M = MARKERS_IN_TOOL @ G[:3, :3].T + G[:3, 3]
        left, right = sim.render()
        for img, cam in ((left, sim.rig().left), (right, sim.rig().right)):
            p = cam.project(M)
            uv, ok = marker_centroids(img, p, 5.0, 200.0)
            assert ok.all()
            worst = max(worst, np.linalg.norm(uv - p, axis=1).max())
    assert worst < 0.5  # a shaded ball: its weighted centroid sits up to ~0.4 px off its centre's projection


@pytest.mark.parametrize("seed", range(6))
def test_grasp_loop_converges_on_rendered_images(seed):
    sim = make_sim()
    rng = np.random.default_rng(seed)
    sim.reset(q_head=Q_HEAD, q_arm=Q_START + rng.uniform(-0.25, 0.25, 5))
    loop = make_loop(sim)
    steps = loop.run(MAX_STEPS)
    assert steps[-1].status == "converged", [s.status for s in steps]
    assert len(steps) <= MAX_STEPS
    assert all(s.status in ("moving", "converged") for s in steps)
    tr = sim.truth()
    T = np.linalg.inv(sim.world_from_arm)
    C = tr["box_corners"] @ T[:3, :3].T + T[:3, 3]
    c, n = true_grasping_circle(C, loop._corner_idx)
    G = sim.arm.fk(sim.q_arm)
    assert np.linalg.norm(G[:3, 3] - c) <= TOL_TRUE_DISTANCE
    assert np.arccos(np.clip(G[:3, 2] @ n, -1, 1)) <= TOL_TRUE_ANGLE
    d = np.array([s.true_distance for s in steps])
    assert d.max() <= d[0] + 5e-3 and d[-1] <= 0.05 * d[0]


def test_corner_indices_are_x1_x2_x3_on_the_base_and_x4_above_x2():
    T = yaw_pose((0.1, 0.025, 0.8), 0.6)
    C = box_corners(T, 0.025)
    idx = grasp_corner_indices(T, 0.025, np.array([0.05, 0.35, 0.0]))
    x1, x2, x3, x4 = C[idx]
    np.testing.assert_allclose([x1[1], x2[1], x3[1], x4[1]], [0, 0, 0, 0.05], atol=1e-15)
    np.testing.assert_allclose([np.linalg.norm(x2 - x1), np.linalg.norm(x3 - x1)], [0.05, 0.05], atol=1e-15)
    np.testing.assert_allclose(x4 - x2, [0, 0.05, 0], atol=1e-15)
    base = C[[i for i in range(8) if C[i][1] < 0.01]]
    assert np.linalg.norm(x1 - [0.05, 0.35, 0.0]) == pytest.approx(np.linalg.norm(base - [0.05, 0.35, 0], axis=1).min())


class _OneEyeBlind:
    """The simulator with the right image replaced by a flat grey one (an occluded camera)."""

    def __init__(self, sim):
        self.sim = sim

    def __getattr__(self, name):
        return getattr(self.sim, name)

    def render(self):
        left, right = self.sim.render()
        return left, np.full_like(right, 150)


def test_corners_not_found_in_one_image_is_a_verdict():
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    loop = make_loop(_OneEyeBlind(sim))
    step = loop.iterate()
    assert step.status == "lost"
    missing = step.measurement.missing
    assert {("x1", "right"), ("x2", "right"), ("x3", "right"), ("x4", "right")} <= set(missing)
    assert not any(img == "left" for _, img in missing)
    np.testing.assert_array_equal(sim.q_arm, Q_START)  # the arm is held
    steps = loop.run(5)
    assert len(steps) == 1 and steps[0].status == "lost"
    # the measurement alone: same verdict, NaN points rather than a guess
    rig = sim.rig()
    left, right = sim.render()
    idx = grasp_corner_indices(sim.box_pose, sim.box_half, rig.left.center)
    G = sim.world_from_arm @ sim.arm.fk(Q_START)
    m = measure(left, np.zeros_like(right), rig, np.linalg.inv(sim.world_from_arm), sim.box_pose, sim.box_half, idx,
                MARKERS_IN_TOOL @ G[:3, :3].T + G[:3, 3])
    assert m.status == "lost" and not m.corners_found and np.all(np.isnan(m.x))
    assert ("marker0", "right") in m.missing


def test_detected_corners_are_the_true_corners():
    """Each of x1..x4 found within 1 px of the projection of the true corner (both images): the
    Harris response of a convex silhouette corner peaks 0.6-0.9 px inside it (measured here)."""
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    rig = sim.rig()
    left, right = sim.render()
    idx = grasp_corner_indices(sim.box_pose, sim.box_half, rig.left.center)
    X = box_corners(sim.truth()["box"], sim.box_half)[idx]
    for img, cam in ((left, rig.left), (right, rig.right)):
        det = vision.detect_corners(img, max_corners=300, quality=0.01, min_distance=3)
        p = cam.project(X)
        d = np.linalg.norm(det[None] - p[:, None], axis=2).min(axis=1)
        assert d.max() < 1.0, d


def test_grasp_experiment_writes_figures_and_numbers(tmp_path):
    import json

    from cgakin.experiments.__main__ import main

    out = tmp_path / "grasp"
    assert main(["grasp", "--out", str(out), "--starts", "1"]) == 0
    for f in ("grasp_3d.png", "grasp_errors.png", "grasp_frames.png"):
        assert (out / f).stat().st_size > 10_000
    r = json.loads((out / "results.json").read_text())
    run = r["runs"][0]
    assert run["status"] == "converged" and run["steps"] <= MAX_STEPS
    assert run["final_true_distance_m"] <= TOL_TRUE_DISTANCE and run["final_true_angle_rad"] <= TOL_TRUE_ANGLE
    assert main(["grasp", "--out", str(out), "--starts", "0"]) == 2


@pytest.mark.parametrize("seed", range(2))
def test_grasp_loop_converges_in_millimetres(seed):
    """The same scene and loop with every length in mm (head, arm, box, markers, radius rho):
    the same bounds, scaled."""
    from cgakin import Arm5
    from cgakin.ik import PanTilt

    s = 1000.0
    head = StereoHead(PanTilt(0.30 * s, 0.05 * s), 0.12 * s, StereoHead().camera)
    sim = GraspSim(head, arm=Arm5(0.125 * s, 0.10 * s, 0.20 * s, 0.15 * s, 0.08 * s),
                   world_from_arm=yaw_pose((-0.40 * s, 0.0, 0.90 * s)), box_half=0.025 * s,
                   box_in_arm=(0.24 * s, -0.08 * s), marker_radius=0.006 * s, units=s)
    rng = np.random.default_rng(seed)
    sim.reset(q_head=Q_HEAD, q_arm=Q_START + rng.uniform(-0.25, 0.25, 5))
    prior = sim.box_pose @ yaw_pose((3.0, 0, -2.0), 0.03)
    loop = GraspLoop(sim, sim.arm, sim.world_from_arm, sim.box_half, prior, rho=0.03 * s,
                     markers_in_tool=sim.markers_in_tool)
    steps = loop.run(MAX_STEPS)
    assert steps[-1].status == "converged", [s_.status for s_ in steps]
    assert steps[-1].true_distance <= TOL_TRUE_DISTANCE * s and steps[-1].true_angle <= TOL_TRUE_ANGLE
    d = np.array([s_.true_distance for s_ in steps])
    assert d.max() <= d[0] + 5e-3 * s and d[-1] <= 0.05 * d[0]


def test_every_step_measures_the_true_circles():
    """The bound (C++) iteration at every step of a run against the simulator's truth: the
    gripper pose fitted to the markers against Arm5.fk at the simulated joints (3 mm, 0.06 rad:
    markers 7 cm apart triangulated at ~0.9 m, some crowded by the box on the way), the
    grasping circle against the numpy circle of the true corners (1.5 mm, 0.04 rad), and the
    commanded joints against the controller's next circle by FK (1e-9)."""
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START + np.array([0.1, -0.2, 0.15, 0.2, -0.1]))
    loop = make_loop(sim)
    steps = loop.run(MAX_STEPS)
    assert steps[-1].status == "converged" and len(steps) <= MAX_STEPS
    T = np.linalg.inv(sim.world_from_arm)
    C = sim.truth()["box_corners"] @ T[:3, :3].T + T[:3, 3]
    c_true, n_true = true_grasping_circle(C, loop._corner_idx)
    for s in steps:
        assert s.status in ("moving", "converged")
        G_true = sim.arm.fk(s.q)  # the joints of that step
        G = s.measurement.gripper
        assert np.linalg.norm(G[:3, 3] - G_true[:3, 3]) <= 3e-3
        assert np.arccos(np.clip(G[:3, 2] @ G_true[:3, 2], -1, 1)) <= 0.06
        g = mp.circle_frame(s.z_t)
        assert np.linalg.norm(g.center - c_true) <= 1.5e-3
        assert np.arccos(np.clip(g.normal @ n_true, -1, 1)) <= TOL_TRUE_ANGLE
        if s.status == "moving":
            np.testing.assert_allclose(sim.arm.fk(s.step.q)[:3, 3], s.step.next.center, atol=1e-9)


def test_loop_core_pickles_with_its_state():
    """The loop's C++ state (the chosen corners, the held object) survives pickling: a clone
    taken mid-run steps exactly as the original on the same frames."""
    import pickle

    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    loop = make_loop(sim)
    for _ in range(3):
        loop.iterate()
    clone = pickle.loads(pickle.dumps(loop._core))
    assert clone.held_count == loop._core.held_count == 3
    np.testing.assert_array_equal(clone.corner_index, loop._corner_idx)
    left, right = sim.render()
    a = loop._core.step(sim.rig(), left, right, sim.q_arm)
    b = clone.step(sim.rig(), left, right, sim.q_arm)
    assert a["status"] == b["status"] == "moving"
    np.testing.assert_array_equal(a["q_command"], b["q_command"])
    assert clone.options == loop._core.options


def test_bound_loop_rejects_bad_input():
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    loop = make_loop(sim)
    core, rig = loop._core, sim.rig()
    left, right = sim.render()
    q = sim.q_arm
    with pytest.raises(ValueError, match="left: expected a uint8 image"):
        core.step(rig, left.astype(float), right, q)
    with pytest.raises(ValueError, match="right: expected a grey image"):
        core.step(rig, left, np.dstack([right] * 3), q)
    with pytest.raises(ValueError, match="640 x 480"):
        core.step(rig, left, np.ascontiguousarray(right[:240, :320]), q)
    with pytest.raises(ValueError, match=r"q: expected shape \(5,\)"):
        core.step(rig, left, right, q[:4])
    with pytest.raises(ValueError, match="q contains NaN"):
        core.step(rig, left, right, np.array([0.3, np.nan, 1.2, 0.0, 0.8]))
    assert core.corner_index is None  # bad input changed no state
    scaled = sim.world_from_arm.copy()
    scaled[:3, :3] *= 1.01
    with pytest.raises(ValueError, match="world_from_arm: expected a rigid pose"):
        GraspLoop(sim, sim.arm, scaled, sim.box_half, sim.box_pose)
    with pytest.raises(ValueError, match="markers_in_tool: expected three non-collinear"):
        GraspLoop(sim, sim.arm, sim.world_from_arm, sim.box_half, sim.box_pose, markers_in_tool=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="rho"):
        GraspLoop(sim, sim.arm, sim.world_from_arm, sim.box_half, sim.box_pose, rho=0.0)


# ---- the corners' checks: a lost target is a status, never a measurement (grasp_measurement.hpp)
UNCHECKED = {"min_corner_strength": 0.0, "max_ray_gap_px": 1e9, "model_px": 1e9}  # the gated search alone


def clear_of_gripper(loop, sim, q):
    """The loop's rule for a clean frame, by numpy: no predicted marker (Arm5.fk at q) within
    clear_px of a prior corner's projection in either image."""
    X = box_corners(loop.box_prior, loop.box_half)[loop._corner_idx]
    G = loop.world_from_arm @ sim.arm.fk(q)
    M = loop.markers_in_tool @ G[:3, :3].T + G[:3, 3]
    rig = sim.rig()
    for cam in (rig.left, rig.right):
        d = np.linalg.norm(cam.project(X)[:, None] - cam.project(M)[None], axis=2)
        if d.min() < loop.clear_px:
            return False
    return True


class _SceneSim(GraspSim):
    """GraspSim with the box absent (box=False), a floor of another contrast, and extra boxes
    (center, half, rotation, grey) drawn in front."""

    def __init__(self, *a, box=True, floor_contrast=12.0, extra=(), **kw):
        self._box, self._contrast, self._extra = box, floor_contrast, list(extra)
        super().__init__(*a, **kw)

    def _ball_scene(self, p):
        s = vision.Scene()
        u = self.units
        s.set_background(True, origin=(-2.0 * u, 0.0, 0.2 * u), axis_u=(4.0 * u, 0.0, 0.0), axis_v=(0.0, 0.0, 3.0 * u),
                         contrast=self._contrast, base=150.0, seed=3)
        if self._box:
            s.add_box(center=self.box_pose[:3, 3], half_size=(self.box_half,) * 3, rotation=self.box_pose[:3, :3],
                      color=(30, 30, 30))
        for c, h, R, g in self._extra:
            s.add_box(center=c, half_size=(h,) * 3, rotation=R, color=(g,) * 3)
        for m in self.markers():
            s.add_ball(center=m, radius=self.marker_radius, color=(self.marker_grey,) * 3)
        return s


def _held_then(loop, sim, other):
    """One clean step on sim, then one on `other` (same joints): (first step, second step, the
    held object before and after, the held counts before and after)."""
    s1 = loop.iterate()
    assert s1.measurement.corners == "found" and loop._core.held_count == 1
    before = loop._core.held_x.copy()
    other.reset(q_head=Q_HEAD, q_arm=sim.q_arm)
    loop.sim = other
    s2 = loop.iterate()
    return s1, s2, before, loop._core.held_x, loop._core.held_count


@pytest.mark.parametrize("contrast,noise", [(12.0, 1.0), (12.0, 4.0), (120.0, 2.0)])
def test_box_absent_on_a_textured_noisy_floor_is_lost(contrast, noise):
    """Without the box the gated search alone takes floor or noise corners for the box's (the
    defect, checked); with the checks the corners are lost with a reason, the step is lost
    (nothing held yet) and, on a loop holding the object, the held estimate is unchanged."""
    absent = _SceneSim(StereoHead(), box=False, floor_contrast=contrast, noise_sigma=noise)
    absent.reset(q_head=Q_HEAD, q_arm=Q_START)
    bare = make_loop(absent, checks=UNCHECKED)
    assert bare.iterate().measurement.corners == "found"  # the defect is real in this frame
    absent.reset(q_head=Q_HEAD, q_arm=Q_START)
    loop = make_loop(absent)
    s = loop.iterate()
    assert s.status == "lost" and s.measurement.corners != "found" and s.measurement.reason
    assert not s.measurement.corners_found and loop._core.held_count == 0 and loop._core.held_x is None
    np.testing.assert_array_equal(absent.q_arm, Q_START)  # no motion
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    s1, s2, before, after, count = _held_then(make_loop(sim), sim, absent)
    assert s2.measurement.corners != "found" and s2.object_held and count == 1
    np.testing.assert_array_equal(after, before)


def test_corner_hidden_by_a_distractor_is_lost():
    """x1 hidden behind a grey cube 3 cm nearer, turned 45 degrees about the view axis, its top
    corner 2.5 px above x1's projection: its corner passes the gated search (checked) and the
    box model rejects it (residual > tolerance, named in the reason)."""
    sim = make_sim()
    sim.reset(q_head=Q_HEAD, q_arm=Q_START)
    rig = sim.rig()
    idx = grasp_corner_indices(sim.box_pose, sim.box_half, rig.left.center)
    x1 = box_corners(sim.box_pose, sim.box_half)[idx[0]]
    R = np.asarray(rig.left.R)
    right, down, fwd = R[0], R[1], R[2]
    mid = 0.5 * (rig.left.center + rig.right.center)
    r = np.linalg.norm(x1 - mid)
    near = r - 0.03
    D = mid + near / r * (x1 - mid) - 2.5 * near / np.asarray(rig.left.K)[0, 0] * down
    h = 0.007
    Rd = np.column_stack([(right + down) / np.sqrt(2), (down - right) / np.sqrt(2), fwd])
    hidden = _SceneSim(StereoHead(), extra=[(D + h * np.sqrt(2) * down + h * fwd, h, Rd, 90)])
    hidden.reset(q_head=Q_HEAD, q_arm=Q_START)
    bare = make_loop(hidden, checks=UNCHECKED)
    b = bare.iterate().measurement
    assert b.corners == "found"
    T = np.linalg.inv(sim.world_from_arm)
    assert np.linalg.norm(b.x[0] - (T[:3, :3] @ x1 + T[:3, 3])) > 0.02  # the distractor's corner, not x1
    hidden.reset(q_head=Q_HEAD, q_arm=Q_START)
    loop = make_loop(hidden)
    s = loop.iterate()
    m = s.measurement
    assert s.status == "lost" and m.corners == "off_model" and m.model_residual > m.model_tolerance
    assert "inconsistent with the box model" in m.reason
    assert {("x1", "geometry"), ("x4", "geometry")} <= set(m.missing)
    s1, s2, before, after, count = _held_then(make_loop(sim), sim, hidden)
    assert s2.measurement.corners == "off_model" and s2.object_held and count == 1
    np.testing.assert_array_equal(after, before)
    assert s2.status in ("moving", "converged")  # on the held object


@pytest.mark.parametrize("seed", range(3))
def test_no_good_frame_is_rejected(seed):
    """Every step of a converging run whose corners are clear of the gripper (the loop's clean
    frames) has them found and fitting the box model, and triangulated within 3 mm of the truth;
    the checks' numbers within their bounds."""
    sim = make_sim()
    rng = np.random.default_rng(seed)
    sim.reset(q_head=Q_HEAD, q_arm=Q_START + rng.uniform(-0.25, 0.25, 5))
    loop = make_loop(sim)
    steps = loop.run(MAX_STEPS)
    assert steps[-1].status == "converged"
    T = np.linalg.inv(sim.world_from_arm)
    X = sim.truth()["box_corners"][loop._corner_idx] @ T[:3, :3].T + T[:3, 3]
    clear = [clear_of_gripper(loop, sim, s.q) for s in steps]
    assert sum(clear) >= 5
    for s, c in zip(steps, clear):
        m = s.measurement
        if c:
            assert m.corners == "found", m.reason
            assert m.ray_gap_px <= m.max_ray_gap_px and m.model_residual <= m.model_tolerance
            assert np.linalg.norm(m.x - X, axis=1).max() <= 3e-3
