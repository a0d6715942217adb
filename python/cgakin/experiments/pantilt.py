"""The stereo head follows a ball (section 9.5-9.6, Figs. 24-26).

Runs three laws through the closed loop of
:mod:`cgakin.sim.loop` on the scenarios of :mod:`cgakin.sim.scenarios`
(a still ball; a ball on a circle and a figure eight; the same with centroid
noise and dropped frames):

* ``feedback`` -- the exact linearization of the 3-DOF head with the virtual
  depth joint (sections 9.1-9.3, eqs 130-137), the paper's controller;
* ``pseudo_inverse`` -- the 2-DOF head's pseudo-inverse in wedges (9.4,
  eqs 139-148) at the measured depth;
* ``ibvs`` -- the baseline users would otherwise pick, ViSP's point feature
  q' = -lambda (L J)^+ (s - s*) at the measured depth;

and writes

* ``focus_xyz.png`` -- x, y, z of the focus of attention against time: the
  measured (triangulated) target, the true target and the head's fixation
  point, on the noisy figure eight (the paper's Figs. 24-26 (a));
* ``pixel_error.png`` -- the true image error (px) against steps, every law
  (and the feedback law coasting over lost frames), the still ball and the
  noisy figure eight;
* ``frames.png`` -- tracked left frames with the measured centroid and the
  true projection drawn (the paper's Figs. 24-26 (b));
* ``lag.png`` -- the image error against time on the moving targets with and
  without the feed-forward of the target's velocity (a constant-velocity Kalman
  filter on the triangulated target, ``ClosedLoop(feedforward=True)``);
* ``results.json`` -- the numbers of every run (cgakin.sim.scenarios.score),
  and of the feedback law with section 9.5's own tracker (the running mean,
  reset when the head moves) on the noise-free scenarios,
  ``feedback_paper_tracker``; and, where frames are dropped, of the
  feedback law coasting over up to 3 lost frames, ``feedback_coast``; on the
  moving targets, of the feedback and pseudo-inverse laws with the feed-forward,
  ``feedback_ff`` and ``pseudo_inverse_ff`` (coasting over up to 3 lost frames
  where frames are dropped).
"""
from __future__ import annotations

import json
import math
import os

import numpy as np

from ..control import PHASES
from ..sim.loop import KALMAN_ACCEL, TRACKER_PAPER
from ..sim.scenarios import SCENARIOS, run_scenario, scenario

#: law name -> degrees of freedom of the state the loop carries
LAWS = {"feedback": 3, "pseudo_inverse": 2, "ibvs": 2}
#: the runs with the feed-forward of the Kalman filter's target velocity: name -> law
FEEDFORWARD = {"feedback_ff": "feedback", "pseudo_inverse_ff": "pseudo_inverse"}

#: The acquisition runs' still target (head frame, m), fixated at about (pan, tilt) = (-0.245, -0.096) rad.
ACQ_TARGET = (-0.25, 0.45, 1.0)
#: case -> (head start (pan, tilt) rad, duration s, acquisition on): the target in
#: the right image only; the same with the paper's loop (no acquisition); the
#: target in neither image, 1 rad of pan away.
ACQ_CASES = {"one_image": ((0.25, -0.15), 2.4, True),
             "one_image_paper_loop": ((0.25, -0.15), 2.4, False),
             "neither_image": ((0.75, -0.1), 4.0, True)}
#: speed of the spiral search along its path (rad/s)
ACQ_SEARCH_SPEED = 2.5


def add_arguments(p) -> None:
    p.add_argument("--scenarios", default=",".join(SCENARIOS),
                   help="comma-separated scenarios (default: %(default)s)")
    p.add_argument("--gain", type=float, default=8.0, help="k of V = -k e and lambda of IBVS, 1/s (default 8)")
    p.add_argument("--dt", type=float, default=0.04, help="control period, s (default 0.04)")
    p.add_argument("--max-rate", type=float, default=2.0, help="joint rate bound, rad/s (default 2)")
    p.add_argument("--image-scale", type=float, default=1.0,
                   help="image size relative to 640x480 with f = 600 px (default 1; 0.5 is faster)")
    p.add_argument("--seed", type=int, default=0, help="seed of the image noise, centroid noise and drops")
    p.add_argument("--no-paper-tracker", action="store_true",
                   help="skip the runs of the feedback law with section 9.5's running-mean tracker")
    p.add_argument("--no-feedforward", action="store_true",
                   help="skip the runs with the feed-forward of the target's velocity and lag.png")
    p.add_argument("--no-acquisition", action="store_true",
                   help="skip the acquisition runs (a target in one image or in neither) and acquisition.png")


