"""The figure of the pantilt experiment's acquisition runs (cgakin.experiments.pantilt,
run_acquisition): ``acquisition.png``."""
from __future__ import annotations

import numpy as np

from ._plot import pyplot

#: case -> (label, colour, line style, short label)
CASES = {"one_image": ("target in one image (acquiring)", "tab:blue", "-", "one image"),
         "one_image_paper_loop": ("the same start, paper's loop (holds)", "0.45", "--", "paper's loop"),
         "neither_image": ("target in neither image (searching)", "tab:purple", "-", "neither image")}
#: phase -> colour of its shading
PHASE_COLOR = {"tracking": "tab:green", "acquiring": "tab:orange", "searching": "tab:red",
               "coasting": "tab:cyan", "holding": "0.75"}


def _spans(phase):
    """[(phase, first step, last step + 1)] of the runs of equal phases."""
    out, k0 = [], 0
    for k in range(1, len(phase) + 1):
        if k == len(phase) or phase[k] != phase[k0]:
            out.append((phase[k0], k0, k))
            k0 = k
    return out


def _shade(ax, h, alpha=0.15, y=None):
    """Shade `ax` by the phases of `h` (over the whole height, or the band `y` = (y0, height))."""
    dt = h.t[1] - h.t[0] if h.steps > 1 else 0.04
    for p, a, b in _spans(h.phase):
        t0, t1 = h.t[a] - dt / 2, h.t[b - 1] + dt / 2
        if y is None:
            ax.axvspan(t0, t1, color=PHASE_COLOR[p], alpha=alpha, lw=0)
        else:
            ax.broken_barh([(t0, t1 - t0)], y, color=PHASE_COLOR[p], alpha=alpha)


