#!/usr/bin/env python3
"""arcbiped vs native (C++) Pinocchio, side by side on this machine.

Builds the Rust timing example (``cargo build --release -p biped-dyn --example
dynamics_timings``) and the C++ timing tool (``bench/native/pinocchio_timings.cpp`` through
``bench/native/build.sh``, cached under ``$CARGO_TARGET_DIR/pinocchio-native``), writes the
robot's URDF (``--example biped_urdf``), then in one invocation runs both tools in alternating
rounds (Rust, C++, Rust, C++, ...) and prints a Markdown table of the median over rounds of
each tool's ns per call (itself the median over batches), the ratio arcbiped / Pinocchio and the
performance targets (9x3 Slotine-Li regressor <= 1/2 of Pinocchio's 9x90
``computeJointTorqueRegressor``; RNEA <= 1x Pinocchio's ``rnea``).

With ``--callgrind`` it also runs both tools once under ``valgrind --tool=callgrind`` with small
counts and reports instructions per call: the inclusive cost of each operation's function
divided by its call count (arcbiped: the ``arc_core::algorithms::*_into`` entry point called from
``biped_dyn::timing::run_operation``; Pinocchio: the non-inlined ``op_*`` wrapper around the
Pinocchio call). Nothing is subtracted; the glue outside those functions (the ``Biped`` wrapper's
own checks inlined into ``run_operation``, the timing loop) is reported separately.

Usage::

    python3 bench/compare_native.py [--rounds 5] [--batches 101] [--calls 2048]
                                    [--callgrind] [--cg-calls 256]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import cast

REPO = Path(__file__).resolve().parent.parent
NATIVE_DIR = REPO / "bench" / "native"
CPP_SOURCE = NATIVE_DIR / "pinocchio_timings.cpp"
BUILD_SCRIPT = NATIVE_DIR / "build.sh"


@dataclass(frozen=True)
class Row:
    """One table row: an arcbiped operation against a Pinocchio one."""

    label: str
    rust: str | None
    pin: str | None
    note: str = ""


ROWS: tuple[Row, ...] = (
    Row("RNEA τ = M q̈ + C q̇ + G", "rnea", "rnea", "target ≤ 1×"),
    Row(
        "mass matrix (full symmetric)",
        "mass_matrix",
        "mass_matrix",
        "crba + symmetrise",
    ),
    Row("mass matrix vs crba (upper only)", "mass_matrix", "crba", "crba as returned"),
    Row("Coriolis matrix C(q, q̇)", "coriolis_matrix", "coriolis_matrix", ""),
    Row("regressor 9×90 (full)", "regressor_9x90", "joint_torque_regressor", ""),
    Row(
        "regressor 9×3 (Slotine–Li, grouped) vs 9×90",
        "regressor_9x3",
        "joint_torque_regressor",
        "target ≤ 0.5×",
    ),
    Row("forward dynamics vs aba", "forward_dynamics", "forward_dynamics", ""),
    Row(
        "Slotine–Li torque (ref: vs rnea)",
        "slotine_li_torque",
        "rnea",
        "no Pinocchio equivalent",
    ),
    Row("nonLinearEffects (Pinocchio only)", None, "nonlinear_effects", ""),
)

# Performance targets: (arcbiped op, Pinocchio op, maximum ratio).
TARGETS: tuple[tuple[str, str, str, float], ...] = (
    (
        "9×3 regressor ≤ ½ Pinocchio computeJointTorqueRegressor",
        "regressor_9x3",
        "joint_torque_regressor",
        0.5,
    ),
    ("RNEA ≤ 1× Pinocchio rnea", "rnea", "rnea", 1.0),
)

# Callgrind attribution: the function whose inclusive cost is one call of each operation.
RUST_CALLER = "biped_dyn::timing::run_operation"
RUST_FUNCTIONS: dict[str, str] = {
    "rnea": "arc_core::algorithms::rnea::rnea_into",
    "mass_matrix": "arc_core::algorithms::mass_matrix::mass_matrix_into",
    "coriolis_matrix": "arc_core::algorithms::coriolis::coriolis_matrix_into",
    "slotine_li_torque": "arc_core::algorithms::slotine_li::slotine_li_into",
    "regressor_9x3": "arc_core::algorithms::regressor::grouped_regressor_into",
    "regressor_9x90": "arc_core::algorithms::regressor::full_regressor_into",
    "forward_dynamics": "arc_core::algorithms::forward_dynamics::forward_dynamics_into",
}
PIN_FUNCTION = re.compile(r"^\(anonymous namespace\)::op_(\w+)\(")


class BenchError(RuntimeError):
    """A build or run step failed; the message says which and why."""


def run(cmd: Sequence[str], what: str, env: dict[str, str] | None = None) -> str:
    """Runs `cmd`, returns its stdout; raises BenchError with its stderr on failure."""
    try:
        proc = subprocess.run(
            list(cmd), cwd=REPO, env=env, capture_output=True, text=True, check=False
        )
    except FileNotFoundError as exc:
        raise BenchError(f"{what}: cannot run {cmd[0]!r}: {exc}") from exc
    if proc.returncode != 0:
        tail = "\n".join((proc.stderr or proc.stdout).strip().splitlines()[-40:])
        raise BenchError(f"{what} failed (exit {proc.returncode}): {' '.join(cmd)}\n{tail}")
    return proc.stdout


def target_dir() -> Path:
    """Cargo's target directory (CARGO_TARGET_DIR or <repo>/target)."""
    env = os.environ.get("CARGO_TARGET_DIR")
    return Path(env) if env else REPO / "target"


