"""Work-precision of DOPRI5 and RADAU5 on the real closed loop, side by side in one run.

For each run (the paper's 3-step ARC run, the 50-step run, one sampled run of
``examples/sweeps/paper_robustness.toml``'s ARC cell: sampled masses, square-wave disturbance,
friction, initial errors and 1 kHz zero-order-held sensor noise) every method is compared with a
tight reference (DOPRI5 rtol 1e-11, atol 1e-13) in every metric: impact times (s), the
per-step ‖e‖∞ just before each touchdown (rad), the run's peak |u| (N·m), β̂ at every impact
and at the end (kg) — "within 1e-6" judges these — and the per-step peak |u| of every joint
(N·m), which is taken at the accepted integrator steps and the 1 ms rows and so depends on the
step grid (shown apart). Printed as Markdown tables (docs/work-precision.md holds a copy) with
rhs evaluations, Jacobians, LU factorisations, linear solves and wall time.

    PYTHONPATH=python python bench/work_precision_closed_loop.py [--runs paper3 paper50 noisy]
        [--reference-rtol 1e-11] [--dopri5 1e-6 1e-8 1e-10] [--radau5 1e-6 1e-7 1e-8 1e-9 1e-10]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from arcbiped import simulate
from arcbiped.config import SimulationSetup, paper_setup
from arcbiped.setup_types import Dopri5, Radau5
from arcbiped.simulation import SimulationResult
from arcbiped.sweep.sampling import build_plan, to_setup
from arcbiped.sweep.spec import load_spec

ROOT = Path(__file__).resolve().parent.parent
#: The reference and the compared settings (rtol; atol = rtol / 100), overridable per call.
REFERENCE_RTOL = 1e-11
DOPRI5_RTOLS = [1e-6, 1e-8, 1e-10]
RADAU5_RTOLS = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
#: Every metric within this of the reference is "the accuracy users need" (issue 12).
TARGET = 1e-6


#: The sample of paper_robustness.toml's ARC cell (K_ξ = 60) studied: samples 0 and 1 fail in
#: step 1 (step too long, invalid impact) with every integrator, sample 2 walks its 3 steps.
NOISY_SAMPLE = 2


def noisy_run() -> SimulationSetup:
    """Sample ``NOISY_SAMPLE`` of paper_robustness.toml's ARC cell with K_ξ = 60."""
    spec, _ = load_spec(ROOT / "examples" / "sweeps" / "paper_robustness.toml")
    plan = build_plan(spec)
    cell = next(
        c for c in plan.cells if c.case == "arc" and dict(c.grid)["controller.gains.k_xi"] == 60.0
    )
    setup: SimulationSetup = to_setup(plan.run(cell.index * spec.samples + NOISY_SAMPLE).setup)
    return setup


RUNS: dict[str, tuple[str, Callable[[], SimulationSetup]]] = {
    "paper3": ("the paper's 3-step ARC run", lambda: paper_setup("arc")),
    "paper50": ("the paper's ARC run, 50 steps", lambda: paper_setup("arc").with_steps(50)),
    "noisy": ("a sampled paper_robustness.toml ARC run (noise, disturbance, friction)", noisy_run),
}


def with_integrator(setup: SimulationSetup, integrator: Dopri5 | Radau5) -> SimulationSetup:
    return setup.replace(simulation=dataclasses.replace(setup.simulation, integrator=integrator))


def errors(run: SimulationResult, ref: SimulationResult) -> dict[str, float]:
    """Max |run − ref| per metric group (inf when the runs completed different steps)."""
    if len(run.steps) != len(ref.steps) or run.outcome.kind != ref.outcome.kind:
        return dict.fromkeys(("impact", "e_end", "u_peak", "beta", "u_peak_steps"), math.inf)

    def diff(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.max(np.abs(np.asarray(a) - np.asarray(b)), initial=0.0))

    def per_step(r: SimulationResult, key: str) -> np.ndarray:
        return np.array([s[key] for s in r.metrics["steps"]], dtype=float)

    beta = diff(
        np.array([s.beta_hat for s in run.steps]), np.array([s.beta_hat for s in ref.steps])
    )
    beta = max(beta, diff(run.metrics["beta_hat_final"], ref.metrics["beta_hat_final"]))
    return {
        "impact": diff(run.impact_times, ref.impact_times),
        "e_end": diff(per_step(run, "final_error_inf"), per_step(ref, "final_error_inf")),
        "u_peak": abs(max(run.metrics["u_peak"]) - max(ref.metrics["u_peak"])),
        "beta": beta,
        "u_peak_steps": diff(per_step(run, "u_peak"), per_step(ref, "u_peak")),
    }


def describe(i: Dopri5 | Radau5) -> str:
    return f"{type(i).__name__.upper()} | rtol {i.rtol:g}"


def table(name: str, title: str, reference: Dopri5, methods: list[Dopri5 | Radau5]) -> str:
    base = RUNS[name][1]()
    ref = simulate(with_integrator(base, reference))
    lines = [
        f"### {title} ({len(ref.steps)} steps, {ref.outcome.kind})",
        "",
        f"Reference DOPRI5 rtol {reference.rtol:g}: {ref.stats.rhs_evals} rhs evaluations, "
        f"{ref.wall_time:.2f} s.",
        "",
        "| method | setting | rhs evals | Jacobians | LU | solves | accepted | rejected "
        "| max ΔT_k [s] | max Δ‖e‖∞ [rad] | Δ u_peak [N·m] | max Δβ̂ [kg] "
        "| max Δ per-step u_peak [N·m] | wall [s] | within 1e-6 |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for integrator in methods:
        r = simulate(with_integrator(base, integrator))
        e = errors(r, ref)
        s = r.stats
        ok = "yes" if max(v for k, v in e.items() if k != "u_peak_steps") <= TARGET else "no"
        lines.append(
            f"| {describe(integrator)} | {s.rhs_evals} | {s.jac_evals} | {s.lu_decomps} "
            f"| {s.linear_solves} | {s.accepted} | {s.rejected} | {e['impact']:.2e} "
            f"| {e['e_end']:.2e} | {e['u_peak']:.2e} | {e['beta']:.2e} "
            f"| {e['u_peak_steps']:.2e} | {r.wall_time:.3f} | {ok} |"
        )
        print(lines[-1], file=sys.stderr, flush=True)
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", choices=list(RUNS), default=list(RUNS))
    parser.add_argument("--reference-rtol", type=float, default=REFERENCE_RTOL)
    parser.add_argument("--dopri5", type=float, nargs="*", default=DOPRI5_RTOLS)
    parser.add_argument("--radau5", type=float, nargs="*", default=RADAU5_RTOLS)
    args = parser.parse_args()
    reference = Dopri5(rtol=args.reference_rtol, atol=args.reference_rtol / 100)
    methods: list[Dopri5 | Radau5] = [Dopri5(rtol=r, atol=r / 100) for r in args.dopri5]
    methods += [Radau5(rtol=r, atol=r / 100) for r in args.radau5]
    for name in args.runs:
        print(table(name, RUNS[name][0], reference, methods), end="\n\n", flush=True)


if __name__ == "__main__":
    main()
