"""``arcbiped certify`` writes its files (and the gain scan with a re-certification)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

import arcbiped
from arcbiped.certificate import Certificate
from arcbiped.cli import main
from arcbiped.config import InitialCondition, SimulationSetup

PNG = b"\x89PNG\r\n\x1a\n"


def test_certify_writes_the_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cert"
    assert main(["certify", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "does not hold" in printed
    png = out / "lyapunov.png"
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == PNG
    assert (out / "lyapunov.pdf").stat().st_size > 1000
    md = (out / "certificate.md").read_text()
    assert md.startswith("## Theorem 1 certificate")
    cert = Certificate.from_json((out / "certificate.json").read_text())
    assert cert.steps == 3
    assert cert.c5
    assert not cert.holds
    assert SimulationSetup.from_toml(out / "config.toml") == arcbiped.paper_setup("arc")
    assert not (out / "gain_scan.md").exists()
    assert not list(out.glob("*.tmp"))
    assert not list(out.glob(".*"))


def test_certify_scan_recertifies_the_nearby_gains(tmp_path: Path) -> None:
    # a small initial error keeps the ω_c = 120 re-certification run fast
    base = arcbiped.paper_setup("arc")
    sim = dataclasses.replace(base.simulation, initial=InitialCondition(0.15, 0.02, 0.03))
    cfg = tmp_path / "in.toml"
    base.replace(simulation=sim).to_toml(cfg)
    out = tmp_path / "scan"
    assert main(["certify", "--out", str(out), "--config", str(cfg), "--steps", "2", "--scan"]) == 0
    table = (out / "gain_scan.md").read_text()
    assert "| ω_c | k_ξ |" in table
    assert "Re-certification of ω_c = 120, k_ξ = 160" in table
    scan = json.loads((out / "gain_scan.json").read_text())
    assert scan["candidate"] == [120.0, 160.0]
    assert scan["recertified_holds"] is True
    assert len(scan["points"]) == 24
    rec = out / "recertified"
    assert (rec / "lyapunov.png").read_bytes()[:8] == PNG
    recert = Certificate.from_json((rec / "certificate.json").read_text())
    assert recert.omega_c == 120.0
    assert recert.holds
    assert recert.holds_as_printed
    b_c = SimulationSetup.from_toml(rec / "config.toml").controller.gains.b_c
    assert b_c == tuple(tuple(14400.0 if i == j else 0.0 for j in range(9)) for i in range(9))
    main_cert = Certificate.from_json((out / "certificate.json").read_text())
    assert main_cert.steps == 2


def test_certify_bad_config_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text('[controller]\ncase = "io_pd"\n')
    assert main(["certify", "--out", str(tmp_path / "o"), "--config", str(cfg)]) == 2
    assert "ARC law" in capsys.readouterr().err
