#!/usr/bin/env python3
"""cgakin's Python algebra against kingdon and clifford, same run, same inputs.

    .venv/bin/python bench/algebra.py          (make bench runs it)

Prints, per operation, the median time per call of each library and the ratio
peer / cgakin.  Peers that are not installed are reported as skipped
(`pip install -r bench/requirements.txt`).
"""
from __future__ import annotations

import platform
import timeit

import numpy as np

import cgakin


def per_call(fn, repeat=7, number=20000):
    fn()  # warm up (JIT compilation in the peers)
    times = timeit.repeat(fn, repeat=repeat, number=number)
    return float(np.median(times)) / number


def main():
    rng = np.random.default_rng(0)
    a_arr, b_arr = rng.standard_normal(32), rng.standard_normal(32)
    x = rng.uniform(-1, 1, 3)
    B = cgakin.Multivector({"e12": 0.3, "e13": -0.2, "e23": 0.5}) + (
        (0.1 * cgakin.e1 + 0.7 * cgakin.e2 - 0.4 * cgakin.e3) ^ cgakin.einf
    )

    # the peers store the orthonormal basis (e+, e-): the same multivectors through from_orthonormal
    A, Bm = cgakin.Multivector.from_orthonormal(a_arr), cgakin.Multivector.from_orthonormal(b_arr)
    M, X = cgakin.exp(B), cgakin.up(x)
    results = {"geometric product (32 x 32)": {}, "motor sandwich M X ~M": {}}
    results["geometric product (32 x 32)"]["cgakin"] = per_call(lambda: A * Bm)
    results["motor sandwich M X ~M"]["cgakin"] = per_call(lambda: M >> X)

    try:
        import kingdon

        alg = kingdon.Algebra(4, 1)
        ka = alg.multivector(values=a_arr, keys=tuple(range(32)))
        kb = alg.multivector(values=b_arr, keys=tuple(range(32)))
        kM = alg.multivector(values=M.to_orthonormal(), keys=tuple(range(32))).filter()
        kX = alg.multivector(values=X.to_orthonormal(), keys=tuple(range(32))).filter()
        results["geometric product (32 x 32)"]["kingdon"] = per_call(lambda: ka * kb, number=2000)
        results["motor sandwich M X ~M"]["kingdon"] = per_call(lambda: kM >> kX, number=2000)
    except ImportError:
        pass
    try:
        import clifford

        layout, _ = clifford.Cl(4, 1)
        ca, cb, cM, cX = (clifford.MultiVector(layout, _to_clifford_order(layout, v))
                          for v in (a_arr, b_arr, M.to_orthonormal(), X.to_orthonormal()))
        # same inputs, same answer: check before timing
        assert np.allclose((ca * cb).value, _to_clifford_order(layout, (A * Bm).to_orthonormal()))
        results["geometric product (32 x 32)"]["clifford"] = per_call(lambda: ca * cb, number=2000)
        results["motor sandwich M X ~M"]["clifford"] = per_call(lambda: cM * cX * ~cM, number=2000)
    except ImportError:
        pass

    print(f"# bench/algebra.py on {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}, numpy {np.__version__}")
    print(f"{'operation':32s} {'library':10s} {'time/call':>12s} {'peer/cgakin':>12s}")
    for op, row in results.items():
        base = row["cgakin"]
        for lib in ("cgakin", "kingdon", "clifford"):
            if lib not in row:
                print(f"{op:32s} {lib:10s} {'skipped':>12s}")
                continue
            t = row[lib]
            print(f"{op:32s} {lib:10s} {t * 1e6:10.3f} us {t / base:11.1f}x")


def _to_clifford_order(layout, coeffs):
    """clifford's coefficient j belongs to blade layout.bladeTupList[j]; ours are bitmask-indexed."""
    idx = [sum(1 << (i - 1) for i in t) for t in layout.bladeTupList]
    return np.asarray(coeffs)[idx]


if __name__ == "__main__":
    main()
