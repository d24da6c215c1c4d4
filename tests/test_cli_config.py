"""Every command reads the config.toml any other wrote (or rejects it in one line saying why),
honours a plain setup's ``simulation.steps``, and writes back one consistent ``steps``."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path
from typing import Any

import pytest

from arcbiped.cli import main
from arcbiped.config import SimulationSetup, paper_setup
from arcbiped.experiments.config_file import read_setup
from arcbiped.experiments.fig3 import Fig3Config

METRICS_FILES = ("metrics.json", "metrics.md", "config.toml")


def _custom_setup() -> SimulationSetup:
    """The paper's ARC setup, one step, with a changed gain and masses (kept through every
    round trip)."""
    base = paper_setup("arc").with_steps(1)
    gains = dataclasses.replace(base.controller.gains, phi=12.5)
    robot = dataclasses.replace(base.robot, masses=(0.45, 0.8, 4.6))
    return base.replace(controller=dataclasses.replace(base.controller, gains=gains), robot=robot)


def _steps_keys(path: Path) -> list[str]:
    return re.findall(r"^steps = .*$", path.read_text(), re.M)


def _written(out: Path) -> None:
    for name in METRICS_FILES:
        assert (out / name).stat().st_size > 0, out / name


def test_the_config_round_trip_between_commands(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    mine = _custom_setup()
    plain = tmp_path / "plain.toml"
    mine.to_toml(plain)
    no_check = tmp_path / "no_check.toml"
    no_check.write_text("[experiment]\nconvergence_check = false\n\n" + _as_setup_table(plain))

    # fig3 honours the plain file's simulation.steps (1) and writes it back once
    fig3 = tmp_path / "fig3"
    assert main(["fig3", "--config", str(plain), "--out", str(fig3)]) == 0
    _written(fig3)
    assert _steps_keys(fig3 / "config.toml") == ["steps = 1"]
    assert json.loads((fig3 / "metrics.json").read_text())["cases"]["arc"]["steps_completed"] == 1
    assert Fig3Config.from_toml(fig3 / "config.toml").setup == mine
    assert read_setup(fig3 / "config.toml", "walk") == mine

    # walk reads fig3's config; certify reads walk's; both keep every value
    walk = tmp_path / "walk"
    assert main(["walk", "--config", str(fig3 / "config.toml"), "--out", str(walk)]) == 0
    _written(walk)
    assert SimulationSetup.from_toml(walk / "config.toml") == mine
    cert = tmp_path / "certify"
    assert main(["certify", "--config", str(walk / "config.toml"), "--out", str(cert)]) == 0
    _written(cert)
    assert SimulationSetup.from_toml(cert / "config.toml") == mine
    certificate = json.loads((cert / "metrics.json").read_text())
    assert certificate["steps_completed"] == 1
    _defined(certificate)
    _defined(json.loads((fig3 / "metrics.json").read_text()))

    # --steps overrides the file's steps, and the written config says so once
    fig3b = tmp_path / "fig3b"
    assert main(["fig3", "--config", str(no_check), "--steps", "2", "--out", str(fig3b)]) == 0
    assert _steps_keys(fig3b / "config.toml") == ["steps = 2"]
    back = Fig3Config.from_toml(fig3b / "config.toml")
    assert (back.steps, back.convergence_check) == (2, False)
    assert back.setup == mine.with_steps(2)
    capsys.readouterr()


def test_another_commands_settings_are_rejected_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    compare_config = tmp_path / "compare.toml"
    compare_config.write_text(
        "[experiment]\ncases = ['arc']\nac_extra_k_xi = 0.0\n\n[setup.simulation]\nsteps = 1\n"
    )
    for command in ("fig3", "fig4", "walk", "certify"):
        out = tmp_path / command
        assert main([command, "--config", str(compare_config), "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1, err
        assert str(compare_config) in err
        assert "ac_extra_k_xi, cases" in err
        assert not out.exists()
    rapier = tmp_path / "rapier.toml"
    rapier.write_text("[experiment]\nplant = 'rapier'\n")
    assert main(["walk", "--config", str(rapier), "--out", str(tmp_path / "w")]) == 2
    assert "experiment.plant: walk runs arcbiped's hybrid model only" in capsys.readouterr().err


def test_an_old_config_with_two_steps_takes_the_experiments(tmp_path: Path) -> None:
    """Files written before the steps had one home carry ``[experiment] steps`` and
    ``[setup.simulation] steps``; the experiment's wins, and the config written back has one."""
    old = tmp_path / "old.toml"
    old.write_text("[experiment]\nsteps = 2\n\n[setup.simulation]\nsteps = 3\n")
    config = Fig3Config.from_toml(old)
    assert config.steps == 2
    assert config.setup.simulation.steps == 2
    assert read_setup(old, "walk").simulation.steps == 2
    config.to_toml(tmp_path / "new.toml")
    assert _steps_keys(tmp_path / "new.toml") == ["steps = 2"]


def _keys(doc: dict[str, Any], out: set[str]) -> set[str]:
    """Every key of a metrics document; below ``cases`` and ``bounds`` the names are data."""
    for key, value in doc.items():
        out.add(key)
        if key in ("cases", "bounds"):
            for record in value.values():
                _keys(record, out)
        elif isinstance(value, dict):
            _keys(value, out)
    return out


def _defined(doc: dict[str, Any]) -> None:
    """Every key of a metrics.json is defined in docs/metrics.md."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "metrics.md").read_text()
    missing = sorted(k for k in _keys(doc, set()) if f"`{k}`" not in text)
    assert not missing, missing


def _as_setup_table(plain: Path) -> str:
    """A plain setup file's text with every table moved under ``[setup]``."""
    return re.sub(r"^\[(.+)\]$", r"[setup.\1]", plain.read_text(), flags=re.M)
