#!/usr/bin/env python3
"""arc-core vs native (C++) Pinocchio on URDF robots, side by side in one run.

The robots of ``bench/urdf_vs_pinocchio.py`` (from example-robot-data): UR5, the double pendulum
(continuous joints), ANYmal C in arcbiped's floating-base coordinates (six single-DOF root
joints; Pinocchio gets the same URDF with that chain, ``tests/urdf_robots.py``) and ANYmal C
with Pinocchio's own free-flyer root. The arc-core side is ``cargo run --release -p arc-core
--example urdf_timings URDF BASE`` (``crates/arc-core/examples/urdf_timings.rs``), the Pinocchio
side ``bench/native/pinocchio_timings.cpp`` (built by ``bench/native/build.sh``, cached under
``$CARGO_TARGET_DIR/pinocchio-native``) given arcbiped's joint order, so both time the same 256
states (Pinocchio's continuous joints get (cos θ, sin θ); with the free-flyer, q gets the same
position and orientation and v, a the same six numbers). Before timing, τ of state 0 from both
tools is compared (not for the free-flyer, whose velocities mean something else).

Rows: RNEA against ``rnea``; arcbiped's Slotine–Li regressor Y(q, q̇, q̇_r, q̈_r) for the ten
parameters of every body's own link (Pinocchio's ``computeJointTorqueRegressor`` columns; Y β +
f0 = M q̈_r + C q̇_r + G) and the full one (every body's ten parameters, n × 10·nbodies) against
``computeJointTorqueRegressor`` (τ = Y π at q̈: no q̇_r); the full symmetric mass matrix against
``crba`` plus symmetrisation; forward dynamics against ``aba``.

Wall clock: both tools in alternating rounds, the median over rounds of each tool's ns per call
(itself the median over batches). ``--callgrind``: each tool once under ``valgrind
--tool=callgrind`` with collection toggled on inside the timed ``op_*`` functions only (setup,
parsing and the timing loop are not collected); instructions per call = the inclusive count of
``op_<name>`` / its calls. Usage::

    python bench/urdf_native.py [--rounds 5] [--batches 31] [--calls 512] [--callgrind]
                                [--no-timings] [--json FILE]

Needs the venv of the tests (pin, example-robot-data) and, for the C++ build, cmeel-eigen and
cmeel-urdfdom-headers (bench/native/README.md).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import cast

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
from compare_native import (  # noqa: E402
    BenchError,
    build_native,
    callgrind_run_toggled,
    cargo_example,
    parse_callgrind,
    run,
    target_dir,
)
from urdf_robots import urdf_path, with_floating_chain  # noqa: E402


@dataclass(frozen=True)
class UrdfRobot:
    """One robot of the comparison and how each side loads it."""

    label: str
    relative: str  # in example-robot-data's robots/
    base: str  # arcbiped's base: "fixed" or "floating"
    free_flyer: bool = False  # Pinocchio's free-flyer root instead of the six-joint chain


ANYMAL = "anymal_c_simple_description/urdf/anymal.urdf"
ROBOTS: tuple[UrdfRobot, ...] = (
    UrdfRobot("UR5", "ur_description/urdf/ur5_robot.urdf", "fixed"),
    UrdfRobot(
        "double pendulum",
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        "fixed",
    ),
    UrdfRobot("ANYmal C", ANYMAL, "floating"),
    UrdfRobot("ANYmal C (free-flyer)", ANYMAL, "floating", free_flyer=True),
)


@dataclass(frozen=True)
class Pair:
    """A table row: an arc-core operation against a Pinocchio one, with its target ratio."""

    label: str
    rust: str
    pin: str
    target: float | None = None


PAIRS: tuple[Pair, ...] = (
    Pair("RNEA vs rnea", "rnea", "rnea", 1.0),
    Pair(
        "regressor (Slotine–Li, body links) vs computeJointTorqueRegressor",
        "regressor",
        "joint_torque_regressor",
        1.0,
    ),
    Pair(
        "full regressor (every body) vs computeJointTorqueRegressor",
        "regressor_full",
        "joint_torque_regressor",
    ),
    Pair("mass matrix vs crba + symmetrise", "mass_matrix", "mass_matrix"),
    Pair("forward dynamics vs aba", "forward_dynamics", "forward_dynamics"),
)
RUST_OPS = ",".join(dict.fromkeys(p.rust for p in PAIRS))
PIN_OPS = ",".join(dict.fromkeys(p.pin for p in PAIRS))
RUST_FUNCTION = re.compile(r"^urdf_timings::op_(\w+)$")
PIN_FUNCTION = re.compile(r"^\(anonymous namespace\)::op_(\w+)\(")


@dataclass
class Prepared:
    """A robot ready to run: each tool's command line (without the counts)."""

    robot: UrdfRobot
    rust: list[str]
    pin: list[str]
    sizes: str


