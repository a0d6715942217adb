"""cgakin.experiments: the paper's experiments, run on a simulator.

``python -m cgakin.experiments NAME [--out DIR] [--sim renderer|mujoco]``
writes the experiment's figures (PNG, matplotlib: ``pip install cgakin[plot]``)
and a JSON file of its measured numbers into DIR and prints DIR.

Experiments register themselves with :func:`experiment`; each is a module
with ``add_arguments(parser)`` and ``run(args, sim_factory) -> dict``.
Today: ``pantilt`` (section 9.5-9.6, Figs. 24-26).  The simulator is chosen
by ``--sim``: ``renderer`` (:class:`cgakin.sim.RendererSim`); ``mujoco``
is reserved for the MuJoCo backend (``cgakin.sim_mujoco``).
"""
from __future__ import annotations

import importlib

__all__ = ["EXPERIMENTS", "SIMULATORS", "experiment", "make_simulator", "main"]

#: name -> module path (imported when run, so one experiment's imports do not slow the others)
EXPERIMENTS: dict[str, str] = {}
#: --sim choices
SIMULATORS = ("renderer", "mujoco")


def experiment(name: str, module: str) -> None:
    """Register an experiment: `module` has add_arguments(parser) and run(args, sim_factory)."""
    EXPERIMENTS[name] = module


experiment("pantilt", "cgakin.experiments.pantilt")


def make_simulator(kind: str, **kwargs):
    """A simulator backend by name: 'renderer' -> cgakin.sim.RendererSim(**kwargs);
    'mujoco' -> cgakin.sim_mujoco's simulator (when installed)."""
    if kind == "renderer":
        from ..sim import RendererSim

        return RendererSim(**kwargs)
    if kind == "mujoco":
        try:
            mod = importlib.import_module("cgakin.sim_mujoco")
        except ImportError as exc:
            raise ValueError(f"--sim mujoco: the MuJoCo backend cgakin.sim_mujoco is not available ({exc})") from exc
        cls = getattr(mod, "MujocoSim", None)
        if cls is None:
            raise ValueError("--sim mujoco: cgakin.sim_mujoco has no MujocoSim")
        return cls(**kwargs)
    raise ValueError(f"--sim: expected one of {SIMULATORS}, got {kind!r}")


def main(argv=None) -> int:
    from .__main__ import main as _main

    return _main(argv)
