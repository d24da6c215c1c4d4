"""Every run can be stopped and every run ends (issue "No input makes it hang, abort or lie").

SIGINT (sent by a timer thread to this process, as Ctrl-C would) during a native run raises
``KeyboardInterrupt`` within a second, for a single very long walk, a batch of 100 runs and a
sweep (whose finished chunks stay on disk and resume); a run that would crawl ends as the
structured outcome ``budget_exceeded`` instead.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

import arcbiped
from arcbiped import _native
from arcbiped.sweep import run_sweep

#: Ctrl-C must return control within this time (the issue's requirement; the native side
#: polls the signal handlers every 50 ms and stops each run at its next rhs evaluation).
INTERRUPT_LAG_LIMIT_S = 1.0
#: When the timer sends SIGINT after the call started.
SIGINT_DELAY_S = 0.5


def long_walk() -> dict[str, Any]:
    """A 10 000-step ARC walk: hours of native work."""
    return {"simulation": {"steps": 10_000, "record_period": 0.01}}


@pytest.fixture
def sigint_later() -> Iterator[Callable[[], float]]:
    """Starts a timer that sends SIGINT to this process; returns a function giving the
    monotonic time at which the signal was sent."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    sent: list[float] = []

    def fire() -> None:
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(SIGINT_DELAY_S, fire)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer.start()
    try:
        yield lambda: sent[0]
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


def lag_after_interrupt(run: Callable[[], object], sent_at: Callable[[], float]) -> float:
    with pytest.raises(KeyboardInterrupt):
        run()
    lag = time.monotonic() - sent_at()
    print(f"control returned {lag * 1e3:.0f} ms after SIGINT")
    return lag


def test_sigint_stops_a_very_long_walk(sigint_later: Callable[[], float]) -> None:
    lag = lag_after_interrupt(lambda: _native.simulate(long_walk()), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_sigint_stops_a_batch_of_100_runs(sigint_later: Callable[[], float]) -> None:
    setups = [{"simulation": {"steps": 20}} for _ in range(100)]
    lag = lag_after_interrupt(lambda: _native.run_summaries(setups), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_sigint_stops_simulate_batch(sigint_later: Callable[[], float]) -> None:
    lag = lag_after_interrupt(lambda: _native.simulate_batch([long_walk()] * 4), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_a_run_after_an_interrupt_is_not_cancelled() -> None:
    # the cancellation reaches the runs in flight only: the next call runs normally
    r = _native.simulate({"controller": {"case": "computed_torque"}, "simulation": {"steps": 1}})
    assert r["outcome"]["kind"] == "completed"


SWEEP_SPEC = """
[sweep]
name = "interrupted"
seed = 1
samples = 4
[set]
"simulation.steps" = {steps}
[[cases]]
case = "computed_torque"
[sample.initial]
position_error = [0.0, 0.05]
"""


def test_sigint_during_a_sweep_keeps_the_finished_chunks(
    tmp_path: Path, sigint_later: Callable[[], float]
) -> None:
    spec = tmp_path / "spec.toml"
    spec.write_text(SWEEP_SPEC.format(steps=1))
    out = tmp_path / "out"
    finished: list[tuple[int, int]] = []
    slow = {"first": True}

    def batch(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
        # the first chunk is a quick real run, every later one a long walk
        if slow["first"]:
            slow["first"] = False
            return list(_native.run_summaries(setups))
        return list(_native.run_summaries([long_walk() for _ in setups]))

    def run() -> None:
        run_sweep(
            spec,
            out,
            chunk_size=1,
            batch=batch,
            progress=False,
            figures=False,
            after_chunk=lambda a, b: finished.append((a, b)),
        )

    lag = lag_after_interrupt(run, sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S
    assert finished == [(0, 1)]
    chunks = sorted(p.name for p in (out / "chunks").iterdir())
    assert chunks == ["runs-000000000-000000001.parquet"]  # no temporary, no partial chunk
    resumed = run_sweep(spec, out, chunk_size=1, progress=False, figures=False)
    assert (resumed.runs_resumed, resumed.runs_executed) == (1, 3)


def test_a_crawling_run_is_a_budget_exceeded_row_in_a_batch() -> None:
    crawling = {
        "simulation": {
            "steps": 1,
            "initial": {"position_error": 3.0},
            "limits": {"min_hip_height": -1.0},
            "budget": {"rhs_evals_per_step": 20_000},
        }
    }
    normal = {"controller": {"case": "computed_torque"}, "simulation": {"steps": 1}}
    rows = _native.run_summaries([crawling, normal])
    assert [r["outcome"] for r in rows] == ["budget_exceeded", "completed"]
    assert "budget" in rows[0]["message"]
    assert rows[0]["rhs_evals"] > 20_000 - 1
    result = arcbiped.simulate(arcbiped.SimulationSetup.from_dict(crawling))
    assert result.outcome.kind == "budget_exceeded"
    assert result.outcome.step == 1


def test_the_new_outcome_kinds_are_listed() -> None:
    kinds = set(arcbiped.OUTCOME_KINDS)
    assert {"budget_exceeded", "step_size_underflow", "cancelled"} <= kinds
