#!/usr/bin/env python3
"""Capability maps (cgakin.workspace): IK problems per second, locally and on Dask.

    PYTHONPATH=build/<dir>/python .venv/bin/python bench/capability.py [--big N] [--skip-big]

Prints markdown tables:
  * IK problems per second of the default Arm5 map (closed-form tool-line IK, every
    problem solved: prune=False) on 1 thread, on all cores, and on a Dask LocalCluster
    of 2 worker processes (1 thread each); the Dask overhead at that size (cluster start,
    scatter of the robot, the blocks' round trips);
  * a 100^3 voxel x 100 direction map (10^8 IK problems) on all cores, measured (or a
    fraction --big-fraction of its voxels, extrapolated, and said so);
  * what a cluster of N machines would take by the measured per-core rate.
"""
from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from cgakin import Arm5
from cgakin.workspace import capability_map

ARM = Arm5()
R = ARM.d1 + ARM.d2 + ARM.d3
W = ARM.r0 + R  # the section 8.1 outer bound, horizontally; a cube around it
BOUNDS = [(-W, ARM.h - W, -W), (W, ARM.h + W, W)]


def _grid(n):
    """Voxel edge giving n voxels along each side of the cube BOUNDS."""
    return (BOUNDS[1][0] - BOUNDS[0][0]) / n


def timed(repeat=3, **kw):
    """(best time of `repeat` runs, the map): the machine is shared, the minimum is the least disturbed."""
    best = float("inf")
    prune = kw.pop("prune", False)
    for _ in range(repeat):
        t = time.perf_counter()
        m = capability_map(ARM, BOUNDS, progress=False, prune=prune, **kw)
        best = min(best, time.perf_counter() - t)
    return best, m


