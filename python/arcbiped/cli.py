"""The ``arcbiped`` command line: one subcommand per task, each a thin call into the package."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from arcbiped import __version__
from arcbiped.config import CASES


def _cmd_version(_args: argparse.Namespace) -> int:
    print(f"arcbiped {__version__}")
    return 0


def _cmd_walk(args: argparse.Namespace) -> int:
    from arcbiped.config import ControllerSpec, SimulationSetup
    from arcbiped.experiments.walk import run_walk, walk_setup

    if args.config is not None:
        setup = SimulationSetup.from_toml(args.config)
        if args.case is not None:
            setup = setup.replace(controller=ControllerSpec.paper(args.case))
    else:
        setup = walk_setup(case=args.case or "computed_torque")
    result, _paths = run_walk(args.out, setup, steps=args.steps)
    return 0 if result.outcome.ok else 1


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="arcbiped",
        description="Adaptive robust control of a 9-DOF 3-D biped.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    version = sub.add_parser("version", help="print the arcbiped version")
    version.set_defaults(func=_cmd_version)
    walk = sub.add_parser(
        "walk",
        help="simulate a walk and save joint plots, a stick figure, the config and the data",
        description="Default: exact-model computed torque, no uncertainty, starting on the "
        "reference. Writes joints.png/pdf, stick_figure.png/pdf, config.toml, result.npz and "
        "summary.json into --out. Exit code 1 if the robot did not complete the steps.",
    )
    walk.add_argument("--steps", type=int, default=None, help="steps to walk (default 4)")
    walk.add_argument("--out", required=True, help="output directory")
    walk.add_argument("--config", default=None, help="a setup TOML file (arcbiped.config)")
    walk.add_argument(
        "--case",
        choices=list(CASES),
        default=None,
        help="controller case with the paper's gains (default computed_torque)",
    )
    walk.set_defaults(func=_cmd_walk)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit code."""
    args = build_parser().parse_args(argv)
    result: int = args.func(args)
    return result
