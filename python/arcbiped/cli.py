"""The ``arcbiped`` command line: one subcommand per task, each a thin call into the package.

Every subcommand gets one contract from :func:`main` (a single wrapper, no per-command copy):

- **User error** (a missing or unreadable file, malformed TOML, a wrong type or value in a
  setup, a bad option such as ``--steps 0``, an ``--out`` that is a file): one line on stderr,
  ``arcbiped CMD: error: FILE: key: what was expected``, exit code 2. Commands check their
  input before they create the output folder, so a user error creates nothing.
- **Failure after the run started** (a run that cannot continue, a full disk): one line
  naming the error and the complete files already written (every file is written atomically:
  temporary file + rename, so a file on disk is whole), exit code 1.
- **Ctrl-C** (``KeyboardInterrupt``): one line, exit code 130; complete files stay on disk
  (a command may add a word through its ``interrupted`` hook: the sweep counts its runs on
  disk and says that the same command resumes). Python raises ``KeyboardInterrupt`` wherever
  the main thread is when its handler runs; if that is a finalizer or a weak-reference
  callback (a figure being collected), CPython ignores the exception and the command would go
  on. :func:`main` therefore repeats a Ctrl-C until the command has stopped
  (:func:`_insistent_interrupts`).

Adding a command: write ``_add_NAME(sub)`` that creates the parser with :func:`add_command`
(its function, the argument holding the output folder, an optional interrupt hook), adds the
arguments and is called from :func:`build_parser`. The function takes the parsed arguments and
returns the exit code; for bad input it raises an :class:`~arcbiped.ArcError` (or OSError)
whose message names the file and the key, and it validates before creating ``--out``. A parser
made with a plain ``sub.add_parser(...).set_defaults(func=...)`` gets the same contract (its
output folder is taken to be ``--out``). Use :func:`positive_int` / :func:`positive_float` as
argparse types for counts and durations.
"""

from __future__ import annotations

import _thread
import argparse
import contextlib
import errno
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn, cast

from arcbiped import __version__
from arcbiped.config import CASES

# Kept equal to arcbiped.sweep.runner's (tested); not imported, so that `arcbiped version`
# does not load pyarrow, dask and matplotlib.
SWEEP_BACKENDS = ("local", "dask")
SWEEP_CHUNK_SIZE = 64

#: The exit codes of the contract.
EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 1, 2, 130

