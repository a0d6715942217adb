"""Grasping by circles on stereo images (section 10, Figs. 30-31).

The closed loop of :class:`cgakin.sim.GraspLoop` -- render both cameras, find the box's
corners and the gripper's markers, triangulate, the grasping circle (155-158) and the
gripper circle (159-161), the error motor (162-169), the control step (170-172), Arm5's IK,
joint rates -- on our renderer (:class:`cgakin.sim.GraspSim`) or on MuJoCo
(``--sim mujoco``: :func:`cgakin.sim_mujoco.grasp.grasp_sim`), from ``--starts`` random
arm configurations (seeded).  Writes

* ``grasp_3d.png`` -- the arm at the start, midway and at the end, the box, the grasping
  circle and the gripper circle at every step converging onto it (Fig. 30);
* ``grasp_errors.png`` -- centre distance (mm) and axis angle (deg) against steps, as
  measured from the images and against the simulator's truth, every start (Fig. 31);
* ``grasp_frames.png`` -- the left image at the start and at the end with the corners and
  markers found;
* ``results.json`` -- per start: steps to converge, final measured and true errors, the
  per-step errors, the time per step.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ._tasks_common import write_json

Q_HEAD = (-0.19, 0.37)
Q_START = np.array([0.3, 0.6, 1.2, 0.0, 0.8])


def add_arguments(p) -> None:
    p.add_argument("--starts", type=int, default=3, help="random starts (default 3)")
    p.add_argument("--max-steps", type=int, default=30, help="steps per run (default 30)")
    p.add_argument("--dt", type=float, default=0.1, help="control period, s (default 0.1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the starts")


def make_sim(kind):
    from ..control import StereoHead

    if kind == "mujoco":
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
        try:
            from ..sim_mujoco.grasp import grasp_sim
        except ImportError as exc:
            raise ValueError(f"--sim mujoco: MuJoCo is not available ({exc})") from exc
        return grasp_sim(StereoHead())
    from ..sim import GraspSim

    return GraspSim(StereoHead())


def make_loop(sim, kind, dt, keep_images=False):
    from ..sim import GraspLoop
    from ..sim.grasp_sim import yaw_pose

    if kind == "mujoco":
        from ..sim_mujoco.grasp import grasp_loop

        return grasp_loop(sim, dt=dt, keep_images=keep_images)
    prior = sim.box_pose @ yaw_pose((0.003, 0.0, -0.002), 0.03)  # a coarse object model, not the truth
    return GraspLoop(sim, sim.arm, sim.world_from_arm, sim.box_half, prior, dt=dt, keep_images=keep_images)


def run_starts(kind, starts=3, max_steps=30, dt=0.1, seed=0, keep_first=True):
    """[(q0, steps, seconds per step)], the sim and the first run's (start, end) images."""
    sim = make_sim(kind)
    rng = np.random.default_rng(seed)
    runs, frames = [], None
    for k in range(starts):
        q0 = Q_START + rng.uniform(-0.25, 0.25, 5)
        sim.reset(q_head=Q_HEAD, q_arm=q0)
        if kind == "mujoco":
            for _ in range(5):  # the box settles on the floor
                sim.step([0.0, 0.0], arm_rates=np.zeros(5))
        loop = make_loop(sim, kind, dt, keep_images=(k == 0 and keep_first))
        t0 = time.perf_counter()
        steps = loop.run(max_steps)
        sec = (time.perf_counter() - t0) / max(len(steps), 1)
        if k == 0 and keep_first:
            frames = (steps[0], steps[-1])
        runs.append((q0, steps, sec, loop))
    return runs, sim, frames


def summary(q0, steps, sec):
    conv = [i for i, s in enumerate(steps) if s.status == "converged"]
    last = steps[-1]
    return {"q0_rad": q0, "status": last.status, "steps": len(steps),
            "steps_to_converge": (conv[0] + 1) if conv else None,
            "final_distance_m": last.distance, "final_angle_rad": last.angle,
            "final_true_distance_m": last.true_distance, "final_true_angle_rad": last.true_angle,
            "object_held_steps": int(sum(s.object_held for s in steps)),
            "distance_m": [s.distance for s in steps], "angle_rad": [s.angle for s in steps],
            "true_distance_m": [s.true_distance for s in steps], "true_angle_rad": [s.true_angle for s in steps],
            "seconds_per_step": sec}


def run(args, sim_factory) -> dict:
    if args.starts < 1 or args.max_steps < 1 or not (args.dt > 0 and math.isfinite(args.dt)):
        raise ValueError("--starts and --max-steps must be >= 1 and --dt > 0")
    runs, sim, frames = run_starts(args.sim, args.starts, args.max_steps, args.dt, args.seed)
    loop0 = runs[0][3]
    out = {"experiment": "grasp", "sim": args.sim, "dt_s": args.dt, "max_steps": args.max_steps,
           "tolerances": {"measured_distance_m": loop0.controller.tol_distance,
                          "measured_angle_rad": loop0.controller.tol_angle},
           "image_size": list(sim.head.camera.image_size), "runs": [summary(q0, st, sec) for q0, st, sec, _ in runs]}
    write_json(args.out, "results.json", out)
    from . import _grasp_figures

    _grasp_figures.write_all(args.out, runs, sim, frames, args.sim)
    if hasattr(sim, "close"):
        sim.close()
    return out
