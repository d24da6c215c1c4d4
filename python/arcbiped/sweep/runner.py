"""Running a sweep: chunks of runs through ``arcbiped.run_summaries``, locally or on Dask.

A *batch function* takes a list of setup dicts and returns one summary dict per setup, in
order. The default, :func:`native_batch`, converts them with
``arcbiped.config.SimulationSetup.from_dict`` and calls ``arcbiped.run_summaries`` (Rust, in
parallel, GIL released). Both backends build the runs' inputs in this process, hand each
chunk's setup dicts to the batch function (in this process, or on a Dask worker), and write
the chunk here as soon as it returns; rows are sorted by run index and typed by one schema, so
the results do not depend on the backend, the chunk size or the order chunks finish.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import pyarrow as pa
from tqdm import tqdm

import arcbiped
from arcbiped import ArcError, InvalidParameterError
from arcbiped.sweep.sampling import Plan, build_plan, input_row, to_setup
from arcbiped.sweep.spec import SweepSpec, load_spec
from arcbiped.sweep.storage import SweepStore, atomic_write_text, chunk_table
from arcbiped.sweep.summary import SummaryFiles, write_summary

BatchFn = Callable[[list[dict[str, Any]]], list[dict[str, Any]]]
Backend = Literal["local", "dask"]
BACKENDS: tuple[Backend, ...] = ("local", "dask")

#: Default runs per chunk: large enough for Rust's thread pool, small enough to lose little.
DEFAULT_CHUNK_SIZE = 64
#: Default number of LocalCluster worker processes (each runs Rust on all its threads).
DEFAULT_DASK_WORKERS = 2
_RUN_SUMMARIES = "run_summaries"


def native_batch(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``arcbiped.run_summaries`` on the setups' :class:`SimulationSetup` objects."""
    run = getattr(arcbiped, _RUN_SUMMARIES, None)
    if run is None:
        raise ArcError("this arcbiped build has no run_summaries (native simulation missing)")
    result: list[dict[str, Any]] = list(run([to_setup(s) for s in setups]))
    return result


