"""Instruction counts per Python call of ``arcbiped.Robot`` and Pinocchio on the URDFs of
``bench/urdf_vs_pinocchio.py`` (UR5, double pendulum, ANYmal C in arcbiped's six-joint
floating-base coordinates and with Pinocchio's free-flyer), counted by valgrind's callgrind, so
that a shared machine's load does not enter the ratio.

Each count covers one whole Python call: CPython's call into the extension, the numpy ↔ native
conversions and the algorithm. The arcbiped calls are driven by ``map`` and the Pinocchio calls
by ``itertools.starmap`` (C-level loops without Python frames), and callgrind collects inside
``map_next`` and ``starmap_next`` only (``--toggle-collect``), with the counters zeroed after
the imports (``callgrind_control --zero``); their inclusive counts divided by the number of
calls are the per-call counts. Run from the repository root::

    python -m bench.urdf_callgrind [--calls 2000] [--robots NAME ...] [--operations OP ...]

(each row is one valgrind run of a Python process, a few minutes on a loaded machine; the
options pick rows, e.g. ``--robots "double pendulum" UR5``).

Needs valgrind. Results are printed, not stored.
"""

from __future__ import annotations

import argparse
import itertools
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

OPERATIONS = ("inverse_dynamics", "regressor")
ROBOTS = ("UR5", "double pendulum", "ANYmal C", "ANYmal C (free-flyer)")


def inner(robot: str, operation: str, calls: int) -> None:
    """The process callgrind watches: ``calls`` arcbiped calls, then ``calls`` Pinocchio calls."""
    import pinocchio as pin
    from bench.urdf_vs_pinocchio import ROBOTS as PATHS
    from bench.urdf_vs_pinocchio import body_links

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    import arcbiped
    from urdf_robots import PinRobot, urdf_path, with_floating_chain

    free_flyer = robot.endswith("(free-flyer)")
    relative, base = PATHS[robot.removesuffix(" (free-flyer)")]
    path = urdf_path(relative)
    arc = arcbiped.Robot.from_urdf(str(path), base=base)
    xml = path.read_text()
    ref = PinRobot(with_floating_chain(xml) if base == "floating" else xml, arc.joint_names)
    arc = arc.with_uncertain([("link", name) for name in body_links(ref, arc)])
    rng = np.random.default_rng(0)
    q, v, a, vr = (rng.uniform(-1.0, 1.0, arc.ndof) for _ in range(4))
    model, data = ref.model, ref.data
    pq, pv, pa = ref.q(q), ref.v(v), ref.v(a)
    if free_flyer:
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        data = model.createData()
        pq = pin.randomConfiguration(model)
        pv, pa = rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, model.nv)
    if operation == "inverse_dynamics":
        ours, our_args = arc.inverse_dynamics, (q, v, a)
        theirs, their_args = pin.rnea, (model, data, pq, pv, pa)
    else:
        ours, our_args = arc.regressor, (q, v, vr, a)
        theirs, their_args = pin.computeJointTorqueRegressor, (model, data, pq, pv, pa)
    ours(*our_args)
    theirs(*their_args)
    # drop what the imports counted inside map_next / starmap_next (library code uses map too)
    subprocess.run(
        ["callgrind_control", "--zero", str(os.getpid())], check=True, capture_output=True
    )
    for _ in map(ours, *(itertools.repeat(x, calls) for x in our_args)):
        pass
    for _ in itertools.starmap(theirs, itertools.repeat(their_args, calls)):
        pass


def inclusive(annotated: str, function: str) -> int:
    """The inclusive instruction count of ``function`` in callgrind_annotate's output."""
    for line in annotated.splitlines():
        match = re.match(r"\s*([\d,]+)\s.*\b" + re.escape(function) + r"\b", line)
        if match:
            return int(match.group(1).replace(",", ""))
    raise RuntimeError(f"{function} not in the callgrind profile")


def count(robot: str, operation: str, calls: int) -> tuple[float, float]:
    """Per-call instruction counts (arcbiped, Pinocchio)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                "--collect-atstart=no",
                "--toggle-collect=map_next",
                "--toggle-collect=starmap_next",
                f"--callgrind-out-file={out}",
                sys.executable,
                "-m",
                "bench.urdf_callgrind",
                "--inner",
                robot,
                operation,
                str(calls),
            ],
            check=True,
            capture_output=True,
        )
        annotated = subprocess.run(
            ["callgrind_annotate", "--inclusive=yes", str(out)],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    return inclusive(annotated, "map_next") / calls, inclusive(annotated, "starmap_next") / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--robots", nargs="+", choices=ROBOTS, default=list(ROBOTS))
    parser.add_argument("--operations", nargs="+", choices=OPERATIONS, default=list(OPERATIONS))
    parser.add_argument("--inner", nargs=3, metavar=("ROBOT", "OPERATION", "CALLS"))
    args = parser.parse_args()
    if args.inner:
        inner(args.inner[0], args.inner[1], int(args.inner[2]))
        return
    print("instructions per Python call (callgrind), arcbiped / Pinocchio\n")
    print("| robot | call | arcbiped | Pinocchio | ratio |")
    print("|---|---|---:|---:|---:|")
    for robot in args.robots:
        for operation in args.operations:
            ours, theirs = count(robot, operation, args.calls)
            print(f"| {robot} | {operation} | {ours:.0f} | {theirs:.0f} | {ours / theirs:.2f} |")


if __name__ == "__main__":
    main()
