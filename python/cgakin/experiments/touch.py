"""Touching a point seen by the head (section 8.1, Fig. 16).

A ball rendered in both cameras -> its centroids -> the triangulated target -> the
reachability verdict, every IK branch, the branch nearest the start within the limits,
and the joint path to it.  Writes ``touch.png`` (the arm at the start and at the end, the
spheres S_t (radius d3 about the target) and S_e (about p0) of the construction, the tool
path; the joint angles along the path) and ``results.json`` (the triangulation error
against the true point, the verdict, the branches, the FK error of every waypoint).

``--robot ur5`` runs the whole pipeline on a UR5 in MuJoCo instead
(:mod:`cgakin.sim_mujoco.touch_ur5`; ``--sim`` is not used): the stereo rig calibrated on
rendered boards held by the tool, the left camera's eye-to-hand calibration, three balls
triangulated and touched.  Writes ``touch_ur5_images.png`` (a calibration pair with its corners,
the ball's pair with its centroids), ``touch_ur5_errors.png`` (each stage's error in mm),
``touch_ur5_path.png`` (the tool paths) and ``results.json`` (section ``ur5``).
"""
from __future__ import annotations

import os

import numpy as np

from .. import geometry, manipulation as mp
from . import _arm_figures as af
from . import _tasks_common
from ._tasks_common import Q0, path_numbers, setup, write_json  # noqa: F401

TARGET = np.array([0.25, 0.10, 0.05])  # the true point, arm frame (m)


def add_arguments(p) -> None:
    _tasks_common.add_arguments(p)
    p.add_argument("--robot", choices=("arm5", "ur5"), default="arm5",
                   help="arm5: the paper's 5-DOF arm on our renderer (default); ur5: the whole pipeline "
                        "(rig and hand-eye calibration, triangulation, touch) on a UR5 in MuJoCo")
    p.add_argument("--views", type=int, default=12, help="--robot ur5: board views for the calibrations (default 12)")
    p.add_argument("--urdf", default=None, help="--robot ur5: the UR5 from this URDF (tip ee_link, fitted by "
                                                "cgakin.ik.for_chain) instead of UrArm.preset('ur5')")


def run_ur5(args) -> dict:
    """The UR5 pipeline in MuJoCo (--robot ur5): figures and the results.json section 'ur5'."""
    from ..sim_mujoco import touch_ur5
    from . import _touch_ur5_figures as tf

    if args.views < 3:
        raise ValueError(f"--views: expected at least 3 board views, got {args.views}")
    if args.image_scale != 1.0:
        raise ValueError(f"--image-scale: the UR5 pipeline renders its 640x480 cameras as they are, got {args.image_scale}")
    arm = None
    if args.urdf is not None:
        if not os.path.isfile(args.urdf):
            raise ValueError(f"--urdf: no such file {args.urdf!r}")
        arm = touch_ur5.urdf_arm(args.urdf)
    res = touch_ur5.run(views=args.views, seed=args.seed, arm=arm)
    rig, he = res["rig"], res["hand_eye"]
    balls = [{"true_m": t["ball"], "triangulated_m": t["triangulation"].get("point"),
              "uv_left_px": t["triangulation"]["uv_left"], "uv_right_px": t["triangulation"]["uv_right"],
              "triangulation_error_m": t["triangulation"].get("error_m"), "reach": t["touch"]["reach"],
              "q_goal_rad": t["touch"]["task"].q_goal if t["touch"]["chosen"] >= 0 else None,
              "touch_distance_m": t["touch"].get("distance_m")} for t in res["touches"]]
    out = {"experiment": "touch", "robot": "ur5", "ur5": {"arm": repr(res["sim"].arm),
        "views": len(res["views"]["q"]), "seed": args.seed, "baseline_m": res["sim"].scene.baseline,
        "rig": {k: v for k, v in rig.items() if k not in ("calibration", "rig")},
        "hand_eye": {"status": he["result"].status, **{k: v for k, v in he.items() if k not in ("result", "X")},
                     "base_T_camera": he["X"]},
        "balls": balls}}
    write_json(args.out, "results.json", out)
    tf.images(res, f"{args.out}/touch_ur5_images.png")
    tf.errors(res, f"{args.out}/touch_ur5_errors.png")
    tf.arm_path(res, f"{args.out}/touch_ur5_path.png")
    return out


def run(args, sim_factory) -> dict:
    if getattr(args, "robot", "arm5") == "ur5":
        return run_ur5(args)
    arm, scene = setup(args)
    obs = scene.observe(TARGET)
    if not obs.found.all():
        raise ValueError(f"touch: the point was not found in {obs.missing}")
    p = obs.points[0]
    t = mp.touch_point(arm, p, Q0)
    S_t, S_e = geometry.decompose(t.S_t), geometry.decompose(t.S_e)
    out = {"experiment": "touch", "sim": args.sim, "true_point_m": TARGET, "triangulated_m": p,
           "triangulation_error_m": float(np.linalg.norm(p - TARGET)), "ray_gap_m": float(obs.gap[0]),
           "reach": t.reach, "reason": t.reason, "branches": list(t.labels),
           "within_limits": np.asarray(t.within_limits).tolist(), "chosen": t.labels[t.chosen] if t.chosen >= 0 else None,
           "q_goal_rad": t.q_goal, "final_tool_error_vs_truth_m": float(np.linalg.norm(arm.fk(t.path.q[-1])[:3, 3] - TARGET)),
           "path": path_numbers(arm, t.path)}
    write_json(args.out, "results.json", out)
    plt, fig = af.figure()
    ax = af.axes3d(fig, 121, "Touching a triangulated point (Fig. 16)")
    af.draw_arm(ax, arm, Q0, color="tab:gray", alpha=0.6, label="start")
    af.draw_arm(ax, arm, t.path.q[-1], color="tab:blue", label=f"end ({t.labels[t.chosen]})")
    af.draw_line(ax, t.path.p_t, "-", color="tab:orange", lw=1.5, label="tool path")
    af.draw_sphere(ax, S_t.center, S_t.radius, color="tab:green", alpha=0.25)
    af.draw_sphere(ax, S_e.center, S_e.radius, color="tab:purple", alpha=0.08, n=12)
    af.draw_points(ax, TARGET, color="red", s=30, label="true point")
    af.draw_points(ax, p, color="black", marker="x", s=40, label="triangulated")
    ax.plot([], [], color="tab:green", label=f"S_t (r = d3 = {S_t.radius * 1e3:.0f} mm)")
    ax.plot([], [], color="tab:purple", label=f"S_e (r = {S_e.radius * 1e3:.0f} mm)")
    af.equal_aspect(ax, np.vstack([af.arm_points(arm, Q0), af.arm_points(arm, t.path.q[-1]), [TARGET]]))
    ax.legend(fontsize=7, loc="upper left")
    ax.view_init(elev=20, azim=-60)
    ax2 = fig.add_subplot(122)
    for j in range(5):
        ax2.plot(np.degrees(t.path.q[:, j]), label=f"θ{j + 1}")
    ax2.set_xlabel("waypoint")
    ax2.set_ylabel("joint angle (deg)")
    ax2.set_title("Joint path to the nearest branch within the limits", fontsize=10)
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{args.out}/touch.png", dpi=110)
    plt.close(fig)
    return out