def _errors(ax, strip, histories, entry):
    """(i) pixel error against time, and a strip of each run's phases below it."""
    for name, h in histories.items():
        label, color, ls, _ = CASES[name]
        c = entry["cases"][name]
        fix = "never < 1 px" if c["steps_to_fixate"] is None else f"< 1 px from {c['time_to_fixate_s']:.2f} s"
        ax.semilogy(h.t, np.maximum(h.pixel_error.max(axis=1), 1e-2), ls, color=color, lw=1.8,
                    label=f"{label}: {fix}")
    ax.axhline(1.0, color="k", ls=":", lw=1, label="1 px")
    ax.set_ylabel("image error, larger of left/right\n(px, log scale, floor 0.01)")
    ax.set_title("(i) image error from the three starts; the phases of each run below", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.add_artist(ax.legend(fontsize=8, loc="center right", title="start", title_fontsize=8))
    phases = sorted({p for h in histories.values() for p in h.phase}, key=list(PHASE_COLOR).index)
    handles = [pyplot().Rectangle((0, 0), 1, 1, color=PHASE_COLOR[p], alpha=0.9) for p in phases]
    ax.legend(handles, phases, fontsize=8, ncol=len(phases), loc="upper right", title="phase (strip below)",
              title_fontsize=8)
    names = list(histories)
    for i, name in enumerate(names):
        _shade(strip, histories[name], alpha=0.9, y=(len(names) - 1 - i + 0.1, 0.8))
    strip.set_yticks([len(names) - 1 - i + 0.5 for i in range(len(names))])
    strip.set_yticklabels([CASES[n][3] for n in names], fontsize=8)
    strip.set_ylim(0, len(names))
    strip.set_xlabel("time (s)")


def _joint_path(ax, h, entry, head):
    """(ii) the joint path of the search start, by phase, with the spiral's reference."""
    from ..control import SpiralSearch

    s = entry["search"]
    searching = [k for k, p in enumerate(h.phase) if p == "searching"]
    if searching:
        pattern = SpiralSearch(head, speed=s["speed"], pitch=s["pitch"], max_rate=s["max_rate"])
        k0, k1 = searching[0], searching[-1]
        ts = np.linspace(0.0, h.t[k1] - h.t[k0], 400)
        ref = np.array([pattern.reference(h.q[k0], t)[0] for t in ts])
        ax.plot(ref[:, 0], ref[:, 1], ":", color="0.3", lw=1.2, label="spiral reference (search)")
    ax.plot(h.q[:, 0], h.q[:, 1], "-", color="0.6", lw=0.8)
    for p, a, b in _spans(h.phase):
        seg = h.q[a:min(b + 1, h.steps)]
        ax.plot(seg[:, 0], seg[:, 1], ".-", color=PHASE_COLOR[p], ms=4, lw=1.4)
    for p in dict.fromkeys(h.phase):
        ax.plot([], [], ".-", color=PHASE_COLOR[p], ms=4, lw=1.4, label=f"head: {p}")
    ax.plot(*h.q[0], "s", color="k", ms=7, mfc="none", mew=1.5, label="start")
    d = entry["target_direction"]
    ax.plot(d[0], d[1], "*", color="gold", mec="k", ms=16, label="target's direction (the (pan, tilt) fixating it)")
    ax.set_xlabel("pan (rad)")
    ax.set_ylabel("tilt (rad)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("(ii) joint path, target in neither image", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="best", framealpha=0.9)


def _rates(ax, h, entry):
    """(iii) pan and tilt rates of the search start, the phases shaded, the hand-overs marked."""
    _shade(ax, h)
    ax.plot(h.t, h.rates[:, 0], "-", color="tab:blue", lw=1.6, label="pan rate")
    ax.plot(h.t, h.rates[:, 1], "-", color="tab:orange", lw=1.6, label="tilt rate")
    r = entry["search"]["max_rate"]
    for y in (-r, r):
        ax.axhline(y, color="k", ls=":", lw=1)
    ax.plot([], [], ":", color="k", lw=1, label=f"rate bound ({r:g} rad/s)")
    c = entry["cases"]["neither_image"]
    lines = ["hand-overs (largest step in a rate):"]
    for i, x in enumerate(c["handovers"]):
        ax.axvline(x["t_s"], color="k", lw=1, ls="--", label="hand-over" if i == 0 else None)
        lines.append(f"{x['t_s']:.2f} s  {x['from']} \u2192 {x['to']}  ({x['rate_change']:.2f} rad/s)")
    ax.text(0.97, 0.78, "\n".join(lines), transform=ax.transAxes, ha="right", va="top", fontsize=8, multialignment="left",
            bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))
    t_end = h.t[-1] if c["time_to_fixate_s"] is None else min(h.t[-1], c["time_to_fixate_s"] + 1.0)
    ax.set_xlim(-0.05, t_end)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("joint rate (rad/s)")
    ax.set_ylim(-1.35 * r, 1.35 * r)
    ax.set_title(f"(iii) joint rates, target in neither image, first {t_end:.1f} s", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right", ncol=2)


def acquisition(path, histories, entry, head):
    """acquisition.png: (i) the image error of every acquisition run against time
    with their phases, (ii) the joint path of the search start, (iii) its rates."""
    plt = pyplot()
    fig = plt.figure(figsize=(12, 9.5))
    outer = fig.add_gridspec(2, 1, height_ratios=(3.8, 4.2), hspace=0.22)
    top = outer[0].subgridspec(2, 1, height_ratios=(3.0, 0.8), hspace=0.06)
    ax = fig.add_subplot(top[0])
    strip = fig.add_subplot(top[1], sharex=ax)
    ax.tick_params(labelbottom=False)
    _errors(ax, strip, histories, entry)
    bottom = outer[1].subgridspec(1, 2, wspace=0.25)
    _joint_path(fig.add_subplot(bottom[0]), histories["neither_image"], entry, head)
    _rates(fig.add_subplot(bottom[1]), histories["neither_image"], entry)
    fig.suptitle("acquiring a still ball beyond section 9.5: feedback-linearized law (3-DOF), "
                 "a target in one image, in neither, and the paper's loop", fontsize=11)
    fig.subplots_adjust(left=0.1, right=0.98, top=0.93, bottom=0.06)
    fig.savefig(path, dpi=110)
    plt.close(fig)
