"""Checked conversion of user arrays at the Python boundary (docs/design.md section 2)."""
from __future__ import annotations

import numpy as np


def real_array(x, what: str) -> np.ndarray:
    """``x`` as a float64 array; ValueError naming ``what`` for a dtype that would convert
    silently but wrongly (complex: the imaginary part dropped; strings: parsed; objects)."""
    a = np.asarray(x)
    if a.dtype.kind not in "fiub":
        raise ValueError(f"{what}: expected a real numeric array, got dtype {a.dtype}")
    return a.astype(float, copy=False)


def count(x, what: str, minimum: int = 0) -> int:
    """``x`` as an int >= ``minimum``; ValueError naming ``what`` for a non-integral value
    (2.5 was silently truncated to 2), a string, NaN, infinity or a value below ``minimum``."""
    if isinstance(x, (bool, np.bool_, str, bytes)):
        raise ValueError(f"{what}: expected an integer >= {minimum}, got {x!r}")
    try:
        if isinstance(x, (int, np.integer)):
            n = int(x)
        else:
            f = float(x)
            if not f.is_integer():
                raise ValueError
            n = int(f)
    except (OverflowError, TypeError, ValueError):
        raise ValueError(f"{what}: expected an integer >= {minimum}, got {x!r}") from None
    if n < minimum:
        raise ValueError(f"{what}: expected an integer >= {minimum}, got {n}")
    return n
