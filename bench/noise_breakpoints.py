"""Sensor noise as integrator breakpoints: DOPRI5 and RADAU5 on noisy closed-loop runs, before
(the noise sample jumping inside the steps) and after (every step ends on a noise instant and
the piece's sample is held up to it), side by side in one run.

"Before" is another checkout's package (``--before PYTHONPATH``, e.g. ``/work/main/python``
built without breakpoints), run in a subprocess; "after" is this checkout's. Every run is
compared with one tight reference (``--reference-rtol``, DOPRI5 with the breakpoints, this
checkout) on impact times (s), the per-step ‖e‖∞ before each touchdown (rad) and β̂ at every
impact and at the end (kg). Runs: the paper's 3-step ARC run with 1 kHz noise (σ_q = 0.002
rad, σ_q̇ = 0.02 rad/s), and samples of ``examples/sweeps/paper_robustness.toml`` (ARC,
K_ξ = 60). Printed as one Markdown table.

    PYTHONPATH=python python bench/noise_breakpoints.py --before /work/main/python
        [--runs paper3 arc:60:2] [--rtol 1e-8] [--reference-rtol 1e-11]

A run is ``paper3`` or ``CASE:K_XI:SAMPLE`` (a sample of the robustness spec's cell).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
TARGET = 1e-6


def paper3_noisy() -> Any:
    from arcbiped.config import paper_setup
    from arcbiped.setup_types import NoiseSpec

    s = paper_setup("arc")
    return s.replace(noise=NoiseSpec(seed=7, period=1e-3, sigma_q=0.002, sigma_qd=0.02))


def robustness_sample(case: str, k_xi: float, sample: int) -> Any:
    from arcbiped.sweep.sampling import build_plan, to_setup
    from arcbiped.sweep.spec import load_spec

    spec, _ = load_spec(ROOT / "examples" / "sweeps" / "paper_robustness.toml")
    plan = build_plan(spec)
    cell = next(
        c for c in plan.cells if c.case == case and dict(c.grid)["controller.gains.k_xi"] == k_xi
    )
    return to_setup(plan.run(cell.index * spec.samples + sample).setup)


def setup_of(run: str) -> Any:
    if run == "paper3":
        return paper3_noisy()
    case, k_xi, sample = run.split(":")
    return robustness_sample(case, float(k_xi), int(sample))


def measure(run: str, method: str, rtol: float) -> dict[str, Any]:
    """One simulation's cost and metrics (run in the checkout on sys.path)."""
    from arcbiped import simulate
    from arcbiped.setup_types import Dopri5, Radau5

    integrator = (Dopri5 if method == "dopri5" else Radau5)(rtol=rtol, atol=rtol / 100)
    base = setup_of(run)
    r = simulate(
        base.replace(simulation=dataclasses.replace(base.simulation, integrator=integrator))
    )
    s = r.stats
    return {
        "outcome": r.outcome.kind,
        "steps": len(r.steps),
        "rhs": s.rhs_evals,
        "jac": s.jac_evals,
        "lu": s.lu_decomps,
        "accepted": s.accepted,
        "rejected": s.rejected,
        "wall": r.wall_time,
        "impact": [float(t) for t in r.impact_times],
        "e_end": [float(x["final_error_inf"]) for x in r.metrics["steps"]],
        "beta": [[float(b) for b in x.beta_hat] for x in r.steps]
        + [[float(b) for b in r.metrics["beta_hat_final"]]],
    }


def in_checkout(pythonpath: str, run: str, method: str, rtol: float) -> dict[str, Any]:
    env = dict(os.environ, PYTHONPATH=pythonpath)
    out = subprocess.run(
        [sys.executable, __file__, "--worker", run, method, repr(rtol)],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    result: dict[str, Any] = json.loads(out.splitlines()[-1])
    return result


def max_diff(a: list[Any], b: list[Any]) -> float:
    flat_a = [float(v) for row in a for v in (row if isinstance(row, list) else [row])]
    flat_b = [float(v) for row in b for v in (row if isinstance(row, list) else [row])]
    if len(flat_a) != len(flat_b):
        return math.inf
    return max((abs(x - y) for x, y in zip(flat_a, flat_b, strict=True)), default=0.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worker", nargs=3, metavar=("RUN", "METHOD", "RTOL"))
    parser.add_argument("--before", help="PYTHONPATH of the checkout without breakpoints")
    parser.add_argument("--runs", nargs="+", default=["paper3", "arc:60:2", "arc:60:3"])
    parser.add_argument("--rtol", type=float, default=1e-8)
    parser.add_argument("--reference-rtol", type=float, default=1e-11)
    args = parser.parse_args()
    if args.worker:
        run, method, rtol = args.worker
        print(json.dumps(measure(run, method, float(rtol))))
        return
    after = os.environ.get("PYTHONPATH", str(ROOT / "python"))
    print(f"load average before: {os.getloadavg()[0]:.2f}\n")
    print(
        "| run | checkout | method | outcome | rhs evals | Jacobians | LU | accepted | rejected "
        "| wall [s] | max ΔT_k [s] | max Δ‖e‖∞ [rad] | max Δβ̂ [kg] | within 1e-6 |"
    )
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for run in args.runs:
        ref = in_checkout(after, run, "dopri5", args.reference_rtol)
        print(
            f"| {run} | after | DOPRI5 rtol {args.reference_rtol:g} (reference) | "
            f"{ref['outcome']} ({ref['steps']}) | {ref['rhs']} | 0 | 0 | {ref['accepted']} "
            f"| {ref['rejected']} | {ref['wall']:.2f} | | | | |",
            flush=True,
        )
        checkouts = [("before", args.before)] if args.before else []
        checkouts.append(("after", after))
        for label, path in checkouts:
            for method in ("dopri5", "radau5"):
                r = in_checkout(path, run, method, args.rtol)
                same = r["outcome"] == ref["outcome"] and r["steps"] == ref["steps"]
                d = {
                    k: max_diff(r[k], ref[k]) if same else math.inf
                    for k in ("impact", "e_end", "beta")
                }
                ok = "yes" if max(d.values()) <= TARGET else "no"
                print(
                    f"| {run} | {label} | {method.upper()} rtol {args.rtol:g} "
                    f"| {r['outcome']} ({r['steps']}) | {r['rhs']} | {r['jac']} | {r['lu']} "
                    f"| {r['accepted']} | {r['rejected']} | {r['wall']:.2f} | {d['impact']:.2e} "
                    f"| {d['e_end']:.2e} | {d['beta']:.2e} | {ok} |",
                    flush=True,
                )
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
