"""The shared timing and table of the closed-form IK benchmarks (bench/ik_ur.py, ik_srs.py,
ik_spherical.py): microseconds per pose, and each row's ratio to cgakin's batch and single call."""
from __future__ import annotations

import os
import platform
import time


def timed(f, n):
    """Microseconds per pose of f(), which solves n poses."""
    t = time.perf_counter()
    f()
    return (time.perf_counter() - t) / n * 1e6


def print_table(title, rows, batch_row, single_row, threads_row=None):
    """The title with the machine, then one line per (name, us/pose) row with its ratios to the
    rows numbered batch_row and single_row; with threads_row, the batch's throughput line."""
    batch, single = rows[batch_row][1], rows[single_row][1]
    print(f"{title}; {platform.processor() or platform.machine()}, {os.cpu_count()} cores")
    print(f"{'solver':36s} {'us/pose':>9s} {'vs cgakin batch':>16s} {'vs cgakin single':>17s}")
    for name, us in rows:
        print(f"{name:36s} {us:9.3f} {us / batch:15.1f}x {us / single:16.1f}x")
    if threads_row is not None:
        print(f"cgakin batch: {1.0 / batch:.2f} M poses/s (one thread), {1.0 / rows[threads_row][1]:.2f} M poses/s "
              f"(threads=0: {os.cpu_count()} threads)")
