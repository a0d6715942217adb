"""Both simulator backends on the same closed loops: ``python -m cgakin.sim_mujoco.compare``.

Runs the pan-tilt loop of :mod:`cgakin.sim.loop` (the 3-DOF exact-linearization
law, ``PanTiltController``) on the scenarios of :mod:`cgakin.sim.scenarios` with
the same head, gain, rate bound and control period, once on the project's
renderer (:class:`cgakin.sim.RendererSim`) and once on MuJoCo
(:class:`MujocoSim`: its images, its servo dynamics), and prints a Markdown table:
steps to fixate within 1 px, final and RMS pixel errors, peak joint rates.  ``--loop
grasp`` (or ``both``) runs the grasp loop of :class:`cgakin.sim.GraspLoop` from the same
random arm starts on both backends (:class:`cgakin.sim.GraspSim`, and
:func:`cgakin.sim_mujoco.grasp.grasp_sim`) and prints steps to converge and the final
measured and true errors.
"""
from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402


def make_head(scale: float):
    from .. import vision
    from ..control import StereoHead

    w, h = int(round(640 * scale)), int(round(480 * scale))
    f = 600.0 * scale
    K = np.array([[f, 0.0, (w - 1) / 2], [0.0, f, (h - 1) / 2], [0.0, 0.0, 1.0]])
    return StereoHead(camera=vision.Camera(K, image_size=(w, h)))


def run(scenarios, scale=0.5, gain=8.0, max_rate=2.0, dt=0.02, starts=((0.0, 0.0),)):
    """Rows (backend, scenario, q0, score dict, seconds)."""
    from ..control import PanTiltController
    from ..sim import RendererSim
    from ..sim.scenarios import run_scenario, scenario
    from .backend import MujocoSim

    head = make_head(scale)
    rows = []
    for backend, sim in (("renderer", RendererSim(head)), ("mujoco", MujocoSim(head))):
        for name in scenarios:
            for q0 in starts if name == "static" else ((0.0, 0.0),):
                sc = scenario(name)
                sc.q0 = q0
                ctl = PanTiltController(head, gain=gain, max_rate=max_rate)
                t0 = time.perf_counter()
                _, s = run_scenario(sim, ctl, sc, dt=dt, dof=3)
                rows.append((backend, name, q0, s, time.perf_counter() - t0))
    return rows


def run_grasp(starts=5, seed=0, max_steps=30, dt=0.1):
    """Rows (backend, summary dicts per start) of the grasp loop on both backends."""
    from ..experiments.grasp import run_starts, summary

    rows = []
    for backend in ("renderer", "mujoco"):
        runs, sim, _ = run_starts(backend, starts, max_steps, dt, seed, keep_first=False)
        rows.append((backend, [summary(q0, st, sec) for q0, st, sec, _ in runs]))
        if hasattr(sim, "close"):
            sim.close()
    return rows


def print_grasp(rows, dt):
    print(f"grasp loop: 640x480, dt {dt} s, converged = measured circles within 1.5 mm and 0.02 rad twice\n")
    print("| backend | starts converged | steps to converge (median, max) | final true distance (mm, max) "
          "| final true angle (rad, max) | final measured distance (mm, max) | time per step (s) |")
    print("|---|---|---|---|---|---|---|")
    for backend, ss in rows:
        conv = [s for s in ss if s["status"] == "converged"]
        n = [s["steps_to_converge"] for s in conv]
        print(f"| {backend} | {len(conv)}/{len(ss)} | {np.median(n) if n else '-'}, {max(n) if n else '-'} "
              f"| {max(s['final_true_distance_m'] for s in ss) * 1e3:.2f} "
              f"| {max(s['final_true_angle_rad'] for s in ss):.3f} "
              f"| {max(s['final_distance_m'] for s in ss) * 1e3:.2f} "
              f"| {np.mean([s['seconds_per_step'] for s in ss]):.2f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", default="static,circle,figure8")
    ap.add_argument("--scale", type=float, default=0.5, help="image size relative to 640x480 (default 0.5)")
    ap.add_argument("--dt", type=float, default=0.02, help="control period, s (default 0.02: 50 Hz)")
    ap.add_argument("--gain", type=float, default=8.0)
    ap.add_argument("--loop", choices=("pantilt", "grasp", "both"), default="pantilt")
    ap.add_argument("--starts", type=int, default=5, help="grasp: random arm starts (default 5)")
    args = ap.parse_args(argv)
    if args.loop in ("grasp", "both"):
        print_grasp(run_grasp(args.starts), 0.1)
        if args.loop == "grasp":
            return
        print()
    starts = ((0.0, 0.0), (0.25, 0.12), (-0.2, -0.15))
    rows = run(args.scenarios.split(","), scale=args.scale, gain=args.gain, dt=args.dt, starts=starts)
    print(f"gain {args.gain} 1/s, dt {args.dt} s, images {int(640 * args.scale)}x{int(480 * args.scale)}\n")
    print("| backend | scenario | q0 | steps to 1 px | final error (px) | RMS error (px) | peak rates (rad/s) | run (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for backend, name, q0, s, sec in rows:
        print(f"| {backend} | {name} | {q0[0]:+.2f}, {q0[1]:+.2f} | {s['steps_to_fixate']} | {s['final_error_px']:.3f} "
              f"| {s['rms_error_px']:.3f} | {s['peak_rate'][0]:.2f}, {s['peak_rate'][1]:.2f} | {sec:.1f} |")


if __name__ == "__main__":
    main()
