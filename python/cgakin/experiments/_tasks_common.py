"""The head, the arm and the scene shared by the task experiments (touch, weld, sphere)."""
from __future__ import annotations

import json
import math
import os

import numpy as np

Q_HEAD = (-0.19, 0.37)  # the head looking at the arm's workspace
Q0 = np.array([0.0, 0.3, 1.0, 0.0, 0.8])  # the arm's start


def add_arguments(p) -> None:
    p.add_argument("--image-scale", type=float, default=1.0,
                   help="image size relative to 640x480 with f = 600 px (default 1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the image noise")


def setup(args):
    """(arm, TaskScene) or ValueError: the task points are rendered by our renderer."""
    if args.sim != "renderer":
        raise ValueError(f"--sim {args.sim}: the task experiments render their points with our renderer only "
                         "(the MuJoCo backend runs the grasp loop: experiments grasp --sim mujoco)")
    if not (args.image_scale > 0.1 and math.isfinite(args.image_scale)):
        raise ValueError(f"--image-scale: expected a value > 0.1, got {args.image_scale}")
    from ..ik import Arm5
    from ..sim import TaskScene
    from ..sim.grasp_sim import yaw_pose
    from .pantilt import make_head

    head = make_head(args.image_scale)
    return Arm5(), TaskScene(head, Q_HEAD, yaw_pose((-0.40, 0.0, 0.90)), seed=args.seed)


def finite(x):
    if isinstance(x, dict):
        return {k: finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite(v) for v in x]
    if isinstance(x, np.ndarray):
        return finite(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def write_json(out_dir, name, data):
    with open(os.path.join(out_dir, name), "w") as f:
        json.dump(finite(data), f, indent=2, allow_nan=False)


def path_numbers(arm, path):
    r = np.asarray(path.reachable, bool)
    fk = arm.fk(path.q[r])[:, :3, 3] if r.any() else np.zeros((0, 3))
    return {"waypoints": len(path), "reachable": int(r.sum()),
            "unreachable_stretches": [list(map(int, s)) for s in path.unreachable_stretches],
            "fk_error_max_m": float(np.abs(fk - path.p_t[r]).max()) if r.any() else None,
            "joint_step_max_rad": float(np.nanmax(path.joint_step)) if len(path) else None}
