"""Monte Carlo robustness sweeps: controller cases × a setting grid × sampled uncertainties.

``run_sweep(spec_path, out)`` (and the ``arcbiped sweep`` command) runs every run of a TOML
spec through ``arcbiped.run_summaries`` in chunks, locally or on Dask, writes the chunks to
Parquet atomically (a killed sweep resumes where it stopped), then the results table and a
summary (figures and a table). See ``docs/sweeps.md``.
"""

from arcbiped.sweep.runner import (
    BACKENDS,
    DEFAULT_CHUNK_SIZE,
    BatchFn,
    SweepResult,
    native_batch,
    run_sweep,
)
from arcbiped.sweep.sampling import Cell, Plan, RunInput, build_plan, run_generators
from arcbiped.sweep.spec import SweepSpec, get_path, load_spec, parse_spec, set_path
from arcbiped.sweep.storage import SweepDirectoryError, SweepStore
from arcbiped.sweep.summary import SummaryFiles, summary_rows

__all__ = [
    "BACKENDS",
    "DEFAULT_CHUNK_SIZE",
    "BatchFn",
    "Cell",
    "Plan",
    "RunInput",
    "SummaryFiles",
    "SweepDirectoryError",
    "SweepResult",
    "SweepSpec",
    "SweepStore",
    "build_plan",
    "get_path",
    "load_spec",
    "native_batch",
    "parse_spec",
    "run_generators",
    "run_sweep",
    "set_path",
    "summary_rows",
]
