"""The feed-forward of a moving target's velocity in the closed loop on rendered
images (``ClosedLoop(feedforward=True)``: a constant-velocity Kalman filter on the
triangulated target, its velocity fed to ``PanTiltController.step``).

Stated bounds (gain k = 8 /s, dt = 0.04 s; 160 x 120 images, f = 150 px, unless
said otherwise), after the transient (from step 25 of 100):

* without noise, from three starts, both laws (3-DOF and 2-DOF): the error is the
  discrete loop's residual of the target's acceleration, at most about
  f alpha dt / k (alpha the largest angular acceleration of the ball seen from the
  head: the filter's velocity lags by up to 0.8 alpha dt, and the rates are held over
  the step while the ball's velocity turns), plus the tracker's error on small
  images: RMS <= f alpha dt / k + 0.25 px and max <= f alpha dt / k + 1 px, where the
  proportional law alone lags by f omega / k (3.6 px RMS here);
* with 1 px of centroid noise (4 px at 640 x 480): RMS <= 1.5 px, max <= 3.5 px,
  at most 0.45 of the feedback law's RMS;
* at 640 x 480 on the scenarios of docs/control.md (``circle``, ``figure8``; 150
  steps, the RMS from step 50): RMS <= 1 px (0.74 and 0.66 measured), max <= 1.2 px,
  where the feedback law alone lags 14.4 and 12.7 px RMS; with 1 px of noise and
  10 % of the frames dropped (``circle_noisy``, ``figure8_noisy``, coasting over up
  to 3 frames) RMS <= 2.6 px (2.40 and 2.19 measured; 14.5 and 12.7 without the
  feed-forward); the filter's velocity is
  the ball's to 6 % of its speed across the optical axis and 15 % along it (RMS;
  the triangulated depth is 14 times rougher than the lateral position).
"""
import numpy as np
import pytest

from cgakin import sim as S
from cgakin.control import ConstantVelocityKalman, IbvsController, PanTiltController
from cgakin.sim.loop import ClosedLoop

from _sim_support import P2, small_head

K, DT, F = 8.0, 0.04, 150.0
STARTS = [(0.0, 0.0), (0.25, -0.1), (-0.1, 0.2)]
PATHS = {"circle": S.Circle(P2 + [0, 0, 1.2], 0.15, 4.0), "figure8": S.FigureEight(P2 + [0, 0, 1.2], (0.2, 0.1), 6.0)}


@pytest.fixture(scope="module")
def head():
    return small_head()


def angular_rates(path, t):
    """(omega_max, alpha_max): the largest angular speed and acceleration of the path seen
    from the head's centre p2, by central differences of its unit direction (rad/s, rad/s^2)."""
    h = 1e-3
    u = lambda s: (path.position(s) - P2) / np.linalg.norm(path.position(s) - P2)  # noqa: E731
    w = [np.linalg.norm(u(s + h) - u(s - h)) / (2 * h) for s in t]
    a = [np.linalg.norm(u(s + h) - 2 * u(s) + u(s - h)) / h ** 2 for s in t]
    return max(w), max(a)


def run(head, path, q0, dof, feedforward, steps=100, **kw):
    sim = S.RendererSim(head, path, rate_limit=(2.0, 2.0))
    loop = ClosedLoop(sim, PanTiltController(head, gain=K, max_rate=2.0), dt=DT, dof=dof, seed=3,
                      feedforward=feedforward, **kw)
    return loop.run(steps, q0=q0)


@pytest.mark.parametrize("name", sorted(PATHS))
@pytest.mark.parametrize("q0", STARTS)
def test_feedforward_removes_the_lag_of_a_moving_ball(head, name, q0):
    path = PATHS[name]
    w, a = angular_rates(path, np.linspace(0, 6, 601))
    residual = F * a * DT / K
    lagging = run(head, path, q0, 3, False).pixel_error.max(axis=1)[25:]
    for dof in (3, 2):
        h = run(head, path, q0, dof, True)
        e = h.pixel_error.max(axis=1)[25:]
        assert h.found.all() and set(h.phase[25:]) == {"tracking"}
        rms = float(np.sqrt(np.mean(e ** 2)))
        assert rms <= residual + 0.25, (dof, rms, residual)
        assert e.max() <= residual + 1.0, (dof, e.max(), residual)
        # the proportional law alone lags by about f omega / k; the feed-forward removes ~90 % of it
        assert np.sqrt(np.mean(lagging ** 2)) > 0.5 * F * w / K
        assert rms < 0.15 * np.sqrt(np.mean(lagging ** 2)), (dof, rms)  # the two laws lag alike without it


