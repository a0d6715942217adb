"""The figures of the ``servo`` experiment: ViSP's classic plots of a visual-servoing run."""
from __future__ import annotations

import os

import numpy as np

from ._plot import pyplot

LABEL = {"current": "IBVS, L at the current depth", "desired": "IBVS, L at the desired depth",
         "mean": "IBVS, mean of both L", "pbvs": "PBVS (error motor)"}
PLANT = {"free": "free camera (our renderer)", "ur5": "UR5 eye-in-hand (MuJoCo)"}
SHORT = {"current": "IBVS, current L", "desired": "IBVS, desired L", "mean": "IBVS, mean L", "pbvs": "PBVS"}
PLANT_SHORT = {"free": "free camera", "ur5": "UR5"}
DOT_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red")


def _image_axes(ax, size, title):
    W, H = size
    ax.plot([-0.5, W - 0.5, W - 0.5, -0.5, -0.5], [-0.5, -0.5, H - 0.5, H - 0.5, -0.5], "k-", lw=0.8)
    ax.set_xlim(-0.15 * W, 1.15 * W)
    ax.set_ylim(1.15 * H, -0.15 * H)
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title(title, fontsize=9)


def _dots(ax, h, lost_marker=True):
    """The found dots' trajectories, the start (o), the desired (x); where the dots were lost: a
    grey dashed continuation of the true projections."""
    for i, c in enumerate(DOT_COLOURS[:h.uv.shape[1]]):
        ax.plot(h.uv[:, i, 0], h.uv[:, i, 1], "-", color=c, lw=1.2)
        if lost_marker and not h.visible[:, i].all():
            ax.plot(h.uv_true[:, i, 0], h.uv_true[:, i, 1], "--", color=c, lw=0.7, alpha=0.6)
        ax.plot(*h.uv_true[0, i], "o", mfc="none", mec=c, ms=7)
        ax.plot(*h.uv_desired[i], "x", color="k", ms=7)


