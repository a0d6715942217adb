"""Visual servoing on four dots: a free camera on our renderer, a UR5 eye-in-hand in MuJoCo.

:class:`cgakin.control.VisualServo` in the loop of :mod:`cgakin.sim.servo_loop` on rendered
images: the free camera (:class:`cgakin.sim.servo_loop.FreeCameraSim`) and the UR5 of
example-robot-data's URDF with a camera on ``tool0`` (:mod:`cgakin.sim_mujoco.servo_ur5`; the
UR5 part always runs on MuJoCo, ``--sim`` is not used).  On each plant, from ``--starts`` random
starts (fixed seed) every law runs on the same starts: IBVS with the interaction at the current
depth (from PnP), at the desired one, their mean, and PBVS by the error motor.  Then the
classical failures: the 180-degree rotation about the optical axis (IBVS retreats or advances),
and a start from which PBVS's straight screw takes the dots out of the image (status
``lost_features``).  On the UR5 a moving target: the plate on a circle at ``--speed`` m/s,
IBVS without and with the feed-forward of the estimated error rate (finite differences, or the
constant-velocity Kalman filter), clean and with ``--noise`` px of Gaussian noise on the dots.

Writes ViSP's classic plots (``servo_image.png`` the dots' trajectories in the image,
``servo_error.png`` the error against time, ``servo_camera_path.png`` the camera path in 3-D,
``servo_rates.png`` the joint rates and the camera twist, ``servo_moving.png`` the moving
target's error with and without feed-forward, ``servo_failures.png`` the failure cases,
``servo_scene.png`` the UR5 at a run's start and end) and ``results.json``.
"""
from __future__ import annotations

import collections
import json
import math
import os

import numpy as np

from ..sim import servo_loop as sl

LAWS = sl.LAWS
TOL_PX = 0.5


def add_arguments(p) -> None:
    """The options of `python -m cgakin.experiments servo`."""
    p.add_argument("--starts", type=int, default=10, help="random starts per plant (default 10)")
    p.add_argument("--steps", type=int, default=100, help="servo steps per run (default 100)")
    p.add_argument("--dt", type=float, default=0.04, help="the control period (s, default 0.04)")
    p.add_argument("--gain", type=float, default=2.5, help="lambda of the laws (1/s, default 2.5)")
    p.add_argument("--image-scale", type=float, default=1.0, help="images of scale x 320x240, f = 300 scale px")
    p.add_argument("--seed", type=int, default=0, help="seed of the starts and the noise (default 0)")
    p.add_argument("--plants", default="free,ur5", help="comma-separated: free (our renderer), ur5 (MuJoCo)")
    p.add_argument("--fail-steps", type=int, default=150, help="steps of the failure cases (default 150)")
    p.add_argument("--speed", type=float, default=0.02, help="the moving target's speed (m/s, default 0.02)")
    p.add_argument("--track-time", type=float, default=8.0, help="the moving target's run (s, default 8)")
    p.add_argument("--noise", type=float, default=1.0, help="pixel noise of the noisy moving run (px, default 1)")


def summary(hs, tol=TOL_PX) -> dict:
    """The convergence numbers of runs `hs` (ServoHistory list)."""
    steps = [sl.convergence_step(h, tol) for h in hs]
    ok = [s for s in steps if s is not None]
    return {"runs": len(hs), "converged": len(ok), "steps_to_tol": steps,
            "steps_max": max(ok) if ok else None, "steps_median": float(np.median(ok)) if ok else None,
            "final_px_max": float(np.nanmax([h.pixel_error[-1] for h in hs])),
            "final_true_px_max": float(np.nanmax([h.true_pixel_error[-1] for h in hs])),
            "statuses": dict(collections.Counter(s for h in hs for s in h.status))}


def truth_run(case, servo, law, start, steps, dt):
    """The law on the TRUE dots and pose (no image): the dots' pixels (steps, n, 2); used to choose
    the failure scenario only."""
    sim, tgt = case.sim, case.sim.target
    case.reset(start)
    K = np.asarray(sim.camera().K)
    x_des = (case.desired_uv - K[:2, 2]) / np.diag(K)[:2]
    z_des = tgt.points_in(case.desired_pose)[:, 2]
    out = np.full((steps, len(tgt.radii), 2), np.nan)
    for k in range(steps):
        cam = sim.camera()
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = np.asarray(cam.R), np.asarray(cam.t).ravel()
        T = T @ sim.target_pose()
        p = tgt.points_in(T)
        if np.any(p[:, 2] <= 0.02):
            break
        out[k] = cam.project(tgt.points_in(sim.target_pose()))
        x = p[:, :2] / p[:, 2:]
        q = None if sim.q is None else np.array(sim.q)
        r = servo.pbvs(q, T, case.desired_pose, dt=dt) if law == "pbvs" else servo.ibvs(q, x, p[:, 2], x_des, z_des, dt=dt)
        sim.step(np.asarray(r.rates), dt)
    return out