@pytest.mark.parametrize("name", sorted(PATHS))
@pytest.mark.parametrize("q0", STARTS[:2])
def test_feedforward_with_one_pixel_of_noise_is_bounded(head, name, q0):
    path = PATHS[name]
    fb = run(head, path, q0, 3, False, pixel_noise=1.0).pixel_error.max(axis=1)[25:]
    e = run(head, path, q0, 3, True, pixel_noise=1.0).pixel_error.max(axis=1)[25:]
    rms, rms_fb = float(np.sqrt(np.mean(e ** 2))), float(np.sqrt(np.mean(fb ** 2)))
    assert rms <= 1.5 and e.max() <= 3.5, (rms, e.max())
    assert rms <= 0.45 * rms_fb, (rms, rms_fb)


def test_without_feedforward_nothing_is_estimated(head):
    assert np.isnan(run(head, PATHS["circle"], (0.0, 0.0), 3, False, steps=5).velocity).all()


def test_a_given_filter_is_used_and_reset(head):
    path = PATHS["circle"]
    kf = ConstantVelocityKalman(3, 1.0, [0.002, 0.002, 0.02])  # the depth (world z) 10 times rougher
    kf.update([9.0, 9.0, 9.0])  # a stale state: the run resets it
    h = run(head, path, (0.0, 0.0), 3, True, steps=60, kalman=kf)
    assert kf.stage == 2
    assert np.allclose(h.velocity[-1], kf.velocity)
    v = path.velocity(h.t[-1])  # in the plane z = 1.2: across the optical axis
    assert np.linalg.norm(kf.velocity[:2] - v[:2]) < 0.15 * np.linalg.norm(v), (kf.velocity, v)
    assert np.linalg.norm(kf.position - h.target[-1]) < 0.02


def test_feedforward_options_bad_input(head):
    sim = S.RendererSim(head, PATHS["circle"])
    with pytest.raises(ValueError, match="IBVS"):
        ClosedLoop(sim, IbvsController(head), feedforward=True)
    with pytest.raises(ValueError, match="kalman"):
        ClosedLoop(sim, PanTiltController(head), feedforward=True, kalman=ConstantVelocityKalman(2, 1.0, 0.01))
    with pytest.raises(ValueError, match="kalman"):
        ClosedLoop(sim, PanTiltController(head), feedforward=True, kalman="kalman")


def test_full_size_scenarios_within_one_pixel():
    """The goal of the feed-forward on the scenarios of docs/control.md at 640 x 480."""
    from cgakin.experiments.pantilt import make_head
    from cgakin.sim.scenarios import run_scenario, scenario

    head = make_head(1.0)
    sim = S.RendererSim(head, rate_limit=(2.0, 2.0), seed=0)
    ctl = PanTiltController(head, gain=K, max_rate=2.0)
    for name in ("circle_noisy", "figure8_noisy"):  # 1 px of noise, 10 % of the frames dropped, coasting
        _, s = run_scenario(sim, ctl, scenario(name), dt=DT, dof=3, seed=0, feedforward=True, coast=3)
        assert s["rms_error_px"] <= 2.6, (name, s["rms_error_px"])
    for name in ("circle", "figure8"):
        sc = scenario(name)
        h, s = run_scenario(sim, ctl, sc, dt=DT, dof=3, seed=0, feedforward=True)
        assert s["rms_error_px"] <= 1.0 and s["max_error_px"] <= 1.2, (name, s["rms_error_px"], s["max_error_px"])
        # the filter's velocity against the path's: across the optical axis (world x, y) and along it
        truth = np.array([sc.target.velocity(t) for t in h.t])[sc.settle:]
        err = h.velocity[sc.settle:] - truth
        speed = np.sqrt(np.mean(np.sum(truth ** 2, axis=1)))
        assert np.all(np.isfinite(err))
        assert np.sqrt(np.mean(np.sum(err[:, :2] ** 2, axis=1))) <= 0.06 * speed, name
        assert np.sqrt(np.mean(err[:, 2] ** 2)) <= 0.15 * speed, name
