"""The capability map of the paper's 5-DOF arm (section 8.1 over a voxel grid).

Computes :func:`cgakin.workspace.capability_map` of the default :class:`cgakin.Arm5`
(closed-form IK of the tool line for a Fibonacci lattice of tool directions per voxel;
the section 8.1 position verdict per voxel), locally or on a Dask LocalCluster
(``--dask N``), checks it against a Monte-Carlo sampling of FK, and writes

* ``slice.png`` -- the arm plane z = 0 as a heat map of the reachability index, with the
  outer boundary of section 8.1 (S_e grown by d3: circles of radius d1 + d2 + d3 around
  the two shoulder positions) dashed;
* ``shell.png`` -- the reachable shell in 3D, cut open;
* ``fk_compare.png`` -- the map against the FK samples (slice and index histograms);
* ``map.npz`` -- the map itself (``cgakin.workspace.load_map``);
* ``results.json`` -- grid, verdict and IK counts, timings, the Monte-Carlo comparison.

The ``--sim`` option of the experiments runner is not used (no simulator is involved).
"""
from __future__ import annotations

import json
import math
import os
import time

import numpy as np

from ..ik import Arm5
from ..workspace import capability_map
from ._plot import pyplot


def add_arguments(p) -> None:
    p.add_argument("--voxel", type=float, default=0.02, help="voxel edge, m (default 0.02)")
    p.add_argument("--directions", type=int, default=100, help="tool directions per voxel (default 100)")
    p.add_argument("--samples", type=int, default=400_000, help="Monte-Carlo FK samples (default 400000)")
    p.add_argument("--dask", type=int, default=0, help="run on a Dask LocalCluster of N worker processes (default 0: local)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _bounds(arm: Arm5, voxel: float):
    """A box around the section 8.1 outer bound, with a voxel centre on the base axis and on
    the plane z = 0 (so that the slice figure is the arm plane)."""
    R = arm.d1 + arm.d2 + arm.d3
    nx = int(np.ceil((arm.r0 + R) / voxel)) + 1
    ylo = voxel * (np.floor((arm.h - R) / voxel) - 1.5)
    yhi = voxel * (np.ceil((arm.h + R) / voxel) + 1.5)
    w = (nx + 0.5) * voxel
    return [(-w, float(ylo), -w), (w, float(yhi), w)]


def _compare(m, p):
    """The Monte-Carlo comparison of tests/python/test_workspace.py, as numbers."""
    from scipy import ndimage
    from scipy.spatial import cKDTree

    ijk = m.voxel_of(p)
    ijk = ijk[ijk[:, 0] >= 0]
    hit = np.zeros(m.shape, bool)
    hit[tuple(ijk.T)] = True
    interior = ndimage.binary_erosion(hit, ndimage.generate_binary_structure(3, 1), border_value=0)
    core = ndimage.binary_erosion(m.index == 0, np.ones((3, 3, 3), bool), border_value=1)
    d, _ = cKDTree(p).query(m.centres()[core.ravel()])
    return {"fk_samples": int(len(p)), "voxels_fk_reached": int(hit.sum()), "voxels_map_reached": int((m.index > 0).sum()),
            "fk_reached_interior": int(interior.sum()),
            "fk_reached_interior_with_zero_index": int((interior & (m.index == 0)).sum()),
            "fk_reached_with_zero_index_boundary": int((hit & (m.index == 0)).sum()),
            "unreachable_core_voxels": int(core.sum()),
            "nearest_fk_sample_to_unreachable_core_in_voxels": float(d.min() / m.voxel) if len(d) else None}


def _figures(m, arm, p, out):
    plt = pyplot()
    from ..workspace_plot import plot_against_fk, plot_shell, plot_slice

    fig = plt.figure(figsize=(7, 6))
    ax = plot_slice(m, "z", 0.0, fig.add_subplot(111))
    t = np.linspace(0, 2 * np.pi, 400)
    R = arm.d1 + arm.d2 + arm.d3
    for s, lab in ((1, "8.1 outer bound |p - p0| = d1+d2+d3 (limits ignored)"), (-1, None)):
        ax.plot(s * arm.r0 + R * np.cos(t), arm.h + R * np.sin(t), "--", color="tab:red", lw=1, label=lab)
    ax.plot([arm.r0, -arm.r0], [arm.h, arm.h], "o", color="tab:red", ms=4, label="shoulder p0 (theta_1 = 0, pi)")
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "slice.png"), dpi=120)
    plt.close(fig)

    fig = plt.figure(figsize=(8, 7))
    plot_shell(m, fig.add_subplot(111, projection="3d"))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "shell.png"), dpi=120)
    plt.close(fig)

    fig = plt.figure(figsize=(13, 5.5))
    plot_against_fk(m, p, "z", 0.0, fig.subplots(1, 2))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fk_compare.png"), dpi=120)
    plt.close(fig)


def run(args, sim_factory=None) -> dict:
    # checked before the map is computed: --voxel nan said "cannot convert float NaN to integer",
    # --samples -1 "negative dimensions are not allowed" after the whole map
    if not (math.isfinite(args.voxel) and args.voxel > 0):
        raise ValueError(f"--voxel: expected a finite voxel edge > 0 (m), got {args.voxel}")
    if args.samples < 1:
        raise ValueError(f"--samples: expected a count >= 1, got {args.samples}")
    if args.dask < 0:
        raise ValueError(f"--dask: expected a worker count >= 0, got {args.dask}")
    arm = Arm5()
    bounds = _bounds(arm, args.voxel)
    t0 = time.perf_counter()
    if args.dask:
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=args.dask, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            m = capability_map(arm, bounds, args.voxel, args.directions, client=client, progress=not args.no_progress)
    else:
        m = capability_map(arm, bounds, args.voxel, args.directions, progress=not args.no_progress)
    seconds = time.perf_counter() - t0
    rng = np.random.default_rng(1)
    p = arm.fk(rng.uniform(*arm.limits, (args.samples, 5)))[:, :3, 3]
    m.save(os.path.join(args.out, "map.npz"))
    _figures(m, arm, p, args.out)
    solved = sum(v for k, v in m.ik_counts.items() if k != "pruned")
    res = {"robot": m.robot, "bounds": bounds, "voxel": m.voxel, "shape": list(m.shape),
           "directions": int(len(m.directions)), "voxels": int(m.index.size), "ik_problems_solved": int(solved),
           "ik_problems_pruned": int(m.ik_counts["pruned"]), "seconds": seconds,
           "ik_per_second": solved / seconds if seconds > 0 else None, "backend": f"dask x{args.dask}" if args.dask else "local",
           "verdict_counts": m.verdict_counts, "ik_counts": m.ik_counts,
           "mean_index_of_reached_voxels": float(m.index[m.index > 0].mean()),
           "voxels_with_every_direction": int((m.index == 1).sum()),
           "monte_carlo": _compare(m, p), "version": m.version}
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(res, f, indent=2)
    return res
