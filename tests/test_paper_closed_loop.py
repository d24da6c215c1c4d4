"""The paper's closed loop (docs/model.md §4.2, ARC, baseline f̃, 0.2 rad / 0.3 rad/s initial
errors): ARC walks 3 steps and 50 steps without failure; the used estimate β̂_π stays inside
[β_min − ε_β, β_max + ε_β] at every sample (the smooth projection's range, (C4)); over the
paper's three steps the end-of-step tracking error shrinks from step to step; every impact is
valid (normal impulse > 0, the old stance foot lifts off)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import arcbiped
from arcbiped.simulation import SimulationResult


def _check_estimates_in_range(result: SimulationResult) -> None:
    g = result.setup.controller.gains
    eps = np.broadcast_to(np.asarray(g.eps_beta, dtype=float), (3,))
    low = np.asarray(g.beta_min) - eps
    high = np.asarray(g.beta_max) + eps
    b = result.beta_hat
    assert np.all(b >= low - 1e-12), f"β̂_π below range: min {b.min(axis=0)} vs {low}"
    assert np.all(b <= high + 1e-12), f"β̂_π above range: max {b.max(axis=0)} vs {high}"


def _check_impacts(result: SimulationResult) -> None:
    for rec in result.steps:
        assert rec.impulse[2] > 0.0, f"step {rec.index}: normal impulse {rec.impulse[2]}"
        assert rec.old_foot_vertical_velocity >= 0.0, (
            f"step {rec.index}: old foot pulled down at {rec.old_foot_vertical_velocity} m/s"
        )


def test_arc_walks_the_papers_three_steps_with_shrinking_error() -> None:
    result = arcbiped.simulate(arcbiped.paper_setup("arc"))
    assert result.outcome.ok, result.outcome.message
    assert len(result.steps) == 3
    errors = [s["final_error_inf"] for s in result.metrics["steps"]]
    assert all(b < a for a, b in itertools.pairwise(errors)), errors
    assert errors[-1] < 0.01, errors
    _check_estimates_in_range(result)
    _check_impacts(result)


@pytest.mark.timeout(600)
def test_arc_walks_fifty_steps() -> None:
    result = arcbiped.simulate(arcbiped.paper_setup("arc").with_steps(50))
    assert result.outcome.ok, result.outcome.message
    assert len(result.steps) == 50
    _check_estimates_in_range(result)
    _check_impacts(result)
    late = [s["final_error_inf"] for s in result.metrics["steps"][10:]]
    # the baseline f̃ keeps acting: the error does not go to zero but stays in the boundary
    # layer's range (measured ≤ 0.02 rad from step 11 on)
    assert max(late) < 0.05, max(late)
    # after the initial transient (steps 1-2, measured 0.314 s and 0.430 s) the step times
    # stay within 5 % of the planned 0.4 s (measured ≤ 3 %)
    durations = result.step_durations[2:]
    assert np.all(np.abs(durations - 0.4) < 0.05 * 0.4), durations