Command = Callable[[argparse.Namespace], int]
#: What a command adds to the interrupt line, from its parsed arguments (None: nothing).
InterruptHook = Callable[[argparse.Namespace], "str | None"]


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (exit code 2)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def positive_int(text: str) -> int:
    """argparse type: an integer ≥ 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer ≥ 1, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def add_command(
    sub: argparse._SubParsersAction[argparse.ArgumentParser],
    name: str,
    func: Command,
    *,
    help: str,
    description: str,
    output: str | None = "out",
    interrupted: InterruptHook | None = None,
) -> argparse.ArgumentParser:
    """Registers subcommand ``name`` running ``func`` under the contract of this module.

    :param output: the argument holding the output folder (None: the command writes none).
    :param interrupted: adds to the Ctrl-C line (e.g. how to resume).
    """
    parser = sub.add_parser(name, help=help, description=description)
    parser.set_defaults(func=func, output_arg=output, interrupted=interrupted)
    return parser


def _cmd_version(_args: argparse.Namespace) -> int:
    print(f"arcbiped {__version__}")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from arcbiped.sweep import run_sweep

    result = run_sweep(
        args.spec,
        args.out,
        backend=args.backend,
        scheduler=args.scheduler,
        chunk_size=args.chunk_size,
        workers=args.workers,
        progress=not args.no_progress,
    )
    print(
        f"{result.runs_total} runs ({result.runs_resumed} already on disk, "
        f"{result.runs_executed} run now) -> {result.results_path}; "
        f"summary {result.summary.markdown}"
    )
    return 0


def _sweep_interrupted(args: argparse.Namespace) -> str | None:
    from arcbiped.sweep.storage import runs_on_disk

    counted = runs_on_disk(Path(args.out))
    if counted is None:
        return None
    done, total = counted
    return f"{done} of {total} runs are on disk in {args.out}; the same command resumes"


def _add_sweep(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    sweep = add_command(
        sub,
        "sweep",
        _cmd_sweep,
        help="run (or resume) a Monte Carlo robustness sweep from a TOML spec",
        description="Runs every run of SPEC in chunks, writes them to DIR as Parquet "
        "(resumable: rerun the same command after an interruption), then the results "
        "table and a summary (docs/sweeps.md).",
        interrupted=_sweep_interrupted,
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
        type=positive_int,
        default=SWEEP_CHUNK_SIZE,
        metavar="N",
        help=f"runs per chunk file (default {SWEEP_CHUNK_SIZE})",
    )
    sweep.add_argument(
        "--workers",
        type=positive_int,
        metavar="N",
        help="LocalCluster worker processes (dask backend without --scheduler; default 2)",
    )
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")


def _cmd_walk(args: argparse.Namespace) -> int:
    """``--config F``: F's setup (any command's config file); ``--case`` and ``--steps`` then
    set only that one field (``controller.case``, ``simulation.steps``) and keep every other
    value of F, its gains included."""
    import dataclasses

    from arcbiped.experiments.config_file import read_setup
    from arcbiped.experiments.walk import run_walk, walk_setup

    if args.config is not None:
        setup = read_setup(args.config, "walk")
        if args.case is not None:
            controller = dataclasses.replace(setup.controller, case=args.case)
            setup = setup.replace(controller=controller)
    else:
        setup = walk_setup(case=args.case or "computed_torque")
    result, _paths = run_walk(args.out, setup, steps=args.steps)
    return 0 if result.outcome.ok else EXIT_FAILED


def _add_walk(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    walk = add_command(
        sub,
        "walk",
        _cmd_walk,
        help="simulate a walk and save joint plots, a stick figure, the metrics and the data",
        description="Default: exact-model computed torque, no uncertainty, starting on the "
        "reference. Writes joints.png/pdf, stick_figure.png/pdf, metrics.json, metrics.md, "
        "config.toml and result.npz (the trajectories) into --out. Exit code 1 if the robot "
        "did not complete the steps.",
    )
    walk.add_argument("--steps", type=positive_int, default=None, help="steps to walk (default 4)")
    walk.add_argument("--out", required=True, metavar="DIR", help="output directory")
    walk.add_argument(
        "--config",
        default=None,
        metavar="FILE",
        help="a setup TOML, or the config.toml any command wrote (its [setup] and steps)",
    )
    walk.add_argument(
        "--case",
        choices=list(CASES),
        default=None,
        help="controller case (default computed_torque) with the paper's gains; with "
        "--config, sets only controller.case and keeps the file's gains",
    )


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
    if getattr(args, "rate", None) is not None:
        from arcbiped.experiments.rates import digital_setup

        config = dataclasses.replace(config, setup=digital_setup(config.setup, args.rate))
    config.validate()
    print(f"arcbiped {args.command}: {config.steps} steps -> {args.out}", flush=True)
    doc = run(args.out, config)
    print((Path(args.out) / "metrics.md").read_text(encoding="utf-8"))
    ok = all(r["outcome"] == "completed" for r in doc["cases"].values())
    return 0 if ok or args.command == "compare" else EXIT_FAILED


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
        p = add_command(
            sub,
            name,
            _cmd_experiment,
            help=text,
            description=f"{text}. Writes PNG and PDF figures, metrics.json, metrics.md and "
            "the config used (config.toml) into --out.",
        )
        p.add_argument("--out", required=True, metavar="DIR", help="output directory")
        p.add_argument(
            "--steps",
            type=positive_int,
            default=None,
            help="steps to walk (default: the config's, else 3)",
        )
        p.add_argument(
            "--config",
            default=None,
            metavar="FILE",
            help="the config.toml any command wrote, or a plain setup TOML (its "
            "simulation.steps is the step count)",
        )
        p.add_argument(
            "--plant",
            choices=("biped-dyn", "rapier"),
            default=None,
            help="arcbiped's hybrid model (default) or the independent rapier plant",
        )
        p.add_argument(
            "--rapier-dt",
            type=positive_float,
            default=None,
            metavar="S",
            help="rapier's step and control period (default 1e-5 s)",
        )
        if name == "fig3":
            p.add_argument(
                "--rate",
                type=positive_float,
                default=None,
                metavar="HZ",
                help="run the digital controller: sampled at HZ, implicit discretization "
                "(docs/model.md §4.6)",
            )
    results = add_command(
        sub,
        "results",
        _cmd_results,
        help="run fig3, fig4, compare and the long walks, and write docs/results.md",
        description="Generates the results document from actual runs: how each of the paper's "
        "five claims (docs/model.md §5) holds or does not, with the numbers.",
        output="work",
    )
    results.add_argument(
        "--out", default="docs/results.md", metavar="FILE", help="the Markdown file (default: "
        "docs/results.md)"
    )  # fmt: skip
    results.add_argument(
        "--work",
        default="out/results",
        metavar="DIR",
        help="where the runs' files go (default: out/results)",
    )
    results.add_argument(
        "--long-steps",
        type=positive_int,
        default=50,
        metavar="N",
        help="steps of the long walks (default: 50)",
    )


def _cmd_rates(args: argparse.Namespace) -> int:
    """rates: the sampled controllers across sample rates (docs/model.md §4.6)."""
    import dataclasses

    from arcbiped.experiments.rates import RatesConfig, run_rates

    config = RatesConfig() if args.config is None else RatesConfig.from_toml(args.config)
    if args.steps is not None:
        config = dataclasses.replace(config, steps=args.steps)
    print(f"arcbiped rates: {config.steps} steps -> {args.out}", flush=True)
    run_rates(args.out, config)
    print((Path(args.out) / "metrics.md").read_text(encoding="utf-8"))
    return 0


def _add_rates(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    text = "sampled ARC (explicit hold, implicit) and the baselines across sample rates"
    p = add_command(
        sub,
        "rates",
        _cmd_rates,
        help=text,
        description=f"{text}. Writes rates.png/pdf, metrics.json, metrics.md and config.toml "
        "into --out.",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument(
        "--steps", type=positive_int, default=None, metavar="N", help="steps to walk (default 50)"
    )
    p.add_argument("--config", default=None, metavar="FILE", help="experiment or setup TOML")


def _cmd_certify(args: argparse.Namespace) -> int:
    from arcbiped.experiments.certify import run_certify
    from arcbiped.experiments.config_file import read_setup

    setup = None if args.config is None else read_setup(args.config, "certify")
    run_certify(args.out, setup, steps=args.steps, scan=args.scan)
    return 0


def _add_certify(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    cert = add_command(
        sub,
        "certify",
        _cmd_certify,
        help="check Theorem 1 (conditions C5, C6 and inequality (45)) on a setup's run",
        description="Simulates the setup (default: the paper's ARC setup, 3 steps) and "
        "computes the Theorem 1 certificate under the paper's printed bound and the "
        "corrected composite one (docs/theorem1.md). Writes certificate.md, "
        "certificate.json, lyapunov.png/pdf, metrics.json, metrics.md and config.toml into "
        "--out; with --scan also gain_scan.md/json and the re-certification of a passing "
        "nearby gain set in recertified/. Prints whether the certificate holds; exit code 0 "
        "whether or not it holds, 2 for an invalid setup.",
    )
    cert.add_argument("--out", required=True, metavar="DIR", help="output directory")
    cert.add_argument(
        "--config",
        default=None,
        metavar="FILE",
        help="a setup TOML, or the config.toml any command wrote (its [setup] and steps)",
    )
    cert.add_argument(
        "--steps", type=positive_int, default=None, metavar="N", help="steps (default 3)"
    )
    cert.add_argument(
        "--scan",
        action="store_true",
        help="also scan ω_c × k_ξ and re-certify a passing candidate on its own run",
    )


def _cmd_track(args: argparse.Namespace) -> int:
    """track: ARC and baselines on a URDF robot; exit 1 if a run stopped early."""
    from arcbiped.experiments.track import read_config, run_track

    setup, controllers = read_config(args.config)
    if args.controllers is not None:
        controllers = tuple(args.controllers.split(","))
    print(f"arcbiped track: {', '.join(controllers)} on {args.urdf} -> {args.out}", flush=True)
    report = run_track(args.urdf, args.out, setup, controllers)
    print((report.files[0].parent / "metrics.md").read_text(encoding="utf-8"))
    return 0 if report.ok else EXIT_FAILED


def _add_track(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    track = add_command(
        sub,
        "track",
        _cmd_track,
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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = _OneLineParser(
        prog="arcbiped",
        description="Adaptive robust control of a 9-DOF 3-D biped.",
    )
    parser.add_argument("--version", action="version", version=f"arcbiped {__version__}")
    # every subparser is a _OneLineParser (argparse makes them of the parser's type)
    sub = cast(
        "argparse._SubParsersAction[argparse.ArgumentParser]",
        parser.add_subparsers(dest="command", required=True, metavar="COMMAND"),
    )
    add_command(
        sub,
        "version",
        _cmd_version,
        help="print the arcbiped version",
        description="Prints the version (as arcbiped --version).",
        output=None,
    )
    _add_sweep(sub)
    _add_walk(sub)
    _add_experiments(sub)
    _add_rates(sub)
    _add_certify(sub)
    _add_track(sub)
    return parser


def _files(folder: Path | None) -> dict[Path, int]:
    """Every complete file under ``folder`` with its mtime (ns); the temporaries of atomic
    writes (hidden names: ``.NAME.*.tmp``, ``.tmp-*``) are not complete files."""
    if folder is None or not folder.is_dir():
        return {}
    return {
        p: p.stat().st_mtime_ns
        for p in sorted(folder.rglob("*"))
        if p.is_file() and not p.name.startswith(".")
    }


def _written(folder: Path | None, before: dict[Path, int]) -> str:
    """The files this command wrote into ``folder`` (new or changed since ``before``)."""
    if folder is None:
        return ""
    now = _files(folder)
    new = [p for p, t in now.items() if before.get(p) != t]
    if not new:
        return f"; nothing was written to {folder}"
    names = ", ".join(str(p.relative_to(folder)) for p in new[:6])
    more = f" and {len(new) - 6} more" if len(new) > 6 else ""
    return f"; the {len(new)} files written to {folder} are complete ({names}{more})"


#: OS errors that are a bad path given by the user (exit code 2); others (a full disk, an
#: I/O error) are failures of the run (exit code 1).
_PATH_ERRNOS = frozenset(
    {errno.ENOENT, errno.EACCES, errno.EPERM, errno.ENOTDIR, errno.EISDIR, errno.EEXIST}
)


def _user_error(err: BaseException) -> bool:
    from arcbiped import SimulationError

    if isinstance(err, OSError):
        return err.errno in _PATH_ERRNOS
    return not isinstance(err, SimulationError)


def _message(err: BaseException) -> str:
    if isinstance(err, OSError) and err.strerror:
        where = f"{err.filename}: " if err.filename else ""
        return f"{where}{err.strerror}"
    return " ".join(str(err).split())


def _load_numpy_bridge() -> None:
    """Makes the native module load numpy's C API now, before the run: it does so at its
    first array, running Python code, and a Ctrl-C landing in that import makes rust-numpy
    panic (a traceback) instead of raising ``KeyboardInterrupt``."""
    import numpy as np

    from arcbiped import mirror

    mirror(np.zeros(9))


#: Seconds between the repeats of a Ctrl-C that has not stopped the command yet: far longer
#: than a command takes to unwind after an interrupt (so a repeat does not land in that
#: unwinding), short against the time a user waits.
REDELIVERY_DELAY = 0.5


@contextlib.contextmanager
def _insistent_interrupts() -> Iterator[None]:
    """Makes Ctrl-C stop the block even where Python loses the ``KeyboardInterrupt``.

    Python raises it wherever the main thread is when the SIGINT handler runs; in a finalizer
    or weak-reference callback (a figure being collected) CPython reports it as "Exception
    ignored" and goes on, and so would the command. Here the first SIGINT also starts a timer
    thread that sends SIGINT to the main thread again every :data:`REDELIVERY_DELAY` seconds
    until the block is left (a real signal: it wakes a blocking call, which
    ``_thread.interrupt_main`` would not), and an interrupt lost that way is not printed. Does
    nothing when SIGINT does not have Python's default handler (embedding, another handler).
    """
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    main_thread = threading.main_thread().ident
    left = threading.Event()
    repeater: list[threading.Thread] = []

    def repeat() -> None:
        while not left.wait(REDELIVERY_DELAY):
            if hasattr(signal, "pthread_kill") and main_thread is not None:
                signal.pthread_kill(main_thread, signal.SIGINT)
            else:
                _thread.interrupt_main()

    def on_sigint(signum: int, frame: Any) -> None:
        if not repeater:
            repeater.append(threading.Thread(target=repeat, name="arcbiped-ctrl-c", daemon=True))
            repeater[0].start()
        raise KeyboardInterrupt

    previous_hook = sys.unraisablehook

    def hook(unraisable: Any) -> None:
        if unraisable.exc_type is None or not issubclass(unraisable.exc_type, KeyboardInterrupt):
            previous_hook(unraisable)

    signal.signal(signal.SIGINT, on_sigint)
    sys.unraisablehook = hook
    try:
        yield
    finally:
        left.set()
        for thread in repeater:
            thread.join()
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sys.unraisablehook = previous_hook


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line under the contract of this module; returns the exit code."""
    from arcbiped import ArcError

    args = build_parser().parse_args(argv)
    name = f"arcbiped {args.command}"
    output_arg = getattr(args, "output_arg", "out")
    folder = Path(getattr(args, output_arg)) if output_arg and hasattr(args, output_arg) else None
    if folder is not None and folder.exists() and not folder.is_dir():
        print(f"{name}: error: --{output_arg} {folder}: exists and is not a directory",
              file=sys.stderr)  # fmt: skip
        return EXIT_USAGE
    before = _files(folder)
    try:
        with _insistent_interrupts():
            if output_arg is not None:
                _load_numpy_bridge()
            result: int = args.func(args)
    except KeyboardInterrupt:
        hook: InterruptHook | None = getattr(args, "interrupted", None)
        extra = hook(args) if hook is not None else None
        tail = f"; {extra}" if extra else _written(folder, before)
        print(f"{name}: interrupted{tail}", file=sys.stderr, flush=True)
        return EXIT_INTERRUPTED
    except (ArcError, OSError) as err:
        code = EXIT_USAGE if _user_error(err) else EXIT_FAILED
        written = _written(folder, before) if folder is not None and folder.exists() else ""
        print(f"{name}: error: {_message(err)}{written}", file=sys.stderr, flush=True)
        return code
    return result


def run() -> NoReturn:
    """The ``arcbiped`` program (the console script and ``python -m arcbiped``): :func:`main`,
    then the exit with its code.

    An interrupted command (code 130) flushes its streams and ends at once (``os._exit``):
    in 3 of about 150 interrupted ``arcbiped results`` runs CPython's exit path still re-raised
    SIGINT after :func:`main` had returned 130 (exit status −2), with one SIGINT received in
    all (strace); the files of an interrupted command are complete on disk before
    :func:`main` returns, so nothing of the interpreter's shutdown is needed.
    """
    code = main()
    if code == EXIT_INTERRUPTED:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)