def cargo_example(name: str, package: str = "biped-dyn") -> Path:
    """Builds an example of `package` in release; returns its executable."""
    out = run(
        [
            "cargo",
            "build",
            "--release",
            "-p",
            package,
            "--example",
            name,
            "--message-format=json-render-diagnostics",
        ],
        f"cargo build of example {name}",
    )
    for line in out.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if (
            msg.get("reason") == "compiler-artifact"
            and msg.get("executable")
            and msg.get("target", {}).get("name") == name
        ):
            return Path(msg["executable"])
    raise BenchError(f"cargo build of example {name}: no executable reported")


def build_native(extra_flags: Sequence[str], rebuild: bool) -> Path:
    """Builds (or reuses) the C++ tool; the cache key covers sources, flags and compiler."""
    cxx = os.environ.get("CXX", "g++")
    try:
        version = subprocess.run(
            [cxx, "--version"], capture_output=True, text=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError) as exc:
        raise BenchError(f"C++ compiler {cxx!r} not usable: {exc}") from exc
    key = hashlib.sha256()
    for part in (CPP_SOURCE.read_bytes(), BUILD_SCRIPT.read_bytes()):
        key.update(part)
    key.update(version.encode())
    key.update(" ".join(extra_flags).encode())
    key.update(sys.executable.encode())
    digest = key.hexdigest()[:16]
    out_dir = target_dir() / "pinocchio-native" / digest
    binary = out_dir / "pinocchio_timings"
    if binary.exists() and not rebuild:
        return binary
    print(
        f"building the C++ tool into {out_dir} (a few minutes: Pinocchio is header-only)",
        file=sys.stderr,
    )
    env = dict(os.environ, PYTHON=sys.executable)
    out = run(["bash", str(BUILD_SCRIPT), str(out_dir), *extra_flags], "C++ build", env)
    built = Path(out.strip().splitlines()[-1])
    if not built.exists():
        raise BenchError(f"C++ build: {built} was not produced")
    return built


def timings(output: str, what: str) -> dict[str, float]:
    """The "timings" object of a tool's JSON output."""
    try:
        data = json.loads(output)
        values = cast(dict[str, float], data["timings"])
        return {k: float(v) for k, v in values.items()}
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise BenchError(f"{what}: unexpected output ({exc}):\n{output[:2000]}") from exc


def ratio_cell(rust: float | None, pin: float | None) -> str:
    if rust is None or pin is None or pin == 0.0:
        return "—"
    return f"{rust / pin:.2f}"


def num_cell(value: float | None, digits: int = 0) -> str:
    return "—" if value is None else f"{value:,.{digits}f}"


