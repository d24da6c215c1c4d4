"""``arcbiped results`` writes, besides docs/results.md, the files every command writes into its
work folder: metrics.json and metrics.md (the claims' verdicts) and config.toml. The runs
themselves are replaced by stubs here (each experiment has its own tests)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import pytest

from arcbiped.experiments import results

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def test_results_writes_its_metrics_and_config(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def run(*_args: Any, **_kwargs: Any) -> dict[str, Any]:
        return {}

    for name in ("run_fig3", "run_fig4", "run_compare", "run_plant_comparison", "run_rates"):
        monkeypatch.setattr(results, name, run)
    monkeypatch.setattr(results, "_sampled_runs", run)
    monkeypatch.setattr(results, "plant_section", lambda *_: "")
    monkeypatch.setattr(results, "rates_section", lambda *_: "")
    monkeypatch.setattr(results, "_document", lambda *_: "# the document\n")
    verdict = [{"claim": "1. accuracy", "verdict": "holds", "evidence": "0.004 rad"}]
    monkeypatch.setattr(results, "claims", lambda *_: verdict)
    out, work = tmp_path / "results.md", tmp_path / "work"
    assert results.write_results(out, work=work, long_steps=7) == out
    assert out.read_text() == "# the document\n"
    metrics = json.loads((work / "metrics.json").read_text())
    assert metrics == {
        "experiment": "results",
        "document": str(out),
        "claims": {"3 steps": verdict, "7 steps": verdict},
    }
    md = (work / "metrics.md").read_text()
    assert "## 7 steps" in md
    assert "| 1. accuracy | **holds** | 0.004 rad |" in md
    config = tomllib.loads((work / "config.toml").read_text())
    assert config == {"results": {"out": str(out), "long_steps": 7}}
