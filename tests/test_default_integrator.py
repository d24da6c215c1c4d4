"""The default integrator (RADAU5 rtol 1e-8, docs/work-precision.md "RADAU5 as the default")
against DOPRI5 at rtol 1e-10 on the paper's 3-step ARC run: every metric within 1e-6 (impact
times in s, the per-step ‖e‖∞ before each touchdown in rad, the per-step peak |u| of every
joint in N·m, β̂ at every impact and at the end in kg), at a fraction of the evaluations; and
the convergence check of the experiments refines RADAU5 as RADAU5."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import arcbiped
from arcbiped.config import Dopri5, Radau5, SimulationSetup
from arcbiped.experiments.common import convergence_report, refined

#: The accuracy users need (issue 12): every metric within this of a tight reference.
METRIC_TOLERANCE = 1e-6


def _with(setup: SimulationSetup, integrator: Dopri5 | Radau5) -> SimulationSetup:
    return setup.replace(simulation=dataclasses.replace(setup.simulation, integrator=integrator))


@pytest.fixture(scope="module")
def runs() -> tuple[arcbiped.SimulationResult, arcbiped.SimulationResult]:
    setup = arcbiped.paper_setup("arc")
    return arcbiped.simulate(setup), arcbiped.simulate(_with(setup, Dopri5(rtol=1e-10, atol=1e-12)))


def test_default_is_radau5_at_rtol_1e_8() -> None:
    assert arcbiped.paper_setup("arc").simulation.integrator == Radau5(rtol=1e-8, atol=1e-10)


def test_paper_run_agrees_with_tight_dopri5_in_every_metric(
    runs: tuple[arcbiped.SimulationResult, arcbiped.SimulationResult],
) -> None:
    default, tight = runs
    assert default.integrator.startswith("RADAU5"), default.integrator
    assert default.outcome.kind == tight.outcome.kind == "completed"
    assert len(default.steps) == len(tight.steps) == 3

    def per_step(r: arcbiped.SimulationResult, key: str) -> np.ndarray:
        return np.array([s[key] for s in r.metrics["steps"]], dtype=float)

    deltas = {
        "impact times [s]": np.abs(default.impact_times - tight.impact_times).max(),
        "step-end ‖e‖∞ [rad]": np.abs(
            per_step(default, "final_error_inf") - per_step(tight, "final_error_inf")
        ).max(),
        "per-step peak |u| [N·m]": np.abs(
            per_step(default, "u_peak") - per_step(tight, "u_peak")
        ).max(),
        "β̂ at the impacts [kg]": np.abs(
            np.array([s.beta_hat for s in default.steps])
            - np.array([s.beta_hat for s in tight.steps])
        ).max(),
        "final β̂ [kg]": np.abs(
            np.asarray(default.metrics["beta_hat_final"])
            - np.asarray(tight.metrics["beta_hat_final"])
        ).max(),
    }
    print({k: f"{v:.2e}" for k, v in deltas.items()})
    assert all(v <= METRIC_TOLERANCE for v in deltas.values()), deltas
    # the point of the method: the stability-limited DOPRI5 needs far more evaluations
    # (measured 23 167 against 562 908)
    assert default.stats.rhs_evals * 10 < tight.stats.rhs_evals, (
        default.stats,
        tight.stats,
    )
    assert default.stats.jac_evals > 0
    assert default.stats.lu_decomps >= default.stats.jac_evals


def test_convergence_check_refines_radau5(
    runs: tuple[arcbiped.SimulationResult, arcbiped.SimulationResult],
) -> None:
    default, _ = runs
    finer_setup = refined(default.setup)
    assert finer_setup.simulation.integrator == Radau5(rtol=1e-9, atol=1e-11)
    report = convergence_report(default, arcbiped.simulate(finer_setup))
    assert report["refined_integrator"].startswith("RADAU5 rtol=1e-9")
    assert report["converged"], report