def table(rust: dict[str, float], pin: dict[str, float], unit: str, digits: int) -> list[str]:
    lines = [
        f"| operation | arcbiped {unit} | Pinocchio {unit} | arcbiped / Pinocchio | note |",
        "|---|---:|---:|---:|---|",
    ]
    for row in ROWS:
        r = rust.get(row.rust) if row.rust else None
        p = pin.get(row.pin) if row.pin else None
        lines.append(
            f"| {row.label} | {num_cell(r, digits)} | {num_cell(p, digits)} | "
            f"{ratio_cell(r, p)} | {row.note} |"
        )
    return lines


def target_lines(rust: dict[str, float], pin: dict[str, float], basis: str) -> list[str]:
    lines = []
    for label, r_op, p_op, limit in TARGETS:
        if r_op not in rust or p_op not in pin:
            lines.append(f"- {label} ({basis}): not measured")
            continue
        ratio = rust[r_op] / pin[p_op]
        verdict = "PASS" if ratio <= limit else "FAIL"
        lines.append(f"- {label} ({basis}): ratio {ratio:.3f} vs limit {limit} → **{verdict}**")
    return lines


# ---------------------------------------------------------------------------------------------
# callgrind


@dataclass
class CallCost:
    """Summed inclusive cost and call count of calls into one function (from one caller)."""

    inclusive: int = 0
    calls: int = 0


def parse_callgrind(
    path: Path,
) -> tuple[dict[tuple[str, str], CallCost], dict[str, int]]:
    """Call arcs (caller, callee) -> inclusive Ir and call count; and self Ir per function.

    Reads the callgrind format directly (name compression, `calls=` lines followed by the
    inclusive cost line of the call); assumes the single event Ir.
    """
    names: dict[str, str] = {}
    arcs: dict[tuple[str, str], CallCost] = {}
    self_cost: dict[str, int] = {}
    npos = 1
    current = ""
    callee = ""
    pending_calls: int | None = None
    name_re = re.compile(r"^\((\d+)\)(?: (.*))?$")

    def resolve(spec: str) -> str:
        m = name_re.match(spec)
        if not m:
            return spec
        ident, name = m.group(1), m.group(2)
        if name is not None:
            names[ident] = name
            return name
        return names.get(ident, spec)

    with path.open(encoding="utf-8", errors="replace") as fh:
        for raw in fh:
            line = raw.rstrip("\n")
            if not line:
                continue
            if line.startswith("positions:"):
                npos = len(line.split()[1:])
            elif line.startswith("fn="):
                current = resolve(line[3:])
            elif line.startswith("cfn="):
                callee = resolve(line[4:])
            elif line.startswith("calls="):
                pending_calls = int(line[6:].split()[0])
            elif line[0].isdigit() or line[0] in "+-*":
                fields = line.split()
                cost = int(fields[npos]) if len(fields) > npos else 0
                if pending_calls is not None:
                    arc = arcs.setdefault((current, callee), CallCost())
                    arc.inclusive += cost
                    arc.calls += pending_calls
                    pending_calls = None
                else:
                    self_cost[current] = self_cost.get(current, 0) + cost
            # other lines (fl=, fi=, fe=, ob=, cob=, cfi=, headers) do not change the function
    return arcs, self_cost


def strip_args(name: str) -> str:
    """`ns::f(args) const` / `ns::f` -> `ns::f` (callgrind names C++ with args, Rust without)."""
    return name.split("(", 1)[0] if not name.startswith("(") else name


def callgrind_run(binary: Path, args: Sequence[str], out_file: Path, what: str) -> Path:
    if shutil.which("valgrind") is None:
        raise BenchError("--callgrind: valgrind is not installed")
    run(
        [
            "valgrind",
            "--tool=callgrind",
            f"--callgrind-out-file={out_file}",
            str(binary),
            *args,
        ],
        f"callgrind run of {what}",
    )
    return out_file


