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
