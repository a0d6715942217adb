"""python -m cgakin.experiments NAME [--out DIR] [--sim renderer|mujoco] [options]"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from . import EXPERIMENTS, SIMULATORS, make_simulator


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m cgakin.experiments",
                                description="Run one of the paper's experiments on a simulator; write its figures "
                                            "(PNG) and numbers (JSON) into a folder and print the folder.")
    sub = p.add_subparsers(dest="experiment", required=True, metavar="EXPERIMENT")
    for name, module in EXPERIMENTS.items():
        mod = importlib.import_module(module)
        sp = sub.add_parser(name, help=(mod.__doc__ or "").strip().splitlines()[0])
        sp.add_argument("--out", default=os.path.join("build", "experiments", name),
                        help="output folder (default: %(default)s)")
        sp.add_argument("--sim", choices=SIMULATORS, default="renderer", help="simulator backend (default: renderer)")
        mod.add_arguments(sp)
        sp.set_defaults(_module=mod)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    try:
        args._module.run(args, lambda head, **kw: make_simulator(args.sim, head, **kw))
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(os.path.abspath(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