def callgrind_run_toggled(cmd: Sequence[str], toggle: str, out_file: Path) -> Path:
    """Runs `cmd` under callgrind collecting only inside functions matching `toggle` (a
    callgrind --toggle-collect pattern), so that setup outside them is not counted."""
    if shutil.which("valgrind") is None:
        raise BenchError("--callgrind: valgrind is not installed")
    run(
        [
            "valgrind",
            "--tool=callgrind",
            "--collect-atstart=no",
            f"--toggle-collect={toggle}",
            f"--callgrind-out-file={out_file}",
            *cmd,
        ],
        f"callgrind run of {cmd[0]}",
    )
    return out_file


def rust_instructions(path: Path, expected_calls: int) -> tuple[dict[str, float], float]:
    """Ir per call of each arcbiped operation, and the per-call glue in run_operation."""
    arcs, self_cost = parse_callgrind(path)
    out: dict[str, float] = {}
    attributed = 0
    for op, func in RUST_FUNCTIONS.items():
        matches = [
            c
            for (caller, callee), c in arcs.items()
            if strip_args(caller) == RUST_CALLER and strip_args(callee) == func
        ]
        if not matches:
            raise BenchError(
                f"callgrind (arcbiped): no call {RUST_CALLER} -> {func}; was it inlined or "
                "renamed? Update RUST_FUNCTIONS in bench/compare_native.py."
            )
        inclusive = sum(c.inclusive for c in matches)
        calls = sum(c.calls for c in matches)
        if calls != expected_calls:
            raise BenchError(
                f"callgrind (arcbiped): {func} called {calls} times from {RUST_CALLER}, "
                f"expected {expected_calls} (one per timed call)"
            )
        out[op] = inclusive / calls
        attributed += inclusive
    glue = sum(c for f, c in self_cost.items() if strip_args(f) == RUST_CALLER) + sum(
        c.inclusive
        for (caller, callee), c in arcs.items()
        if strip_args(caller) == RUST_CALLER and strip_args(callee) not in RUST_FUNCTIONS.values()
    )
    return out, glue / (expected_calls * len(RUST_FUNCTIONS))


def pin_instructions(path: Path, expected_calls: int) -> dict[str, float]:
    """Ir per call of each Pinocchio operation (inclusive cost of its op_* wrapper)."""
    arcs, _ = parse_callgrind(path)
    totals: dict[str, CallCost] = {}
    for (_, callee), c in arcs.items():
        m = PIN_FUNCTION.match(callee)
        if m:
            t = totals.setdefault(m.group(1), CallCost())
            t.inclusive += c.inclusive
            t.calls += c.calls
    if not totals:
        raise BenchError("callgrind (Pinocchio): no op_* functions found (built with -g?)")
    out = {}
    for op, t in totals.items():
        if t.calls != expected_calls:
            raise BenchError(
                f"callgrind (Pinocchio): op_{op} called {t.calls} times, expected {expected_calls}"
            )
        out[op] = t.inclusive / t.calls
    return out


