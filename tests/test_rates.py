"""``arcbiped rates`` and the digital controller in the setup (docs/model.md §4.6): the sampled
setup round-trips, the study's metrics of a short run, the command writes its files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from arcbiped import ArcError
from arcbiped.cli import main
from arcbiped.config import Sampled, SimulationSetup, paper_setup
from arcbiped.experiments.rates import RatesConfig, digital_setup, rate_metrics, run_rates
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


def test_rates_command_writes_its_files(tmp_path: Path) -> None:
    config = tmp_path / "rates.toml"
    RatesConfig(steps=1, rates=(2000.0,), baselines=("io_pd",)).to_toml(config)
    out = tmp_path / "out"
    assert main(["rates", "--out", str(out), "--config", str(config)]) == 0
    for name in ("rates.png", "rates.pdf", "metrics.json", "metrics.md", "config.toml"):
        assert (out / name).is_file(), name
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["continuous"]) == {"arc", "io_pd"}
    assert doc["series"]["ARC implicit, κ = 0.15"]["2000"]["outcome"] == "completed"
    assert "| ARC explicit ZOH | 2000 |" in (out / "metrics.md").read_text()


def test_run_rates_config_is_reloadable(tmp_path: Path) -> None:
    cfg = RatesConfig(steps=1, rates=(2000.0,), baselines=())
    run_rates(tmp_path, cfg)
    assert RatesConfig.from_toml(tmp_path / "config.toml") == cfg
