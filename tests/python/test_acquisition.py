"""Acquiring the target in cgakin.sim.ClosedLoop on images: from starts where the
target is in one image only and in none, on our renderer and in MuJoCo, for the
three laws; a target that jumps out of view is found again; the hand-over's
bound.  Truth: the simulators' ground truth (the target's true projections
against the pixels of the head's own fixation point at the target's depth,
cgakin.sim.loop.desired_pixels) -- the loop sees only the images.  MuJoCo is
required: its tests fail without it."""
import math
import os
import pickle

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin import control, sim, vision  # noqa: E402
from cgakin.sim.paths import TargetPath  # noqa: E402
from cgakin.sim_mujoco import MujocoSim  # noqa: E402

K_SMALL = np.array([[300.0, 0.0, 159.5], [0.0, 300.0, 119.5], [0.0, 0.0, 1.0]])
TARGET = np.array([-0.22, 0.52, 0.95])  # the ball of the report: left of the head, above the cameras


def small_head():
    """The default head's field of view at 320 x 240 (f = 300 px)."""
    return control.StereoHead(camera=vision.Camera(K_SMALL, image_size=(320, 240)))


def _seen(cam, p, r_px=12.0):
    """1: the ball wholly in the image, -1: wholly out (or behind), 0: on the edge."""
    x = cam.R @ p + cam.t.ravel()
    if x[2] <= 0:
        return -1
    u, v = cam.project(p[None])[0]
    w, h = cam.image_size
    if r_px <= u <= w - 1 - r_px and r_px <= v <= h - 1 - r_px:
        return 1
    return -1 if (u < -r_px or u > w - 1 + r_px or v < -r_px or v > h - 1 + r_px) else 0


def starts(head, target, want, spread, n, seed):
    """n starts within `spread` rad where the (left, right) sightings are `want` (either order)."""
    rng, out = np.random.default_rng(seed), []
    while len(out) < n:
        q = rng.uniform(-spread, spread, 2) * (1.0, 0.6)
        rig = head.rig(q)
        s = (_seen(rig.left, target), _seen(rig.right, target))
        if s == want or s[::-1] == want:
            out.append(q)
    return out


def fixated_from(h, tol=1.0):
    """The first step from which the true pixel error stays below tol in both images (None: never)."""
    ok = np.all(h.pixel_error < tol, axis=1)
    bad = np.flatnonzero(~ok)
    k = 0 if bad.size == 0 else bad[-1] + 1
    return None if k >= h.steps else int(k)


def handover_jump(h):
    """The largest change of a joint rate (rad/s) between two frames at a change of phase."""
    ch = [k for k in range(1, h.steps) if h.phase[k] != h.phase[k - 1]]
    return max((float(np.abs(h.rates[k] - h.rates[k - 1]).max()) for k in ch), default=0.0)


def laws(head):
    return {"feedback": (control.PanTiltController(head, gain=4.0), 3),
            "pseudo_inverse": (control.PanTiltController(head, gain=4.0), 2),
            "ibvs": (control.IbvsController(head, gain=4.0), 2)}


@pytest.fixture(scope="module")
def renderer():
    return sim.RendererSim(small_head(), sim.StaticPoint(TARGET), wall="none")


# ------------------------------------------------------------------ our renderer
def test_target_in_one_image_is_acquired_and_fixated_on_the_renderer(renderer):
    """10 starts with the ball in one image only (2-DOF law), 3 each for the other laws:
    acquired from that camera, fixated within 1 px within 40 steps (1.6 s)."""
    head = renderer.head
    qs = starts(head, TARGET, (1, -1), 0.7, 10, seed=1)
    runs = [("pseudo_inverse", q) for q in qs] + [(law, q) for law in ("feedback", "ibvs") for q in qs[:3]]
    for law, q0 in runs:
        ctl, dof = laws(head)[law]
        h = sim.ClosedLoop(renderer, ctl, dt=0.04, dof=dof).run(60, q0=q0)
        k = fixated_from(h)
        print(f"{law} q0 {np.round(q0, 3)}: phases {h.phase[:3]}, fixated from {k}, jump {handover_jump(h):.3f}")
        assert h.phase[0] == "acquiring" and "searching" not in h.phase
        assert k is not None and k <= 40
        assert handover_jump(h) <= 1.0  # |delta| / (N + 1), |delta| <= 2 max_rate, N = 5


def test_the_papers_loop_holds_where_the_acquiring_loop_fixates(renderer):
    q0 = starts(renderer.head, TARGET, (1, -1), 0.7, 1, seed=1)[0]
    ctl = control.PanTiltController(renderer.head, gain=4.0)
    h = sim.ClosedLoop(renderer, ctl, dt=0.04, acquisition=False).run(20, q0=q0)
    assert set(h.phase) == {"holding"} and set(h.status) == {"no_target"}
    assert np.all(h.rates == 0.0)


def test_target_in_neither_image_is_searched_for_and_fixated_on_the_renderer(renderer):
    """10 starts with the ball outside both images, up to 1.1 rad away: the spiral
    (2.5 rad/s) finds it, then fixation within 1 px within 200 steps (8 s)."""
    head = renderer.head
    acq = control.Acquisition(head, pattern=control.SpiralSearch(head, speed=2.5))
    ctl = control.PanTiltController(head, gain=4.0)
    for q0 in starts(head, TARGET, (-1, -1), 1.1, 10, seed=2):
        h = sim.ClosedLoop(renderer, ctl, dt=0.04, acquisition=acq).run(220, q0=q0)
        k = fixated_from(h)
        n_search = h.phase.count("searching")
        print(f"q0 {np.round(q0, 3)}: searching {n_search} steps, fixated from {k}, jump {handover_jump(h):.3f}")
        assert h.phase[0] == "searching" and h.status[0] == "searching"
        assert k is not None and k <= 200
        assert handover_jump(h) <= 1.0


