"""The sweep directory: manifest, atomic Parquet chunks, resume, and the results schema.

Layout of ``DIR`` (``docs/sweeps.md``)::

    manifest.json          spec hash, setups hash, normalized spec, run count (written first)
    spec.toml              the spec file as given
    chunks/runs-SSSSSSSSS-EEEEEEEEE.parquet   runs [S, E), one file per finished chunk
    results.parquet        every run, sorted by run_index (written at the end)
    metrics.md/.json, summary.csv, config.toml (the spec again), figures/*.png|pdf

Every file is written to a hidden temporary file in its final directory, flushed and
fsync'ed, then ``os.replace``'d over its name, and the directory is fsync'ed: a file either
exists complete or not at all. The chunk files themselves are the record of progress (the
manifest is never rewritten), so a kill at any point loses at most the chunks in flight.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from arcbiped import ArcError, InvalidParameterError, _native
from arcbiped.sweep.sampling import NDOF, Plan, input_columns

MANIFEST = "manifest.json"
CHUNK_DIR = "chunks"
RESULTS = "results.parquet"
FORMAT = "arcbiped-sweep/1"
_CHUNK_RE = re.compile(r"^runs-(\d{9})-(\d{9})\.parquet$")
_TMP_PREFIX = ".tmp-"

#: The outcomes ``run_summaries`` reports (Rust's ``FailureKind``, plus "completed").
OUTCOMES: tuple[str, ...] = tuple(_native.outcome_kinds())
_SCALAR_FLOATS = (
    "failure_t",
    "time_to_threshold",
    "settling_time",
    "final_error_inf",
    "beta_error_final",
    "unmodeled_norm_max",
    "duration",
)
_VECTORS = ("u_peak", "u_rms", "chattering")


class SweepDirectoryError(InvalidParameterError):
    """The output directory belongs to another sweep (or is not a sweep directory)."""


# ---------------------------------------------------------------------------------------------
# atomic files


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):  # not every platform/filesystem supports it
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def atomic_write(path: Path, write: Callable[[Path], None]) -> None:
    """Calls ``write(tmp)`` on a temporary path beside ``path``, fsyncs it and renames it over
    ``path`` (``os.replace``), then fsyncs the directory. On error the temporary file is
    removed and ``path`` is untouched."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{_TMP_PREFIX}{os.getpid()}-{path.name}")
    try:
        write(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise
    _fsync_dir(path.parent)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    def write(tmp: Path) -> None:
        tmp.write_bytes(data)

    atomic_write(path, write)


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def remove_stale_temporaries(directory: Path) -> int:
    """Deletes temporary files left by a killed writer; returns how many."""
    n = 0
    if directory.is_dir():
        for p in directory.iterdir():
            if p.name.startswith(_TMP_PREFIX) and p.is_file():
                p.unlink()
                n += 1
    return n


# ---------------------------------------------------------------------------------------------
# the results table


def runs_on_disk(root: Path) -> tuple[int, int] | None:
    """(runs in finished chunk files, total runs) of the sweep in ``root``; None when ``root``
    holds no readable sweep manifest. Reads only the manifest and the chunk file names."""
    try:
        total = int(json.loads((root / MANIFEST).read_text(encoding="utf-8"))["total_runs"])
        names = [p.name for p in (root / CHUNK_DIR).iterdir()]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    done = 0
    for name in names:
        m = _CHUNK_RE.match(name)
        if m:
            done += int(m.group(2)) - int(m.group(1))
    return done, total


def results_schema(plan: Plan) -> pa.Schema:
    """Inputs, then metrics; per-step columns for steps 1..K (K = the most steps of any cell).

    Float columns are nullable: a value that does not exist (``failure_t`` of a completed run,
    a step never reached, an absent square wave) is stored as null, never NaN, so that two
    result tables compare equal with ``pyarrow.Table.equals`` exactly when they are."""
    kinds = {"int": pa.int64(), "float": pa.float64(), "bool": pa.bool_(), "str": pa.string()}
    fields = [
        pa.field(name, kinds[kind], nullable=kind == "float") for name, kind in input_columns(plan)
    ]
    fields.append(pa.field("outcome", pa.string(), nullable=False))
    fields.append(pa.field("success", pa.bool_(), nullable=False))
    fields.append(pa.field("steps_completed", pa.int64(), nullable=False))
    fields += [pa.field(n, pa.float64()) for n in _SCALAR_FLOATS]
    fields.append(pa.field("rhs_evals", pa.int64(), nullable=False))
    for v in _VECTORS:
        fields.append(pa.field(f"{v}_max", pa.float64()))
        fields += [pa.field(f"{v}_{j}", pa.float64()) for j in range(NDOF)]
    fields += [pa.field(f"beta_hat_final_{i}", pa.float64()) for i in range(3)]
    for k in range(1, plan.steps + 1):
        for n in ("e_final_inf", "rms_error_max", "duration", "planned_duration"):
            fields.append(pa.field(f"{n}_step_{k}", pa.float64()))
    return pa.schema(fields)


def _num(value: Any, key: str) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ArcError(f"run_summaries: '{key}' is not a number: {value!r}")
    return float(value)


def _vec(value: Any, key: str, n: int) -> list[float]:
    if not isinstance(value, Sequence) or len(value) != n:
        raise ArcError(f"run_summaries: '{key}' must have {n} values, got {value!r}")
    return [_num(v, key) for v in value]


def _nanmax(values: Sequence[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return max(finite) if finite else math.nan


def flatten_summary(summary: Mapping[str, Any], steps: int) -> dict[str, Any]:
    """One ``run_summaries`` dict as scalar columns (missing values NaN; stored as null)."""
    try:
        outcome = summary["outcome"]
        if outcome not in OUTCOMES:
            raise ArcError(f"run_summaries: unknown outcome {outcome!r}")
        row: dict[str, Any] = {
            "outcome": outcome,
            "success": outcome == "completed",
            "steps_completed": int(summary["steps_completed"]),
            "rhs_evals": int(summary["rhs_evals"]),
        }
        for key in _SCALAR_FLOATS:
            row[key] = _num(summary[key], key)
        for key in _VECTORS:
            v = _vec(summary[key], key, NDOF)
            row[f"{key}_max"] = _nanmax(v)
            row.update({f"{key}_{j}": v[j] for j in range(NDOF)})
        b = _vec(summary["beta_hat_final"], "beta_hat_final", 3)
        row.update({f"beta_hat_final_{i}": b[i] for i in range(3)})
        per_step = list(summary["steps"])
    except KeyError as err:
        raise ArcError(f"run_summaries: a summary has no key {err}") from err
    if len(per_step) > steps:
        raise ArcError(f"run_summaries: {len(per_step)} steps reported, at most {steps} planned")
    for k in range(1, steps + 1):
        st: Mapping[str, Any] = per_step[k - 1] if k <= len(per_step) else {}
        row[f"e_final_inf_step_{k}"] = _num(st.get("final_error_inf"), "final_error_inf")
        rms = st.get("rms_error")
        row[f"rms_error_max_step_{k}"] = (
            math.nan if rms is None else _nanmax(_vec(rms, "rms_error", NDOF))
        )
        row[f"duration_step_{k}"] = _num(st.get("duration"), "duration")
        row[f"planned_duration_step_{k}"] = _num(st.get("planned_duration"), "planned_duration")
    return row


def chunk_table(
    schema: pa.Schema,
    inputs: Sequence[Mapping[str, Any]],
    summaries: Sequence[Mapping[str, Any]],
    steps: int,
) -> pa.Table:
    """The rows of one chunk (inputs and flattened metrics), sorted by run index."""
    if len(inputs) != len(summaries):
        raise ArcError(
            f"run_summaries returned {len(summaries)} summaries for {len(inputs)} setups"
        )
    rows = [
        {
            k: None if isinstance(v, float) and math.isnan(v) else v
            for k, v in {**dict(i), **flatten_summary(s, steps)}.items()
        }
        for i, s in sorted(zip(inputs, summaries, strict=True), key=lambda p: p[0]["run_index"])
    ]
    return pa.Table.from_pylist(rows, schema=schema)


# ---------------------------------------------------------------------------------------------
# the directory


@dataclass(frozen=True)
class Manifest:
    spec_hash: str
    setups_hash: str
    total_runs: int
    data: Mapping[str, Any]


def _own_spec(path: Path, spec_text: str) -> bool:
    """Whether ``path`` is the ``spec.toml`` a killed start of this same spec left behind."""
    if path.name != "spec.toml" or not path.is_file():
        return False
    try:
        return path.read_text(encoding="utf-8") == spec_text
    except (OSError, UnicodeDecodeError):
        return False


def _chunk_name(start: int, stop: int) -> str:
    return f"runs-{start:09d}-{stop:09d}.parquet"


class SweepStore:
    """A sweep's output directory. :meth:`open` creates it or checks that it holds the same
    sweep (same spec hash and resolved setups) before anything is written."""

    def __init__(self, root: Path, manifest: Manifest, schema: pa.Schema) -> None:
        self.root = root
        self.manifest = manifest
        self.schema = schema
        self.chunk_dir = root / CHUNK_DIR

    @classmethod
    def open(
        cls, root: str | Path, plan: Plan, spec_text: str, extra: Mapping[str, Any] | None = None
    ) -> SweepStore:
        root = Path(root)
        spec_hash = plan.spec.digest()
        setups_hash = plan.setups_digest()
        schema = results_schema(plan)
        path = root / MANIFEST
        if path.exists():
            try:
                data = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError) as err:
                raise SweepDirectoryError(f"{path}: unreadable sweep manifest ({err})") from err
            if data.get("format") != FORMAT:
                raise SweepDirectoryError(f"{path}: not an arcbiped sweep manifest")
            if data.get("spec_hash") != spec_hash:
                raise SweepDirectoryError(
                    f"{root} holds the results of a different sweep spec "
                    f"(its spec hash {str(data.get('spec_hash'))[:12]}…, this spec "
                    f"{spec_hash[:12]}…); choose another --out directory or delete {root}"
                )
            if data.get("setups_hash") != setups_hash:
                raise SweepDirectoryError(
                    f"{root}: same spec, but the cases' setups (paper_setup) changed since the "
                    "sweep started; its results cannot be mixed with new ones — use another "
                    "--out directory"
                )
        else:
            if root.exists() and not root.is_dir():
                raise SweepDirectoryError(f"--out {root}: exists and is not a directory")
            if root.is_dir():
                # a start killed before the manifest was written leaves temporaries and this
                # spec's spec.toml (written just before the manifest): neither holds results
                remove_stale_temporaries(root)
            if root.is_dir() and any(not _own_spec(p, spec_text) for p in root.iterdir()):
                raise SweepDirectoryError(
                    f"--out {root}: the directory is not empty and holds no {MANIFEST}; "
                    "refusing to write a sweep into it"
                )
            data = {
                "format": FORMAT,
                "spec_hash": spec_hash,
                "setups_hash": setups_hash,
                "total_runs": plan.total_runs,
                "cells": len(plan.cells),
                "samples_per_cell": plan.spec.samples,
                "steps": plan.steps,
                "columns": schema.names,
                "spec": plan.spec.to_dict(),
                **(extra or {}),
            }
            root.mkdir(parents=True, exist_ok=True)
            atomic_write_text(root / "spec.toml", spec_text)
            atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True) + "\n")
        manifest = Manifest(spec_hash, setups_hash, plan.total_runs, data)
        store = cls(root, manifest, schema)
        store.chunk_dir.mkdir(exist_ok=True)
        remove_stale_temporaries(store.chunk_dir)
        remove_stale_temporaries(root)
        return store

    def chunk_files(self) -> Iterator[tuple[int, int, Path]]:
        """(start, stop, path) of every finished chunk, in run order."""
        found = []
        for p in self.chunk_dir.iterdir():
            m = _CHUNK_RE.match(p.name)
            if m:
                found.append((int(m.group(1)), int(m.group(2)), p))
        yield from sorted(found)

    def finished_ranges(self) -> list[tuple[int, int]]:
        """The run ranges already written; overlapping or out-of-range files are an error."""
        ranges: list[tuple[int, int]] = []
        end = 0
        for start, stop, p in self.chunk_files():
            if start < end or stop <= start or stop > self.manifest.total_runs:
                raise SweepDirectoryError(f"{p}: chunk range overlaps another or is invalid")
            ranges.append((start, stop))
            end = stop
        return ranges

    def pending_chunks(self, chunk_size: int) -> list[tuple[int, int]]:
        """The runs not yet written, split into chunks of at most ``chunk_size`` runs."""
        gaps: list[tuple[int, int]] = []
        cursor = 0
        for start, stop in [*self.finished_ranges(), (self.manifest.total_runs,) * 2]:
            if start > cursor:
                gaps.append((cursor, start))
            cursor = max(cursor, stop)
        return [
            (a, min(a + chunk_size, stop))
            for start, stop in gaps
            for a in range(start, stop, chunk_size)
        ]

    def write_chunk(self, start: int, stop: int, table: pa.Table) -> Path:
        """Writes runs [start, stop) atomically (the spec hash is in the file's metadata)."""
        if table.num_rows != stop - start:
            raise ArcError(f"chunk {start}..{stop}: {table.num_rows} rows")
        table = table.replace_schema_metadata({"arcbiped_sweep_spec_hash": self.manifest.spec_hash})
        path = self.chunk_dir / _chunk_name(start, stop)
        atomic_write(path, lambda tmp: pq.write_table(table, tmp))
        return path

    def read_results(self) -> pa.Table:
        """Every finished run, sorted by run index, checked against the schema and the hash."""
        tables = []
        for start, stop, p in self.chunk_files():
            t = pq.read_table(p)
            meta = t.schema.metadata or {}
            if meta.get(b"arcbiped_sweep_spec_hash") != self.manifest.spec_hash.encode():
                raise SweepDirectoryError(f"{p}: written by another sweep spec")
            t = t.replace_schema_metadata(None)
            if not t.schema.equals(self.schema):
                raise SweepDirectoryError(f"{p}: columns differ from this sweep's schema")
            if t.num_rows != stop - start:
                raise SweepDirectoryError(f"{p}: {t.num_rows} rows for runs {start}..{stop}")
            tables.append(t)
        if not tables:
            return self.schema.empty_table()
        table = pa.concat_tables(tables)
        return table.sort_by("run_index").combine_chunks()

    def write_results(self, table: pa.Table) -> Path:
        path = self.root / RESULTS
        atomic_write(path, lambda tmp: pq.write_table(table, tmp))
        return path
