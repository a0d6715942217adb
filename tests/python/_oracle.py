"""Converters between cgakin.Multivector and kingdon multivectors.

kingdon's Algebra(4, 1) works over the orthonormal basis e1..e4 (+1), e5 (-1), i.e.
e1, e2, e3, e+, e-; cgakin stores the null basis (e1, e2, e3, e0, einf), so the
coefficients go through Multivector.to_orthonormal / from_orthonormal.
"""
import numpy as np

import cgakin


def to_kingdon(alg, X):
    return alg.multivector(values=X.to_orthonormal(), keys=tuple(range(32)))


def from_kingdon(x):
    """The null-basis coefficients (cgakin's storage) of a kingdon multivector."""
    out = np.zeros(32)
    vals = np.asarray(x.values(), dtype=float) if len(x.keys()) else []
    for k, v in zip(x.keys(), vals):
        out[k] += float(v)
    return cgakin.Multivector.from_orthonormal(out).to_array()


def rel_err(a, b):
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
