"""Following a sphere at a set distance (section 8.3, Figs. 20-21).

Four rendered points on a ball (centre (0.22, 0.05, 0) m, radius 5 cm in the arm's frame)
-> triangulated -> the sphere through them (21), the guide spheres of radii rho + gamma and
rho + gamma + d3 dilated about its centre, a path by azimuth at a fixed polar angle
(123-124) -> IK at every waypoint.  Writes ``sphere.png`` (the arm, the three spheres, the
tool and wrist paths; the path's distance from the TRUE sphere) and ``results.json``.
"""
from __future__ import annotations

import numpy as np

from .. import manipulation as mp
from . import _arm_figures as af
from ._tasks_common import Q0, add_arguments, path_numbers, setup, write_json  # noqa: F401

CENTER, RADIUS, GAMMA, POLAR = np.array([0.22, 0.05, 0.0]), 0.05, 0.02, 0.6
DIRS = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.577, 0.577, -0.577]], float)


def run(args, sim_factory) -> dict:
    arm, scene = setup(args)
    X4 = CENTER + RADIUS * DIRS / np.linalg.norm(DIRS, axis=1)[:, None]
    obs = scene.observe(X4)
    if not obs.found.all():
        raise ValueError(f"sphere: points not found: {obs.missing}")
    angles = [[az, POLAR] for az in np.linspace(0, 2 * np.pi, 25)]
    s = mp.sphere_path(arm, obs.points, gamma=GAMMA, angles=angles, q_current=Q0)
    dist = np.linalg.norm(s.path.p_t - CENTER, axis=1) - (RADIUS + GAMMA)
    out = {"experiment": "sphere", "sim": args.sim, "status": s.status, "gamma_m": GAMMA,
           "true_center_m": CENTER, "true_radius_m": RADIUS, "center_m": s.center, "radius_m": s.radius,
           "center_error_m": float(np.linalg.norm(s.center - CENTER)), "radius_error_m": float(s.radius - RADIUS),
           "path_distance_error_vs_true_sphere_max_m": float(np.abs(dist).max()), "path": path_numbers(arm, s.path)}
    write_json(args.out, "results.json", out)
    plt, fig = af.figure(12, 5.5)
    ax = af.axes3d(fig, 121, "Following a sphere at distance γ (Figs. 20-21)")
    af.draw_sphere(ax, s.center, s.radius, color="tab:red", alpha=0.35)
    af.draw_sphere(ax, s.center, s.radius + GAMMA, color="tab:orange", alpha=0.12)
    af.draw_sphere(ax, s.center, s.radius + GAMMA + arm.d3, color="tab:brown", alpha=0.06, n=12)
    ax.plot([], [], color="tab:red", label=f"S (ρ = {s.radius * 1e3:.1f} mm)")
    ax.plot([], [], color="tab:orange", label="S1 (ρ + γ)")
    ax.plot([], [], color="tab:brown", label="S2 (ρ + γ + d3)")
    qs = s.path.q[s.path.reachable]
    for k in range(0, len(qs), 6):
        af.draw_arm(ax, arm, qs[k], color="tab:blue", alpha=0.45, lw=2)
    af.draw_line(ax, s.path.p_t, "-", color="black", lw=1.3, label="tool path")
    af.draw_line(ax, s.path.p_2, "--", color="tab:green", lw=1.0, label="wrist path")
    af.draw_points(ax, X4, color="black", s=12, label="rendered points")
    af.equal_aspect(ax, np.vstack([af.arm_points(arm, qs[0]), s.path.p_2, s.path.p_t]))
    ax.legend(fontsize=7, loc="upper left")
    ax.view_init(elev=25, azim=-55)
    af.path_panels(plt, fig, np.degrees(np.linspace(0, 2 * np.pi, 25)), dist * 1e3, s.path.q,
                   xlabel="azimuth (deg)", ylabel="|p_t − c| − (ρ + γ)\nvs the true sphere (mm)",
                   title="Distance from the TRUE sphere along the path", path=f"{args.out}/sphere.png")
    return out
