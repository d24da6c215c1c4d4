"""``arcbiped fig3``: the paper's Fig. 3 — ARC on the paper's setup over three steps
(docs/model.md §4.2, §5): the nine joint-tracking panels, the parameter estimates with their true
values and bounds, the torques; plus the metrics and a convergence check of the integrator.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from arcbiped.experiments.common import (
    IMPACT_WINDOW,
    ExperimentConfig,
    convergence_report,
    metrics_markdown,
    metrics_record,
    write_json,
    write_text,
)
from arcbiped.plotting import (
    case_name,
    estimates_figure,
    plot_joints,
    save_figure,
    torques_figure,
    tracking_error_figure,
    tracking_error_log_figure,
)
from arcbiped.simulation import SimulationResult

__all__ = ["Fig3Config", "estimates_plot", "run_fig3", "run_title", "write_run_figures"]


@dataclass(frozen=True)
class Fig3Config(ExperimentConfig):
    """Fig. 3: the setup (default the paper's ARC setup), steps (3), convergence check."""


def estimates_plot(result: SimulationResult, title: str) -> Figure:
    """The estimates of one run: β̂_π with the raw β̂ and the projection bounds for ARC (the
    one law that projects), the estimate alone otherwise."""
    projects = result.setup.controller.case == "arc"
    gains = result.setup.controller.gains
    return estimates_figure(
        result.t,
        result.beta_hat,
        result.setup.robot.masses,
        list(result.impact_times),
        title,
        beta_hat_raw=result.beta_hat_raw if projects else None,
        bounds=(gains.beta_min, gains.beta_max) if projects else None,
    )


def write_run_figures(result: SimulationResult, out: Path, title: str) -> list[Path]:
    """Tracking, tracking error (linear and log |e|), estimates and torques of one run."""
    impacts = list(result.impact_times)
    paths = save_figure(
        plot_joints(
            result.t, result.q, result.q_des, impacts,
            title=f"{title}: joint angles q and reference $q_d$",
        ),
        out / "tracking",
    )  # fmt: skip
    paths += save_figure(
        tracking_error_figure(
            result.t, result.q, result.q_des, impacts, f"{title}: tracking error $e = q - q_d$"
        ),
        out / "tracking_error",
    )
    paths += save_figure(
        tracking_error_log_figure(
            result.t, result.q, result.q_des, impacts, f"{title}: tracking error $|e|$, log scale"
        ),
        out / "tracking_error_log",
    )
    paths += save_figure(estimates_plot(result, f"{title}: parameter estimates"), out / "estimates")
    # the initial reset (0.2 rad, 0.3 rad/s off the reference) gives the torque peak
    zoom_after = float(result.t[0]) + IMPACT_WINDOW * result.setup.gait.step_period
    paths += save_figure(
        torques_figure(result.t, result.u, impacts, f"{title}: joint torques", zoom_after),
        out / "torques",
    )
    return paths


def run_title(figure: str, result: SimulationResult, detail: str | None = None) -> str:
    """ "Fig. 3 — ARC, 3 steps" (``detail`` replaces the case name)."""
    what = case_name(result.setup.controller.case) if detail is None else detail
    n = result.setup.simulation.steps
    return f"{figure} — {what}, {n} step{'' if n == 1 else 's'}"


def run_fig3(out: str | os.PathLike[str], config: Fig3Config | None = None) -> dict[str, Any]:
    """Runs Fig. 3 and writes figures (PNG, PDF), ``metrics.json``, ``metrics.md`` and
    ``config.toml`` into ``out``. Returns the metrics document."""
    cfg = Fig3Config() if config is None else config
    cfg.validate()
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    setup = cfg.run_setup()
    results, finer = cfg.run_checked([setup], setup, "fig3")
    result = results[0]
    case = setup.controller.case
    record = metrics_record(result)
    doc: dict[str, Any] = {"experiment": "fig3", "cases": {case: record}}
    if finer is not None:
        doc["convergence"] = convergence_report(result, finer)
    if result.plant is not None:
        doc["plant"] = result.plant
    write_run_figures(result, out_dir, run_title("Fig. 3", result))
    write_json(out_dir / "metrics.json", doc)
    write_text(out_dir / "metrics.md", _markdown("Fig. 3", doc))
    cfg.to_toml(out_dir / "config.toml")
    return doc


def _markdown(title: str, doc: dict[str, Any]) -> str:
    text = f"# {title}\n\n" + metrics_markdown(doc["cases"])
    conv = doc.get("convergence")
    if conv is not None:
        changes = ", ".join(f"{k} {v:.2e}" for k, v in conv["max_change"].items() if v is not None)
        verdict = "converged" if conv["converged"] else "NOT converged"
        text += (
            f"\nIntegrator {conv['integrator']}; convergence check against "
            f"{conv['refined_integrator']}: {verdict} (largest changes: {changes}; "
            f"tolerance {conv['tolerance']:.0e}).\n"
        )
    return text
