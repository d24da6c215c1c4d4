"""Timing helpers and the Pinocchio side of the per-call cost comparison.

Every timing is the median over many repeats of a single call, measured with
``time.perf_counter_ns`` after a warm-up, so it includes the Python → C++ (or Rust) call and
the numpy conversions: the cost a Python user pays per call. Run from the repository root::

    python -m bench.pinocchio_anchor            # 9-DOF chain from tests/urdf_models.py

Results are printed, not stored in the repository.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class Timing:
    """Per-call wall time of one function, in nanoseconds."""

    name: str
    median_ns: float
    p10_ns: float
    p90_ns: float
    repeats: int

    def row(self) -> str:
        return (
            f"{self.name:<34} {self.median_ns:>10.0f} ns  "
            f"(p10 {self.p10_ns:.0f}, p90 {self.p90_ns:.0f}, n={self.repeats})"
        )


def time_call(
    name: str,
    fn: Callable[[], object],
    *,
    repeats: int = 20_000,
    warmup: int = 2_000,
    inner: int = 10,
) -> Timing:
    """Median per-call time of ``fn()``: ``repeats`` samples, each the mean of ``inner``
    back-to-back calls (to stay well above the clock's resolution), after ``warmup`` calls."""
    for _ in range(warmup):
        fn()
    samples = []
    clock = time.perf_counter_ns
    for _ in range(repeats):
        start = clock()
        for _ in range(inner):
            fn()
        samples.append((clock() - start) / inner)
    deciles = statistics.quantiles(samples, n=10)
    return Timing(name, statistics.median(samples), deciles[0], deciles[-1], repeats)


def pinocchio_suite(urdf: str, *, seed: int = 0, repeats: int = 20_000) -> list[Timing]:
    """Times ``pin.rnea``, ``pin.crba``, ``pin.computeCoriolisMatrix`` and
    ``pin.computeJointTorqueRegressor`` on the fixed-base model of ``urdf`` at a random state."""
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    rng = np.random.default_rng(seed)
    q, v, a = (rng.uniform(-1.0, 1.0, model.nv) for _ in range(3))
    nv = model.nv
    return [
        time_call(f"pin.rnea ({nv} DOF)", lambda: pin.rnea(model, data, q, v, a), repeats=repeats),
        time_call(f"pin.crba ({nv} DOF)", lambda: pin.crba(model, data, q), repeats=repeats),
        time_call(
            f"pin.computeCoriolisMatrix ({nv} DOF)",
            lambda: pin.computeCoriolisMatrix(model, data, q, v),
            repeats=repeats,
        ),
        time_call(
            f"pin.computeJointTorqueRegressor ({nv})",
            lambda: pin.computeJointTorqueRegressor(model, data, q, v, a),
            repeats=repeats,
        ),
    ]


def main() -> None:
    from tests.urdf_models import chain_urdf

    from arcbiped import _native

    urdf = chain_urdf(9, massless=(0, 1, 4))
    q = np.linspace(-0.5, 0.5, 9)
    q_list = q.tolist()
    rows = [
        time_call("python no-op lambda", lambda: None),
        time_call("_native.check_vector (ndarray f64)", lambda: _native.check_vector("q", q, 9)),
        time_call("_native.check_vector (list)", lambda: _native.check_vector("q", q_list, 9)),
        time_call("np.asarray(q, dtype=float64)", lambda: np.asarray(q, dtype=np.float64)),
        *pinocchio_suite(urdf),
    ]
    for row in rows:
        print(row.row())


if __name__ == "__main__":
    main()
