"""The pan-tilt closed loop of cgakin.sim on images rendered by MuJoCo.

Truths: MuJoCo's ground truth (the ball's body position projected by the head's
cameras at MuJoCo's joint state) scores a loop that only sees MuJoCo's images:
render -> centroid tracker -> triangulation (153-154) -> PanTiltController ->
MuJoCo's velocity servos.  The loop is cgakin.sim.ClosedLoop, unchanged.
MuJoCo is required: this file fails without it.
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin import vision  # noqa: E402
from cgakin.control import PanTiltController, StereoHead  # noqa: E402
from cgakin.sim import Circle, StaticPoint  # noqa: E402
from cgakin.sim.scenarios import Scenario, run_scenario  # noqa: E402
from cgakin.sim_mujoco import MujocoSim  # noqa: E402

DT = 1.0 / 50.0  # the camera rate of the MuJoCo loop: 50 Hz (physics at 500 Hz)


@pytest.fixture(scope="module")
def half_size_sim():
    """The head at half the default resolution (320 x 240, f = 300 px), the paper's set-up."""
    K = np.array([[300.0, 0.0, 159.5], [0.0, 300.0, 119.5], [0.0, 0.0, 1.0]])
    head = StereoHead(camera=vision.Camera(K, image_size=(320, 240)))
    sim = MujocoSim(head)
    yield sim
    sim.close()


@pytest.mark.parametrize("q0", [(0.0, 0.0), (0.25, 0.12), (-0.2, -0.15)])
def test_static_target_is_fixated_within_one_pixel(half_size_sim, q0):
    sim = half_size_sim
    controller = PanTiltController(sim.head, gain=8.0, max_rate=2.0)
    sc = Scenario("static", StaticPoint((0.15, 0.45, 1.0)), 60, q0=q0, settle=40)
    h, s = run_scenario(sim, controller, sc, dt=DT, dof=3)
    print(f"\nq0 {q0}: fixated from step {s['steps_to_fixate']} (bound 40), final error {s['final_error_px']:.3f} px, "
          f"peak rates {np.round(s['peak_rate'], 3)} rad/s, frames with target {s['frames_with_target']}/{h.steps}")
    assert s["frames_with_target"] == h.steps
    assert s["steps_to_fixate"] is not None and s["steps_to_fixate"] <= 40
    assert s["final_error_px"] < 1.0
    assert np.all(h.pixel_error[-10:] < 1.0)


def test_moving_target_is_tracked_with_bounded_error(half_size_sim):
    sim = half_size_sim
    controller = PanTiltController(sim.head, gain=8.0, max_rate=2.0)
    sc = Scenario("circle", Circle((0.0, 0.35, 1.2), 0.15, 4.0), 150, settle=50)
    h, s = run_scenario(sim, controller, sc, dt=DT, dof=3)
    print(f"\ncircle: RMS error {s['rms_error_px']:.2f} px, max {s['max_error_px']:.2f} px after step 50; "
          f"smoothness joint {s['smoothness']['joint_rad2']:.2e} vs measured {s['smoothness']['measured_joint_rad2']:.2e}")
    assert s["frames_with_target"] == h.steps
    # a first-order law lags a moving target: |e| ~ |v| / k = (0.15 * 2 pi / 4) / 8 = 29 mm at 1.2 m ~ 7 px
    assert s["max_error_px"] < 12.0
    assert s["smoothness"]["joint_rad2"] < s["smoothness"]["measured_joint_rad2"]
