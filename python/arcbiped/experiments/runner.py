"""Running simulations from experiments with a progress indication on stderr.

:func:`simulate` releases the GIL, so runs in worker threads execute in parallel in Rust while
the main thread drives a tqdm bar: a count of finished runs for a batch, elapsed seconds for a
single long run. The bars show only on a terminal. On an interrupt (Ctrl-C) the runs not yet
started are cancelled and the ``KeyboardInterrupt`` propagates at once; runs in flight stop
when the native core notices the interrupt.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from concurrent.futures import TimeoutError as FutureTimeout

from tqdm import tqdm

from arcbiped.config import SimulationSetup
from arcbiped.simulation import Plant, SimulationResult, simulate

__all__ = ["run_all", "run_one"]


def run_one(
    setup: SimulationSetup, label: str, plant: Plant = "biped-dyn", rapier_dt: float = 1e-5
) -> SimulationResult:
    """One run in a worker thread, with an elapsed-time bar for runs longer than a second."""
    pool = ThreadPoolExecutor(max_workers=1)
    try:
        future = pool.submit(simulate, setup, plant=plant, rapier_dt=rapier_dt)
        start = time.perf_counter()
        try:
            return future.result(timeout=1.0)
        except FutureTimeout:
            pass
        with tqdm(desc=label, unit="s", file=sys.stderr, leave=False, disable=None) as bar:
            while not future.done():
                time.sleep(0.1)
                bar.update(round(time.perf_counter() - start, 1) - bar.n)
        return future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def run_all(
    setups: Sequence[SimulationSetup],
    label: str,
    plant: Plant = "biped-dyn",
    rapier_dt: float = 1e-5,
) -> list[SimulationResult]:
    """Runs every setup (in parallel threads, one per core) with a bar counting finished
    runs; results in input order."""
    workers = max(1, min(len(setups), os.cpu_count() or 1))
    results: list[SimulationResult | None] = [None] * len(setups)
    pool = ThreadPoolExecutor(max_workers=workers)
    bar = tqdm(
        total=len(setups), desc=label, unit="run", file=sys.stderr, leave=False, disable=None
    )
    try:
        futures = {
            pool.submit(simulate, s, plant=plant, rapier_dt=rapier_dt): i
            for i, s in enumerate(setups)
        }
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            bar.update(1)
    finally:
        bar.close()
        pool.shutdown(wait=False, cancel_futures=True)
    return [r for r in results if r is not None]
