"""matplotlib, headless, or a clear error naming the extra that installs it."""
from __future__ import annotations


def pyplot():
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ValueError("the experiments' figures need matplotlib: pip install 'cgakin[plot]'") from exc
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
