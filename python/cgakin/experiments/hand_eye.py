"""Hand-eye calibration by motors against OpenCV's five methods, error against pose noise.

Synthetic eye-in-hand calibrations with a known X (tool_T_camera): ``--views`` views of a
board about 0.5 m ahead, each turned by up to 0.6 rad about a random axis; every robot and
camera pose perturbed by a rotation of sigma rad and a translation of 0.1 sigma m per axis,
at eight noise levels sigma from 1e-4 to 3e-2 rad, ``--trials`` seeded trials each.  Writes

* ``hand_eye_noise.png`` -- the mean rotation error (rad) and translation error (m) of X
  against sigma for cgakin (linear and refined) and cv::calibrateHandEye's TSAI, PARK,
  HORAUD, ANDREFF and DANIILIDIS on the same poses (docs/figures/hand_eye_noise.png);
* ``results.json`` -- the same numbers.

The ``--sim`` option of the experiments runner is not used (no simulator is involved).
"""
from __future__ import annotations

import json
import os

import numpy as np

from .. import vision
from .._core.vision import _opencv_hand_eye
from ._plot import pyplot

METHODS = ("tsai", "park", "horaud", "andreff", "daniilidis")
LEVELS = (1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2)


def add_arguments(p) -> None:
    p.add_argument("--trials", type=int, default=20, help="seeded trials per noise level (default 20)")
    p.add_argument("--views", type=int, default=12, help="views (poses) per calibration (default 12)")


def _rot(w):
    a = float(np.linalg.norm(w))
    if a == 0:
        return np.eye(3)
    k = np.asarray(w) / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def _pose(R, t):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _inv(T):
    return _pose(T[:3, :3].T, -T[:3, :3].T @ T[:3, 3])


def _random_rotation(rng):
    return _rot(rng.normal(size=3) * 10.0)


def _synthetic(rng, views, sigma):
    """Truth X and noisy eye-in-hand poses (robot base_T_tool = Y C^-1 X^-1)."""
    X = _pose(_random_rotation(rng), [0.05, -0.04, 0.1] * rng.uniform(0.5, 1.5, 3))
    Y = _pose(_random_rotation(rng), [0.6, 0.1, 0.3] * rng.uniform(0.5, 1.5, 3))
    R0 = _random_rotation(rng)
    robot, camera = [], []
    for _ in range(views):
        w = rng.normal(size=3)
        C = _pose(_rot(0.6 * rng.uniform() * w / np.linalg.norm(w)) @ R0, [0, 0, 0.5] + 0.1 * rng.uniform(-1, 1, 3))
        P = Y @ _inv(C) @ _inv(X)
        robot.append(P @ _pose(_rot(rng.normal(0, sigma, 3)), rng.normal(0, 0.1 * sigma, 3)))
        camera.append(C @ _pose(_rot(rng.normal(0, sigma, 3)), rng.normal(0, 0.1 * sigma, 3)))
    return X, np.array(robot), np.array(camera)


def _errors(A, X):
    d = np.linalg.norm(A[:3, :3] - X[:3, :3]) / (2 * np.sqrt(2))
    return 2 * np.arcsin(min(1.0, d)), float(np.linalg.norm(A[:3, 3] - X[:3, 3]))


def measure(trials: int, views: int) -> dict:
    """Mean rotation (rad) and translation (m) errors of X per method and noise level."""
    names = ("cgakin", "cgakin linear") + METHODS
    out = {n: {"rotation": [], "translation": []} for n in names}
    for k, sigma in enumerate(LEVELS):
        rng = np.random.default_rng(100 + k)
        acc = {n: np.zeros(2) for n in names}
        for _ in range(trials):
            X, robot, camera = _synthetic(rng, views, sigma)
            r = vision.hand_eye(robot, camera)
            acc["cgakin"] += _errors(r.X, X)
            acc["cgakin linear"] += _errors(r.X_linear, X)
            for m in METHODS:
                acc[m] += _errors(_opencv_hand_eye(robot, camera, m), X)
        for n in names:
            out[n]["rotation"].append(float(acc[n][0] / trials))
            out[n]["translation"].append(float(acc[n][1] / trials))
    return out


def _figure(errors, path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, key, unit in ((axes[0], "rotation", "rad"), (axes[1], "translation", "m")):
        for name, e in errors.items():
            style = {"cgakin": dict(color="k", lw=2.5), "cgakin linear": dict(color="k", ls="--")}.get(
                name, dict(lw=1, marker="o", ms=3))
            ax.loglog(LEVELS, e[key], label=name if name.startswith("cgakin") else name.upper(), **style)
        ax.set_xlabel("pose noise sigma: rotation per axis (rad); translation 0.1 sigma (m)")
        ax.set_ylabel(f"mean {key} error of X ({unit})")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Hand-eye calibration (eye in hand, synthetic X): cgakin vs cv::calibrateHandEye")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(args, sim_factory=None) -> dict:
    if args.trials < 1:
        raise ValueError(f"--trials: expected a count >= 1, got {args.trials}")
    if args.views < 3:
        raise ValueError(f"--views: expected at least 3 views (2 motions), got {args.views}")
    errors = measure(args.trials, args.views)
    _figure(errors, os.path.join(args.out, "hand_eye_noise.png"))
    results = {"levels_rad": list(LEVELS), "translation_noise_m": [0.1 * s for s in LEVELS], "trials": args.trials,
               "views": args.views, "errors": errors}
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    return results
