"""Per-call cost of ``arcbiped.Robot`` (URDF import) against Pinocchio on URDFs from
example-robot-data, side by side in one run: RNEA and the regressor on UR5, a double pendulum
(continuous joints) and ANYmal C (floating base), plus the per-state cost of the batched forms.

Pinocchio evaluates the same URDF. For the floating base it is timed twice: in arcbiped's own
coordinates (the URDF with six single-DOF root joints, as the oracle tests use) and with its
native free-flyer joint. arcbiped's regressor is the Slotine–Li Y(q, q̇, q̇_r, q̈_r) with the ten
parameters of every body's link (Y β + f0 = M q̈_r + C q̇_r + G); Pinocchio has no Slotine–Li
regressor, its ``computeJointTorqueRegressor`` (τ = Y π at q̈) is the nearest call. Each pair is
timed alternately over several rounds; medians and the ratio arcbiped / Pinocchio (< 1:
arcbiped is faster) are printed. Run from the repository root::

    python -m bench.urdf_vs_pinocchio [--rounds 5] [--repeats 5000] [--rows 100]

Results are printed, not stored; the machine may be shared, so only medians and ratios mean
anything.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pinocchio as pin
from bench.pinocchio_anchor import time_call

import arcbiped

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from urdf_robots import PinRobot, urdf_path, with_floating_chain

ROBOTS = {
    "UR5": ("ur_description/urdf/ur5_robot.urdf", "fixed"),
    "double pendulum": (
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        "fixed",
    ),
    "ANYmal C": ("anymal_c_simple_description/urdf/anymal.urdf", "floating"),
}

Pair = tuple[str, Callable[[], object], str, Callable[[], object]]


def body_links(ref: PinRobot, arc: arcbiped.Robot) -> list[str]:
    """The link that each moving joint carries (its body frame), where arcbiped has it."""
    names = []
    for jid in ref.joint_ids:
        for frame in ref.model.frames:
            if (
                frame.parentJoint == jid
                and frame.type == pin.FrameType.BODY
                and frame.placement.isIdentity()
                and frame.name in arc.frame_names
            ):
                names.append(frame.name)
                break
    return names


def pairs(label: str, seed: int) -> list[Pair]:
    relative, base = ROBOTS[label]
    path = urdf_path(relative)
    arc = arcbiped.Robot.from_urdf(str(path), base=base)
    xml = path.read_text()
    ref = PinRobot(with_floating_chain(xml) if base == "floating" else xml, arc.joint_names)
    arc = arc.with_uncertain([("link", name) for name in body_links(ref, arc)])
    rng = np.random.default_rng(seed)
    q, v, a, vr = (rng.uniform(-1.0, 1.0, arc.ndof) for _ in range(4))
    model, data = ref.model, ref.data
    pq, pv, pa = ref.q(q), ref.v(v), ref.v(a)
    out: list[Pair] = [
        (f"inverse_dynamics (n={arc.ndof})", lambda: arc.inverse_dynamics(q, v, a), "rnea",
         lambda: pin.rnea(model, data, pq, pv, pa)),
        (f"regressor ({arc.ndof}x{arc.nparams}, Slotine-Li)", lambda: arc.regressor(q, v, vr, a),
         f"computeJointTorqueRegressor ({model.nv}x{10 * (model.njoints - 1)})",
         lambda: pin.computeJointTorqueRegressor(model, data, pq, pv, pa)),
    ]  # fmt: skip
    if base == "floating":
        ff = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        ff_data = ff.createData()
        fq, fv, fa = (
            pin.randomConfiguration(ff),
            rng.uniform(-1, 1, ff.nv),
            rng.uniform(-1, 1, ff.nv),
        )
        out += [
            ("inverse_dynamics", lambda: arc.inverse_dynamics(q, v, a), "rnea (free-flyer)",
             lambda: pin.rnea(ff, ff_data, fq, fv, fa)),
            ("regressor (Slotine-Li)", lambda: arc.regressor(q, v, vr, a),
             "computeJointTorqueRegressor (free-flyer)",
             lambda: pin.computeJointTorqueRegressor(ff, ff_data, fq, fv, fa)),
        ]  # fmt: skip
    return out


def batch_ns(fn: Callable[[], object], rows: int, rounds: int) -> float:
    """Median over ``rounds`` samples of the per-state time of one batched call on ``rows``
    states (short batches, so that a shared machine's preemption hits few samples)."""
    fn()
    samples = []
    for _ in range(rounds):
        start = time.perf_counter_ns()
        fn()
        samples.append((time.perf_counter_ns() - start) / rows)
    return statistics.median(samples)


def batches(label: str, rows: int, rounds: int) -> tuple[float, float, int]:
    """Per-state ns of ``inverse_dynamics_batch`` and ``regressor_batch`` (the same body links
    as the single-call table), and p."""
    relative, base = ROBOTS[label]
    path = urdf_path(relative)
    arc = arcbiped.Robot.from_urdf(str(path), base=base)
    xml = path.read_text()
    ref = PinRobot(with_floating_chain(xml) if base == "floating" else xml, arc.joint_names)
    arc = arc.with_uncertain([("link", name) for name in body_links(ref, arc)])
    rng = np.random.default_rng(1)
    qs, qds, qdrs, qddrs = (rng.uniform(-1.0, 1.0, (rows, arc.ndof)) for _ in range(4))
    rnea = batch_ns(lambda: arc.inverse_dynamics_batch(qs, qds, qddrs), rows, rounds)
    reg = batch_ns(lambda: arc.regressor_batch(qs, qds, qdrs, qddrs), rows, rounds)
    return rnea, reg, arc.nparams


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=5_000)
    parser.add_argument("--rows", type=int, default=100)
    args = parser.parse_args()
    print(f"arcbiped {arcbiped.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}")
    print(f"median per-call wall time over {args.rounds} alternating rounds\n")
    print("| robot | arcbiped call | ns | Pinocchio call | ns | ratio |")
    print("|---|---|---:|---|---:|---:|")
    for label in ROBOTS:
        for ours, our_fn, theirs, their_fn in pairs(label, seed=0):
            our_ns, their_ns = [], []
            for _ in range(args.rounds):
                our_ns.append(time_call(ours, our_fn, repeats=args.repeats).median_ns)
                their_ns.append(time_call(theirs, their_fn, repeats=args.repeats).median_ns)
            a, b = statistics.median(our_ns), statistics.median(their_ns)
            print(f"| {label} | {ours} | {a:.0f} | {theirs} | {b:.0f} | {a / b:.2f} |")
    print(f"\nbatched forms, {args.rows} states per call, median ns per state (GIL released):")
    for label in ROBOTS:
        rnea, reg, p = batches(label, args.rows, 20 * args.rounds)
        print(f"  {label}: inverse_dynamics_batch {rnea:.0f}, regressor_batch (p={p}) {reg:.0f}")


if __name__ == "__main__":
    main()
