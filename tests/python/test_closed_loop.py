"""The closed loop of section 9.5-9.6 on rendered images (cgakin.sim.loop).

Every step renders the stereo pair from the head's pose, tracks the ball in
both images, triangulates, runs the controller and moves the head; the truth
is the renderer's: the ball centre's true projection and where a fixated
point projects (the point of the optical axis at the ball's depth).  Images
are 160 x 120 (f = 150 px) to keep the suite fast.

Stated bounds (gain k = 8 /s, dt = 0.04 s, so k dt = 0.32):
* a still ball is fixated within 1 px in both images in <= 15 steps from
  each of four starts (initial errors 20-56 px: the exactly linearized error
  decays as (1 - k dt)^n, which needs 8-11 steps; the rest is margin for the
  tracker's ~0.1 px bias and the first step's rate saturation), and the
  error stays within 1.1 e0 (1 - k dt)^n + 0.5 px on the way;
* a ball moving at angular speed w is followed with the lag of a
  proportional law, w / k rad: the error after the transient is bounded by
  1.5 f w_max / k + 1 px;
* the joint trajectory is smoother than the measured target's (mean squared
  second difference at most half of the measured path's in joint angles, a
  fifth in space for the focus of attention of the 3-DOF law).
"""
import math

import numpy as np
import pytest

from cgakin import sim as S
from cgakin.control import IbvsController, PanTiltController
from cgakin.sim.loop import TRACKER_PAPER, ClosedLoop
from cgakin.sim.scenarios import measured_joint_path, msd2, score

from _sim_support import P2, small_head

K, DT, F = 8.0, 0.04, 150.0
STARTS = [(0.0, 0.0), (0.25, -0.1), (-0.1, 0.2), (0.3, 0.15)]


@pytest.fixture(scope="module")
def head():
    return small_head()


def laws(head):
    return [("feedback", PanTiltController(head, gain=K, max_rate=2.0), 3),
            ("pseudo_inverse", PanTiltController(head, gain=K, max_rate=2.0), 2),
            ("ibvs", IbvsController(head, gain=K, max_rate=2.0), 2)]


def run(head, target, steps, q0=(0.0, 0.0), ctl=None, dof=3, **kw):
    sim_kw = {k: kw.pop(k) for k in ("noise_sigma", "blur_sigma") if k in kw}
    sim = S.RendererSim(head, target, rate_limit=(2.0, 2.0), **sim_kw)
    ctl = ctl if ctl is not None else PanTiltController(head, gain=K, max_rate=2.0)
    return ClosedLoop(sim, ctl, dt=DT, dof=dof, **kw).run(steps, q0=q0)


@pytest.mark.parametrize("q0", STARTS)
def test_a_still_ball_is_fixated_within_one_pixel(head, q0):
    target = S.StaticPoint(P2 + [0.12, 0.08, 1.0])
    for name, ctl, dof in laws(head):
        h = run(head, target, 25, q0, ctl, dof)
        e = h.pixel_error          # (N, 2) left, right
        emax = e.max(axis=1)
        assert h.found.all(), name
        assert emax[0] > 15, (name, emax[0])
        n = np.arange(len(emax))
        bound = 1.1 * emax[0] * (1 - K * DT) ** n + 0.5
        assert np.all(emax <= bound), (name, emax, bound)
        s = score(h, head)
        assert s["steps_to_fixate"] is not None and s["steps_to_fixate"] <= 15, (name, q0, emax)
        assert np.all(e[15:] <= 1.0), (name, e[15:])
        # and the 3D focus of attention of the 3-DOF law sits on the ball (triangulation at f = 150 px: cm)
        if dof == 3:
            assert np.linalg.norm(h.fixation[-1] - target.position(0)) < 0.03


@pytest.mark.parametrize("path", [S.Circle(P2 + [0, 0, 1.2], 0.15, 4.0),
                                  S.FigureEight(P2 + [0, 0, 1.2], (0.2, 0.1), 6.0)], ids=["circle", "figure8"])
