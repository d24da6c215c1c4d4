"""The paper experiments run end to end on short walks: ``fig3``, ``fig4`` and ``compare`` write
their PNG and PDF figures, ``metrics.json`` (per case at least ``outcome``, ``steps_completed``,
``e_final_inf`` per step, ``u_peak``, ``beta_hat_final``), ``metrics.md`` and the config used,
which reads back to the same experiment; the convergence check reports the refined integrator;
a baseline that falls is a reported outcome, not an error; the claims logic gives verdicts
from the numbers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from arcbiped import InvalidParameterError
from arcbiped.cli import main
from arcbiped.experiments.compare import CompareConfig, run_compare
from arcbiped.experiments.fig3 import Fig3Config, run_fig3
from arcbiped.experiments.fig4 import Fig4Config, run_fig4
from arcbiped.experiments.results import claims

REQUIRED = {"outcome", "steps_completed", "e_final_inf", "u_peak", "beta_hat_final"}


def _assert_files(out: Path, stems: list[str]) -> None:
    for stem in stems:
        for ext in ("png", "pdf"):
            path = out / f"{stem}.{ext}"
            assert path.stat().st_size > 1000, path
    for name in ("metrics.json", "metrics.md", "config.toml"):
        assert (out / name).stat().st_size > 0, name


def test_fig3_writes_figures_metrics_config_and_converges(tmp_path: Path) -> None:
    doc = run_fig3(tmp_path, Fig3Config(steps=1))
    _assert_files(
        tmp_path, ["tracking", "tracking_error", "tracking_error_log", "estimates", "torques"]
    )
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved == json.loads(json.dumps(doc))
    arc = saved["cases"]["arc"]
    assert set(arc) >= REQUIRED
    assert arc["outcome"] == "completed"
    assert arc["steps_completed"] == 1
    assert len(arc["e_final_inf"]) == 1
    assert 0.0 < arc["e_final_inf"][0] < 0.2
    conv = saved["convergence"]
    assert conv["converged"], conv
    assert "rtol=1e-9" in conv["refined_integrator"]
    back = Fig3Config.from_toml(tmp_path / "config.toml")
    assert back == Fig3Config(steps=1)


def test_compare_reports_every_case_and_a_failing_baseline(tmp_path: Path) -> None:
    doc = run_compare(tmp_path, CompareConfig(steps=1))
    names = set(doc["cases"])
    assert {"Case 1 IO-PD", "Case 2 AC", "Case 3 RC", "Case 4 ARC"} <= names
    for record in doc["cases"].values():
        assert set(record) >= REQUIRED
    # Case 1 (PD on the wrong masses) does not touch down within the allowed phase range
    io_pd = doc["cases"]["Case 1 IO-PD"]
    assert io_pd["outcome"] != "completed"
    assert io_pd["failure"]
    assert doc["cases"]["Case 4 ARC"]["outcome"] == "completed"
    _assert_files(tmp_path, ["comparison", "estimates_case_4_arc"])


def test_fig4_variants_differ_only_in_the_square_wave(tmp_path: Path) -> None:
    doc = run_fig4(tmp_path, Fig4Config(steps=1, convergence_check=False))
    assert doc["main_variant"].startswith("square wave A=10")
    cases = doc["cases"]
    assert set(cases) == {v[0] for v in Fig4Config().variants}
    nominal, main = cases["nominal"], cases[doc["main_variant"]]
    assert main["unmodeled_norm_max"] > nominal["unmodeled_norm_max"]
    _assert_files(tmp_path, ["tracking", "variants"])


def test_cli_fig3_and_config_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fig3", "--out", str(tmp_path), "--steps", "1"]) == 0
    assert "| arc |" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("[experiment]\nstepz = 2\n")
    with pytest.raises(InvalidParameterError, match="stepz"):
        Fig3Config.from_toml(bad)


def _record(final: float, peak: float, after: float, rest: float, beta: float) -> dict[str, object]:
    return {
        "outcome": "completed",
        "e_final_inf": [0.05, final],
        "time_to_threshold": 0.5,
        "u_peak": 100.0,
        "u_peak_per_step": [100.0, peak],
        "u_rms": 5.0,
        "chattering_after_impacts": after,
        "chattering_rest_of_steps": rest,
        "chattering_after_initial_reset": after,
        "beta_error_final": beta,
        "beta_hat_final": [0.4, 0.8, 4.8],
    }


def test_claim_verdicts_follow_the_numbers() -> None:
    good = {
        "cases": {
            "Case 4 ARC": _record(0.004, 10.0, 900.0, 100.0, 0.5),
            "Case 2 AC": _record(0.006, 40.0, 500.0, 100.0, 3.0),
        }
    }
    fig4 = {
        "main_variant": "w",
        "cases": {"nominal": _record(0.004, 10, 1, 1, 1), "w": _record(0.005, 10, 1, 1, 1)},
    }
    verdicts = [c["verdict"] for c in claims({}, good, fig4, 6.56)]
    assert verdicts == ["holds"] * 5
    bad = {
        "cases": {
            "Case 4 ARC": _record(0.05, 10.0, 100.0, 100.0, 6.0),
            "Case 2 AC": _record(0.001, 11.0, 100.0, 100.0, 3.0),
        }
    }
    fig4_bad = {
        "main_variant": "w",
        "cases": {"nominal": _record(0.004, 10, 1, 1, 1), "w": _record(0.05, 10, 1, 1, 1)},
    }
    verdicts = [c["verdict"] for c in claims({}, bad, fig4_bad, 6.56)]
    assert verdicts == [
        "holds in part",
        "does not hold",
        "does not hold",
        "holds in part",
        "does not hold",
    ]