def _execute(batch: BatchFn, setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The task of one chunk (module level so that Dask can pickle it by reference)."""
    out = batch(setups)
    if len(out) != len(setups):
        raise ArcError(f"batch function returned {len(out)} summaries for {len(setups)} setups")
    return out


@dataclass(frozen=True)
class Chunk:
    start: int
    stop: int
    inputs: list[dict[str, Any]]
    setups: list[dict[str, Any]]


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did and where it put it."""

    out: Path
    results: pa.Table
    results_path: Path
    summary: SummaryFiles
    runs_total: int
    runs_executed: int
    runs_resumed: int


def _chunks(plan: Plan, ranges: Sequence[tuple[int, int]]) -> Iterator[Chunk]:
    for start, stop in ranges:
        runs = [plan.run(i) for i in range(start, stop)]
        yield Chunk(start, stop, [input_row(r) for r in runs], [r.setup for r in runs])


def _local(batch: BatchFn, chunks: Iterator[Chunk]) -> Iterator[tuple[Chunk, list[Any]]]:
    for chunk in chunks:
        yield chunk, _execute(batch, chunk.setups)


def _dask(
    batch: BatchFn,
    chunks: Iterator[Chunk],
    scheduler: str | None,
    workers: int | None,
) -> Iterator[tuple[Chunk, list[Any]]]:
    # dask.distributed is untyped; imported here so that the local backend does not need it.
    dd: Any = importlib.import_module("dask.distributed")
    with contextlib.ExitStack() as stack:
        if scheduler is None:
            cluster = stack.enter_context(
                dd.LocalCluster(
                    n_workers=workers or DEFAULT_DASK_WORKERS,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                )
            )
            client = stack.enter_context(dd.Client(cluster))
        else:
            client = stack.enter_context(dd.Client(scheduler))
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        window = 2 * n_workers  # chunks in flight: keeps every worker busy, bounds memory
        in_flight: dict[Any, Chunk] = {}
        done = dd.as_completed()
        for chunk in chunks:
            future = client.submit(_execute, batch, chunk.setups, pure=False)
            in_flight[future] = chunk
            done.add(future)
            if len(in_flight) >= window:
                finished = next(done)
                yield in_flight.pop(finished), finished.result()
        for finished in done:
            yield in_flight.pop(finished), finished.result()


def run_sweep(
    spec: str | Path | SweepSpec,
    out: str | Path,
    *,
    backend: Backend = "local",
    scheduler: str | None = None,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    workers: int | None = None,
    batch: BatchFn | None = None,
    progress: bool = True,
    after_chunk: Callable[[int, int], None] | None = None,
    spec_text: str | None = None,
    figures: bool = True,
) -> SweepResult:
    """Runs (or resumes) a sweep into ``out`` and writes its results and summary.

    ``spec``: a TOML path or a parsed :class:`SweepSpec` (then ``spec_text`` is stored as
    ``spec.toml`` if given). ``batch`` replaces :func:`native_batch` (it must be picklable for
    Dask). ``after_chunk(start, stop)`` is called after each chunk file is written.
    ``figures=False`` writes the summary table without the figures.
    Raises :class:`InvalidParameterError` for a bad spec or option, and
    :class:`~arcbiped.sweep.storage.SweepDirectoryError` when ``out`` holds another sweep.
    """
    if backend not in BACKENDS:
        raise InvalidParameterError(f"backend must be one of {', '.join(BACKENDS)}: {backend!r}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InvalidParameterError(f"chunk size must be an integer ≥ 1, got {chunk_size!r}")
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise InvalidParameterError(f"workers must be ≥ 1, got {workers!r}")
    if backend == "local" and (scheduler is not None or workers is not None):
        raise InvalidParameterError("--scheduler and --workers apply to the dask backend only")
    if scheduler is not None and workers is not None:
        raise InvalidParameterError("--workers starts a LocalCluster; it conflicts --scheduler")
    if backend == "dask" and importlib.util.find_spec("distributed") is None:
        raise InvalidParameterError(
            "the dask backend needs dask.distributed: pip install 'arcbiped[cluster]'"
        )
    if isinstance(spec, SweepSpec):
        parsed, text = spec, spec_text or ""
    else:
        parsed, text = load_spec(spec)
    plan = build_plan(parsed)
    store = SweepStore.open(
        out, plan, text, extra={"arcbiped_version": str(getattr(arcbiped, "__version__", "?"))}
    )
    pending = store.pending_chunks(chunk_size)
    todo = sum(stop - start for start, stop in pending)
    resumed = plan.total_runs - todo
    fn = batch or native_batch
    chunks = _chunks(plan, pending)
    stream = _local(fn, chunks) if backend == "local" else _dask(fn, chunks, scheduler, workers)
    with tqdm(
        total=plan.total_runs,
        initial=resumed,
        unit="run",
        desc=f"sweep {parsed.name}",
        disable=not progress,
        dynamic_ncols=True,
    ) as bar:
        for chunk, summaries in stream:
            table = _chunk_table(store, plan, chunk, summaries)
            store.write_chunk(chunk.start, chunk.stop, table)
            bar.update(chunk.stop - chunk.start)
            if after_chunk is not None:
                after_chunk(chunk.start, chunk.stop)
    results = store.read_results()
    if results.num_rows != plan.total_runs:
        raise ArcError(f"{out}: {results.num_rows} of {plan.total_runs} runs on disk")
    results_path = store.write_results(results)
    summary = write_summary(results, plan, store.root, figures=figures)
    if text:
        atomic_write_text(store.root / "config.toml", text)
    return SweepResult(
        out=store.root,
        results=results,
        results_path=results_path,
        summary=summary,
        runs_total=plan.total_runs,
        runs_executed=todo,
        runs_resumed=resumed,
    )


def _chunk_table(
    store: SweepStore, plan: Plan, chunk: Chunk, summaries: Sequence[Mapping[str, Any]]
) -> pa.Table:
    try:
        return chunk_table(store.schema, chunk.inputs, summaries, plan.steps)
    except ArcError as err:
        raise ArcError(f"runs {chunk.start}..{chunk.stop}: {err}") from err
