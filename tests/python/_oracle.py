"""Converters between cgakin.Multivector and kingdon multivectors (same bitmask keys)."""
import numpy as np

import cgakin


def to_kingdon(alg, X):
    return alg.multivector(values=X.to_array(), keys=tuple(range(32)))


def from_kingdon(x):
    out = np.zeros(32)
    vals = np.asarray(x.values(), dtype=float) if len(x.keys()) else []
    for k, v in zip(x.keys(), vals):
        out[k] += float(v)
    return out


def rel_err(a, b):
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))