# ---------------------------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds (default 5)")
    parser.add_argument("--batches", type=int, default=101, help="batches per operation")
    parser.add_argument("--calls", type=int, default=2048, help="calls per batch")
    parser.add_argument(
        "--callgrind",
        action="store_true",
        help="also count instructions per call under callgrind",
    )
    parser.add_argument("--cg-batches", type=int, default=1, help="batches under callgrind")
    parser.add_argument("--cg-calls", type=int, default=256, help="calls per batch (callgrind)")
    parser.add_argument("--no-timings", action="store_true", help="skip the wall-clock rounds")
    parser.add_argument(
        "--prebuilt-pinocchio",
        action="store_true",
        help="time the wheel's prebuilt libpinocchio_default instantiations "
        "instead of compiling the algorithms from the headers",
    )
    parser.add_argument("--rebuild", action="store_true", help="rebuild the C++ tool")
    parser.add_argument("--json", type=Path, help="also write all results to this JSON file")
    args = parser.parse_args(argv)
    if min(args.rounds, args.batches, args.calls, args.cg_batches, args.cg_calls) < 1:
        parser.error("counts must be positive")

    try:
        rust_bin = cargo_example("dynamics_timings")
        urdf_bin = cargo_example("biped_urdf")
        extra = ["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"] if args.prebuilt_pinocchio else []
        pin_bin = build_native(extra, args.rebuild)
        work = target_dir() / "pinocchio-native"
        work.mkdir(parents=True, exist_ok=True)
        # the Rust timing example times the left-stance robot
        urdf = work / "biped_left.urdf"
        urdf.write_text(run([str(urdf_bin), "left"], "URDF export"), encoding="utf-8")

        results: dict[str, object] = {
            "rust_binary": str(rust_bin),
            "pin_binary": str(pin_bin),
        }
        print(f"# arcbiped vs Pinocchio (native C++), {os.cpu_count()} CPUs\n")
        if not args.no_timings:
            counts = [str(args.batches), str(args.calls)]
            rust_rounds: list[dict[str, float]] = []
            pin_rounds: list[dict[str, float]] = []
            for k in range(args.rounds):
                print(f"round {k + 1}/{args.rounds}", file=sys.stderr)
                rust_rounds.append(
                    timings(
                        run([str(rust_bin), *counts], "arcbiped timings"),
                        "arcbiped timings",
                    )
                )
                pin_rounds.append(
                    timings(
                        run([str(pin_bin), str(urdf), *counts], "Pinocchio timings"),
                        "Pinocchio timings",
                    )
                )
            rust_med = {op: statistics.median(r[op] for r in rust_rounds) for op in rust_rounds[0]}
            pin_med = {op: statistics.median(r[op] for r in pin_rounds) for op in pin_rounds[0]}
            print(
                f"## Wall clock: ns per call, median over {args.rounds} alternating rounds "
                f"(each the median of {args.batches} batches of {args.calls} calls)\n"
            )
            print("\n".join(table(rust_med, pin_med, "ns", 1)))
            print()
            print("\n".join(target_lines(rust_med, pin_med, "wall clock")))
            spread = {
                op: (min(r[op] for r in rust_rounds), max(r[op] for r in rust_rounds))
                for op in rust_med
            }
            pin_spread = {
                op: (min(r[op] for r in pin_rounds), max(r[op] for r in pin_rounds))
                for op in pin_med
            }
            print(
                "\nround-to-round range (min–max ns): arcbiped "
                + ", ".join(f"{op} {lo:.0f}–{hi:.0f}" for op, (lo, hi) in spread.items())
                + "; Pinocchio "
                + ", ".join(f"{op} {lo:.0f}–{hi:.0f}" for op, (lo, hi) in pin_spread.items())
            )
            print()
            results["wall_ns"] = {
                "arcbiped": rust_med,
                "pinocchio": pin_med,
                "rounds": {"arcbiped": rust_rounds, "pinocchio": pin_rounds},
            }

        if args.callgrind:
            counts = [str(args.cg_batches), str(args.cg_calls)]
            expected = (args.cg_batches + 1) * args.cg_calls  # warm-up batch included
            print("callgrind runs", file=sys.stderr)
            rust_cg = callgrind_run(rust_bin, counts, work / "callgrind.arcbiped.out", "arcbiped")
            pin_cg = callgrind_run(
                pin_bin,
                [str(urdf), *counts],
                work / "callgrind.pinocchio.out",
                "Pinocchio",
            )
            rust_ir, glue = rust_instructions(rust_cg, expected)
            pin_ir = pin_instructions(pin_cg, expected)
            print(f"## callgrind: instructions (Ir) per call ({expected} calls per operation)\n")
            print("\n".join(table(rust_ir, pin_ir, "Ir", 0)))
            print()
            print("\n".join(target_lines(rust_ir, pin_ir, "instructions")))
            print(
                f"\nattribution: inclusive Ir of the operation's function / calls; arcbiped "
                f"glue outside the attributed functions (Biped wrapper checks, loop): "
                f"{glue:.0f} Ir per call, not counted. Profiles: {rust_cg}, {pin_cg}"
            )
            results["callgrind_ir"] = {
                "arcbiped": rust_ir,
                "pinocchio": pin_ir,
                "arcbiped_glue_per_call": glue,
            }
        if args.json:
            args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    except BenchError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
