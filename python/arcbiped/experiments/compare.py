"""``arcbiped compare``: the four cases of docs/model.md §4.4 on one setup — Case 1 IO-PD on the
nominal (wrong) model, Case 2 adaptive control (K_ξ = 60 I; also K_ξ = 40 I), Case 3 robust
control with a frozen estimate, Case 4 ARC — with the same compensator, reference, initial
state, f̃ and impact handling, and a metrics table per case.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from arcbiped._native import InvalidParameterError
from arcbiped.config import CASES, ControllerCase, SimulationSetup, paper_setup
from arcbiped.experiments.common import (
    ExperimentConfig,
    metrics_markdown,
    metrics_record,
    write_json,
    write_text,
)
from arcbiped.experiments.fig3 import estimates_plot
from arcbiped.plotting import ComparisonRun, comparison_figure, save_figure
from arcbiped.simulation import SimulationResult

__all__ = ["CompareConfig", "case_setups", "comparison_run", "gains_label", "run_compare"]

CASE_TITLES = {
    "io_pd": "Case 1 IO-PD",
    "ac": "Case 2 AC",
    "rc": "Case 3 RC",
    "arc": "Case 4 ARC",
    "computed_torque": "exact computed torque",
}


@dataclass(frozen=True)
class CompareConfig(ExperimentConfig):
    """The comparison: base setup, steps, the cases, the extra AC gain."""

    #: The compared cases, each with the paper's gains (docs/model.md §4.4).
    cases: tuple[str, ...] = ("io_pd", "ac", "rc", "arc")
    #: Also run AC with this K_ξ (docs/model.md §4.4: "also report K_ξ = 40 I"); 0: skip.
    ac_extra_k_xi: float = 40.0
    #: No convergence re-runs by default for the comparison (fig3 checks ARC).
    convergence_check: bool = False

    def validate(self) -> None:
        """As :meth:`ExperimentConfig.validate`, and the cases and the extra AC gain."""
        super().validate()
        unknown = [c for c in self.cases if c not in CASES]
        if not self.cases or unknown:
            raise InvalidParameterError(
                f"experiment.cases: expected a non-empty list of {', '.join(CASES)}, "
                f"got {list(self.cases)!r}"
            )
        k = self.ac_extra_k_xi
        if isinstance(k, bool) or not isinstance(k, (int, float)) or not 0.0 <= k < math.inf:
            raise InvalidParameterError(
                f"experiment.ac_extra_k_xi: expected a number ≥ 0 (0: skip), got {k!r}"
            )


def case_setups(cfg: CompareConfig) -> dict[str, SimulationSetup]:
    """One setup per case: the base setup with that case's paper controller."""
    base = cfg.run_setup()
    out: dict[str, SimulationSetup] = {}
    for case in cfg.cases:
        spec = paper_setup(case).controller  # type: ignore[arg-type]
        out[CASE_TITLES.get(case, case)] = base.replace(controller=spec)
    if cfg.ac_extra_k_xi > 0 and "ac" in cfg.cases:
        tree = {"controller": {"case": "ac", "gains": {"k_xi": cfg.ac_extra_k_xi}}}
        spec = SimulationSetup.from_dict(tree).controller
        out[f"Case 2 AC (K_ξ = {cfg.ac_extra_k_xi:g} I)"] = base.replace(controller=spec)
    return out


def run_compare(out: str | os.PathLike[str], config: CompareConfig | None = None) -> dict[str, Any]:
    """Runs every case (in parallel) and writes ``comparison.{png,pdf}``, the estimates of the
    adapting cases, ``metrics.json``, ``metrics.md`` and ``config.toml`` into ``out``."""
    cfg = CompareConfig() if config is None else config
    cfg.validate()
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    setups = case_setups(cfg)
    results = dict(zip(setups, cfg.run(list(setups.values()), "compare"), strict=True))
    doc: dict[str, Any] = {
        "experiment": "compare",
        "cases": {name: metrics_record(r) for name, r in results.items()},
    }
    curves = [
        comparison_run(r, f"{CASE_TITLES.get(r.setup.controller.case, n)} ({gains_label(r.setup)})")
        for n, r in results.items()
    ]
    save_figure(comparison_figure(curves, f"Cases 1–4 — {cfg.steps} steps"), out_dir / "comparison")
    for name, r in results.items():
        case: ControllerCase = r.setup.controller.case
        if case in ("ac", "arc"):
            fig = estimates_plot(r, f"{name} — parameter estimates ({gains_label(r.setup)})")
            save_figure(fig, out_dir / f"estimates_{_slug(name)}")
    write_json(out_dir / "metrics.json", doc)
    write_text(out_dir / "metrics.md", "# Cases 1–4\n\n" + metrics_markdown(doc["cases"]))
    cfg.to_toml(out_dir / "config.toml")
    return doc


def _gain(value: Any) -> str:
    """A gain equal to s·I (given as the number s or as the matrix) as "s I", any other
    matrix as "(matrix)"."""
    if isinstance(value, (int, float)):
        return rf"{value:g}\,I"
    m = np.asarray(value, dtype=float)
    if m.ndim == 2 and m.shape[0] == m.shape[1] and np.array_equal(m, m[0, 0] * np.eye(len(m))):
        return rf"{m[0, 0]:g}\,I"
    return r"\mathrm{(matrix)}"


def gains_label(setup: SimulationSetup) -> str:
    """The gains that tell the compared laws apart, in mathtext: K_p, K_d for the PD laws,
    K_ξ (and Γ when adapting, K_s with a robust term) for the sliding laws."""
    c = setup.controller
    g = c.gains
    if c.case in ("io_pd", "computed_torque"):
        return rf"$K_p = {c.kp:g}\,I$, $K_d = {c.kd:g}\,I$"
    parts = [rf"$K_\xi = {_gain(g.k_xi)}$"]
    if c.case in ("ac", "arc"):
        parts.append(rf"$\Gamma = {_gain(g.gamma)}$")
    if c.case in ("rc", "arc"):
        parts.append(rf"$K_s = {_gain(g.k_s)}$")
    return ", ".join(parts)


def comparison_run(result: SimulationResult, label: str) -> ComparisonRun:
    """The ‖e‖∞ and ‖u‖₂ curves of a run and how it ended, for :func:`comparison_figure`."""
    return ComparisonRun(
        label=label,
        t=result.t,
        e_inf=np.max(np.abs(result.error), axis=1),
        u_norm=np.linalg.norm(result.u, axis=1),
        outcome=result.outcome.kind,
        failure_t=None if result.outcome.ok else result.outcome.t,
        step_end_t=result.impact_times,
        step_end_e=[s["final_error_inf"] for s in result.metrics["steps"]],
    )


def _slug(name: str) -> str:
    ascii_name = name.lower().replace("ξ", "xi")
    return "_".join("".join(c if c.isascii() and c.isalnum() else " " for c in ascii_name).split())