def image_trajectories(res, path, start=0):
    """The dots' trajectories in the image for one start, every law (rows: plants)."""
    plt = pyplot()
    plants = [p for p in ("free", "ur5") if p in res]
    fig, axes = plt.subplots(len(plants), 4, figsize=(15, 3.3 * len(plants) + 0.6), squeeze=False)
    for r, p in enumerate(plants):
        for c, (law, hs) in enumerate(res[p]["runs"].items()):
            h = hs[start]
            _image_axes(axes[r, c], h_size(res, p), f"{PLANT[p]}\n{LABEL[law]}")
            _dots(axes[r, c], h)
    axes[0, 0].plot([], [], "ko", mfc="none", label="start")
    axes[0, 0].plot([], [], "kx", label="desired")
    axes[0, 0].legend(fontsize=8, loc="lower left")
    fig.suptitle(f"The four dots in the image from start {start + 1} (found in the rendered images)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def h_size(res, p):
    """The image size (W, H) of plant p."""
    return tuple(res[p]["case"].sim.camera().image_size)


def error_norm(res, path, tol=0.5):
    """The largest dot error (px, log scale) against time, every start, every law."""
    plt = pyplot()
    plants = [p for p in ("free", "ur5") if p in res]
    fig, axes = plt.subplots(len(plants), 4, figsize=(15, 3.0 * len(plants) + 0.6), squeeze=False, sharey=True)
    for r, p in enumerate(plants):
        for c, (law, hs) in enumerate(res[p]["runs"].items()):
            ax = axes[r, c]
            for h in hs:
                ax.semilogy(h.t, np.maximum(h.pixel_error, 1e-3), lw=0.9)
            ax.axhline(tol, color="k", ls="--", lw=0.8, label=f"{tol} px")
            n = sum(1 for h in hs if np.isfinite(h.pixel_error[-1]) and h.pixel_error[-1] < tol)
            ax.set_title(f"{PLANT[p]}\n{SHORT[law]}: {n}/{len(hs)} starts end below {tol} px", fontsize=9)
            ax.set_xlabel("time (s)")
            ax.grid(True, which="both", alpha=0.3)
        axes[r, 0].set_ylabel("largest dot error (px)")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def camera_path(res, path, start=0):
    """The camera centre's path in 3-D (target frame, mm) for one start, every law."""
    plt = pyplot()
    plants = [p for p in ("free", "ur5") if p in res]
    fig = plt.figure(figsize=(6.5 * len(plants), 5.8))
    for k, p in enumerate(plants):
        ax = fig.add_subplot(1, len(plants), k + 1, projection="3d")
        tgt = res[p]["case"].sim.target
        pts = []
        for law, hs in res[p]["runs"].items():
            h = hs[start]
            T0inv = np.linalg.inv(h.target[0])
            c = np.array([(T0inv @ np.r_[T[:3, 3], 1.0])[:3] for T in h.camera]) * 1e3
            ax.plot(c[:, 0], c[:, 1], c[:, 2], lw=1.4, label=LABEL[law])
            pts.append(c)
        ax.scatter(*pts[0][0], marker="o", facecolors="none", edgecolors="k", s=40, label="start")
        Td = np.linalg.inv(res[p]["runs"]["current"][start].target[0]) @ res[p]["case"].desired_camera
        ax.scatter(*(Td[:3, 3] * 1e3), marker="x", color="k", s=40, label="desired camera")
        dots = tgt.centres * 1e3
        ax.scatter(dots[:, 0], dots[:, 1], dots[:, 2], color="0.4", marker="s", s=25, label="the four dots (z = 0)")
        ax.view_init(elev=22, azim=-58)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_zlabel("z, towards the plate (mm)")
        ax.set_title(f"{PLANT[p]}: camera centre, start {start + 1}\n(target frame)", fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def rates(res, path, start=0, law="current"):
    """The commanded rates against time: the camera twist (free) and the UR5's joint rates."""
    plt = pyplot()
    plants = [p for p in ("free", "ur5") if p in res]
    n = 2 * ("free" in plants) + ("ur5" in plants)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 3.8), squeeze=False)
    axes, k = axes[0], 0
    for p in plants:
        h = res[p]["runs"][law][start]
        if p == "free":
            for i, c in enumerate("xyz"):
                axes[k].plot(h.t, h.rates[:, i] * 1e3, label=f"v_{c}")
                axes[k + 1].plot(h.t, h.rates[:, 3 + i], label=f"w_{c}")
            axes[k].set_ylabel("camera velocity (mm/s)")
            axes[k + 1].set_ylabel("camera angular velocity (rad/s)")
            axes[k].set_title(f"free camera: translation\n{LABEL[law]}, start {start + 1}", fontsize=9)
            axes[k + 1].set_title(f"free camera: rotation\n{LABEL[law]}, start {start + 1}", fontsize=9)
            k += 2
        else:
            names = res[p]["case"].sim.chain.joint_names
            for i in range(h.rates.shape[1]):
                axes[k].plot(h.t, h.rates[:, i], label=names[i].replace("_joint", ""))
            axes[k].set_ylabel("joint rate (rad/s)")
            axes[k].set_title(f"UR5 joint rates\n{LABEL[law]}, start {start + 1}", fontsize=9)
            k += 1
    for a in axes:
        a.set_xlabel("time (s)")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def moving(res, path):
    """The moving target: the true dot error against time without and with the feed-forward."""
    plt = pyplot()
    m = res["moving"]
    hs, nums = m["histories"], m["numbers"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), sharey=True)
    for ax, noise in zip(axes, sorted({v["noise_px"] for v in nums["runs"].values()})):
        for key, h in hs.items():
            v = nums["runs"][key]
            if v["noise_px"] != noise:
                continue
            lab = {"none": "no feed-forward", "difference": "feed-forward, finite differences",
                   "kalman": "feed-forward, Kalman filter"}[v["feedforward"]]
            ax.semilogy(h.t, np.maximum(h.true_pixel_error, 1e-3), label=f"{lab}: steady max {v['steady_true_px_max']:.2f} px")
        ax.axvline(h.t[len(h.t) // 2], color="k", ls=":", lw=0.8)
        ax.set_title(f"UR5, the plate on a circle at {nums['speed_m_s'] * 1e3:.0f} mm/s "
                     f"(r = {nums['radius_m'] * 1e3:.0f} mm), pixel noise {noise:g} px", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("largest true dot error (px)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def failures(res, path):
    """The failure cases: the 180-degree roll (every law: the camera's distance from the plate)
    and the PBVS start that loses the dots (image trajectories of PBVS and IBVS)."""
    plt = pyplot()
    plants = [p for p in ("free", "ur5") if p in res]
    fig, axes = plt.subplots(len(plants), 3, figsize=(15, 4.8 * len(plants)), squeeze=False)
    for r, p in enumerate(plants):
        roll, ex = res[p]["roll"], res[p]["exit"]
        ax = axes[r, 0]
        for law, h in roll.items():
            ax.semilogy(h.t, h.distance, label=f"{LABEL[law]} ({_end_status(h)})")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("camera to plate centre (m)")
        ax.set_title(f"{PLANT[p]}\nstart rolled 180 deg about the optical axis", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=2)
        for c, law in ((1, "pbvs"), (2, "current")):
            h = ex[law]
            lost = next((k for k, s in enumerate(h.status) if s == "lost_features"), None)
            note = f"lost_features from t = {h.t[lost]:.2f} s" if lost is not None else \
                f"converged, {h.pixel_error[-1]:.2f} px at the end"
            _image_axes(axes[r, c], h_size(res, p), f"{PLANT[p]}, {SHORT[law]}\nfrom the PBVS-exit start: {note}")
            _dots(axes[r, c], h)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def scene(res, path, start=0, law="current"):
    """The UR5 scene at the start and at the end of one run: the overview (the arm as sticks) and
    the eye camera's image with the dots found and their desired positions."""
    plt = pyplot()
    from ..sim.servo_features import DotTracker

    case = res["ur5"]["case"]
    h = res["ur5"]["runs"][law][start]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.2))
    for c, (k, when) in enumerate(((0, "start"), (len(h.t) - 1, f"end (t = {h.t[-1]:.2f} s)"))):
        case.reset(h.q[k])
        axes[0, c].imshow(case.sim.overview())
        axes[0, c].set_title(f"UR5 at the {when}: overview camera (links drawn as sticks)", fontsize=9)
        img = case.sim.render()
        uv, _ = DotTracker(case.sim.target).update(img)
        axes[1, c].imshow(img, cmap="gray", vmin=0, vmax=255)
        axes[1, c].plot(uv[:, 0], uv[:, 1], "r+", ms=12, mew=1.5, label="dots found")
        axes[1, c].plot(case.desired_uv[:, 0], case.desired_uv[:, 1], "cx", ms=9, mew=1.5, label="desired")
        axes[1, c].set_title(f"the camera on tool0 at the {when}: {h.pixel_error[k]:.2f} px", fontsize=9)
        axes[1, c].set_xlabel("u (px)")
        axes[1, c].set_ylabel("v (px)")
        axes[1, c].legend(fontsize=8, loc="lower right")
    for ax in axes[0]:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{PLANT['ur5']}, {LABEL[law]}, start {start + 1}", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _end_status(h):
    lost = "lost_features" in h.status
    e = h.pixel_error[-1]
    return "lost features" if lost else (f"{e:.2f} px" if np.isfinite(e) else "no dots")


def write_all(res, args):
    """Every figure into args.out."""
    out = args.out
    image_trajectories(res, os.path.join(out, "servo_image.png"))
    error_norm(res, os.path.join(out, "servo_error.png"))
    camera_path(res, os.path.join(out, "servo_camera_path.png"))
    rates(res, os.path.join(out, "servo_rates.png"))
    failures(res, os.path.join(out, "servo_failures.png"))
    if "moving" in res:
        moving(res, os.path.join(out, "servo_moving.png"))
    if "ur5" in res:
        scene(res, os.path.join(out, "servo_scene.png"))
