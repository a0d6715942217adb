"""Figures of the pantilt experiment (see cgakin.experiments.pantilt)."""
from __future__ import annotations

import os

import numpy as np

from ._plot import pyplot

LABEL = {"feedback": "feedback linearization (9.2-9.4)", "ibvs": "IBVS baseline (ViSP point feature)"}
COLOR = {"feedback": "tab:blue", "ibvs": "tab:orange"}


def _pick(names, *prefs):
    for p in prefs:
        if p in names:
            return p
    return names[0]


def focus_xyz(path, h, title):
    """x, y, z of the focus of attention against time (Figs. 24-26 (a))."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for i, (ax, c) in enumerate(zip(axes, "xyz")):
        ax.plot(h.t, h.measured[:, i], ".", color="0.45", ms=3.5, label="measured target (triangulated)")
        ax.plot(h.t, h.target[:, i], "--", color="tab:green", lw=1.2, label="true target")
        ax.plot(h.t, h.fixation[:, i], "-", color="tab:blue", lw=2.0, label="head: focus of attention x'_p")
        ax.set_ylabel(f"{c} (m)")
        ax.grid(alpha=0.3)
    axes[0].set_title(title, fontsize=10)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3, framealpha=0.9)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def pixel_error(path, runs, titles):
    """True image error (px, larger of the two images) against steps, both laws."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(5.2 * len(runs), 4.2), squeeze=False)
    for ax, (name, by_law), title in zip(axes[0], runs, titles):
        for law, h in by_law.items():
            e = h.pixel_error.max(axis=1)
            ax.semilogy(np.arange(len(e)), np.maximum(e, 1e-3), color=COLOR[law], lw=1.6, label=LABEL[law])
        ax.axhline(1.0, color="k", ls=":", lw=1, label="1 px")
        ax.set_xlabel("step")
        ax.set_ylabel("image error, max of left/right (px)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def frames(path, h, title):
    """Tracked left frames with the measured centroid and the true projection (Figs. 24-26 (b))."""
    plt = pyplot()
    ks = sorted(h.frames)
    fig, axes = plt.subplots(1, len(ks), figsize=(3.6 * len(ks), 3.3), squeeze=False)
    for ax, k in zip(axes[0], ks):
        left, _, m = h.frames[k]
        ax.imshow(left, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
        H, W = left.shape
        d = h.uv_desired[k, 0]
        ax.plot(d[0], d[1], "x", color="tab:cyan", ms=12, mew=2, label="fixation (desired)")
        t = h.uv_true[k, 0]
        ax.plot(t[0], t[1], "o", mfc="none", color="tab:green", ms=14, mew=1.5, label="true ball centre")
        if m.found:
            ax.plot(m.uv_left[0], m.uv_left[1], "+", color="red", ms=14, mew=2, label="measured centroid")
        ax.set_title(f"step {k}, t = {h.t[k]:.2f} s, error {h.pixel_error[k, 0]:.1f} px", fontsize=9)
        ax.set_xlim(0, W - 1)
        ax.set_ylim(H - 1, 0)
        ax.set_xlabel("u (px)")
        ax.set_ylabel("v (px)")
    axes[0][0].legend(loc="lower left", fontsize=7, framealpha=0.9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_all(out, histories, names, head):
    moving = _pick(names, "figure8_noisy", "circle_noisy", "figure8", "circle", "static")
    h = histories[(moving, "feedback")]
    focus_xyz(os.path.join(out, "focus_xyz.png"), h,
              f"focus of attention, '{moving}', feedback-linearized law: smooth head path from rough measurements")
    runs, titles = [], []
    for n in dict.fromkeys([_pick(names, "static"), moving]):
        runs.append((n, {law: histories[(n, law)] for law in ("feedback", "ibvs") if (n, law) in histories}))
        titles.append(f"image error, '{n}'")
    pixel_error(os.path.join(out, "pixel_error.png"), runs, titles)
    frames(os.path.join(out, "frames.png"), h, f"tracked left frames, '{moving}', feedback-linearized law")