@pytest.mark.parametrize("noise", [0.0, 0.5])
def test_a_moving_ball_is_tracked_with_bounded_error_and_a_smoother_head(head, path, noise):
    h = run(head, path, 100, pixel_noise=noise, seed=3)
    # the lag bound of a proportional law: w_max / k rad, w the ball's angular speed seen from the head
    t = np.linspace(0, 6, 601)
    w = [np.linalg.norm(np.cross(path.position(s) - P2, path.velocity(s))) / np.linalg.norm(path.position(s) - P2) ** 2
         for s in t]
    bound = 1.5 * F * max(w) / K + 1.0
    e = h.pixel_error.max(axis=1)
    assert h.found.all()
    assert e[25:].max() <= bound, (e[25:].max(), bound)
    assert e[25:].max() > 0.3 * F * max(w) / K  # it does lag: the bound is not vacuous
    # smoothness (section 9.6): the head's path against the measured target's
    q_meas = measured_joint_path(head, h.measured)
    assert msd2(h.q[25:]) < 0.5 * msd2(q_meas[25:]), (msd2(h.q[25:]), msd2(q_meas[25:]))
    assert msd2(h.fixation[25:]) < 0.2 * msd2(h.measured[25:]), (msd2(h.fixation[25:]), msd2(h.measured[25:]))


def test_a_ball_out_of_view_holds_the_head_and_says_so(head):
    # The paper's loop (no acquisition) holds; the default loop searches (test_acquisition.py).
    h = run(head, S.StaticPoint(P2 + [3.0, 0.0, 1.0]), 8, q0=(0.1, -0.05), acquisition=False)
    assert not h.found.any() and set(h.status) == {"no_target"} and set(h.phase) == {"holding"}
    assert np.all(h.rates == 0) and np.allclose(h.q, [0.1, -0.05])
    assert not h.visible.any() and np.all(np.isnan(h.measured))
    h = run(head, S.StaticPoint(P2 + [3.0, 0.0, 1.0]), 8, q0=(0.1, -0.05))
    assert set(h.status) == {"searching"} and set(h.phase) == {"searching"} and np.all(h.rates[1:] != 0)


class Hiding(S.TargetPath):
    """Still at `a`, but at `b` (out of view) for t in [t0, t1)."""

    def __init__(self, a, b, t0, t1):
        self.a, self.b, self.t0, self.t1 = np.asarray(a, float), np.asarray(b, float), t0, t1

    def position(self, t):
        return (self.b if self.t0 <= t < self.t1 else self.a).copy()

    def velocity(self, t):
        return np.zeros(3)


def test_a_ball_that_leaves_the_view_is_held_then_reacquired(head):
    a = P2 + [0.12, 0.08, 1.0]
    path = Hiding(a, P2 + [-3.0, 0.0, 1.0], 0.2, 0.6)  # steps 5-14 out of view
    h = run(head, path, 40, acquisition=False)  # the paper's loop: hold (the default searches)
    out = (h.t >= 0.2 - 1e-9) & (h.t < 0.6 - 1e-9)
    assert out.sum() == 10
    assert not h.found[out].any() and all(h.status[k] == "no_target" for k in np.nonzero(out)[0])
    assert np.all(h.rates[out] == 0)
    assert np.allclose(h.q[out], h.q[np.nonzero(out)[0][0]])  # held
    assert h.found[~out].all()
    assert h.pixel_error[-1].max() <= 1.0 and h.pixel_error[30:].max() <= 1.0