class _Jump(TargetPath):
    """A ball that jumps at t_jump from a to b (out of view): the fastest motion there is."""

    def __init__(self, a, b, t_jump):
        self.a, self.b, self.t_jump = np.asarray(a, float), np.asarray(b, float), float(t_jump)

    def position(self, t):
        return (self.a if t < self.t_jump else self.b).copy()

    def velocity(self, t):
        return np.zeros(3)


def test_a_target_that_leaves_the_view_is_found_again_after_coasting():
    head = small_head()
    b = np.array([0.9, 0.35, 0.6])  # about 1 rad to the side: in neither image after the jump
    s = sim.RendererSim(head, _Jump(TARGET, b, 2.0), wall="none")
    acq = control.Acquisition(head, coast=3, pattern=control.SpiralSearch(head, speed=2.5))
    h = sim.ClosedLoop(s, control.PanTiltController(head, gain=4.0), dt=0.04, acquisition=acq).run(300)
    k_jump = int(np.searchsorted(h.t, 2.0))
    after = h.phase[k_jump:]
    assert after[:3] == ["coasting"] * 3 and "searching" in after
    k = fixated_from(h)
    print(f"jump at step {k_jump}: phases after {sorted(set(after))}, fixated again from {k}")
    assert k is not None and k <= k_jump + 200
    assert np.allclose(h.target[-1], b)


# ------------------------------------------------------------------ MuJoCo
@pytest.fixture(scope="module")
def mujoco_sim():
    s = MujocoSim(small_head(), target=sim.StaticPoint(TARGET))
    yield s
    s.close()


def test_the_report_start_is_fixated_by_all_three_laws_in_mujoco(mujoco_sim):
    """The report: head at (0.25, -0.15), the ball outside the left image and inside the
    right; all three laws held for 40 steps.  Now each fixates within 1 px within 80 steps."""
    mujoco_sim.reset((0.25, -0.15))
    assert list(mujoco_sim.truth()["visible"]) == [False, True]  # the ball's centre: right image only
    for law, (ctl, dof) in laws(mujoco_sim.head).items():
        h = sim.ClosedLoop(mujoco_sim, ctl, dt=0.02, dof=dof).run(100, q0=(0.25, -0.15))
        k = fixated_from(h)
        print(f"{law}: phases {h.phase[:3]}, fixated from {k}, final {h.pixel_error[-1].max():.3f} px")
        assert h.phase[0] == "acquiring"
        assert k is not None and k <= 80


def test_one_image_and_no_image_starts_are_fixated_in_mujoco(mujoco_sim):
    """10 starts of each case (3-DOF law; MuJoCo's velocity servos, 25 Hz): one image
    within 45 steps (1.8 s), neither within 140 steps (5.6 s)."""
    head = mujoco_sim.head
    ctl = control.PanTiltController(head, gain=4.0)
    acq = control.Acquisition(head, pattern=control.SpiralSearch(head, speed=2.5))
    cases = [((1, -1), 0.7, 3, 55, 45), ((-1, -1), 1.0, 4, 150, 140)]
    for want, spread, seed, steps, bound in cases:
        for q0 in starts(head, TARGET, want, spread, 10, seed):
            h = sim.ClosedLoop(mujoco_sim, ctl, dt=0.04, dof=3, acquisition=acq).run(steps, q0=q0)
            k = fixated_from(h)
            print(f"{want} q0 {np.round(q0, 3)}: first phase {h.phase[0]}, fixated from {k}")
            assert h.phase[0] == ("acquiring" if want == (1, -1) else "searching")
            assert k is not None and k <= bound


# ------------------------------------------------------------------ the pieces from Python
def test_spiral_and_acquisition_pickle_and_answer_alike():
    head = small_head()
    s = control.SpiralSearch(head, speed=2.0)
    s2 = pickle.loads(pickle.dumps(s))
    assert s2.pitch == s.pitch == pytest.approx(math.atan(120 / 300), abs=1e-15)
    q, qd = s.reference((0.1, 0.2), 1.3)
    q2, qd2 = s2.reference((0.1, 0.2), 1.3)
    assert np.array_equal(q, q2) and np.array_equal(qd, qd2)
    assert np.linalg.norm(qd) == pytest.approx(2.0, rel=1e-12)  # the stated speed, unclamped
    a = control.Acquisition(head, coast=2, prior_distance=0.9)
    a2 = pickle.loads(pickle.dumps(a))
    assert a2.options == a.options and a2.phase == "holding"
    assert a.update(False, False, False, False, (0.1, 0.2)) == "searching"
    rig = head.rig(np.array([0.1, 0.2]))
    p = a.ray_target(rig, 1, (10.0, 20.0))
    assert np.linalg.norm(p - np.asarray(rig.right.center).ravel()) == pytest.approx(0.9, rel=1e-12)
    assert np.allclose(rig.right.project(p[None])[0], (10.0, 20.0), atol=1e-9)
