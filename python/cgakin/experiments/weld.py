"""Following the line where two planes meet (section 8.2, Figs. 17-19).

Three rendered points on each of two planes (the floor y = 0 and a wall x = 0.25 m in the
arm's frame) -> triangulated -> the planes, their meet l, the guide lines l' (gamma above)
and l'' (d3 further) -> the tool stepping along l' with the wrist on l'' -> IK at every
step.  Writes ``weld.png`` (the arm along the path, the planes, l, l', l'', the tool path;
the path's distance from the TRUE line and the joint angles) and ``results.json``.
"""
from __future__ import annotations

import numpy as np

from .. import manipulation as mp
from . import _arm_figures as af
from ._tasks_common import Q0, add_arguments, path_numbers, setup, write_json  # noqa: F401

PLANE_A = np.array([[0.2, 0, -0.05], [0.3, 0, -0.05], [0.25, 0, 0.05]])  # the floor y = 0
PLANE_B = np.array([[0.25, 0.02, 0.0], [0.25, 0.08, -0.03], [0.25, 0.04, 0.06]])  # the wall x = 0.25
TRUE_POINT, TRUE_DIR = np.array([0.25, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
GAMMA = 0.03
E2 = np.array([0.0, 1.0, 0.0])


def run(args, sim_factory) -> dict:
    arm, scene = setup(args)
    obs = scene.observe(np.vstack([PLANE_A, PLANE_B]))
    if not obs.found.all():
        raise ValueError(f"weld: points not found: {obs.missing}")
    w = mp.weld_path(arm, obs.points[:3], obs.points[3:], gamma=GAMMA, start=[.25, 0, -.1], end=[.25, 0, .1],
                     q_current=Q0, steps=20)
    foot = w.path.p_t - GAMMA * E2
    rel = foot - TRUE_POINT
    off = np.linalg.norm(rel - np.outer(rel @ TRUE_DIR, TRUE_DIR), axis=1)
    out = {"experiment": "weld", "sim": args.sim, "status": w.status, "gamma_m": GAMMA,
           "triangulation_error_max_m": float(np.linalg.norm(obs.points - np.vstack([PLANE_A, PLANE_B]), axis=1).max()),
           "line_point_m": w.point, "line_direction": w.direction,
           "line_angle_error_rad": float(np.arccos(min(1.0, abs(w.direction @ TRUE_DIR)))),
           "path_distance_from_true_line_max_m": float(off.max()), "path": path_numbers(arm, w.path)}
    write_json(args.out, "results.json", out)
    plt, fig = af.figure(12, 5.5)
    ax = af.axes3d(fig, 121, "Welding along the meet of two planes (Figs. 17-19)")
    af.draw_plane(ax, [0.25, 0, 0], [1, 0, 0], [0, 0, 1], 0.12, color="tab:olive", alpha=0.15)
    af.draw_plane(ax, [0.25, 0.06, 0], [0, 1, 0], [0, 0, 1], 0.06, color="tab:cyan", alpha=0.15)
    L = lambda p0, s: np.array([p0 - 0.12 * w.direction, p0 + 0.12 * w.direction]) + s * E2  # noqa: E731
    af.draw_line(ax, L(w.point, 0.0), "-", color="red", lw=2, label="l = meet of the planes")
    af.draw_line(ax, L(w.point, GAMMA), "--", color="tab:orange", lw=1.5, label="l' (γ above)")
    af.draw_line(ax, L(w.point, GAMMA + arm.d3), ":", color="tab:brown", lw=1.5, label="l'' (γ + d3)")
    qs = w.path.q[w.path.reachable]
    for k in (0, len(qs) // 2, len(qs) - 1):
        af.draw_arm(ax, arm, qs[k], color="tab:blue", alpha=0.35 + 0.3 * (k == len(qs) - 1))
    af.draw_arm(ax, arm, Q0, color="tab:gray", alpha=0.5, label="start", lw=2)
    af.draw_line(ax, w.path.p_t, "-", color="black", lw=1.2, label="tool path")
    af.draw_points(ax, np.vstack([PLANE_A, PLANE_B]), color="black", s=12, label="rendered points")
    af.equal_aspect(ax, np.vstack([af.arm_points(arm, Q0), af.arm_points(arm, qs[-1]), w.path.p_t]))
    ax.legend(fontsize=7, loc="upper left")
    ax.view_init(elev=22, azim=-50)
    af.path_panels(plt, fig, np.arange(len(off)), off * 1e3, w.path.q, xlabel="waypoint",
                   ylabel="distance from\nthe true line (mm)", title="Tool path minus γ e2 against the true meet",
                   path=f"{args.out}/weld.png")
    return out
