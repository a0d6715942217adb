"""Figures of the pantilt experiment (see cgakin.experiments.pantilt)."""
from __future__ import annotations

import os

import numpy as np

from ._plot import pyplot

LABEL = {"feedback": "feedback linearization, 3-DOF (9.2-9.3)", "pseudo_inverse": "pseudo-inverse, 2-DOF (9.4)",
         "ibvs": "IBVS baseline (ViSP point feature)",
         "feedback_coast": "feedback, coasting over lost frames"}
COLOR = {"feedback": "tab:blue", "pseudo_inverse": "tab:purple", "ibvs": "tab:orange", "feedback_coast": "tab:green"}
STYLE = {"feedback": "-", "pseudo_inverse": "--", "ibvs": ":", "feedback_coast": "-"}


def _pick(names, *prefs):
    for p in prefs:
        if p in names:
            return p
    return names[0]


def focus_xyz(path, h, title):
    """x, y, z of the focus of attention against time (Figs. 24-26 (a))."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.8), sharex=True)
    for i, (ax, c) in enumerate(zip(axes, "xyz")):
        ax.plot(h.t, h.measured[:, i], ".", color="0.35", ms=4, label="measured target (triangulated centroids)")
        ax.plot(h.t, h.target[:, i], "--", color="tab:green", lw=1.3, label="true target")
        ax.plot(h.t, h.fixation[:, i], "-", color="tab:blue", lw=2.0, label="head: focus of attention x'_p")
        ax.set_ylabel(f"{c} (m)")
        ax.grid(alpha=0.3)
    lost = ~h.found
    if lost.any():
        for ax in axes:
            ax.plot(h.t[lost], np.full(lost.sum(), ax.get_ylim()[0]), "|", color="tab:red", ms=8)
        axes[0].plot([], [], "|", color="tab:red", ms=8, label="no measurement (dropped frame)")
    axes[-1].set_xlabel("time (s)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=2, fontsize=8.5, bbox_to_anchor=(0.5, 0.955))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.91))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def pixel_error(path, runs, titles):
    """True image error (px, larger of the two images) against steps, all laws."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(5.4 * len(runs), 4.3), squeeze=False)
    for ax, (name, by_law), title in zip(axes[0], runs, titles):
        moving = name != "static"
        for law, h in by_law.items():
            e = h.pixel_error.max(axis=1)
            x = np.arange(len(e))
            if moving:
                ax.plot(x, e, STYLE[law], color=COLOR[law], lw=1.8, label=LABEL[law])
            else:
                ax.semilogy(x, np.maximum(e, 1e-2), STYLE[law], color=COLOR[law], lw=1.8, label=LABEL[law])
        ax.axhline(1.0, color="k", ls=":", lw=1, label="1 px")
        if moving:  # room above the curves for the legend
            top = max(np.nanmax(h.pixel_error) for h in by_law.values())
            ax.set_ylim(0, 1.8 * top)
        ax.set_xlabel("step")
        ax.set_ylabel("image error, larger of left/right (px)" + ("" if moving else ", log scale"))
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper right" if not moving else "upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _marks(ax, h, k, m, ms):
    d, t = h.uv_desired[k, 0], h.uv_true[k, 0]
    ax.plot(d[0], d[1], "x", color="tab:cyan", ms=ms, mew=2, label="fixation (desired)")
    ax.plot(t[0], t[1], "o", mfc="none", color="tab:green", ms=ms, mew=1.5, label="true ball centre")
    if m.found:
        ax.plot(m.uv_left[0], m.uv_left[1], "+", color="red", ms=ms, mew=2, label="measured centroid")


