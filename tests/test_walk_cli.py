"""``arcbiped walk`` writes its files."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from arcbiped.cli import main
from arcbiped.config import SimulationSetup, paper_setup
from arcbiped.experiments.walk import walk_setup


def test_walk_writes_the_files(tmp_path: Path) -> None:
    out = tmp_path / "walk"
    assert main(["walk", "--steps", "2", "--out", str(out)]) == 0
    for name in ("joints", "stick_figure"):
        for ext in ("png", "pdf"):
            path = out / f"{name}.{ext}"
            assert path.stat().st_size > 1000, path
    assert (out / "joints.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert SimulationSetup.from_toml(out / "config.toml") == walk_setup(steps=2)
    record = json.loads((out / "metrics.json").read_text())["cases"]["computed_torque"]
    assert record["outcome"] == "completed"
    assert record["steps_completed"] == 2
    assert len(record["step_durations"]) == 2
    assert "| computed_torque | completed | 2 |" in (out / "metrics.md").read_text()
    with np.load(out / "result.npz") as data:
        assert data["q"].shape[1] == 9
        assert data["steps_end"].shape == (2,)
    assert not list(out.glob("*.tmp"))


def test_walk_from_a_config_and_a_failed_walk(tmp_path: Path) -> None:
    cfg = tmp_path / "in.toml"
    walk_setup(steps=1).to_toml(cfg)
    out = tmp_path / "o"
    # Case 1 on the wrong masses β̂(0) does not complete the step: exit code 1, files written
    assert main(["walk", "--config", str(cfg), "--out", str(out), "--case", "io_pd"]) == 1
    assert SimulationSetup.from_toml(out / "config.toml").controller.case == "io_pd"
    record = json.loads((out / "metrics.json").read_text())["cases"]["io_pd"]
    assert record["outcome"] != "completed"
    assert record["failure"]
    assert (out / "stick_figure.png").stat().st_size > 1000


def test_walk_case_flag_keeps_the_config_gains(tmp_path: Path) -> None:
    """``--case`` sets only ``controller.case``: every gain of ``--config`` is kept (issue 11)."""
    base = walk_setup(steps=1)
    gains = dataclasses.replace(
        base.controller.gains, phi=12.5, k_xi=55.0, beta_hat0=(0.5, 0.9, 5.0)
    )
    mine = base.replace(controller=dataclasses.replace(base.controller, gains=gains, kp=90.0))
    cfg = tmp_path / "in.toml"
    mine.to_toml(cfg)
    out = tmp_path / "o"
    main(["walk", "--config", str(cfg), "--out", str(out), "--case", "arc", "--steps", "1"])
    written = SimulationSetup.from_toml(out / "config.toml")
    assert written.controller.case == "arc"
    assert written.controller.gains == mine.controller.gains
    assert written.controller.gains != paper_setup("arc").controller.gains
    assert written.controller.kp == 90.0
    assert written.replace(controller=mine.controller) == mine
