"""A run with 1 kHz zero-order-held sensor noise (σ_q = 0.002 rad, σ_q̇ = 0.02 rad/s) on the
paper's ARC setup: the noise instants are integrator breakpoints (simulation/closed_loop.rs),
so the default RADAU5 (rtol 1e-8) and DOPRI5 rtol 1e-8 agree with a tight DOPRI5 reference
(rtol 1e-10) to 1e-6 in impact time (s), step-end ‖e‖∞ (rad) and β̂ (kg), and the noise stays
a pure function of (seed, sample, channel): the same setup gives the same run bit for bit."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import arcbiped
from arcbiped.config import Dopri5, Radau5, SimulationSetup
from arcbiped.setup_types import NoiseSpec

#: The accuracy users need (issue 12): every metric within this of a tight reference.
METRIC_TOLERANCE = 1e-6


def _noisy() -> SimulationSetup:
    s = arcbiped.paper_setup("arc").with_steps(1)
    return s.replace(noise=NoiseSpec(seed=7, period=1e-3, sigma_q=0.002, sigma_qd=0.02))


def _with(setup: SimulationSetup, integrator: Dopri5 | Radau5) -> SimulationSetup:
    return setup.replace(simulation=dataclasses.replace(setup.simulation, integrator=integrator))


@pytest.fixture(scope="module")
def reference() -> arcbiped.SimulationResult:
    return arcbiped.simulate(_with(_noisy(), Dopri5(rtol=1e-10, atol=1e-12)))


def _deltas(run: arcbiped.SimulationResult, ref: arcbiped.SimulationResult) -> dict[str, float]:
    assert run.outcome.kind == ref.outcome.kind
    assert len(run.steps) == len(ref.steps) == 1

    def per_step(r: arcbiped.SimulationResult, key: str) -> np.ndarray:
        return np.array([s[key] for s in r.metrics["steps"]], dtype=float)

    return {
        "impact times [s]": float(np.abs(run.impact_times - ref.impact_times).max()),
        "step-end ‖e‖∞ [rad]": float(
            np.abs(per_step(run, "final_error_inf") - per_step(ref, "final_error_inf")).max()
        ),
        "β̂ [kg]": float(
            np.abs(
                np.asarray(run.metrics["beta_hat_final"])
                - np.asarray(ref.metrics["beta_hat_final"])
            ).max()
        ),
    }


@pytest.mark.parametrize(
    "integrator", [Radau5(rtol=1e-8, atol=1e-10), Dopri5(rtol=1e-8, atol=1e-10)], ids=str
)
def test_noisy_run_matches_the_tight_reference(
    reference: arcbiped.SimulationResult, integrator: Dopri5 | Radau5
) -> None:
    run = arcbiped.simulate(_with(_noisy(), integrator))
    deltas = _deltas(run, reference)
    print(integrator, run.stats, {k: f"{v:.2e}" for k, v in deltas.items()})
    assert all(v <= METRIC_TOLERANCE for v in deltas.values()), deltas


def test_noisy_run_is_reproducible() -> None:
    a, b = arcbiped.simulate(_noisy()), arcbiped.simulate(_noisy())
    assert a.stats.rhs_evals == b.stats.rhs_evals
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.u, b.u)
