"""Native objects shared by threads: concurrent calls (single and batched, overlapping while
the batched ones release the GIL) give exactly the serial results."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import arcbiped
from arcbiped import _native

THREADS = 4
CALLS_PER_THREAD = 40


def test_one_biped_shared_by_threads_gives_the_serial_results() -> None:
    biped = arcbiped.Biped()
    rng = np.random.default_rng(7)
    qs = rng.normal(size=(64, 9))
    qds = rng.normal(size=(64, 9))
    serial_batch = biped.mass_matrix_batch(qs)
    serial = [biped.coriolis_matrix(q, qd) for q, qd in zip(qs, qds, strict=True)]

    def work(k: int) -> bool:
        ok = True
        for i in range(CALLS_PER_THREAD):
            j = (k * CALLS_PER_THREAD + i) % len(qs)
            if (k + i) % 2:
                ok &= bool(np.array_equal(biped.mass_matrix_batch(qs), serial_batch))
            else:
                ok &= bool(np.array_equal(biped.coriolis_matrix(qs[j], qds[j]), serial[j]))
        return ok

    with ThreadPoolExecutor(THREADS) as pool:
        assert all(pool.map(work, range(THREADS * 2)))


def test_simulations_from_threads_give_the_serial_results() -> None:
    setup = {"controller": {"case": "computed_torque"}, "simulation": {"steps": 1}}
    serial = _native.simulate(setup)["t"]
    with ThreadPoolExecutor(THREADS) as pool:
        results = list(pool.map(lambda _: _native.simulate(setup)["t"], range(THREADS)))
    assert all(np.array_equal(r, serial) for r in results)
