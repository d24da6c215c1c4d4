"""``arcbiped rates``: the controller as it would run on a robot (docs/model.md §4.6) — ARC
sampled with the explicit zero-order hold, the implicit discretization with the controller's
own model (prediction scale κ = 1) and with a lighter prediction model (κ of the
configuration), and the baselines with the explicit hold, at each sample rate on the same
setup, against each case in continuous time. Metrics per run: outcome, the largest step-end
‖e‖∞ over steps 4–N, peak and RMS torque after step 1, the chattering index and ‖β̂_π − β‖.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from arcbiped.config import Sampled, SimulationSetup, paper_setup
from arcbiped.experiments.common import (
    CONVERGENCE_TOLERANCE,
    ExperimentConfig,
    convergence_report,
    metrics_record,
    write_json,
    write_text,
)
from arcbiped.plotting import save_figure
from arcbiped.plotting.rates import RateSeries, rates_figure
from arcbiped.simulation import SimulationResult

__all__ = [
    "RATE_METRICS",
    "RatesConfig",
    "digital_setup",
    "rate_convergence",
    "rate_metrics",
    "run_rates",
]

#: The implicit discretization's prediction scale that walks at 1 kHz: the prediction model
#: κ β̂_π must not be heavier than the plant by more than a third in any direction
#: (docs/model.md §4.6), and the paper's β̂(0) is up to 6.75 times the true shank mass.
DIGITAL_PREDICTION_SCALE = 0.15

#: (key, label) of the metrics drawn against the rate.
RATE_METRICS = (
    ("e_end_max", "max ‖e‖∞ at step ends 4–N (rad)"),
    ("u_peak_after_1", "peak |u| after step 1 (N·m)"),
    ("u_rms_after_1", "RMS ‖u‖ after step 1 (N·m)"),
    ("chattering", "chattering index (N·m/s)"),
    ("beta_error", "‖β̂_π − β‖ at the end (kg)"),
)


@dataclass(frozen=True)
class RatesConfig(ExperimentConfig):
    """The rate study: base setup (the paper's), steps (50), rates, cases and κ."""

    steps: int = 50
    #: Re-run every run at a tenth of the tolerance and mark each row converged or not: an
    #: outcome at the edge of stability can change with the tolerance (docs/model.md §4.6,
    #: "Outcomes at the edge of stability"). Doubles the study's cost.
    convergence_check: bool = True
    #: Sample rates (Hz).
    rates: tuple[float, ...] = (250.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0)
    #: The baselines run with the explicit hold (ARC is always run).
    baselines: tuple[str, ...] = ("io_pd", "ac", "rc")
    #: κ of the lighter-model implicit ARC variant.
    prediction_scale: float = DIGITAL_PREDICTION_SCALE


def digital_setup(
    base: SimulationSetup,
    rate: float,
    discretization: str = "implicit",
    prediction_scale: float = DIGITAL_PREDICTION_SCALE,
) -> SimulationSetup:
    """``base`` sampled at ``rate`` Hz with the given discretization and prediction scale."""
    timing = Sampled(
        control_period=1.0 / rate,
        discretization=discretization,  # type: ignore[arg-type]
        computation_delay=False,
        prediction_scale=prediction_scale,
    )
    return base.replace(simulation=dataclasses.replace(base.simulation, timing=timing))


def _with_case(base: SimulationSetup, case: str) -> SimulationSetup:
    return base.replace(controller=paper_setup(case).controller)  # type: ignore[arg-type]


def _variants(cfg: RatesConfig) -> dict[str, tuple[str, str, float]]:
    """Series label → (case, discretization, κ)."""
    out = {
        "ARC explicit ZOH": ("arc", "zoh_explicit", 1.0),
        "ARC implicit, own model (κ = 1)": ("arc", "implicit", 1.0),
        f"ARC implicit, κ = {cfg.prediction_scale:g}": ("arc", "implicit", cfg.prediction_scale),
    }
    names = {"io_pd": "IO-PD", "ac": "AC", "rc": "RC"}
    for case in cfg.baselines:
        out[f"{names.get(case, case)} explicit ZOH"] = (case, "zoh_explicit", 1.0)
    return out


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def rate_metrics(result: SimulationResult) -> dict[str, Any]:
    """The study's metrics of one run (None where undefined: a failed run has no step-end
    error over steps 4–N unless it completed them)."""
    rec = metrics_record(result)
    ends = [e for e in rec["e_final_inf"][3:] if e is not None]
    peaks = [p for p in rec["u_peak_per_step"][1:] if p is not None]
    later = result.step > 1
    u_rms = (
        float(np.linalg.norm(np.sqrt(np.mean(result.u[later] ** 2, axis=0))))
        if later.any()
        else math.nan
    )
    completed = rec["outcome"] == "completed"
    return {
        "outcome": rec["outcome"],
        "steps_completed": rec["steps_completed"],
        "e_end_max": max(ends) if ends and completed else None,
        "u_peak_after_1": max(peaks) if peaks and completed else None,
        "u_rms_after_1": _finite(u_rms) if completed else None,
        "chattering": rec["chattering"] if completed else None,
        "beta_error": rec["beta_error_final"] if completed else None,
        "failure": rec["failure"],
        "integrator": rec["integrator"],
        "wall_time": rec["wall_time"],
    }


def rate_convergence(base: SimulationResult, finer: SimulationResult) -> dict[str, Any]:
    """How one run of the study changes when its integrator is refined.

    ``same_outcome``: the same outcome after the same number of steps. ``converged``: that,
    and for a completed run also impact times, step-end errors, peak torque and estimate within
    ``CONVERGENCE_TOLERANCE``. ``largest_change`` is the largest of those absolute changes and
    ``largest_change_metric`` its metric, for a completed run with the same outcome only (None
    otherwise: a failed run reports only its outcome and steps, and what a diverging run's
    torque reached before it failed is not a result)."""
    report = convergence_report(base, finer)
    metric, worst = max(report["max_change"].items(), key=lambda kv: kv[1])
    worst = float(worst)  # impact times are numpy floats
    same = bool(report["same_outcome"])
    compared = same and base.outcome.kind == "completed"
    return {
        "refined_integrator": report["refined_integrator"],
        "same_outcome": same,
        "converged": same and (not compared or worst <= CONVERGENCE_TOLERANCE),
        "refined_outcome": finer.outcome.kind,
        "refined_steps_completed": int(finer.metrics["steps_completed"]),
        "largest_change": _finite(worst) if compared else None,
        "largest_change_metric": metric if compared else None,
    }


def _convergence_cell(rec: dict[str, Any]) -> str:
    c = rec["convergence"]
    if not c["same_outcome"]:
        return f"**{c['refined_outcome']} after {c['refined_steps_completed']} steps**"
    if rec["outcome"] != "completed":
        return "same outcome"
    if c["converged"]:
        return "converged"
    change = c["largest_change"]
    moved = "not comparable" if change is None else f"moves {change:.1g}"
    return f"**{c['largest_change_metric']} {moved}**"


def _fmt(v: Any) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def _runs(doc: dict[str, Any]) -> list[tuple[str, str, dict[str, Any]]]:
    """(controller, rate, record) of every run of a study document, continuous time first."""
    rows = [(case, "continuous", rec) for case, rec in doc["continuous"].items()]
    rows += [
        (label, rate, rec) for label, runs in doc["series"].items() for rate, rec in runs.items()
    ]
    return rows


def _has_convergence(runs: list[tuple[str, str, dict[str, Any]]]) -> bool:
    """Whether every run (of :func:`_runs`) carries its convergence re-run."""
    return bool(runs) and all("convergence" in rec for *_, rec in runs)


def rates_markdown(doc: dict[str, Any]) -> str:
    """The study's table: one row per run, continuous time first; with the convergence re-runs,
    a last column says how each run changes at a tenth of the tolerance."""
    cols = [
        ("outcome", "outcome"),
        ("steps", "steps_completed"),
        ("max ‖e‖∞ step ends 4–N (rad)", "e_end_max"),
        ("peak |u| after step 1 (N·m)", "u_peak_after_1"),
        ("RMS ‖u‖ after step 1 (N·m)", "u_rms_after_1"),
        ("chattering (N·m/s)", "chattering"),
        ("‖β̂_π−β‖ end (kg)", "beta_error"),
    ]
    rows = _runs(doc)
    checked = _has_convergence(rows)
    headers = [c for c, _ in cols] + (["refined run"] if checked else [])
    lines = [
        "| controller | rate (Hz) | " + " | ".join(headers) + " |",
        "|---|---|" + "---|" * len(headers),
    ]
    for label, rate, rec in rows:
        cells = [_fmt(rec[k]) for _, k in cols] + ([_convergence_cell(rec)] if checked else [])
        lines.append(f"| {label} | {rate} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def convergence_markdown(doc: dict[str, Any]) -> str:
    """What the convergence re-runs found: the integrators, how many completed runs converged,
    the runs whose outcome changes and the completed runs whose metrics move."""
    runs = _runs(doc)
    if not _has_convergence(runs):
        return "No convergence re-runs (`experiment.convergence_check = false`).\n"
    rows = [
        (f"{label} in continuous time" if rate == "continuous" else f"{label} at {rate} Hz", rec)
        for label, rate, rec in runs
    ]
    first = rows[0][1]
    completed = [(run, rec) for run, rec in rows if rec["outcome"] == "completed"]
    changed = [
        f"{run} ({rec['outcome']} after {rec['steps_completed']} steps, refined: "
        f"{rec['convergence']['refined_outcome']} after "
        f"{rec['convergence']['refined_steps_completed']})"
        for run, rec in rows
        if not rec["convergence"]["same_outcome"]
    ]
    moved = [
        f"{run} ({_convergence_cell(rec).strip('*')})"
        for run, rec in completed
        if rec["convergence"]["same_outcome"] and not rec["convergence"]["converged"]
    ]
    converged = sum(rec["convergence"]["converged"] for _, rec in completed)
    return (
        f"Every run was repeated with {first['convergence']['refined_integrator']} (the runs: "
        f"{first['integrator']}): {converged} of {len(completed)} completed runs converged "
        f"(impact times, step-end errors, peak torque and estimate within "
        f"{CONVERGENCE_TOLERANCE:g}). The outcome changes for "
        + ("; ".join(changed) if changed else "no run")
        + ". Completed, but the metrics move: "
        + ("; ".join(moved) if moved else "none")
        + ". An outcome that changes is marginal, not a result.\n"
    )


def targets_markdown(doc: dict[str, Any], label: str, rates: tuple[str, ...]) -> str:
    """The ratios of a series to continuous-time ARC at the given rates (targets: ‖e‖∞ and
    chattering within 2×, peak |u| within 1.5×)."""
    arc = doc["continuous"]["arc"]
    lines = [
        f"Against continuous-time ARC ({label}):",
        "",
        "| rate (Hz) | outcome | ‖e‖∞ ratio (target ≤ 2) | peak |u| ratio (≤ 1.5) "
        "| chattering ratio (≤ 2) |",
        "|---|---|---|---|---|",
    ]
    for rate in rates:
        rec = doc["series"][label].get(rate)
        if rec is None:
            continue

        def ratio(key: str, rec: dict[str, Any] = rec) -> str:
            a, b = rec[key], arc[key]
            return "–" if a is None or not b else f"{a / b:.2f}"

        lines.append(
            f"| {rate} | {rec['outcome']} | {ratio('e_end_max')} | {ratio('u_peak_after_1')} "
            f"| {ratio('chattering')} |"
        )
    return "\n".join(lines) + "\n"


def run_rates(out: str | os.PathLike[str], config: RatesConfig | None = None) -> dict[str, Any]:
    """Runs every variant at every rate and each case in continuous time (in parallel), and
    writes ``rates.{png,pdf}``, ``metrics.json``, ``metrics.md`` and ``config.toml``."""
    cfg = RatesConfig() if config is None else config
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    base = cfg.run_setup()
    variants = _variants(cfg)
    cases = ["arc", *cfg.baselines]
    setups = [_with_case(base, c) for c in cases]
    keys: list[tuple[str, str]] = []
    for label, (case, disc, kappa) in variants.items():
        for rate in cfg.rates:
            setups.append(digital_setup(_with_case(base, case), rate, disc, kappa))
            keys.append((label, f"{rate:g}"))
    if cfg.convergence_check:
        results, finer = cfg.run_refined(setups, "rates")
    else:
        results, finer = cfg.run(setups, "rates"), []
    records = [rate_metrics(r) for r in results]
    for rec, r, f in zip(records, results, finer, strict=False):
        rec["convergence"] = rate_convergence(r, f)
    doc: dict[str, Any] = {
        "experiment": "rates",
        "steps": cfg.steps,
        "continuous": dict(zip(cases, records, strict=False)),
        "series": {label: {} for label in variants},
    }
    for (label, rate_key), rec in zip(keys, records[len(cases) :], strict=True):
        doc["series"][label][rate_key] = rec
    series = [
        RateSeries(
            label=label,
            case=variants[label][0],
            rates=list(cfg.rates),
            values={
                k: [doc["series"][label][f"{r:g}"][k] for r in cfg.rates] for k, _ in RATE_METRICS
            },
        )
        for label in variants
    ]
    fig = rates_figure(
        series,
        {c: doc["continuous"][c] for c in cases},
        RATE_METRICS,
        f"Sampled controllers against the sample rate — {cfg.steps} steps (x: run failed)",
    )
    save_figure(fig, out_dir / "rates")
    write_json(out_dir / "metrics.json", doc)
    kappa_label = f"ARC implicit, κ = {cfg.prediction_scale:g}"
    text = (
        f"# Sampled controllers, {cfg.steps} steps\n\n"
        + rates_markdown(doc)
        + "\n"
        + convergence_markdown(doc)
        + "\n"
        + targets_markdown(doc, kappa_label, ("500", "1000"))
    )
    write_text(out_dir / "metrics.md", text)
    cfg.to_toml(out_dir / "config.toml")
    return doc


def _refined_column_text(doc: dict[str, Any]) -> str:
    """The sentence on the table's last column, when the study has its convergence re-runs."""
    if not _has_convergence(_runs(doc)):
        return ""
    return (
        ' The last column: the run repeated at a tenth of the tolerance ("converged"; "same\n'
        'outcome": a failed run fails the same way after as many steps; otherwise what changes).'
    )


def rates_section(doc: dict[str, Any]) -> str:
    """The docs/results.md section of a rate study (``run_rates``'s document)."""
    steps = doc["steps"]
    kappa = next(label for label in doc["series"] if "κ = " in label and "κ = 1)" not in label)

    def completed(label: str) -> str:
        rates = [r for r, rec in doc["series"][label].items() if rec["outcome"] == "completed"]
        return ", ".join(f"{r} Hz" for r in rates) if rates else "no rate"

    return f"""## The controller as it would run on a robot: sampled ARC across rates, {steps} steps

`arcbiped rates` (docs/model.md §4.6): the torque computed once per period and held. ARC with
the explicit zero-order hold, with the implicit discretization predicting with its own
estimate (κ = 1) and with the lighter prediction model κ β̂_π, and the baselines with the
explicit hold, against each case in continuous time ("continuous"). Columns: the largest
step-end ‖e‖∞ over steps 4–{steps}, peak and RMS torque after step 1, the chattering index (total
variation of u per second on the 1 ms rows, summed over joints), ‖β̂_π − β‖ at the end; "–"
where the run failed.{_refined_column_text(doc)}

{rates_markdown(doc)}
{convergence_markdown(doc)}
{targets_markdown(doc, kappa, ("500", "1000"))}
Completed {steps} steps: explicit hold at {completed("ARC explicit ZOH")}; implicit with the
controller's own model at {completed("ARC implicit, own model (κ = 1)")}; {kappa} at
{completed(kappa)}. M(β̂(0)) is 2.25–6.75 times the plant's inertia, and a backward-Euler step
that trusts its model overshoots by that ratio: the scheme is stable only for a prediction at
most 4/3 of the plant's inertia (docs/model.md §4.6).
"""