def _inside(uv, size, margin=0.0):
    W, H = size
    return (uv[..., 0] > margin) & (uv[..., 0] < W - 1 - margin) & (uv[..., 1] > margin) & (uv[..., 1] < H - 1 - margin)


def roll_start(case, angle=math.pi):
    """The desired camera turned by `angle` about its optical axis (a pose, or the UR5's joints)."""
    T = case.desired_camera @ sl.twist_pose([0, 0, 0, 0, 0, angle])
    if case.sim.q is None:
        return T
    q = case.sim.ik_camera(T, case.sim.q_desired)
    if q is None:
        raise ValueError("the rolled camera is not reachable")
    # the last joint half a turn from the desired one either way: the turn within [-pi, pi] leaves
    # the law room to turn it back by half a turn in either direction within the +-2 pi limits
    q[5] -= 2 * np.pi * np.round(q[5] / (2 * np.pi))
    return q


def exit_start(case, args, candidates=400):
    """A start from which PBVS takes a dot out of the image (the dot centres 5 px inside for the first
    three steps at least), run on the true poses (no image) among wide random starts (fixed seed): the
    first one from which IBVS (current) keeps the dots inside and converges within three times
    as many steps, else the first exit."""
    size = case.sim.camera().image_size
    accept = None if case.sim.q is None else (lambda T: case.sim.ik_camera(T, case.sim.q_desired))
    poses, vals = sl.random_camera_poses(case.desired_camera, case.sim.camera(), case.sim.target,
                                         case.sim.target_pose(), candidates, args.seed + 7, shift=0.3, along=0.3,
                                         tilt=0.6, roll=3.1, margin=5.0, accept=accept)
    opts = _options(case)
    pbvs, ibvs = case.servo("pbvs", args.gain, **opts), case.servo("current", args.gain, **opts)
    n, first = args.fail_steps, None
    for T, v in zip(poses, vals):
        start = T if case.sim.q is None else v
        uv = truth_run(case, pbvs, "pbvs", start, n, args.dt)
        inside = _inside(uv, size) & np.isfinite(uv[..., 0])
        # PBVS keeps the dots, or loses them at once (the first three steps: the centres 5 px inside)
        if inside.all() or not _inside(uv[:3], size, 5.0 * args.image_scale).all():
            continue
        first = start if first is None else first
        uv = truth_run(case, ibvs, "current", start, 3 * n, args.dt)
        if np.isfinite(uv).all() and _inside(uv, size, 5.0).all() and \
                np.linalg.norm(uv[-1] - case.desired_uv, axis=1).max() < TOL_PX:
            return start
    if first is None:
        raise ValueError("no start found from which PBVS loses the dots")
    return first


def _hist_json(h, dt):
    e = h.pixel_error
    return {"law": h.law, "final_px": float(e[-1]), "final_true_px": float(h.true_pixel_error[-1]),
            "steps_to_tol": sl.convergence_step(h), "statuses": dict(collections.Counter(h.status)),
            "first_lost_step": next((k for k, s in enumerate(h.status) if s == "lost_features"), None),
            "distance_m": {"start": float(h.distance[0]), "end": float(h.distance[-1]),
                           "min": float(h.distance.min()), "max": float(h.distance.max())}}


def _options(case) -> dict:
    """The UR5's options (sim_mujoco.servo_ur5.UR5_OPTIONS: its rate bound, the singular threshold);
    a free camera's are the defaults."""
    if case.sim.q is None:
        return {}
    from ..sim_mujoco.servo_ur5 import UR5_OPTIONS

    return dict(UR5_OPTIONS)


def plant_runs(case, args) -> dict:
    """Every law from the same random starts, the failure cases; the numbers and the histories."""
    if case.sim.q is None:
        starts, _ = sl.random_camera_poses(case.desired_camera, case.sim.camera(), case.sim.target,
                                           case.sim.target_pose(), args.starts, args.seed)
    else:
        from ..sim_mujoco.servo_ur5 import random_starts

        starts = random_starts(case.sim, args.starts, args.seed)
    opts = _options(case)
    runs = {law: [case.run(s, law, args.steps, args.dt, args.gain, opts) for s in starts] for law in LAWS}
    roll = {law: case.run(roll_start(case), law, args.fail_steps, args.dt, args.gain, opts) for law in LAWS}
    ex = exit_start(case, args)
    exit_runs = {law: case.run(ex, law, args.fail_steps * (1 if law == "pbvs" else 3), args.dt, args.gain, opts)
                 for law in ("pbvs", "current")}
    return {"runs": runs, "roll": roll, "exit": exit_runs,
            "numbers": {"laws": {law: summary(hs) for law, hs in runs.items()},
                        "roll_180": {law: _hist_json(h, args.dt) for law, h in roll.items()},
                        "pbvs_exit": {law: _hist_json(h, args.dt) for law, h in exit_runs.items()}}}