def frames(path, h, title, zoom=48):
    """Tracked left frames (top) and a zoom on the ball (bottom) with the measured
    centroid, the true projection and the fixation drawn (Figs. 24-26 (b))."""
    plt = pyplot()
    ks = sorted(h.frames)
    fig, axes = plt.subplots(2, len(ks), figsize=(3.6 * len(ks), 6.6), squeeze=False)
    for j, k in enumerate(ks):
        left, _, m = h.frames[k]
        H, W = left.shape
        for row in (0, 1):
            ax = axes[row][j]
            ax.imshow(left, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
            _marks(ax, h, k, m, 9 if row == 0 else 16)
            if row == 0:
                ax.set_xlim(-0.5, W - 0.5)
                ax.set_ylim(H - 0.5, -0.5)
                ax.set_title(f"step {k}, t = {h.t[k]:.2f} s\nerror {h.pixel_error[k, 0]:.1f} px"
                             + ("" if m.found else ", no measurement"), fontsize=9)
            else:
                c = h.uv_true[k, 0]
                ax.set_xlim(c[0] - zoom, c[0] + zoom)
                ax.set_ylim(c[1] + zoom, c[1] - zoom)
                ax.set_title(f"zoom: {2 * zoom} x {2 * zoom} px around the ball", fontsize=8.5)
            ax.set_xlabel("u (px)")
            ax.set_ylabel("v (px)")
    axes[1][0].legend(loc="lower left", fontsize=7, framealpha=0.9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def lag(path, histories, names):
    """Image error against time on the moving targets, with and without the
    feed-forward of the target's velocity (log scale: 15 px and 0.7 px)."""
    plt = pyplot()
    paths = [p for p in ("circle", "figure8") if any(n.startswith(p) for n in names)]
    fig, axes = plt.subplots(1, len(paths), figsize=(6.2 * len(paths), 4.8), squeeze=False)
    runs = [("", "feedback", "feedback, no feed-forward", "tab:blue", "-"),
            ("", "feedback_ff", "feedback + Kalman feed-forward", "tab:red", "-"),
            ("_noisy", "feedback_coast", "noisy: feedback, coasting", "tab:blue", ":"),
            ("_noisy", "feedback_ff", "noisy: feedback + feed-forward, coasting", "tab:red", ":")]
    for ax, p in zip(axes[0], paths):
        for suffix, law, label, color, style in runs:
            h = histories.get((p + suffix, law))
            if h is None:
                continue
            ax.semilogy(h.t, np.maximum(h.pixel_error.max(axis=1), 1e-2), style, color=color, lw=1.6, label=label)
        ax.axhline(1.0, color="k", ls="--", lw=1, label="1 px")
        ax.set_ylim(0.05, 200)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("image error, larger of left/right (px, log scale)")
        ax.set_title({"circle": "circle, r = 0.15 m, 4 s a turn", "figure8": "figure eight, 0.4 x 0.2 m, 6 s"}[p],
                     fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper right", ncol=1)
    fig.suptitle("moving targets: the feedback law (3-DOF) with and without the feed-forward of the Kalman "
                 "filter's target velocity\n(noisy: 1 px of centroid noise, 10 % of the frames dropped)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_all(out, histories, names, head):
    moving = _pick(names, "figure8_noisy", "circle_noisy", "figure8", "circle", "static")
    h = histories[(moving, "feedback")]
    focus_xyz(os.path.join(out, "focus_xyz.png"), h,
              f"focus of attention, '{moving}', feedback-linearized law (3-DOF)")
    runs, titles = [], []
    for n in dict.fromkeys([_pick(names, "static"), moving]):
        runs.append((n, {law: histories[(n, law)] for law in LABEL if (n, law) in histories}))
        titles.append(f"image error, '{n}' (the three laws nearly coincide)")
    pixel_error(os.path.join(out, "pixel_error.png"), runs, titles)
    if any(law == "feedback_ff" for (_, law) in histories):
        lag(os.path.join(out, "lag.png"), histories, names)
    frames(os.path.join(out, "frames.png"), h, f"tracked left frames, '{moving}', feedback-linearized law",
           zoom=max(12, int(round(0.08 * head.camera.image_size[0]))))
