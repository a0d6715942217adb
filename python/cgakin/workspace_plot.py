"""Figures of capability maps (matplotlib: ``pip install cgakin[plot]``).

* :func:`plot_slice` -- one plane of the map as a heat map of the reachability index;
* :func:`plot_shell` -- the reachable shell in 3D (the reachable voxels with an
  unreachable face neighbour), cut open, coloured by the index;
* :func:`plot_against_fk` -- the map's reachable set in a slice against a Monte-Carlo
  sampling of forward kinematics, and the index of the voxels the samples reach.

Each takes a :class:`cgakin.workspace.CapabilityMap` and a matplotlib Axes (made if
None) and returns the Axes; lengths are labelled in ``unit`` (default "m").
"""
from __future__ import annotations

import numpy as np

__all__ = ["plot_slice", "plot_shell", "plot_against_fk", "slice_index"]

_AXES = "xyz"


def _plt():
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ValueError("capability map figures need matplotlib: pip install 'cgakin[plot]'") from exc
    return plt


def slice_index(m, axis: str = "z", value: float = 0.0):
    """(k, 2-D array, (u axis name, u centres), (v axis name, v centres)) of the plane of voxels
    normal to `axis` whose centre is nearest to `value`."""
    a = _AXES.index(axis)
    k = int(np.clip(np.round((value - m.origin[a]) / m.voxel - 0.5), 0, m.shape[a] - 1))
    plane = np.take(m.index, k, axis=a)
    (u, v) = [b for b in range(3) if b != a]
    return k, plane, (_AXES[u], m.axes[u]), (_AXES[v], m.axes[v])


def plot_slice(m, axis: str = "z", value: float = 0.0, ax=None, unit: str = "m", cmap: str = "viridis"):
    """Heat map of the index in the plane of voxels normal to `axis` nearest `value`
    (unreachable voxels white)."""
    plt = _plt()
    if ax is None:
        ax = plt.figure(figsize=(6, 5)).add_subplot(111)
    k, plane, (un, uc), (vn, vc) = slice_index(m, axis, value)
    h = m.voxel / 2
    img = np.ma.masked_equal(plane.T, 0.0)
    im = ax.imshow(img, origin="lower", extent=(uc[0] - h, uc[-1] + h, vc[0] - h, vc[-1] + h), cmap=cmap,
                   vmin=0.0, vmax=1.0, interpolation="nearest")
    cb = ax.figure.colorbar(im, ax=ax, shrink=0.85)
    what = {"tool line": "tool directions", "pose": "tool poses"}.get(m.mode, "IK problems")
    cb.set_label(f"reachability index (fraction of {m.problems_per_voxel} {what})")
    at = m.axes[_AXES.index(axis)][k]
    ax.set_title(f"{axis} = {at:.3g} {unit} slice, voxel {m.voxel:.3g} {unit} ({m.method}; white: unreachable)")
    ax.set_xlabel(f"{un} ({unit})")
    ax.set_ylabel(f"{vn} ({unit})")
    ax.set_aspect("equal")
    return ax


def _shell(m):
    reach = m.index > 0
    inner = reach.copy()
    for a in range(3):
        for s in (1, -1):
            nb = np.roll(reach, s, axis=a)
            edge = [slice(None)] * 3
            edge[a] = 0 if s == 1 else -1
            nb[tuple(edge)] = False
            inner &= nb
    return reach & ~inner


