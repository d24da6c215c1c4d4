"""Running simulations from experiments with a progress indication on stderr.

Every native call is made from the calling (main) thread: :func:`simulate` and
:func:`simulate_many` release the GIL and run in Rust (a batch in parallel, one rayon thread per
core), and a native call made from the main thread is the one Ctrl-C can interrupt (the native
core polls the signal handlers while it works, and the ``KeyboardInterrupt`` then propagates
to the command line). A daemon thread meanwhile ticks a bar of elapsed seconds, shown only on
a terminal and only for calls longer than a second.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from tqdm import tqdm

from arcbiped.config import SimulationSetup
from arcbiped.simulation import Plant, SimulationResult, simulate, simulate_many

__all__ = ["run_all", "run_one"]


@contextmanager
def _elapsed(label: str) -> Iterator[None]:
    """An elapsed-seconds bar, ticked by a daemon thread while the block runs."""
    done = threading.Event()
    bar = tqdm(desc=label, unit="s", file=sys.stderr, leave=False, disable=None, delay=1.0)
    start = time.perf_counter()

    def tick() -> None:
        while not done.wait(0.1):
            bar.update(round(time.perf_counter() - start, 1) - bar.n)

    ticker = threading.Thread(target=tick, name="arcbiped-progress", daemon=True)
    ticker.start()
    try:
        yield
    finally:
        done.set()
        ticker.join()
        bar.close()


def run_one(
    setup: SimulationSetup, label: str, plant: Plant = "biped-dyn", rapier_dt: float = 1e-5
) -> SimulationResult:
    """One run, with an elapsed-time bar for runs longer than a second."""
    with _elapsed(label):
        return simulate(setup, plant=plant, rapier_dt=rapier_dt)


def run_all(
    setups: Sequence[SimulationSetup],
    label: str,
    plant: Plant = "biped-dyn",
    rapier_dt: float = 1e-5,
) -> list[SimulationResult]:
    """Runs every setup, results in input order: on biped-dyn in parallel (one native batch,
    :func:`simulate_many`), on rapier one after the other."""
    with _elapsed(f"{label} ({len(setups)} runs)"):
        if plant == "biped-dyn":
            return simulate_many(setups)
        return [simulate(s, plant=plant, rapier_dt=rapier_dt) for s in setups]
