"""Scenarios of the closed loop and the numbers that score a run.

A scenario is a target path, a start of the head and the loop's options
(noise, dropped frames); :func:`run_scenario` runs one controller on it and
:func:`score` reduces the :class:`~cgakin.sim.loop.History` to the numbers
of the comparison in docs/control.md and the experiment's JSON:

* ``steps_to_fixate`` -- the first step from which the true pixel error is
  <= 1 px in both images for the rest of the run (None if never);
* ``final_error_px`` -- the larger of the two images' errors at the last step;
* ``rms_error_px`` -- RMS of the larger error over the tracking phase (the
  steps from ``settle`` on);
* ``rms_3d_m`` -- RMS distance of the focus of attention (the fixation point
  x'_p at the depth the law uses) from the true target over the same steps;
* ``smoothness`` -- mean squared second difference (per step) of the joint
  trajectory q (rad^2) and of the measured target's path expressed as the
  joint angles that fixate it (``PanTilt.ik``, the front branch): the
  paper's claim (section 9.6) is ``joint < measured``; the same for the
  focus of attention against the measured target in space (m^2);
* ``peak_rate`` -- the largest |pan rate| and |tilt rate| (rad/s).
"""
from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from .loop import ClosedLoop, History
from .paths import Circle, FigureEight, StaticPoint, TargetPath

__all__ = ["Scenario", "SCENARIOS", "scenario", "score", "msd2", "run_scenario", "measured_joint_path"]


def msd2(x) -> float:
    """Mean squared second difference of a path (N,) or (N,d) per step: the mean
    of |x[k+1] - 2 x[k] + x[k-1]|^2 over the triples of consecutive steps
    without NaN (a lost measurement drops the triples it is in)."""
    x = np.asarray(x, float)
    x = x.reshape(len(x), -1)
    if len(x) < 3:
        return math.nan
    d2 = x[2:] - 2 * x[1:-1] + x[:-2]
    d2 = d2[np.all(np.isfinite(d2), axis=1)]
    return float(np.mean(np.sum(d2 * d2, axis=1))) if len(d2) else math.nan


def measured_joint_path(head, measured) -> np.ndarray:
    """(N,2) the (pan, tilt) that fixate each measured point (front branch of
    ``PanTilt.ik``, eqs 114-118); NaN where there is no measurement."""
    out = np.full((len(measured), 2), np.nan)
    pt = head.pan_tilt
    for i, p in enumerate(np.asarray(measured, float)):
        if np.all(np.isfinite(p)):
            sol = pt.ik(p).solutions
            if len(sol):
                out[i] = sol[0]
    return out


@dataclasses.dataclass
class Scenario:
    """A run's setting: the target path, the head's start, the loop's options."""

    name: str
    target: TargetPath
    steps: int
    q0: tuple = (0.0, 0.0)
    pixel_noise: float = 0.0  #: px on the centroids
    drop_rate: float = 0.0    #: probability of a lost frame
    settle: int = 0           #: first step of the tracking phase (for the RMS numbers)
    description: str = ""


def scenario(name: str, center=(0.0, 0.35, 1.2)) -> Scenario:
    """The named scenarios of docs/control.md and the experiment (head centre p2
    at (0, 0.35, 0), looking along +z at home):

    * ``static`` -- a still ball at (0.15, 0.45, 1.0), head at home (about
      8.5 deg of pan, 6 deg of tilt to go), 60 steps;
    * ``circle`` -- radius 0.15 m about ``center`` in 4 s, 150 steps;
    * ``figure8`` -- half-size 0.2 x 0.1 m about ``center`` in 6 s, 150 steps;
    * ``circle_noisy`` / ``figure8_noisy`` -- the same with 1.0 px of noise
      on the centroids and 10 % of the frames dropped.
    """
    if name not in SCENARIOS:
        raise ValueError(f"scenario: unknown name {name!r}; expected one of {list(SCENARIOS)}")
    c = np.asarray(center, float)
    if name == "static":
        return Scenario(name, StaticPoint((0.15, 0.45, 1.0)), 60, settle=40,
                        description="a still ball, head at home")
    if name.startswith("circle"):
        s = Scenario(name, Circle(c, 0.15, 4.0), 150, q0=(0.0, 0.0), settle=50,
                     description="a ball on a circle of radius 0.15 m, 4 s a turn")
    else:
        s = Scenario(name, FigureEight(c, (0.2, 0.1), 6.0), 150, settle=50,
                     description="a ball on a figure eight of 0.4 x 0.2 m, 6 s")
    if name.endswith("_noisy"):
        s.pixel_noise, s.drop_rate = 1.0, 0.1
        s.description += ", 1 px centroid noise, 10 % frames dropped"
    return s


SCENARIOS = ("static", "circle", "figure8", "circle_noisy", "figure8_noisy")


def score(h: History, head, settle: int = 0) -> dict:
    """The numbers of a run (see the module docstring)."""
    with warnings.catch_warnings():  # all-NaN slices (no measurement at all) give NaN, not a warning
        warnings.simplefilter("ignore", RuntimeWarning)
        return _score(h, head, settle)


def _score(h: History, head, settle: int) -> dict:
    e = h.pixel_error.max(axis=1)
    ok = e <= 1.0
    steps_to_fixate = None
    if ok[-1]:
        bad = np.nonzero(~ok)[0]
        steps_to_fixate = int(bad[-1] + 1) if len(bad) else 0
    tail = slice(settle, None)
    et = e[tail]
    d3 = np.linalg.norm(h.fixation[tail] - h.target[tail], axis=1)
    q_meas = measured_joint_path(head, h.measured)
    return {
        "steps": h.steps,
        "steps_to_fixate": steps_to_fixate,
        "final_error_px": float(e[-1]),
        "rms_error_px": float(np.sqrt(np.nanmean(et ** 2))),
        "max_error_px": float(np.nanmax(et)),
        "rms_3d_m": float(np.sqrt(np.nanmean(d3 ** 2))),
        "smoothness": {
            "joint_rad2": msd2(h.q[tail]),
            "measured_joint_rad2": msd2(q_meas[tail]),
            "focus_m2": msd2(h.fixation[tail]),
            "measured_m2": msd2(h.measured[tail]),
        },
        "peak_rate": [float(np.max(np.abs(h.rates[:, 0]))), float(np.max(np.abs(h.rates[:, 1])))],
        "frames_with_target": int(np.sum(h.found)),
        "status_counts": {s: h.status.count(s) for s in sorted(set(h.status))},
    }


def run_scenario(sim, controller, sc: Scenario, *, dt=0.04, dof=2, tracker=None, seed=0, keep_frames=(), coast=0,
                 feedforward=False, kalman=None):
    """Run `controller` on `sim` with the scenario's target and options
    (ClosedLoop's dt, dof, tracker, seed, keep_frames, coast, feedforward, kalman):
    (History, score dict)."""
    sim.target = sc.target
    loop = ClosedLoop(sim, controller, dt=dt, dof=dof, tracker=tracker, pixel_noise=sc.pixel_noise,
                      drop_rate=sc.drop_rate, seed=seed, keep_frames=keep_frames, coast=coast,
                      feedforward=feedforward, kalman=kalman)
    h = loop.run(sc.steps, q0=sc.q0)
    return h, score(h, sim.head, sc.settle)
