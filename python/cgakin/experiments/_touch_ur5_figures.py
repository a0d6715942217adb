"""The figures of ``touch --robot ur5`` (cgakin.sim_mujoco.touch_ur5): the camera images, the
error of each stage, the arm's path.  Coordinates: the UR5's base frame, z up, in mm."""
from __future__ import annotations

import numpy as np

from ._plot import pyplot

MM = 1000.0


def images(res, path) -> None:
    """A calibration pair with its corners (top), the ball's pair with its centroids (bottom)."""
    plt = pyplot()
    cal, v = res["rig"]["calibration"], res["views"]
    tri = res["touches"][0]["triangulation"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.6))
    k = 0
    for j, (side, corners) in enumerate((("left", cal.corners_left), ("right", cal.corners_right))):
        ax = axes[0, j]
        ax.imshow(v[side][cal.used[k]], cmap="gray", vmin=0, vmax=255)
        c = np.asarray(corners[k])
        ax.plot(c[:, 0], c[:, 1], "r+", ms=5, label=f"{len(c)} corners found")
        ax.set_title(f"{side} camera: board held by the tool (view {cal.used[k] + 1} of {len(v['q'])})", fontsize=9)
        ax.legend(fontsize=8, loc="lower right")
        ax = axes[1, j]
        ax.imshow(tri["images"]["ball"][j])
        uv = tri[f"uv_{side}"]
        if uv is not None:
            ax.plot(*uv, "o", mfc="none", mec="c", ms=16, mew=1.2, label=f"centroid ({uv[0]:.1f}, {uv[1]:.1f}) px")
            ax.legend(fontsize=8, loc="lower right")
            # the ball is ~17 px across: a zoom on it (axes in px), the centroid marked
            zoom = ax.inset_axes([0.03, 0.5, 0.4, 0.45])
            zoom.imshow(tri["images"]["ball"][j])
            zoom.plot(*uv, "c+", ms=12, mew=1.5)
            zoom.set_xlim(uv[0] - 15, uv[0] + 15)
            zoom.set_ylim(uv[1] + 15, uv[1] - 15)
            zoom.tick_params(labelsize=6)
        ax.set_title(f"{side} camera: the marked ball, board put away", fontsize=9)
    for ax in axes.ravel():
        ax.set_xlabel("u (px)")
        ax.set_ylabel("v (px)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def errors(res, path) -> None:
    """Each stage's error against the scene's truth, in mm (one bar per ball for the last two)."""
    plt = pyplot()
    rig, he = res["rig"], res["hand_eye"]
    names = ["rig: baseline", "rig: T (right\nin left)", "hand-eye:\ncamera in base", "hand-eye:\nboard on tool"]
    vals = [rig["baseline_error_m"], rig["T_error_m"], he["X_translation_error_m"], he["Y_translation_error_m"]]
    colors = ["tab:blue"] * 2 + ["tab:green"] * 2
    for i, t in enumerate(res["touches"]):
        names += [f"triangulated\nball {i + 1}", f"touch\nball {i + 1}"]
        vals += [t["triangulation"].get("error_m", np.nan), t["touch"].get("distance_m", np.nan)]
        colors += ["tab:orange", "tab:red"]
    fig, ax = plt.subplots(figsize=(11, 4.5))
    x = np.arange(len(vals))
    ax.bar(x, np.asarray(vals, float) * MM, color=colors)
    for xi, val in zip(x, vals):
        ax.text(xi, val * MM, f"{val * MM:.2f}", ha="center", va="bottom", fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels(names, fontsize=8)
    ax.set_ylabel("error against the scene's truth (mm)")
    ax.set_title(f"UR5 touch in MuJoCo: each stage's error (rig R {rig['R_error_rad'] * 1e3:.2f} mrad, "
                 f"camera in base {he['X_rotation_error_rad'] * 1e3:.2f} mrad, K {rig['K_error_px']:.2f} px)",
                 fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def arm_path(res, path) -> None:
    """The tool's paths to the balls (MuJoCo's kinematics), the arm's joint points at the start
    and at each end, the cameras, the true and the triangulated balls."""
    plt = pyplot()
    sim = res["sim"]
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(111, projection="3d")
    from ..sim_mujoco.touch_ur5 import _chain

    chain = _chain(sim.arm)

    def joints(q):
        return np.vstack([np.zeros(3)] + [T[:3, 3] for T in chain.joint_poses(q)] + [sim.arm.fk(q)[:3, 3]]) * MM

    J = joints(res["touches"][0]["touch"]["task"].path.q[0])
    ax.plot(*J.T, "-o", color="tab:gray", ms=3, lw=2, label="UR5 at the start (joint points)")
    for i, t in enumerate(res["touches"]):
        if t["touch"].get("chosen", -1) < 0:
            continue
        P = t["touch"]["tool_path"] * MM
        ax.plot(*P.T, "-", color=f"C{i}", lw=1.5, label=f"tool path to ball {i + 1}")
        ax.plot(*joints(t["touch"]["task"].path.q[-1]).T, "-o", color=f"C{i}", ms=2, lw=1, alpha=0.6)
        ax.scatter(*(t["ball"] * MM), color="red", s=25)
        ax.scatter(*(t["triangulation"]["point"] * MM), color="k", marker="x", s=30)
    ax.scatter([], [], color="red", s=25, label="true ball centres")
    ax.scatter([], [], color="k", marker="x", s=30, label="triangulated")
    C = np.array([T[:3, 3] for T in sim.scene.camera_poses()]) * MM
    ax.scatter(*C.T, color="tab:purple", marker="s", s=30, label="stereo cameras (looking down)")
    lim = np.array([[-100, 800], [-450, 450], [0, 1050]])
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    ax.set_zlim(*lim[2])
    ax.set_box_aspect(lim[:, 1] - lim[:, 0])
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z, up (mm)")
    ax.set_title("UR5 touching the triangulated balls (section 8.1)", fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    ax.view_init(elev=22, azim=-50)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
