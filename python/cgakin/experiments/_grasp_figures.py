"""Figures of the grasp experiment (Figs. 30-31)."""
from __future__ import annotations

import os

import numpy as np

from .. import manipulation as mp
from . import _arm_figures as af


def _arm_frame(loop, tr):
    T = loop.T_arm_head
    C = tr["box_corners"] @ T[:3, :3].T + T[:3, 3]
    return C


def fig_3d(path, runs, sim, name):
    q0, steps, _, loop = runs[0]
    arm = loop.arm
    plt, fig = af.figure(8, 7)
    ax = af.axes3d(fig, 111, f"Gripper circle onto the grasping circle ({name}, Fig. 30)")
    C = _arm_frame(loop, sim.truth())  # the box where the run ended (it may have been moved)
    af.draw_box(ax, C, color="black", lw=1.0)
    good = [s for s in steps if s.z_t is not None]
    g = mp.circle_frame(good[-1].z_t)
    cmap = plt.get_cmap("viridis")
    for i, s in enumerate(good):
        f = mp.circle_frame(s.z_h)
        af.draw_circle(ax, f.center, f.normal, f.radius, color=cmap(i / max(len(good) - 1, 1)), lw=1.0)
    af.draw_circle(ax, g.center, g.normal, g.radius, color="red", lw=2.5, label="grasping circle z_t (measured)")
    ax.plot([], [], color=cmap(0.0), label="gripper circle z_h, first step")
    ax.plot([], [], color=cmap(1.0), label="gripper circle z_h, last step")
    qs = [s.q for s in steps]
    af.draw_arm(ax, arm, qs[0], color="tab:gray", alpha=0.6, label="start", lw=2)
    af.draw_arm(ax, arm, qs[len(qs) // 3], color="tab:blue", alpha=0.35, lw=2)
    af.draw_arm(ax, arm, sim.q_arm, color="tab:blue", label="end")
    pts = np.array([arm.fk(q)[:3, 3] for q in qs])
    af.draw_line(ax, pts, ".-", color="tab:orange", lw=1, label="tool point per step")
    af.equal_aspect(ax, np.vstack([af.arm_points(arm, qs[0]), af.arm_points(arm, sim.q_arm), C]))
    ax.legend(fontsize=7, loc="upper left")
    ax.view_init(elev=25, azim=-60)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_errors(path, runs, name):
    plt, fig = af.figure(11, 4.5)
    a1, a2 = fig.add_subplot(121), fig.add_subplot(122)
    for k, (_, steps, _, loop) in enumerate(runs):
        c = f"C{k}"
        i = np.arange(len(steps))
        a1.semilogy(i, [s.distance * 1e3 for s in steps], "o-", color=c, ms=3, label=f"start {k}: measured")
        a1.semilogy(i, [s.true_distance * 1e3 for s in steps], "--", color=c, label=f"start {k}: true")
        a2.semilogy(i, np.degrees([s.angle for s in steps]), "o-", color=c, ms=3)
        a2.semilogy(i, np.degrees([s.true_angle for s in steps]), "--", color=c)
    tol_d, tol_a = runs[0][3].controller.tol_distance, runs[0][3].controller.tol_angle
    a1.axhline(tol_d * 1e3, color="gray", lw=0.8, ls=":", label="tolerance (measured)")
    a2.axhline(np.degrees(tol_a), color="gray", lw=0.8, ls=":")
    a1.set_ylabel("centre distance |c_h − c_t| (mm)")
    a2.set_ylabel("axis angle θ (deg)")
    for a in (a1, a2):
        a.set_xlabel("step (0.1 s each)")
        a.grid(alpha=0.3, which="both")
    a1.set_title(f"Centre distance ({name}, Fig. 31)", fontsize=10)
    a2.set_title("Axis angle: solid measured from images, dashed true", fontsize=10)
    a1.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_frames(path, frames, sim, name):
    if frames is None:
        return
    plt, fig = af.figure(11, 4.2)
    for j, (title, st) in enumerate((("first step", frames[0]), ("last step", frames[1]))):
        ax = fig.add_subplot(1, 2, j + 1)
        m, img = st.measurement, st.left
        ax.set_title(f"{name}, left image at the {title}", fontsize=10)
        if img is not None:
            ax.imshow(img, cmap="gray", vmin=0, vmax=255)
        uc, um = m.uv_corners[0], m.uv_markers[0]
        ax.plot(uc[:, 0], uc[:, 1], "r+", ms=10, mew=1.5, label="corners x1..x4")
        ax.plot(um[:, 0], um[:, 1], "cx", ms=8, mew=1.5, label="markers")
        ok = np.isfinite(uc).all(1)
        P = np.vstack([uc[ok], um[np.isfinite(um).all(1)]])
        if len(P):
            c = P.mean(0)
            r = max(60.0, np.abs(P - c).max() + 25)
            ax.set_xlim(c[0] - r, c[0] + r)
            ax.set_ylim(c[1] + r, c[1] - r)
        ax.set_xlabel("u (px)")
        ax.set_ylabel("v (px)")
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_all(out, runs, sim, frames, name):
    fig_3d(os.path.join(out, "grasp_3d.png"), runs, sim, name)
    fig_errors(os.path.join(out, "grasp_errors.png"), runs, name)
    fig_frames(os.path.join(out, "grasp_frames.png"), frames, sim, name)
