"""Running sweeps: reproducibility by run index, atomic chunks and resume after a kill, the
refusal of a foreign directory, the CLI, and the real simulation when it is built.

``arcbiped.run_summaries`` and ``arcbiped.config`` are replaced by the deterministic fakes of
``sweep_fakes`` (the real ones are written concurrently); the last test uses the real ones.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import arcbiped
import sweep_fakes
from arcbiped import InvalidParameterError
from arcbiped.cli import SWEEP_BACKENDS, SWEEP_CHUNK_SIZE, main
from arcbiped.sweep import (
    BACKENDS,
    DEFAULT_CHUNK_SIZE,
    SweepDirectoryError,
    build_plan,
    load_spec,
    run_generators,
    run_sweep,
)
from arcbiped.sweep.sampling import input_columns

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "examples" / "sweeps" / "tiny.toml"


@pytest.fixture(autouse=True)
def fakes(monkeypatch: pytest.MonkeyPatch) -> None:
    sweep_fakes.install(monkeypatch)


def read_outputs(out: Path) -> tuple[pa.Table, str, str, str, str]:
    return (
        pq.read_table(out / "results.parquet"),
        (out / "summary.csv").read_text(),
        (out / "metrics.md").read_text(),
        (out / "metrics.json").read_text(),
        (out / "config.toml").read_text(),
    )


def test_run_index_alone_fixes_the_inputs(tmp_path: Path) -> None:
    spec, _ = load_spec(TINY)
    plan = build_plan(spec)
    inputs = [name for name, _ in input_columns(plan)]
    tables = []
    for size in (1, 5, 12, 100):
        result = run_sweep(
            TINY, tmp_path / f"c{size}", chunk_size=size, progress=False, figures=False
        )
        assert len(list((tmp_path / f"c{size}" / "chunks").iterdir())) == -(-12 // size)
        tables.append(result.results)
    for t in tables[1:]:
        assert t.select(inputs).equals(tables[0].select(inputs))
        assert t.equals(tables[0])
    # The documented seeding: run i of cell c draws from SeedSequence([seed, sample]) (paired).
    run = plan.run(7)
    assert run.sample_index == 7 % spec.samples
    assert run.cell.index == 7 // spec.samples
    child = np.random.SeedSequence([spec.seed, run.sample_index]).spawn(5)[2]
    u = np.random.Generator(np.random.PCG64(child)).random(9)
    expected = -0.2 + 0.4 * u
    assert np.array_equal(np.array(run.setup["simulation"]["initial"]["position_error"]), expected)
    g = run_generators(spec.seed, run.sample_index)["initial"]
    assert np.array_equal(g.random(9), u)
    # Paired: the same sample index sees the same plant in every cell (common random numbers).
    row = tables[0].to_pylist()
    assert row[1]["position_error_3"] == row[1 + 3 * spec.samples]["position_error_3"]
    assert row[1]["position_error_3"] != row[2]["position_error_3"]
    # The setup values of a run are the columns (case settings kept, sampled values recorded).
    assert row[7]["label"] == "arc_limited k_xi=40.0"
    assert row[7]["controller.gains.k_xi"] == 40.0
    assert row[7]["mass_2"] == run.setup["robot"]["masses"][2]
    assert row[7]["noise_seed"] == run.setup["noise"]["seed"]


def test_unpaired_sampling_draws_per_run() -> None:
    spec, _ = load_spec(TINY)
    plan = build_plan(spec.__class__(**{**spec.__dict__, "paired": False}))
    a, b = plan.run(1), plan.run(1 + spec.samples)
    assert a.setup["robot"]["masses"] != b.setup["robot"]["masses"]


def test_killed_sweep_resumes_to_the_same_results(tmp_path: Path) -> None:
    reference = run_sweep(TINY, tmp_path / "ref", chunk_size=5, progress=False, figures=False)

    class Killed(Exception):
        pass

    written: list[tuple[int, int]] = []

    def kill_after_two(start: int, stop: int) -> None:
        written.append((start, stop))
        if len(written) == 2:
            raise Killed

    out = tmp_path / "resumed"
    with pytest.raises(Killed):
        run_sweep(
            TINY, out, chunk_size=5, progress=False, after_chunk=kill_after_two, figures=False
        )
    assert not (out / "results.parquet").exists()
    assert len(list((out / "chunks").iterdir())) == 2
    # A writer killed mid-file leaves only a hidden temporary, which the rerun removes.
    (out / "chunks" / ".tmp-999-runs-000000010-000000012.parquet").write_bytes(b"partial")
    calls: list[int] = []
    real = sweep_fakes.fake_batch

    def counting(setups: list[dict[str, object]]) -> list[dict[str, object]]:
        calls.append(len(setups))
        return real(setups)

    # Resume with another chunk size: only the missing runs are simulated.
    resumed = run_sweep(TINY, out, chunk_size=3, progress=False, batch=counting, figures=False)
    assert sum(calls) == 2
    assert resumed.runs_executed == 2
    assert resumed.runs_resumed == 10
    assert sorted(p.name for p in (out / "chunks").iterdir()) == [
        "runs-000000000-000000005.parquet",
        "runs-000000005-000000010.parquet",
        "runs-000000010-000000012.parquet",
    ]
    assert resumed.results.equals(reference.results)
    assert read_outputs(out) == read_outputs(tmp_path / "ref")
    # Rerunning a finished sweep simulates nothing and rewrites the same outputs.
    calls.clear()
    again = run_sweep(TINY, out, progress=False, batch=counting)
    assert calls == []
    assert again.runs_executed == 0
    assert read_outputs(out) == read_outputs(tmp_path / "ref")
    for name in ("success_rate", "tracking_error", "parameter_error"):
        for ext in ("png", "pdf"):
            assert (out / "figures" / f"{name}.{ext}").stat().st_size > 1000


def test_sigkilled_process_resumes_to_the_same_results(tmp_path: Path) -> None:
    reference = run_sweep(TINY, tmp_path / "ref", chunk_size=2, progress=False, figures=False)
    out = tmp_path / "killed"
    script = (
        "import sys, time, sweep_fakes, arcbiped\n"
        "sweep_fakes.install_globally()\n"
        "fast = arcbiped.run_summaries\n"
        "def slow(setups):\n"
        "    time.sleep(0.3)\n"
        "    return fast(setups)\n"
        "arcbiped.run_summaries = slow\n"
        "from arcbiped.cli import main\n"
        f"sys.exit(main(['sweep', {str(TINY)!r}, '--out', {str(out)!r}, '--chunk-size', '2',"
        " '--no-progress']))\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "tests"), *sys.path])}
    proc = subprocess.Popen([sys.executable, "-c", script], env=env, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while not list((out / "chunks").glob("runs-*.parquet")):
            assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
            assert time.monotonic() < deadline, "no chunk written within 60 s"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=60)
        if proc.stderr:
            proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    done = len(list((out / "chunks").glob("runs-*.parquet")))
    assert 1 <= done < 6
    resumed = run_sweep(TINY, out, chunk_size=2, progress=False, figures=False)
    assert resumed.runs_resumed == 2 * done
    assert resumed.results.equals(reference.results)
    assert read_outputs(out) == read_outputs(tmp_path / "ref")


def test_a_different_spec_into_a_used_directory_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_sweep(TINY, out, progress=False, figures=False)
    other = tmp_path / "other.toml"
    other.write_text(TINY.read_text().replace("seed = 7", "seed = 8"))
    before = sorted(p.name for p in out.rglob("*"))
    with pytest.raises(SweepDirectoryError, match="different sweep spec"):
        run_sweep(other, out, progress=False, figures=False)
    assert sorted(p.name for p in out.rglob("*")) == before
    # Comments and formatting are not part of the spec: the same sweep resumes.
    same = tmp_path / "same.toml"
    same.write_text("# a comment\n" + TINY.read_text())
    assert run_sweep(same, out, progress=False, figures=False).runs_executed == 0
    # A directory with other files is not taken over.
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(SweepDirectoryError, match="not empty"):
        run_sweep(TINY, foreign, progress=False, figures=False)
    assert issubclass(SweepDirectoryError, InvalidParameterError)


def test_changed_setups_are_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    run_sweep(TINY, out, progress=False, figures=False)
    original = sweep_fakes.paper_dict

    def changed(case: str) -> dict[str, object]:
        d = original(case)
        d["gait"]["step_period"] = 0.6  # type: ignore[index]
        return d

    monkeypatch.setattr(sweep_fakes, "paper_dict", changed)
    with pytest.raises(SweepDirectoryError, match=r"setups .* changed"):
        run_sweep(TINY, out, progress=False, figures=False)


def test_options_are_checked(tmp_path: Path) -> None:
    for kwargs, message in [
        ({"chunk_size": 0}, "chunk size"),
        ({"backend": "mpi"}, "backend"),
        ({"workers": 2}, "dask backend only"),
        ({"backend": "dask", "workers": 0}, "workers must be ≥ 1"),
    ]:
        with pytest.raises(InvalidParameterError, match=message):
            run_sweep(TINY, tmp_path / "x", progress=False, **kwargs)  # type: ignore[arg-type]
    assert not (tmp_path / "x").exists()


def test_cli_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert (SWEEP_BACKENDS, SWEEP_CHUNK_SIZE) == (BACKENDS, DEFAULT_CHUNK_SIZE)
    out = tmp_path / "out"
    assert main(["sweep", str(TINY), "--out", str(out), "--chunk-size", "4"]) == 0
    captured = capsys.readouterr()
    assert "12 runs (0 already on disk, 12 run now)" in captured.out
    assert "12/12" in captured.err  # the progress bar
    table = pq.read_table(out / "results.parquet")
    assert table.column("run_index").to_pylist() == list(range(12))
    assert (out / "manifest.json").exists()
    assert (out / "spec.toml").read_text() == TINY.read_text()
    # the files every command writes: its metrics (one row per cell) and its config
    assert (out / "config.toml").read_text() == TINY.read_text()
    metrics = json.loads((out / "metrics.json").read_text())
    assert (metrics["experiment"], metrics["runs"]) == ("sweep", 12)
    assert [c["cell"] for c in metrics["cells"]] == list(range(len(metrics["cells"])))
    md = (out / "metrics.md").read_text()
    assert md.startswith("# Sweep summary: ")
    assert "| cell | label |" in md
    bad = tmp_path / "bad.toml"
    bad.write_text(TINY.read_text().replace("samples = 3", "samples = -3"))
    assert main(["sweep", str(bad), "--out", str(tmp_path / "b"), "--no-progress"]) == 2
    assert "samples: must be ≥ 1" in capsys.readouterr().err


def test_dask_backend_matches_local(tmp_path: Path) -> None:
    cloudpickle = pytest.importorskip("cloudpickle")
    dd = pytest.importorskip("dask.distributed")
    cloudpickle.register_pickle_by_value(sweep_fakes)  # workers need not import the tests
    try:
        local = run_sweep(TINY, tmp_path / "local", chunk_size=2, progress=False, figures=False)
        # The runner's own LocalCluster ...
        own = run_sweep(
            TINY,
            tmp_path / "dask",
            backend="dask",
            workers=2,
            chunk_size=2,
            progress=False,
            figures=False,
            batch=sweep_fakes.fake_batch,
        )
        # ... and a scheduler address (here of a cluster the test starts).
        with dd.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster:
            remote = run_sweep(
                TINY,
                tmp_path / "remote",
                backend="dask",
                scheduler=cluster.scheduler_address,
                chunk_size=3,
                progress=False,
                figures=False,
                batch=sweep_fakes.fake_batch,
            )
    finally:
        cloudpickle.unregister_pickle_by_value(sweep_fakes)
    for result in (own, remote):
        assert result.results.sort_by("run_index").equals(local.results.sort_by("run_index"))
        assert result.results.schema.equals(local.results.schema)
        assert read_outputs(result.out) == read_outputs(local.out)


def test_real_simulation_small_sweep(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """4 runs of 1 step through the real ``run_summaries`` (skipped until it is built)."""
    monkeypatch.undo()  # the real arcbiped.config and run_summaries
    if not hasattr(arcbiped, "run_summaries"):
        pytest.skip("arcbiped.run_summaries is not in this build yet")
    pytest.importorskip("arcbiped.config")
    spec = tmp_path / "real.toml"
    spec.write_text(
        "cases = ['arc', 'computed_torque']\n"
        "[sweep]\nname = 'real'\nseed = 3\nsamples = 2\n"
        "[set]\n'simulation.steps' = 1\n"
        "[sample.initial]\nposition_error = [0.0, 0.05]\nvelocity_error = [0.0, 0.1]\n"
    )
    result = run_sweep(spec, tmp_path / "out", chunk_size=3, progress=False, figures=False)
    assert result.results.num_rows == 4
    outcomes = result.results.column("outcome").to_pylist()
    assert all(isinstance(o, str) for o in outcomes)
    again = run_sweep(spec, tmp_path / "again", chunk_size=1, progress=False, figures=False)
    assert again.results.equals(result.results)
