"""Per-call cost of arcbiped's Python API against Pinocchio's, side by side in one run.

Both libraries evaluate the same robot (Pinocchio loads ``Biped.to_urdf()``) at the same
state; each pair is timed alternately over several rounds and the median per-call time of each
is reported with the ratio arcbiped / Pinocchio (< 1: arcbiped is faster). Also reports the
batched 9×3 regressor per state. Run from the repository root::

    python -m bench.python_vs_pinocchio [--rounds 5] [--repeats 20000]

Results are printed, not stored in the repository; the machine is shared, so only medians and
ratios mean anything.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin
from bench.pinocchio_anchor import time_call

import arcbiped

Pair = tuple[str, Callable[[], object], str, Callable[[], object]]


def pairs(biped: arcbiped.Biped, seed: int) -> list[Pair]:
    """(arcbiped name, call, Pinocchio name, call) for each comparable operation."""
    model = pin.buildModelFromXML(biped.to_urdf())
    data = model.createData()
    rng = np.random.default_rng(seed)
    q, v, a, qdr = (rng.uniform(-1.0, 1.0, 9) for _ in range(4))
    regressor = "computeJointTorqueRegressor"
    return [
        ("inverse_dynamics", lambda: biped.inverse_dynamics(q, v, a), "rnea",
         lambda: pin.rnea(model, data, q, v, a)),
        ("mass_matrix", lambda: biped.mass_matrix(q), "crba", lambda: pin.crba(model, data, q)),
        ("coriolis_matrix", lambda: biped.coriolis_matrix(q, v), "computeCoriolisMatrix",
         lambda: pin.computeCoriolisMatrix(model, data, q, v)),
        ("regressor (9x3, Slotine-Li)", lambda: biped.regressor(q, v, qdr, a), regressor,
         lambda: pin.computeJointTorqueRegressor(model, data, q, v, a)),
        ("full_regressor (9x90)", lambda: biped.full_regressor(q, v, qdr, a), regressor,
         lambda: pin.computeJointTorqueRegressor(model, data, q, v, a)),
        ("forward_dynamics", lambda: biped.forward_dynamics(q, v, a), "aba",
         lambda: pin.aba(model, data, q, v, a)),
    ]  # fmt: skip


def batched_regressor_ns(biped: arcbiped.Biped, rows: int, rounds: int) -> float:
    """Median over rounds of the per-state time of ``regressor_batch`` on ``rows`` states."""
    rng = np.random.default_rng(1)
    qs, qds, qdrs, qddrs = (rng.uniform(-1.0, 1.0, (rows, 9)) for _ in range(4))
    biped.regressor_batch(qs, qds, qdrs, qddrs)
    samples = []
    for _ in range(rounds):
        start = time.perf_counter_ns()
        biped.regressor_batch(qs, qds, qdrs, qddrs)
        samples.append((time.perf_counter_ns() - start) / rows)
    return statistics.median(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=20_000)
    args = parser.parse_args()
    biped = arcbiped.Biped()
    print(f"arcbiped {arcbiped.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}")
    print(f"median per-call wall time over {args.rounds} alternating rounds\n")
    print("| arcbiped call | ns | Pinocchio call | ns | ratio |")
    print("|---|---:|---|---:|---:|")
    for ours, our_fn, theirs, their_fn in pairs(biped, seed=0):
        our_ns, their_ns = [], []
        for _ in range(args.rounds):
            our_ns.append(time_call(ours, our_fn, repeats=args.repeats).median_ns)
            their_ns.append(time_call(theirs, their_fn, repeats=args.repeats).median_ns)
        a, b = statistics.median(our_ns), statistics.median(their_ns)
        print(f"| {ours} | {a:.0f} | {theirs} | {b:.0f} | {a / b:.2f} |")
    per_state = batched_regressor_ns(biped, rows=20_000, rounds=args.rounds)
    print(f"\nregressor_batch (9x3), 20000 states: {per_state:.0f} ns per state")


if __name__ == "__main__":
    main()
