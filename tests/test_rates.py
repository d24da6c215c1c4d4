"""``arcbiped rates`` and the digital controller in the setup (docs/model.md §4.6): the sampled
setup round-trips, the study's metrics of a short run, each run's convergence re-run at a tenth
of the tolerance, the command writes its files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from arcbiped import ArcError
from arcbiped.cli import main
from arcbiped.config import Sampled, SimulationSetup, paper_setup
from arcbiped.experiments import rates
from arcbiped.experiments.common import refined
from arcbiped.experiments.rates import (
    RatesConfig,
    convergence_markdown,
    digital_setup,
    rate_convergence,
    rate_metrics,
    rates_markdown,
    run_rates,
)
from arcbiped.simulation import simulate


def test_digital_setup_round_trips_and_bad_values_name_their_key() -> None:
    s = digital_setup(paper_setup("arc"), 1000.0, "implicit", 0.15)
    timing = s.simulation.timing
    assert isinstance(timing, Sampled)
    assert timing.control_period == pytest.approx(1e-3)
    assert timing.discretization == "implicit"
    assert SimulationSetup.from_dict(s.to_dict()) == s
    bad = s.to_dict()
    bad["simulation"]["timing"]["prediction_scale"] = -1.0
    with pytest.raises(ArcError, match=r"simulation\.timing\.prediction_scale"):
        SimulationSetup.from_dict(bad)


def test_implicit_arc_at_one_kilohertz_completes_a_step_with_moderate_torque() -> None:
    setup = digital_setup(paper_setup("arc").with_steps(2), 1000.0, "implicit", 0.15)
    m = rate_metrics(simulate(setup))
    assert m["outcome"] == "completed", m["failure"]
    # continuous-time ARC peaks at 15.9 N·m in step 2 (docs/results.md)
    assert m["u_peak_after_1"] is not None
    assert m["u_peak_after_1"] < 40.0
    explicit = rate_metrics(
        simulate(digital_setup(paper_setup("arc").with_steps(2), 1000.0, "zoh_explicit"))
    )
    assert explicit["outcome"] != "completed"
    assert explicit["e_end_max"] is None


def test_a_run_converges_and_a_changed_outcome_is_flagged() -> None:
    setup = digital_setup(paper_setup("arc").with_steps(1), 2000.0, "implicit", 0.15)
    base, finer = simulate(setup), simulate(refined(setup))
    same = rate_convergence(base, finer)
    assert same["converged"], same
    json.dumps(same, allow_nan=False)  # plain JSON values (metrics.json)
    assert same["refined_integrator"] != base.integrator
    assert same["largest_change"] is not None
    assert same["largest_change"] <= 1e-6
    # a "refined" run that ends otherwise (the explicit hold scuffs at 2 kHz) is not converged
    explicit = digital_setup(paper_setup("arc").with_steps(1), 2000.0, "zoh_explicit")
    failed = simulate(explicit)
    changed = rate_convergence(base, failed)
    assert not changed["same_outcome"]
    assert not changed["converged"]
    assert changed["refined_outcome"] == failed.outcome.kind != "completed"
    # a failed run that fails the same way refined: only its outcome and steps are compared
    again = rate_convergence(failed, simulate(refined(explicit)))
    assert again["same_outcome"], again
    assert again["converged"]
    assert again["largest_change"] is None  # a failed run's metrics are not compared
    doc = {
        "continuous": {"arc": {**rate_metrics(base), "convergence": same}},
        "series": {
            "ARC implicit": {"2000": {**rate_metrics(base), "convergence": changed}},
            "ARC explicit ZOH": {"2000": {**rate_metrics(failed), "convergence": again}},
        },
    }
    lines = rates_markdown(doc).splitlines()
    assert lines[0].endswith("| refined run |")
    assert lines[2].startswith("| arc | continuous |")
    assert lines[2].endswith("| converged |")
    assert lines[3].endswith(f"| **{failed.outcome.kind} after 0 steps** |")
    assert lines[4].endswith("| same outcome |")
    summary = convergence_markdown(doc)
    assert "1 of 2 completed runs converged" in summary
    assert f"ARC implicit at 2000 Hz (completed after 1 steps, refined: {failed.outcome.kind}" in (
        summary
    )


def test_the_convergence_record_is_plain_json_when_numpy_floats_move_most(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Impact times are numpy floats: when one of them is the largest change, the record must
    still hold only JSON values (a numpy bool in ``converged`` broke ``metrics.json``)."""
    setup = digital_setup(paper_setup("arc").with_steps(1), 2000.0, "implicit", 0.15)
    base = simulate(setup)
    report = {
        "refined_integrator": "finer",
        "same_outcome": True,
        "max_change": {"impact_times": np.float64(2e-7), "u_peak": 1e-9},
    }
    monkeypatch.setattr(rates, "convergence_report", lambda *_: report)
    record = rate_convergence(base, base)
    assert record["converged"] is True
    assert record["largest_change_metric"] == "impact_times"
    json.dumps(record, allow_nan=False)


def test_rates_command_writes_its_files(tmp_path: Path) -> None:
    config = tmp_path / "rates.toml"
    RatesConfig(steps=1, rates=(2000.0,), baselines=("io_pd",)).to_toml(config)
    out = tmp_path / "out"
    assert main(["rates", "--out", str(out), "--config", str(config)]) == 0
    for name in ("rates.png", "rates.pdf", "metrics.json", "metrics.md", "config.toml"):
        assert (out / name).is_file(), name
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["continuous"]) == {"arc", "io_pd"}
    implicit = doc["series"]["ARC implicit, κ = 0.15"]["2000"]
    assert implicit["outcome"] == "completed"
    assert implicit["convergence"]["converged"], implicit["convergence"]
    assert all("convergence" in rec for rec in doc["continuous"].values())
    text = (out / "metrics.md").read_text()
    assert "| ARC explicit ZOH | 2000 |" in text
    assert "| refined run |" in text


def test_run_rates_config_is_reloadable(tmp_path: Path) -> None:
    cfg = RatesConfig(steps=1, rates=(2000.0,), baselines=())
    run_rates(tmp_path, cfg)
    assert RatesConfig.from_toml(tmp_path / "config.toml") == cfg
