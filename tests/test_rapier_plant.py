"""The independent rapier plant from Python: the paper's ARC setup walks on rapier (free root,
contact impacts, a held stance foot) with the controller computing torques from arcbiped's
model; the result has the same arrays and metrics as the biped-dyn plant plus the plant's own
record (slip, touchdown impulses next to arcbiped's impact map); its tracking stays close to
the biped-dyn run; bad plant options, and settings the plant cannot honour, are clear errors;
fig3 runs on either plant."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import arcbiped
from arcbiped.config import Rk4, Sampled
from arcbiped.experiments.fig3 import Fig3Config, run_fig3
from arcbiped.experiments.plant_comparison import (
    plant_section,
    run_plant_comparison,
    touchdown_rows,
)

DT = 2e-5  # the impact comparison is close to the map at ≤ 2e-5 s (at 5e-5 it degrades)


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
    # rapier's contact stopped the landing foot; its post-impact rates and impulse are close
    # to arcbiped's impact map at rapier's pre-impact state (measured at this step: rate gaps
    # 0.171, 0.082 rad/s at scales 1.33, 1.49; vertical impulses 0.193, 0.158 N·s against
    # 0.173, 0.143)
    for td in on_rapier.plant["touchdowns"]:
        assert td["contact_steps"] <= 5  # measured 3 and 2: the contact stops the foot at once
        gap = np.max(np.abs(np.subtract(td["qd_plus"], td["map_qd_plus"])))
        assert gap < 0.15 * np.max(np.abs(td["map_qd_plus"])), gap
        assert 0.8 < td["contact_impulse"][2] / td["map_impulse"][2] < 1.3
    # same controller, same gait: end-of-step errors agree to 3e-3 rad (measured 0.0437/0.0122
    # against 0.0451/0.0127 rad), step durations to 3e-3 s (measured 0.3155/0.4284 against
    # 0.3140/0.4304 s)
    e_rapier = [s["final_error_inf"] for s in on_rapier.metrics["steps"]]
    e_ideal = [s["final_error_inf"] for s in ideal.metrics["steps"]]
    assert np.allclose(e_rapier, e_ideal, atol=3e-3), (e_rapier, e_ideal)
    assert np.allclose(on_rapier.step_durations, ideal.step_durations, atol=3e-3)


def test_bad_plant_options() -> None:
    setup = arcbiped.paper_setup("arc").with_steps(1)
    with pytest.raises(arcbiped.InvalidParameterError, match="plant"):
        arcbiped.simulate(setup, plant="mujoco")  # type: ignore[arg-type]
    with pytest.raises(arcbiped.InvalidParameterError, match="dt"):
        arcbiped.simulate(setup, plant="rapier", rapier_dt=-1.0)


def test_settings_rapier_cannot_honour_are_errors() -> None:
    """The rapier plant integrates with its own scheme at rapier_dt and samples the controller
    at whole multiples of it: another integrator or control period is an error naming the
    setting, raised before anything runs."""
    setup = arcbiped.paper_setup("arc").with_steps(1)
    rk4 = setup.replace(simulation=dataclasses.replace(setup.simulation, integrator=Rk4(dt=1e-4)))
    with pytest.raises(arcbiped.InvalidParameterError, match=r"^simulation\.integrator: "):
        arcbiped.simulate(rk4, plant="rapier", rapier_dt=DT)
    sampled = setup.replace(
        simulation=dataclasses.replace(setup.simulation, timing=Sampled(control_period=1.5 * DT))
    )
    with pytest.raises(
        arcbiped.InvalidParameterError, match=r"^simulation\.timing\.control_period: "
    ):
        arcbiped.simulate(sampled, plant="rapier", rapier_dt=DT)


def test_fig3_on_rapier(tmp_path: Path) -> None:
    doc = run_fig3(tmp_path, Fig3Config(steps=1, plant="rapier", rapier_dt=DT))
    assert doc["cases"]["arc"]["outcome"] == "completed"
    assert doc["plant"]["dt"] == DT
    assert doc["convergence"]["same_outcome"]
    assert (tmp_path / "tracking.png").stat().st_size > 1000


def test_plant_comparison_section_reports_every_touchdown(tmp_path: Path) -> None:
    docs = run_plant_comparison(tmp_path, steps=1, rapier_dt=DT)
    rows = touchdown_rows(docs["rapier"]["plant"])
    assert [r.step for r in rows] == [1]
    row = rows[0]
    assert row.contact_time < 1e-3  # the time cap was not reached
    assert row.rate_gap < 0.15 * row.rate_scale
    text = plant_section(docs)
    assert "## The rapier plant against biped-dyn, 1 step" in text
    assert f"| 1 | {row.slip:.1e} | {row.contact_time * 1e3:.2f} | {row.rate_gap:.3f}" in text
    assert "ARC on rapier" in text
    assert "ARC on biped-dyn" in text
    assert (tmp_path / "rapier" / "metrics.json").exists()
    assert (tmp_path / "biped-dyn" / "metrics.json").exists()