def make_head(scale: float):
    """The project's StereoHead with its default camera scaled by `scale`."""
    from .. import vision
    from ..control import StereoHead

    w, h = int(round(640 * scale)), int(round(480 * scale))
    f = 600.0 * scale
    K = np.array([[f, 0.0, (w - 1) / 2], [0.0, f, (h - 1) / 2], [0.0, 0.0, 1.0]])
    return StereoHead(camera=vision.Camera(K, image_size=(w, h)))


def make_controllers(head, gain: float, max_rate: float) -> dict:
    from ..control import IbvsController, PanTiltController

    return {"feedback": PanTiltController(head, gain=gain, max_rate=max_rate),
            "pseudo_inverse": PanTiltController(head, gain=gain, max_rate=max_rate),
            "ibvs": IbvsController(head, gain=gain, max_rate=max_rate)}


def _finite(x):
    """NaN and infinities as null: strict JSON."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def run(args, sim_factory) -> dict:
    names = [s.strip() for s in args.scenarios.split(",") if s.strip()]
    for n in names:
        scenario(n)  # ValueError for an unknown name, before any work
    if not (args.image_scale > 0.1 and math.isfinite(args.image_scale)):
        raise ValueError(f"--image-scale: expected a value > 0.1, got {args.image_scale}")
    head = make_head(args.image_scale)
    sim = sim_factory(head, rate_limit=(args.max_rate, args.max_rate), seed=args.seed)
    laws = make_controllers(head, args.gain, args.max_rate)
    results, histories = {}, {}
    for n in names:
        sc = scenario(n)
        results[n] = {"description": sc.description, "steps": sc.steps, "settle": sc.settle}
        for law, ctl in laws.items():
            keep = (0, 10, sc.steps // 2, sc.steps - 1) if law == "feedback" else ()
            h, s = run_scenario(sim, ctl, sc, dt=args.dt, dof=LAWS[law], seed=args.seed, keep_frames=keep)
            results[n][law] = s
            histories[(n, law)] = h
        if sc.drop_rate > 0:
            # the same feedback law coasting over up to 3 lost frames (constant rates)
            h, s = run_scenario(sim, laws["feedback"], sc, dt=args.dt, dof=3, seed=args.seed, coast=3)
            results[n]["feedback_coast"] = s
            histories[(n, "feedback_coast")] = h
        if n != "static" and not args.no_feedforward:
            for name, law in FEEDFORWARD.items():
                h, s = run_scenario(sim, laws[law], sc, dt=args.dt, dof=LAWS[law], seed=args.seed,
                                    coast=3 if sc.drop_rate > 0 else 0, feedforward=True)
                results[n][name] = s
                histories[(n, name)] = h
        if not args.no_paper_tracker and not n.endswith("_noisy"):
            # the same feedback law with section 9.5's tracker: running mean, reset when the head moves
            _, s = run_scenario(sim, laws["feedback"], sc, dt=args.dt, dof=3, seed=args.seed, tracker=TRACKER_PAPER)
            results[n]["feedback_paper_tracker"] = s
    out = {"experiment": "pantilt", "sim": args.sim,
           "laws": {"feedback": "exact linearization, 3-DOF head with the virtual depth joint (eqs 130-137)",
                    "pseudo_inverse": "2-DOF head, pseudo-inverse in wedges at the measured depth (eqs 139-148)",
                    "ibvs": "ViSP point feature, q' = -lambda (L J)^+ (s - s*), at the measured depth",
                    "feedback_paper_tracker": "feedback, with the running-mean tracker reset on motion (9.5)",
                    "feedback_coast": "feedback, keeping the last rates over up to 3 lost frames",
                    "feedback_ff": "feedback with the feed-forward of the Kalman filter's target velocity "
                                   "(coasting over up to 3 lost frames where frames are dropped)",
                    "pseudo_inverse_ff": "pseudo-inverse with the same feed-forward"},
           "settings": {"gain": args.gain, "dt": args.dt, "max_rate": args.max_rate,
                        "image_size": list(head.camera.image_size), "focal_px": float(head.camera.K[0, 0]),
                        "baseline_m": float(head.baseline), "seed": args.seed,
                        "kalman_accel_head_sizes_per_s2": KALMAN_ACCEL},
           "scenarios": results}
    acq_histories = None
    if not args.no_acquisition:
        out["acquisition"], acq_histories = run_acquisition(sim, head, args)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(_finite(out), f, indent=2, allow_nan=False)
    from . import _pantilt_figures as figs

    figs.write_all(args.out, histories, names, head)
    if acq_histories is not None:
        from . import _acquisition_figures

        _acquisition_figures.acquisition(os.path.join(args.out, "acquisition.png"), acq_histories,
                                         out["acquisition"], head)
    return out


def acquisition_numbers(h) -> dict:
    """The numbers of an acquisition run: steps per phase (``cgakin.control.PHASES``);
    ``steps_to_fixate``, the first step from which the true pixel error (larger of
    the two images) stays < 1 px to the end (None if never); the final error; the
    hand-overs (every change of phase: step, time, phases, rate change); and the
    largest step-to-step change of a joint rate (rad/s) at a hand-over and in the run."""
    e = h.pixel_error.max(axis=1)
    ok = e < 1.0  # NaN (behind a camera) is not fixated
    fix = None
    if ok[-1]:
        bad = np.nonzero(~ok)[0]
        fix = int(bad[-1] + 1) if len(bad) else 0
    jump = np.r_[0.0, np.max(np.abs(np.diff(h.rates, axis=0)), axis=1)]  # (N,) rad/s, at step k from k-1
    handovers = [{"step": k, "t_s": float(h.t[k]), "from": h.phase[k - 1], "to": h.phase[k],
                  "rate_change": float(jump[k])} for k in range(1, h.steps) if h.phase[k] != h.phase[k - 1]]
    return {"steps": h.steps, "phase_steps": {p: h.phase.count(p) for p in PHASES},
            "steps_to_fixate": fix, "time_to_fixate_s": None if fix is None else float(h.t[fix]),
            "final_error_px": float(e[-1]), "handovers": handovers,
            "max_rate_change_at_handover": max((x["rate_change"] for x in handovers), default=None),
            "max_rate_change": float(jump.max())}


def run_acquisition(sim, head, args):
    """The acquisition runs (``ACQ_CASES``) on `sim`: the still ball at ``ACQ_TARGET``,
    the feedback law (3-DOF, ``--gain``, ``--max-rate``), the loop's
    :class:`cgakin.control.Acquisition` with a :class:`cgakin.control.SpiralSearch`
    at ``ACQ_SEARCH_SPEED`` within ``--max-rate`` (or ``acquisition=False``, the
    paper's loop).  Returns (the ``results.json`` entry, case -> History)."""
    from ..control import Acquisition, PanTiltController, SpiralSearch
    from ..sim.loop import ClosedLoop
    from ..sim.paths import StaticPoint

    pattern = SpiralSearch(head, speed=ACQ_SEARCH_SPEED, max_rate=args.max_rate)
    acq = Acquisition(head, pattern=pattern)
    law = PanTiltController(head, gain=args.gain, max_rate=args.max_rate)
    sim.target = StaticPoint(ACQ_TARGET)
    cases, histories = {}, {}
    for name, (q0, duration, on) in ACQ_CASES.items():
        sim.reset(q0, 0.0)
        visible = [bool(v) for v in sim.truth()["visible"]]
        loop = ClosedLoop(sim, law, dt=args.dt, dof=3, seed=args.seed, acquisition=acq if on else False)
        histories[name] = loop.run(int(math.ceil(duration / args.dt - 1e-9)), q0=q0)
        cases[name] = {"q0": list(q0), "visible_at_start": visible, "acquisition": on,
                       **acquisition_numbers(histories[name])}
    o = acq.options
    entry = {"description": "a still ball seen by one camera (one_image) or by neither (neither_image) at the "
                            "start; the feedback law (3-DOF); one_image_paper_loop: acquisition=False",
             "target": list(ACQ_TARGET), "target_direction": [float(x) for x in head.pan_tilt.ik(
                 np.asarray(ACQ_TARGET, float)).solutions[0]],
             "search": {"speed": pattern.speed, "pitch": pattern.pitch, "max_rate": args.max_rate,
                        "handover_time": o["handover_time"]},
             "cases": cases}
    return entry, histories
