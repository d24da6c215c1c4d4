"""The closed-loop timing table: DOPRI5 (rtol 1e-8, the former default) and RADAU5 (rtol 1e-8,
the default) on the paper's ARC run with 3 and 50 steps, in one run on one core.

Wall time per simulated second is the median of ``--repeats`` runs (the machine may be shared:
wall times move with its load); rhs evaluations, Jacobians and LU factorisations are
repeatable and are the cost measure.

    PYTHONPATH=python python bench/closed_loop_timing.py [--repeats 3] [--steps 3 50]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics

from arcbiped import simulate
from arcbiped.config import SimulationSetup, paper_setup
from arcbiped.setup_types import Dopri5, Radau5

INTEGRATORS: list[Dopri5 | Radau5] = [Dopri5(rtol=1e-8, atol=1e-10), Radau5(rtol=1e-8, atol=1e-10)]


def setup_for(steps: int, integrator: Dopri5 | Radau5) -> SimulationSetup:
    s = paper_setup("arc").with_steps(steps)
    return s.replace(simulation=dataclasses.replace(s.simulation, integrator=integrator))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, nargs="+", default=[3, 50])
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print()
    print(
        "| run | integrator | simulated [s] | wall [s] (median) | wall / simulated s "
        "| rhs evals | Jacobians | LU | wall ratio | rhs ratio |"
    )
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for steps in args.steps:
        first: tuple[float, int] | None = None
        for integrator in INTEGRATORS:
            runs = [simulate(setup_for(steps, integrator)) for _ in range(args.repeats)]
            r = runs[0]
            wall = statistics.median(x.wall_time for x in runs)
            simulated = float(r.t[-1] - r.t[0])
            s = r.stats
            first = first or (wall, s.rhs_evals)
            name = f"{type(integrator).__name__.upper()} rtol {integrator.rtol:g}"
            print(
                f"| {steps} steps ({r.outcome.kind}) | {name} | {simulated:.3f} | {wall:.3f} "
                f"| {wall / simulated:.3f} | {s.rhs_evals} | {s.jac_evals} | {s.lu_decomps} "
                f"| {first[0] / wall:.1f}× | {first[1] / s.rhs_evals:.1f}× |",
                flush=True,
            )
    print()
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
