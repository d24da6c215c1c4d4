"""The ``arcbiped`` command line: one subcommand per task, each a thin call into the package."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from arcbiped import __version__
from arcbiped.config import CASES

# Kept equal to arcbiped.sweep.runner's (tested); not imported, so that `arcbiped version`
# does not load pyarrow, dask and matplotlib.
SWEEP_BACKENDS = ("local", "dask")
SWEEP_CHUNK_SIZE = 64


def _cmd_version(_args: argparse.Namespace) -> int:
    print(f"arcbiped {__version__}")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    import sys

    from arcbiped import InvalidParameterError
    from arcbiped.sweep import run_sweep

    try:
        result = run_sweep(
            args.spec,
            args.out,
            backend=args.backend,
            scheduler=args.scheduler,
            chunk_size=args.chunk_size,
            workers=args.workers,
            progress=not args.no_progress,
        )
    except InvalidParameterError as err:
        print(f"arcbiped sweep: error: {err}", file=sys.stderr)
        return 2
    print(
        f"{result.runs_total} runs ({result.runs_resumed} already on disk, "
        f"{result.runs_executed} run now) -> {result.results_path}; "
        f"summary {result.summary.markdown}"
    )
    return 0


def _add_sweep(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    sweep = sub.add_parser(
        "sweep",
        help="run (or resume) a Monte Carlo robustness sweep from a TOML spec",
        description="Runs every run of SPEC in chunks, writes them to DIR as Parquet "
        "(resumable: rerun the same command after an interruption), then the results "
        "table and a summary (docs/sweeps.md).",
    )
    sweep.add_argument("spec", metavar="SPEC", help="the sweep spec (TOML)")
    sweep.add_argument("--out", required=True, metavar="DIR", help="output directory")
    sweep.add_argument("--backend", choices=SWEEP_BACKENDS, default="local", help="default: local")
    sweep.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="Dask scheduler address (dask backend; default: start a LocalCluster)",
    )
    sweep.add_argument(
        "--chunk-size",
        type=int,
        default=SWEEP_CHUNK_SIZE,
        metavar="N",
        help=f"runs per chunk file (default {SWEEP_CHUNK_SIZE})",
    )
    sweep.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="LocalCluster worker processes (dask backend without --scheduler; default 2)",
    )
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    sweep.set_defaults(func=_cmd_sweep)


def _cmd_walk(args: argparse.Namespace) -> int:
    """``--config F``: F's setup; ``--case`` and ``--steps`` then set only that one field
    (``controller.case``, ``simulation.steps``) and keep every other value of F, its gains
    included."""
    import dataclasses

    from arcbiped.config import SimulationSetup
    from arcbiped.experiments.walk import run_walk, walk_setup

    if args.config is not None:
        setup = SimulationSetup.from_toml(args.config)
        if args.case is not None:
            controller = dataclasses.replace(setup.controller, case=args.case)
            setup = setup.replace(controller=controller)
    else:
        setup = walk_setup(case=args.case or "computed_torque")
    result, _paths = run_walk(args.out, setup, steps=args.steps)
    return 0 if result.outcome.ok else 1


def _cmd_experiment(args: argparse.Namespace) -> int:
    """fig3 | fig4 | compare: run the experiment, write its files, print the metrics table."""
    import dataclasses

    from arcbiped.experiments.common import ExperimentConfig
    from arcbiped.experiments.compare import CompareConfig, run_compare
    from arcbiped.experiments.fig3 import Fig3Config, run_fig3
    from arcbiped.experiments.fig4 import Fig4Config, run_fig4

    kinds: dict[str, tuple[type[ExperimentConfig], Any]] = {
        "fig3": (Fig3Config, run_fig3),
        "fig4": (Fig4Config, run_fig4),
        "compare": (CompareConfig, run_compare),
    }
    config_type, run = kinds[args.command]
    config = config_type() if args.config is None else config_type.from_toml(args.config)
    if args.steps is not None:
        config = dataclasses.replace(config, steps=args.steps)
    if args.plant is not None:
        config = dataclasses.replace(config, plant=args.plant)
    if args.rapier_dt is not None:
        config = dataclasses.replace(config, rapier_dt=args.rapier_dt)
    print(f"arcbiped {args.command}: {config.steps} steps -> {args.out}", flush=True)
    doc = run(args.out, config)
    from pathlib import Path

    print((Path(args.out) / "metrics.md").read_text(encoding="utf-8"))
    ok = all(r["outcome"] == "completed" for r in doc["cases"].values())
    return 0 if ok or args.command == "compare" else 1


def _cmd_results(args: argparse.Namespace) -> int:
    """results: run every experiment and write docs/results.md."""
    from arcbiped.experiments.results import write_results

    path = write_results(args.out, work=args.work, long_steps=args.long_steps)
    print(f"wrote {path}")
    return 0


def _add_experiments(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    helps = {
        "fig3": "the paper's Fig. 3: ARC over three steps (tracking, estimates, torques)",
        "fig4": "the paper's Fig. 4: ARC with the extra nonlinearity, next to the nominal run",
        "compare": "Cases 1-4 (IO-PD, AC, RC, ARC) on one setup, with a metrics table",
    }
    for name, text in helps.items():
        p = sub.add_parser(
            name,
            help=text,
            description=f"{text}. Writes PNG and PDF figures, metrics.json, metrics.md and "
            "the config used (config.toml) into --out.",
        )
        p.add_argument("--out", required=True, metavar="DIR", help="output directory")
        p.add_argument("--steps", type=int, default=None, help="steps to walk (default 3)")
        p.add_argument(
            "--config",
            default=None,
            metavar="FILE",
            help="experiment TOML ([experiment] and [setup] tables) or a plain setup TOML",
        )
        p.add_argument(
            "--plant",
            choices=("biped-dyn", "rapier"),
            default=None,
            help="arcbiped's hybrid model (default) or the independent rapier plant",
        )
        p.add_argument(
            "--rapier-dt",
            type=float,
            default=None,
            metavar="S",
            help="rapier's step and control period (default 1e-5 s)",
        )
        p.set_defaults(func=_cmd_experiment)
    results = sub.add_parser(
        "results",
        help="run fig3, fig4, compare and the long walks, and write docs/results.md",
        description="Generates the results document from actual runs: how each of the paper's "
        "five claims (docs/model.md §5) holds or does not, with the numbers.",
    )
    results.add_argument("--out", default="docs/results.md", help="the Markdown file")
    results.add_argument(
        "--work", default="out/results", metavar="DIR", help="where the runs' files go"
    )
    results.add_argument(
        "--long-steps", type=int, default=50, help="steps of the long walks (default 50)"
    )
    results.set_defaults(func=_cmd_results)


def _cmd_certify(args: argparse.Namespace) -> int:
    import sys

    from arcbiped import ArcError
    from arcbiped.config import SimulationSetup
    from arcbiped.experiments.certify import run_certify

    try:
        setup = None if args.config is None else SimulationSetup.from_toml(args.config)
        run_certify(args.out, setup, steps=args.steps, scan=args.scan)
    except ArcError as err:
        print(f"arcbiped certify: error: {err}", file=sys.stderr)
        return 2
    return 0


def _add_certify(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    cert = sub.add_parser(
        "certify",
        help="check Theorem 1 (conditions C5, C6 and inequality (45)) on a setup's run",
        description="Simulates the setup (default: the paper's ARC setup, 3 steps) and "
        "computes the Theorem 1 certificate under the paper's printed bound and the "
        "corrected composite one (docs/theorem1.md). Writes certificate.md, "
        "certificate.json, lyapunov.png/pdf and config.toml into --out; with --scan also "
        "gain_scan.md/json and the re-certification of a passing nearby gain set in "
        "recertified/. Prints whether the certificate holds; exit code 0 whether or not it "
        "holds, 2 for an invalid setup.",
    )
    cert.add_argument("--out", required=True, metavar="DIR", help="output directory")
    cert.add_argument("--config", default=None, metavar="FILE", help="a setup TOML file")
    cert.add_argument("--steps", type=int, default=None, metavar="N", help="steps (default 3)")
    cert.add_argument(
        "--scan",
        action="store_true",
        help="also scan ω_c × k_ξ and re-certify a passing candidate on its own run",
    )
    cert.set_defaults(func=_cmd_certify)


def _cmd_track(args: argparse.Namespace) -> int:
    """track: ARC and baselines on a URDF robot; exit 1 if a run stopped early."""
    from arcbiped.experiments.track import read_config, run_track

    setup, controllers = read_config(args.config)
    if args.controllers is not None:
        controllers = tuple(args.controllers.split(","))
    report = run_track(args.urdf, args.out, setup, controllers)
    print((report.files[0].parent / "metrics.md").read_text(encoding="utf-8"))
    return 0 if report.ok else 1


def _add_track(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    track = sub.add_parser(
        "track",
        help="ARC against AC and RC tracking a joint trajectory on a fixed-base URDF robot",
        description="Writes positions/error/torques/estimates figures, metrics.json, "
        "metrics.md and config.toml into --out (docs/urdf.md). Exit code 1 if a run stopped "
        "early.",
    )
    track.add_argument("--urdf", required=True, metavar="FILE", help="the robot (URDF)")
    track.add_argument("--out", required=True, metavar="DIR", help="output directory")
    track.add_argument("--config", default=None, metavar="FILE", help="a tracking setup (TOML)")
    track.add_argument(
        "--controllers",
        default=None,
        metavar="LIST",
        help="e.g. arc,ac,rc,io_pd (default arc,ac,rc)",
    )
    track.set_defaults(func=_cmd_track)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="arcbiped",
        description="Adaptive robust control of a 9-DOF 3-D biped.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    version = sub.add_parser("version", help="print the arcbiped version")
    version.set_defaults(func=_cmd_version)
    _add_sweep(sub)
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
        help="controller case (default computed_torque) with the paper's gains; with "
        "--config, sets only controller.case and keeps the file's gains",
    )
    walk.set_defaults(func=_cmd_walk)
    _add_experiments(sub)
    _add_certify(sub)
    _add_track(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit code."""
    args = build_parser().parse_args(argv)
    result: int = args.func(args)
    return result
