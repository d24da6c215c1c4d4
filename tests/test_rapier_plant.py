"""The independent rapier plant from Python: the paper's ARC setup walks on rapier (free root,
contact impacts, a held stance foot) with the controller computing torques from arcbiped's
model; the result has the same arrays and metrics as the biped-dyn plant plus the plant's own
record (slip, touchdown impulses next to arcbiped's impact map); its tracking stays close to
the biped-dyn run; bad plant options are clear errors; fig3 runs on either plant."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import arcbiped
from arcbiped.experiments.fig3 import Fig3Config, run_fig3

DT = 5e-5  # the paper's gains need ≤ 5e-5 s on rapier (1e-4 fails by step 3)


def test_arc_walks_on_rapier_close_to_biped_dyn() -> None:
    setup = arcbiped.paper_setup("arc").with_steps(2)
    on_rapier = arcbiped.simulate(setup, plant="rapier", rapier_dt=DT)
    ideal = arcbiped.simulate(setup)
    assert on_rapier.outcome.ok, on_rapier.outcome.message
    assert on_rapier.plant is not None
    assert on_rapier.plant["name"] == "rapier"
    assert ideal.plant is None
    assert on_rapier.q.shape[1] == 9
    assert on_rapier.metrics["steps_completed"] == 2
    # the held stance foot does not slip; every touchdown has a positive normal impulse
    assert max(on_rapier.plant["slip"]) < 1e-6
    for td in on_rapier.plant["touchdowns"]:
        assert td["impulse_window"][2] > 0.0
        assert td["map_impulse"][2] > 0.0
    # same controller, same gait: end-of-step errors agree to 1e-2 rad at this step (measured
    # 0.052/0.016 against 0.045/0.013 rad; at 1e-5 s they agree to 2e-4 rad), step durations to
    # 1e-2 s (measured 0.3197/0.4285 against 0.3140/0.4304 s: rapier's soft, finite-duration
    # contact and the touchdown detected at rapier's step)
    e_rapier = [s["final_error_inf"] for s in on_rapier.metrics["steps"]]
    e_ideal = [s["final_error_inf"] for s in ideal.metrics["steps"]]
    assert np.allclose(e_rapier, e_ideal, atol=1e-2), (e_rapier, e_ideal)
    assert np.allclose(on_rapier.step_durations, ideal.step_durations, atol=1e-2)


def test_bad_plant_options() -> None:
    setup = arcbiped.paper_setup("arc").with_steps(1)
    with pytest.raises(arcbiped.InvalidParameterError, match="plant"):
        arcbiped.simulate(setup, plant="mujoco")  # type: ignore[arg-type]
    with pytest.raises(arcbiped.InvalidParameterError, match="dt"):
        arcbiped.simulate(setup, plant="rapier", rapier_dt=-1.0)


def test_fig3_on_rapier(tmp_path: Path) -> None:
    doc = run_fig3(tmp_path, Fig3Config(steps=1, plant="rapier", rapier_dt=DT))
    assert doc["cases"]["arc"]["outcome"] == "completed"
    assert doc["plant"]["dt"] == DT
    assert doc["convergence"]["same_outcome"]
    assert (tmp_path / "tracking.png").stat().st_size > 1000