#: the Kalman filter's white-noise acceleration of the features (normalized image units^2 / s^3),
#: tuned over 1e-5 ... 1e-2 on the UR5's circle (the dots' image acceleration is ~0.03 / s^2)
KALMAN_Q = 1e-3


def feedforward_estimator(kind, noise_px, f_px):
    """The error-rate estimator of the moving runs: None ('none'), the finite differences
    ('difference': raw when clean, smoothed over 0.3 s with noise) or the constant-velocity Kalman
    filter ('kalman': q = KALMAN_Q, r = the pixel noise / f, 0.05 px when clean)."""
    if kind == "none":
        return None
    if kind == "difference":
        return sl.FeatureRate(tau=0.0 if noise_px == 0 else 0.3)
    if kind == "kalman":
        return sl.KalmanFeatureRate(KALMAN_Q, max(noise_px, 0.05) / f_px)
    raise ValueError(f"feed-forward: expected 'none', 'difference' or 'kalman', got {kind!r}")


def moving_runs(args) -> dict:
    """The UR5 on the plate moving on a circle of radius 0.04 m at --speed: IBVS (current) without
    and with the feed-forward (finite differences, Kalman), clean and noisy; the steady error over
    the last half."""
    from ..sim_mujoco import servo_ur5

    radius = 0.04
    path = None
    case = servo_ur5.ur5_case(args.image_scale)
    path = sl.circle_path(case.sim.scene.target_pose, radius, args.speed / radius)
    case.sim.path = path
    steps = int(round(args.track_time / args.dt))
    out, hs = {}, {}
    f = 300.0 * args.image_scale
    for noise in (0.0, args.noise):
        for ff in ("none", "difference", "kalman"):
            est = feedforward_estimator(ff, noise, f)
            h = case.run(case.sim.q_desired, "current", steps, args.dt, args.gain, _options(case),
                         pixel_noise=noise, seed=args.seed, feedforward=est)
            key = f"{ff}_noise{noise:g}"
            hs[key] = h
            e = h.true_pixel_error[steps // 2:]
            out[key] = {"feedforward": ff, "noise_px": noise, "steady_true_px_max": float(e.max()),
                        "steady_true_px_mean": float(e.mean()), "steady_found_px_max": float(h.pixel_error[steps // 2:].max())}
    return {"histories": hs, "numbers": {"radius_m": radius, "speed_m_s": args.speed, "omega_rad_s": args.speed / radius,
                                         "gain": args.gain, "dt": args.dt, "runs": out}}


def _check(args):
    if args.starts < 1 or args.steps < 2 or args.fail_steps < 2:
        raise ValueError(f"--starts >= 1, --steps and --fail-steps >= 2 expected, got {args.starts}, {args.steps}, "
                         f"{args.fail_steps}")
    if not (args.dt > 0 and args.gain > 0 and args.image_scale > 0 and args.speed > 0 and args.track_time > 0
            and args.noise >= 0):
        raise ValueError("--dt, --gain, --image-scale, --speed, --track-time must be > 0 and --noise >= 0")
    plants = [p for p in args.plants.split(",") if p]
    if not plants or any(p not in ("free", "ur5") for p in plants):
        raise ValueError(f"--plants: expected a comma-separated subset of free,ur5, got {args.plants!r}")
    return plants


def run(args, sim_factory) -> dict:
    """Run the experiment (see the module doc); write the figures and results.json into args.out."""
    from . import _servo_figures as fig

    plants = _check(args)
    res, out = {}, {"image_size": [int(round(320 * args.image_scale)), int(round(240 * args.image_scale))],
                    "f_px": 300.0 * args.image_scale, "gain": args.gain, "dt": args.dt, "steps": args.steps,
                    "starts": args.starts, "tolerance_px": TOL_PX}
    for p in plants:
        if p == "free":
            case = sl.free_camera_case(args.image_scale, seed=args.seed)
        else:
            from ..sim_mujoco import servo_ur5

            case = servo_ur5.ur5_case(args.image_scale)
        res[p] = plant_runs(case, args)
        res[p]["case"] = case
        out[p] = res[p]["numbers"]
    if "ur5" in plants:
        res["moving"] = moving_runs(args)
        out["moving"] = res["moving"]["numbers"]
    fig.write_all(res, args)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(out, f, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
    return out