def numerical_rate(cores):
    """A numerical map (Chain.ik, pose mode) of a UR5 from its DH table: problems per second."""
    from cgakin import Chain

    ur5 = [[0, np.pi / 2, 0.089159, 0], [-0.425, 0, 0, 0], [-0.39225, 0, 0, 0],
           [0, np.pi / 2, 0.10915, 0], [0, -np.pi / 2, 0.09465, 0], [0, 0, 0.0823, 0]]
    chain = Chain.from_dh(ur5, lower=-2 * np.pi * np.ones(6), upper=2 * np.pi * np.ones(6))
    t = time.perf_counter()
    m = capability_map(chain, [(-1, -1, -0.2), (1, 1, 0.8)], 0.25, 20, rolls=2, progress=False, workers=cores)
    dt = time.perf_counter() - t
    n = m.index.size * m.problems_per_voxel
    print(f"\nnumerical map, UR5 (Chain.ik, max_attempts 8): {m.index.size} voxels x 20 directions x 2 rolls = "
          f"{n} problems in {dt:.1f} s on {cores} threads: {n / dt:.3g} / s "
          f"({m.verdict_counts['converged'] / n:.0%} converged)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--side", type=int, default=40, help="voxels per side of the rate maps (default 40)")
    ap.add_argument("--big", type=int, default=100, help="voxels per side of the big map (default 100)")
    ap.add_argument("--big-fraction", type=float, default=1.0, help="fraction of the big map's voxels to run")
    ap.add_argument("--skip-big", action="store_true")
    args = ap.parse_args()
    cores = os.cpu_count() or 1
    print(f"machine: {platform.processor() or platform.machine()}, {cores} cores, load {os.getloadavg()[0]:.1f}")
    v = _grid(args.side)
    rows = []
    t1, m1 = timed(voxel=v, directions=100, workers=1)
    n = m1.index.size * 100
    rows.append(("local, 1 thread", t1, n))
    tc, mc = timed(voxel=v, directions=100, workers=cores)
    rows.append((f"local, {cores} threads", tc, n))
    tp, mp = timed(voxel=v, directions=100, workers=cores, prune=True)
    solved = sum(c for k, c in mp.ik_counts.items() if k != "pruned")
    from distributed import Client, LocalCluster

    t = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        start = time.perf_counter() - t
        td, md = timed(voxel=v, directions=100, client=client)
        td2 = td
        nblocks = -(-md.index.size // max(1, (1 << 20) // 100))
    assert md.index.tobytes() == mc.index.tobytes(), "Dask map differs from the local map"
    rows.append(("Dask LocalCluster, 2 workers x 1 thread", min(td, td2), n))
    print(f"\nmap: {m1.shape[0]}x{m1.shape[1]}x{m1.shape[2]} voxels x 100 directions = {n:.3g} IK problems "
          f"(prune=False)\n")
    print("| backend | time (s) | IK problems / s | per core |")
    print("|---|---:|---:|---:|")
    for name, t_, n_ in rows:
        k = 2 if "Dask" in name else (1 if "1 thread" in name else cores)
        print(f"| {name} | {t_:.2f} | {n_ / t_:.3g} | {n_ / t_ / k:.3g} |")
    print(f"| local, {cores} threads, prune=True: only the {solved:.3g} problems at position-reachable voxels | "
          f"{tp:.2f} | {solved / tp:.3g} | {solved / tp / cores:.3g} |")
    print(f"\nDask: cluster start {start:.2f} s (not in the times above); overhead at this size "
          f"{min(td, td2) - tc:+.2f} s against the local {cores} threads ({(min(td, td2) / tc - 1) * 100:+.0f} %), "
          f"{nblocks} blocks: {(td - tc) / nblocks * 1e3:+.0f} ms per block of 2^20 problems")
    block_overhead = max(0.0, (td - tc) / nblocks)
    if args.skip_big:
        return
    vb = _grid(args.big)
    nb = int(np.prod([int(np.ceil((BOUNDS[1][k] - BOUNDS[0][k]) / vb * (1 - 1e-12))) for k in range(3)]))
    frac = args.big_fraction
    if frac < 1.0:
        # the same grid, a slab of it (lower x) -- extrapolated by the voxel count
        hi = list(BOUNDS[1])
        hi[0] = BOUNDS[0][0] + vb * max(1, round(frac * args.big))
        t = time.perf_counter()
        mb = capability_map(ARM, [BOUNDS[0], tuple(hi)], vb, 100, progress=False, prune=False, workers=cores)
        tb = time.perf_counter() - t
        done = mb.index.size * 100
        print(f"\nbig map: {done:.3g} of {nb * 100:.3g} IK problems measured in {tb:.1f} s; "
              f"extrapolated {tb * nb * 100 / done:.0f} s for the whole map")
        tb = tb * nb * 100 / done
    else:
        tb, mb = timed(repeat=2, voxel=vb, directions=100, workers=cores)
        print(f"\nbig map: {mb.shape[0]}x{mb.shape[1]}x{mb.shape[2]} = {mb.index.size:.3g} voxels x 100 directions = "
              f"{mb.index.size * 100:.3g} IK problems, measured {tb:.1f} s on {cores} threads "
              f"({mb.index.size * 100 / tb:.3g} / s); with prune=True the "
              f"{mb.verdict_counts['unreachable']} unreachable voxels are skipped")
        tq, mq = timed(repeat=2, voxel=vb, directions=100, workers=cores, prune=True)
        assert mq.index.tobytes() == mb.index.tobytes(), "prune changed the map"
        print(f"same map with prune=True (the default): {tq:.1f} s")
    numerical_rate(cores)
    per_core = 1e8 / (tq * cores)  # map problems (10^8, prune=True: the default) per core-second, measured
    print(f"\nby the measured per-core rate of the 10^8 map ({per_core:.3g} map problems / s / core, prune=True) "
          f"plus the Dask overhead per block ({block_overhead * 1e3:.0f} ms / block of 2^20 problems, spread "
          f"over the cores):\n")
    print("| machines | 2 cores each | 32 cores each |")
    print("|---:|---:|---:|")
    for N in (1, 10, 100, 1000):
        t2 = (1e8 / per_core + 1e8 / (1 << 20) * block_overhead) / (2 * N)
        t32 = (1e8 / per_core + 1e8 / (1 << 20) * block_overhead) / (32 * N)
        print(f"| {N} | {t2:.3g} s | {t32:.3g} s |")


if __name__ == "__main__":
    main()