def tool_json(output: str, what: str) -> dict[str, object]:
    try:
        return cast(dict[str, object], json.loads(output))
    except json.JSONDecodeError as exc:
        raise BenchError(f"{what}: not JSON ({exc}):\n{output[:2000]}") from exc


def prepare(robot: UrdfRobot, rust_bin: Path, pin_bin: Path, work: Path) -> Prepared:
    """Both command lines, after checking that both tools see the same states (τ of state 0)."""
    path = urdf_path(robot.relative)
    rust = [str(rust_bin), str(path), robot.base]
    described = tool_json(run([*rust, "1", "1", "--ops", "rnea"], "arc-core"), robot.label)
    model = cast(dict[str, object], described["model"])
    joints = cast(list[str], model["joints"])
    if robot.free_flyer:
        pin_urdf = path
        extra = ["--free-flyer"]
    elif robot.base == "floating":
        pin_urdf = work / (path.stem + "_floating_chain.urdf")
        pin_urdf.write_text(with_floating_chain(path.read_text()), encoding="utf-8")
        extra = []
    else:
        pin_urdf, extra = path, []
    pin = [str(pin_bin), str(pin_urdf)]
    pin_tail = ["--joints", ",".join(joints), *extra]
    checked = tool_json(run([*pin, "1", "1", *pin_tail, "--ops", "rnea"], "Pinocchio"), robot.label)
    pin_model = cast(dict[str, object], checked["model"])
    if not robot.free_flyer:
        ours = cast(list[float], model["rnea_state0"])
        theirs = cast(list[float], pin_model["rnea_state0"])
        scale = max(1.0, *(abs(t) for t in theirs))
        worst = max(abs(a - b) for a, b in zip(ours, theirs, strict=True))
        if not math.isfinite(worst) or worst > 1e-9 * scale:
            raise BenchError(
                f"{robot.label}: τ(state 0) differs between the tools by {worst:.3g} "
                f"(arc-core {ours}, Pinocchio {theirs}): not the same states or model"
            )
    sizes = (
        f"n = {model['ndof']}, arc-core bodies {model['nbodies']}, p = {model['nparams']}; "
        f"Pinocchio nq = {pin_model['nq']}, nv = {pin_model['nv']}"
    )
    return Prepared(robot, [*rust, "--ops", RUST_OPS], [*pin, *pin_tail, "--ops", PIN_OPS], sizes)


def with_counts(cmd: list[str], counts: Sequence[str]) -> list[str]:
    """`cmd` with BATCHES CALLS after the URDF arguments (tool, URDF[, BASE])."""
    head = 3 if cmd[0].endswith("urdf_timings") else 2
    return [*cmd[:head], *counts, *cmd[head:]]


def timings(output: str, what: str) -> dict[str, float]:
    values = cast(dict[str, float], tool_json(output, what)["timings"])
    return {k: float(v) for k, v in values.items()}


def wall(prep: Prepared, counts: Sequence[str], rounds: int) -> tuple[dict[str, float], ...]:
    """Median ns per call over alternating rounds: (arc-core, Pinocchio)."""
    ours: list[dict[str, float]] = []
    theirs: list[dict[str, float]] = []
    for k in range(rounds):
        print(f"{prep.robot.label}: round {k + 1}/{rounds}", file=sys.stderr)
        ours.append(timings(run(with_counts(prep.rust, counts), "arc-core"), "arc-core"))
        theirs.append(timings(run(with_counts(prep.pin, counts), "Pinocchio"), "Pinocchio"))
    return tuple(
        {op: statistics.median(r[op] for r in side) for op in side[0]} for side in (ours, theirs)
    )


