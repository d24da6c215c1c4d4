"""Sweeps check before they write: a grid axis mixing value types, or a cell whose setup only
fails when planned, is refused before the manifest exists; a start killed before its manifest
was written leaves nothing that blocks the rerun."""

from __future__ import annotations

from pathlib import Path

import pytest

import sweep_fakes
from arcbiped import InvalidParameterError
from arcbiped.sweep import load_spec, run_sweep

BASE = """
[sweep]
name = "robust"
seed = 2
samples = 1
[set]
"simulation.steps" = 1
[[cases]]
case = "rc"
"""


@pytest.fixture(autouse=True)
def fakes(monkeypatch: pytest.MonkeyPatch) -> None:
    sweep_fakes.install(monkeypatch)


def write(tmp_path: Path, text: str) -> Path:
    spec = tmp_path / "spec.toml"
    spec.write_text(BASE + text)
    return spec


def test_a_grid_mixing_a_number_and_a_list_is_refused(tmp_path: Path) -> None:
    spec = write(tmp_path, '[grid]\n"controller.gains.k_xi" = [40.0, [40.0, 40.0, 40.0]]\n')
    with pytest.raises(InvalidParameterError, match="one type"):
        load_spec(spec)


def test_a_cell_that_fails_when_planned_is_refused_before_the_manifest(tmp_path: Path) -> None:
    spec = write(tmp_path, '[grid]\n"simulation.limits.min_hip_height" = [0.3, 5.0]\n')
    out = tmp_path / "out"
    with pytest.raises(InvalidParameterError, match="min_hip_height"):
        run_sweep(spec, out, progress=False, figures=False)
    assert not (out / "manifest.json").exists()


def test_a_killed_start_does_not_block_the_rerun(tmp_path: Path) -> None:
    spec = write(tmp_path, "")
    out = tmp_path / "out"
    out.mkdir()
    # what a kill between creating --out and writing the manifest leaves behind
    (out / ".tmp-12345-manifest.json").write_text("{")
    (out / "spec.toml").write_text(spec.read_text())
    result = run_sweep(spec, out, progress=False, figures=False)
    assert result.runs_executed == 1
    # a foreign file still makes the directory refused
    other = tmp_path / "other"
    other.mkdir()
    (other / "spec.toml").write_text("# someone else's file\n")
    with pytest.raises(InvalidParameterError, match="not empty"):
        run_sweep(spec, other, progress=False, figures=False)
