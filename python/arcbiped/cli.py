"""The ``arcbiped`` command line: one subcommand per task, each a thin call into the package."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from arcbiped import __version__


def _cmd_version(_args: argparse.Namespace) -> int:
    print(f"arcbiped {__version__}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="arcbiped",
        description="Adaptive robust control of a 9-DOF 3-D biped.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    version = sub.add_parser("version", help="print the arcbiped version")
    version.set_defaults(func=_cmd_version)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit code."""
    args = build_parser().parse_args(argv)
    result: int = args.func(args)
    return result