def instructions(
    path: Path, pattern: re.Pattern[str], expected: int, what: str
) -> dict[str, float]:
    """Inclusive Ir per call of each `op_*` function in a callgrind profile."""
    arcs, _ = parse_callgrind(path)
    totals: dict[str, list[int]] = {}
    for (_, callee), cost in arcs.items():
        m = pattern.match(callee)
        if m:
            t = totals.setdefault(m.group(1), [0, 0])
            t[0] += cost.inclusive
            t[1] += cost.calls
    out = {}
    for op, (inclusive, calls) in totals.items():
        if calls != expected:
            raise BenchError(f"callgrind ({what}): op_{op} called {calls} times, not {expected}")
        out[op] = inclusive / calls
    if not out:
        raise BenchError(f"callgrind ({what}): no op_* functions in {path}")
    return out


def counted(
    prep: Prepared, counts: Sequence[str], expected: int, work: Path
) -> tuple[dict[str, float], ...]:
    """Instructions per call under callgrind: (arc-core, Pinocchio)."""
    stem = re.sub(r"\W+", "_", prep.robot.label).strip("_").lower()
    print(f"{prep.robot.label}: callgrind", file=sys.stderr)
    ours = callgrind_run_toggled(
        with_counts(prep.rust, counts), "urdf_timings::op_*", work / f"callgrind.arc.{stem}.out"
    )
    theirs = callgrind_run_toggled(
        with_counts(prep.pin, counts),
        "(anonymous namespace)::op_*",
        work / f"callgrind.pin.{stem}.out",
    )
    return (
        instructions(ours, RUST_FUNCTION, expected, "arc-core"),
        instructions(theirs, PIN_FUNCTION, expected, "Pinocchio"),
    )


def table(results: dict[str, tuple[dict[str, float], ...]], unit: str, digits: int) -> list[str]:
    lines = [
        f"| robot | operation | arc-core {unit} | Pinocchio {unit} | ratio | target |",
        "|---|---|---:|---:|---:|---|",
    ]
    for label, (ours, theirs) in results.items():
        for pair in PAIRS:
            a, b = ours[pair.rust], theirs[pair.pin]
            ratio = a / b
            target = (
                ""
                if pair.target is None
                else (f"≤ {pair.target:g}: {'PASS' if ratio <= pair.target else 'FAIL'}")
            )
            lines.append(
                f"| {label} | {pair.label} | {a:,.{digits}f} | {b:,.{digits}f} | "
                f"{ratio:.2f} | {target} |"
            )
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds (default 5)")
    parser.add_argument("--batches", type=int, default=31, help="batches per operation")
    parser.add_argument("--calls", type=int, default=512, help="calls per batch")
    parser.add_argument("--callgrind", action="store_true", help="also count instructions")
    parser.add_argument("--cg-calls", type=int, default=256, help="calls per batch (callgrind)")
    parser.add_argument("--no-timings", action="store_true", help="skip the wall-clock rounds")
    parser.add_argument("--rebuild", action="store_true", help="rebuild the C++ tool")
    parser.add_argument("--json", type=Path, help="also write all results to this JSON file")
    args = parser.parse_args(argv)
    if min(args.rounds, args.batches, args.calls, args.cg_calls) < 1:
        parser.error("counts must be positive")
    try:
        rust_bin = cargo_example("urdf_timings", package="arc-core")
        pin_bin = build_native([], args.rebuild)
        work = target_dir() / "pinocchio-native"
        work.mkdir(parents=True, exist_ok=True)
        prepared = [prepare(robot, rust_bin, pin_bin, work) for robot in ROBOTS]
        print(f"# arc-core vs Pinocchio (native C++) on URDF robots, {os.cpu_count()} CPUs\n")
        for prep in prepared:
            print(f"- {prep.robot.label}: {prep.sizes}")
        print()
        results: dict[str, object] = {"rust_binary": str(rust_bin), "pin_binary": str(pin_bin)}
        if not args.no_timings:
            counts = [str(args.batches), str(args.calls)]
            measured = {p.robot.label: wall(p, counts, args.rounds) for p in prepared}
            print(
                f"## Wall clock: ns per call, median over {args.rounds} alternating rounds "
                f"(each the median of {args.batches} batches of {args.calls} calls)\n"
            )
            print("\n".join(table(measured, "ns", 1)) + "\n")
            results["wall_ns"] = measured
        if args.callgrind:
            counts = ["1", str(args.cg_calls)]
            expected = 2 * args.cg_calls  # the warm-up batch and one timed batch
            measured = {p.robot.label: counted(p, counts, expected, work) for p in prepared}
            print(f"## callgrind: instructions per call ({expected} calls per operation)\n")
            print("\n".join(table(measured, "Ir", 0)) + "\n")
            results["callgrind_ir"] = measured
        if args.json:
            args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    except BenchError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
