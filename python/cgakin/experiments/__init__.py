"""cgakin.experiments: the paper's experiments, run on a simulator.

``python -m cgakin.experiments NAME [--out DIR] [--sim renderer|mujoco]``
writes the experiment's figures (PNG, matplotlib: ``pip install cgakin[plot]``)
and a JSON file of its measured numbers into DIR and prints DIR.

Experiments register themselves with :func:`experiment`; each is a module
with ``add_arguments(parser)`` and ``run(args, sim_factory) -> dict``, where
``sim_factory(head, rate_limit=None, seed=0)`` builds the chosen backend.
Today: ``pantilt`` (section 9.5-9.6, Figs. 24-26), ``touch``, ``weld``, ``sphere``
(section 8, Figs. 16, 18, 21), ``grasp`` (section 10, Figs. 30-31) and ``capability``
(the capability map of the 5-DOF arm, section 8.1; no simulator) and ``hand_eye`` (hand-eye
calibration by motors against OpenCV's five methods over pose noise; no simulator) and ``servo`` (visual
servoing of a free camera on our renderer and of a UR5 in MuJoCo, ViSP's plots).  The simulator is chosen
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
experiment("touch", "cgakin.experiments.touch")
experiment("weld", "cgakin.experiments.weld")
experiment("sphere", "cgakin.experiments.sphere")
experiment("grasp", "cgakin.experiments.grasp")
experiment("capability", "cgakin.experiments.capability")
experiment("hand_eye", "cgakin.experiments.hand_eye")
experiment("servo", "cgakin.experiments.servo")


def make_simulator(kind: str, head, *, rate_limit=None, seed: int = 0):
    """A simulator backend by name, with the head `head`:
    'renderer' -> cgakin.sim.RendererSim(head, rate_limit=..., seed=...);
    'mujoco' -> cgakin.sim_mujoco.MujocoSim(head) (its servos set the rate
    limits), when that package is there.  ValueError otherwise."""
    if kind == "renderer":
        from ..sim import RendererSim

        kw = {} if rate_limit is None else {"rate_limit": rate_limit}
        return RendererSim(head, seed=seed, **kw)
    if kind == "mujoco":
        try:
            mod = importlib.import_module("cgakin.sim_mujoco")
        except ImportError as exc:
            raise ValueError(f"--sim mujoco: the MuJoCo backend cgakin.sim_mujoco is not available ({exc})") from exc
        cls = getattr(mod, "MujocoSim", None)
        if cls is None:
            raise ValueError("--sim mujoco: cgakin.sim_mujoco has no MujocoSim")
        return cls(head)
    raise ValueError(f"--sim: expected one of {SIMULATORS}, got {kind!r}")


def main(argv=None) -> int:
    """``python -m cgakin.experiments NAME [--out DIR] [--sim renderer|mujoco] ...``: run one
    experiment, write its figures (PNG) and numbers (JSON) into the folder and print it.

    ``argv``: the arguments (default ``sys.argv[1:]``).  Returns the exit code: 0, or 2
    when the experiment raised ValueError (bad input; the message goes to stderr).
    """
    from .__main__ import main as _main

    return _main(argv)
