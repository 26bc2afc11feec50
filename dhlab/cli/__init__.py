"""The ``dhlab`` command line.

Each group of subcommands lives in its own module, which defines ``register(subparsers)``:
it adds its subcommands and sets ``func`` on each parser. ``main`` imports the modules
listed in ``MODULES`` (those that exist), so ``dhlab --help`` shows every command.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

# module name -> what its commands are about
MODULES = {
    "robot_commands": "robot files and forward kinematics (show, fk, new)",
    "ik_commands": "classification and inverse kinematics (classify, ik)",
    "sim_commands": "URDF and PyBullet (urdf, simulate)",
    "trajectory_commands": "trajectories (traj, line)",
    "grade_commands": "grading exercises (grade, autograder, release)",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dhlab", description="Denavit-Hartenberg kinematics for teaching.")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress (INFO level)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in MODULES:
        try:
            mod = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue
            raise
        mod.register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"dhlab {args.command}: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
