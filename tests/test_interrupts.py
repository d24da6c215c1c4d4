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


def sigint_after(delay: float) -> tuple[threading.Timer, list[float]]:
    """A started timer that sends SIGINT to this process after ``delay`` seconds, and the list
    that receives the monotonic time it was sent."""
    sent: list[float] = []

    def fire() -> None:
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, fire)
    timer.start()
    return timer, sent


@pytest.fixture
def python_sigint_handler() -> Iterator[None]:
    """Python's own SIGINT handler (raising KeyboardInterrupt) for the test."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@pytest.fixture
def sigint_later(python_sigint_handler: None) -> Iterator[Callable[[], float]]:
    """SIGINT sent SIGINT_DELAY_S after the test starts; returns a function giving the
    monotonic time at which it was sent."""
    timer, sent = sigint_after(SIGINT_DELAY_S)
    try:
        yield lambda: sent[0]
    finally:
        timer.cancel()


def lag_after_interrupt(run: Callable[[], object], sent_at: Callable[[], float]) -> float:
    with pytest.raises(KeyboardInterrupt):
        run()
    lag = time.monotonic() - sent_at()
    print(f"control returned {lag * 1e3:.0f} ms after SIGINT")
    return lag


def test_sigint_stops_a_very_long_walk(sigint_later: Callable[[], float]) -> None:
    lag = lag_after_interrupt(lambda: _native.simulate(long_walk()), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_sigint_stops_a_walk_on_the_rapier_plant(sigint_later: Callable[[], float]) -> None:
    walk = {"simulation": {"steps": 1_000, "record_period": 0.01}}
    lag = lag_after_interrupt(lambda: _native.simulate_rapier(walk, 1e-5), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_the_rapier_plant_keeps_the_step_budget() -> None:
    setup = {"simulation": {"steps": 1, "budget": {"steps_per_step": 100}}}
    outcome = _native.simulate_rapier(setup, 1e-5)["outcome"]
    assert outcome["kind"] == "budget_exceeded"
    assert "steps_per_step = 100" in outcome["message"]


def test_sigint_stops_a_batch_of_100_runs(sigint_later: Callable[[], float]) -> None:
    setups = [{"simulation": {"steps": 20}} for _ in range(100)]
    lag = lag_after_interrupt(lambda: _native.run_summaries(setups), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_sigint_stops_simulate_batch(sigint_later: Callable[[], float]) -> None:
    lag = lag_after_interrupt(lambda: _native.simulate_batch([long_walk()] * 4), sigint_later)
    assert lag < INTERRUPT_LAG_LIMIT_S


def test_a_run_after_an_interrupt_is_not_cancelled() -> None:
    # the cancellation reaches the runs in flight only: the next call runs normally
    r = _native.simulate({"simulation": {"steps": 1}})
    assert r["outcome"]["kind"] == "completed"


SWEEP_SPEC = """
[sweep]
name = "interrupted"
seed = 1
samples = 4
[set]
"simulation.steps" = 1
[[cases]]
case = "arc"
[sample.initial]
position_error = [0.0, 0.05]
velocity_error = [0.0, 0.1]
"""


def test_sigint_during_a_sweep_keeps_the_finished_chunks(
    tmp_path: Path, python_sigint_handler: None
) -> None:
    spec = tmp_path / "spec.toml"
    spec.write_text(SWEEP_SPEC)
    out = tmp_path / "out"
    finished: list[tuple[int, int]] = []
    timers: list[list[float]] = []  # the send time of the one SIGINT, once sent

    def batch(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
        # the first chunk is a quick real run; the second a long walk, interrupted
        if not finished:
            return list(_native.run_summaries(setups))
        timer, sent = sigint_after(SIGINT_DELAY_S)
        timers.append(sent)
        try:
            return list(_native.run_summaries([long_walk() for _ in setups]))
        finally:
            timer.cancel()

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

    lag = lag_after_interrupt(run, lambda: timers[0][0])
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
            "integrator": {"method": "dopri5", "rtol": 1e-8, "atol": 1e-10},
            "initial": {"position_error": 3.0},
            "limits": {"min_hip_height": -1.0},
            "budget": {"rhs_evals_per_step": 20_000},
        }
    }
    normal = {"simulation": {"steps": 1}}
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
