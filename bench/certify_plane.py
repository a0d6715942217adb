"""Certify the position + gripper plane IK (eqs 96-101) over many random poses.

Every real root of the condition F (eigenvalues of the companion matrix of z^10 F, from
the independent oracle tests/python/_plane_oracle.py, batched) whose elbow is real must
be a branch the library returns, every returned branch must reach the target, and the
joint vector that made the target must be among the returned ones.  Also the degree of
F: the largest DFT coefficient (256 samples) above degree 10 and 12, relative to the
sum of all.  Usage:

    PYTHONPATH=build/dev/python .venv/bin/python bench/certify_plane.py [poses] [seed]

Prints the counts (poses, expected branches, returned, missed, wrong, original missed)
per unit (m and mm) and the time.
"""
from __future__ import annotations

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))

import cgakin as cg  # noqa: E402
from _plane_oracle import check_poses, fourier, random_targets  # noqa: E402

CHUNK = 2000


def main(poses: int = 100_000, seed: int = 2026) -> None:
    for unit, name in ((1.0, "m"), (1000.0, "mm")):
        arm = cg.Arm5(0.125 * unit, 0.10 * unit, 0.20 * unit, 0.15 * unit, 0.08 * unit)
        rng = np.random.default_rng(seed)
        pts, ns, qs = random_targets(arm, poses, rng)
        t0 = time.perf_counter()
        total = dict(poses=0, expected=0, returned=0, missed=0, wrong=0, original_missed=0, degree_above_10=0)
        bad, deg = [], np.zeros(129)
        for s in range(0, poses, CHUNK):
            sl = slice(s, min(s + CHUNK, poses))
            c = check_poses(arm, pts[sl], ns[sl], qs[sl])
            for k in total:
                total[k] += c[k]
            bad += [s + i for i in c["bad_poses"]]
            mag, S = fourier(arm, pts[sl], ns[sl], samples=256)
            deg = np.maximum(deg, (mag / S[:, None]).max(axis=0))
        dt = time.perf_counter() - t0
        print(f"{name}: " + ", ".join(f"{k} {v}" for k, v in total.items()) +
              f"; max |c_k| / sum above degree 10: {deg[11:].max():.1e}, above 12: {deg[13:].max():.1e}; "
              f"{dt:.0f} s; bad poses {bad[:10]}", flush=True)


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