def plot_shell(m, ax=None, unit: str = "m", cut: str = "z", max_points: int = 40000, cmap: str = "viridis"):
    """The reachable shell in 3D: reachable voxels with an unreachable face neighbour,
    the half with `cut` > 0 removed to show the inside, coloured by the index."""
    plt = _plt()
    if ax is None:
        ax = plt.figure(figsize=(7, 6)).add_subplot(111, projection="3d")
    a = _AXES.index(cut)
    # the shell of the half cut <= 0, and the whole cut face (the last voxel layer at cut <= 0),
    # where the inside of the map shows
    face_k = int(np.searchsorted(m.axes[a], 0.0, side="right")) - 1
    face = np.zeros(m.shape, bool)
    sl = [slice(None)] * 3
    sl[a] = face_k
    face[tuple(sl)] = True
    show = ((_shell(m) | face) & (m.index > 0)).ravel()
    c = m.centres()[show]
    idx = m.index.ravel()[show]
    keep = c[:, a] <= m.axes[a][max(face_k, 0)] + 1e-12
    c, idx = c[keep], idx[keep]
    if len(c) > max_points:
        sel = np.random.default_rng(0).choice(len(c), max_points, replace=False)
        c, idx = c[sel], idx[sel]
    # the arm's y axis (up) is drawn vertical
    sc = ax.scatter(c[:, 0], c[:, 2], c[:, 1], c=idx, s=3, cmap=cmap, vmin=0, vmax=1, depthshade=False)
    cb = ax.figure.colorbar(sc, ax=ax, shrink=0.7, pad=0.1)
    cb.set_label("reachability index")
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"z ({unit})")
    ax.set_zlabel(f"y, up ({unit})")
    ax.set_title(f"reachable shell and the cut face {cut} = {m.axes[a][max(face_k, 0)]:.3g} {unit} ({cut} > 0 cut away)")
    lo, hi = m.origin, m.origin + np.array(m.shape) * m.voxel
    ax.view_init(elev=20, azim=65)  # looking at the cut face from the removed side
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[2], hi[2])
    ax.set_zlim(lo[1], hi[1])
    try:
        ax.set_box_aspect((hi[0] - lo[0], hi[2] - lo[2], hi[1] - lo[1]))
    except AttributeError:  # pragma: no cover - old matplotlib
        pass
    return ax


def plot_against_fk(m, fk_points, axis: str = "z", value: float = 0.0, axes=None, unit: str = "m"):
    """Left: the map's reachable voxels (index > 0, grey) in a slice, with the FK sample
    points within half a voxel of the slice plane (dots).  Right: histograms of the index
    over the voxels that FK samples reach and over those they do not."""
    plt = _plt()
    if axes is None:
        axes = plt.figure(figsize=(12, 5)).subplots(1, 2)
    ax, bx = axes
    a = _AXES.index(axis)
    k, plane, (un, uc), (vn, vc) = slice_index(m, axis, value)
    h = m.voxel / 2
    ax.imshow((plane.T > 0).astype(float), origin="lower", cmap="Greys", vmin=0, vmax=2.5,
              extent=(uc[0] - h, uc[-1] + h, vc[0] - h, vc[-1] + h), interpolation="nearest")
    p = np.asarray(fk_points, dtype=float)
    near = np.abs(p[:, a] - m.axes[a][k]) <= h
    u, v = [b for b in range(3) if b != a]
    ax.plot(p[near, u], p[near, v], ".", ms=1.0, color="tab:red", alpha=0.5,
            label=f"FK samples within {h:.3g} {unit} of the plane ({near.sum()})")
    ax.set_xlabel(f"{un} ({unit})")
    ax.set_ylabel(f"{vn} ({unit})")
    ax.set_aspect("equal")
    ax.set_title(f"map index > 0 (grey) vs Monte-Carlo FK, {axis} = {m.axes[a][k]:.3g} {unit}")
    ax.legend(loc="lower left", fontsize=8, markerscale=8)
    ijk = m.voxel_of(p)
    ijk = ijk[ijk[:, 0] >= 0]
    hit = np.zeros(m.shape, bool)
    hit[tuple(ijk.T)] = True
    bins = np.linspace(0, 1, 21)
    bx.hist(m.index[hit], bins=bins, alpha=0.7, label=f"voxels FK samples reach ({hit.sum()})")
    bx.hist(m.index[~hit], bins=bins, alpha=0.7, label=f"voxels no FK sample reaches ({(~hit).sum()})")
    bx.set_yscale("log")
    bx.set_xlabel("reachability index (fraction of tool directions)")
    bx.set_ylabel("voxels")
    bx.set_title(f"{len(p)} FK samples, uniform in the joint limits")
    bx.legend(fontsize=8)
    return axes