def test_dropped_frames_hold_and_the_loop_still_converges(head):
    target = S.StaticPoint(P2 + [0.12, 0.08, 1.0])
    h = run(head, target, 25, drop_steps=range(2, 7))
    for k in range(2, 7):
        assert h.status[k] == "no_target" and not h.found[k] and np.all(h.rates[k] == 0)
    assert np.allclose(h.q[2], h.q[6])
    s = score(h, head)
    assert s["steps_to_fixate"] is not None and s["steps_to_fixate"] <= 15 + 5
    # random drops (30 %)
    h = run(head, target, 40, drop_rate=0.3, seed=11)
    assert 5 < np.sum(~h.found) < 20
    assert np.all(h.rates[~h.found] == 0)
    assert h.pixel_error[-5:].max() <= 1.0


def test_measurement_noise_leaves_a_bounded_fixation_error(head):
    target = S.StaticPoint(P2 + [0.12, 0.08, 1.0])
    # 0.5 px of centroid noise: the law passes a fraction of it to the head
    h = run(head, target, 60, pixel_noise=0.5, seed=5)
    e = h.pixel_error[20:]
    assert np.sqrt(np.mean(e ** 2)) < 0.4 and e.max() < 1.0, (np.sqrt(np.mean(e ** 2)), e.max())
    # sensor noise and blur in the images themselves (8 grey levels)
    h = run(head, target, 25, noise_sigma=8.0, blur_sigma=0.8)
    assert h.found.all() and h.pixel_error[15:].max() <= 1.0


def test_the_papers_running_mean_loses_a_still_ball_and_stops_and_goes_on_a_moving_one(head):
    # Section 9.5 as printed: background = mean of the last frames, reset when the head moves.
    # (The paper's loop: without acquisition, which would search for the unseen ball.)
    h = run(head, S.StaticPoint(P2 + [0.12, 0.08, 1.0]), 12, tracker=TRACKER_PAPER, acquisition=False)
    assert not h.found.any() and np.all(h.rates == 0)  # the ball is part of the first background
    h = run(head, S.Circle(P2 + [0, 0, 1.2], 0.15, 4.0), 40, tracker=TRACKER_PAPER, acquisition=False)
    moved = np.any(h.rates != 0, axis=1)
    assert 5 < h.found.sum() < 35
    # the frame after a move is a fresh background: never a target there
    assert not np.any(h.found[1:] & moved[:-1])


def test_loop_bad_input(head):
    sim = S.RendererSim(head)
    ctl = PanTiltController(head)
    with pytest.raises(ValueError, match="Simulator"):
        ClosedLoop(object(), ctl)
    with pytest.raises(ValueError, match="dof"):
        ClosedLoop(sim, ctl, dof=4)
    with pytest.raises(ValueError, match="dof"):
        ClosedLoop(sim, IbvsController(head), dof=3)
    with pytest.raises(ValueError, match="dt"):
        ClosedLoop(sim, ctl, dt=-1)
    with pytest.raises(ValueError, match="drop_rate"):
        ClosedLoop(sim, ctl, drop_rate=2.0)
    with pytest.raises(ValueError, match="steps"):
        ClosedLoop(sim, ctl).run(0)


def test_coasting_keeps_the_last_rates_over_a_few_dropped_frames(head):
    path = S.Circle(P2 + [0, 0, 1.2], 0.15, 4.0)
    h = run(head, path, 40, drop_steps=[20, 30, 31, 32], coast=2)
    assert [h.status[k] for k in (20, 30, 31, 32)] == ["coasting", "coasting", "coasting", "no_target"]
    assert np.array_equal(h.rates[20], h.rates[19]) and np.array_equal(h.rates[31], h.rates[29])
    assert np.all(h.rates[32] == 0) and h.status[33] != "no_target"
    # over single drops, coasting keeps the joints as smooth as without drops; holding does not
    clean = run(head, path, 100)
    drops = list(range(30, 100, 7))
    held = run(head, path, 100, drop_steps=drops)
    coasted = run(head, path, 100, drop_steps=drops, coast=1)
    assert msd2(coasted.q[25:]) < 1.5 * msd2(clean.q[25:]) < msd2(held.q[25:]), (
        msd2(coasted.q[25:]), msd2(clean.q[25:]), msd2(held.q[25:]))
