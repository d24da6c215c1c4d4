"""The summary of a finished sweep: one table row per cell (Markdown and CSV) and three
figures (PNG and PDF): success rate per cell with its 95 % Wilson interval, and the
distributions of the final tracking error and of the final parameter error over the completed
runs of each cell. Every file is written atomically (``storage.atomic_write``).

Pure functions of the results table, so a resumed sweep gives the same summary as an
uninterrupted one.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import NDArray

from arcbiped.sweep.sampling import Plan
from arcbiped.sweep.storage import (
    OUTCOMES,
    atomic_write,
    atomic_write_text,
    remove_stale_temporaries,
)

FIGURES = ("success_rate", "tracking_error", "parameter_error")
_CASE_COLORS = {
    "io_pd": "tab:gray",
    "ac": "tab:orange",
    "rc": "tab:green",
    "arc": "tab:blue",
    "computed_torque": "tab:purple",
}
#: z of the two-sided 95 % normal quantile, for the Wilson score interval.
_Z95 = 1.959963984540054


@dataclass(frozen=True)
class SummaryFiles:
    markdown: Path
    json: Path
    csv: Path
    figures: tuple[Path, ...]


def wilson_interval(successes: int, n: int, z: float = _Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (sensible at 0 % and 100 %)."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def _finite(values: NDArray[np.float64]) -> NDArray[np.float64]:
    return values[np.isfinite(values)]


def _quantile(values: NDArray[np.float64], q: float) -> float:
    v = _finite(values)
    return float(np.quantile(v, q)) if v.size else math.nan


def _column(table: pa.Table, name: str) -> NDArray[Any]:
    return np.asarray(table.column(name).to_numpy(zero_copy_only=False))


def summary_rows(results: pa.Table, plan: Plan) -> list[dict[str, Any]]:
    """One row per cell, in cell order."""
    cell_idx = _column(results, "cell_index")
    outcome = _column(results, "outcome")
    success = _column(results, "success").astype(bool)
    e_fin = _column(results, "final_error_inf").astype(np.float64)
    b_err = _column(results, "beta_error_final").astype(np.float64)
    u_pk = _column(results, "u_peak_max").astype(np.float64)
    settle = _column(results, "settling_time").astype(np.float64)
    rows: list[dict[str, Any]] = []
    for cell in plan.cells:
        sel = cell_idx == cell.index
        ok = sel & success
        n, k = int(sel.sum()), int(ok.sum())
        lo, hi = wilson_interval(k, n)
        row: dict[str, Any] = {"cell": cell.index, "label": cell.label, "case": cell.case}
        row.update(dict(cell.grid))
        row.update(
            {
                "runs": n,
                "completed": k,
                "success_rate": k / n if n else math.nan,
                "success_ci95_low": lo,
                "success_ci95_high": hi,
            }
        )
        row.update({f"n_{o}": int((sel & (outcome == o)).sum()) for o in OUTCOMES[1:]})
        row.update(
            {
                "final_error_inf_median": _quantile(e_fin[ok], 0.5),
                "final_error_inf_p90": _quantile(e_fin[ok], 0.9),
                "beta_error_final_median": _quantile(b_err[ok], 0.5),
                "beta_error_final_p90": _quantile(b_err[ok], 0.9),
                "u_peak_max_median": _quantile(u_pk[ok], 0.5),
                "settling_time_median": _quantile(settle[ok], 0.5),
            }
        )
        rows.append(row)
    return rows


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "–" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def to_markdown(rows: Sequence[dict[str, Any]], title: str, description: str) -> str:
    keys = list(rows[0])
    lines = [f"# Sweep summary: {title}", ""]
    if description:
        lines += [description, ""]
    lines += [
        "Success = outcome 'completed'. Error and torque statistics are over the completed "
        "runs of each cell (– when none completed). CI: 95 % Wilson interval.",
        "",
        "| " + " | ".join(keys) + " |",
        "|" + "|".join("---" for _ in keys) + "|",
    ]
    lines += ["| " + " | ".join(_fmt(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def to_csv(rows: Sequence[dict[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    return buf.getvalue()


def cell_axis_label(plan: Plan) -> str:
    """The x-axis label of the per-cell figures: the case and the swept setting paths."""
    paths = [axis.path for axis in plan.spec.grid]
    return "cell: controller case" + (f" and swept {', '.join(paths)}" if paths else "")


def _cell_axes(fig: Figure, plan: Plan, ylabel: str) -> Any:
    """One axes with a tick per cell, labelled with its case and swept values."""
    ax = fig.add_subplot()
    ax.set_xticks(range(len(plan.cells)))
    ax.set_xticklabels([c.label for c in plan.cells], rotation=30, ha="right", fontsize=8)
    ax.set_xlim(-0.6, len(plan.cells) - 0.4)
    ax.set_xlabel(cell_axis_label(plan))
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    return ax


def _case_legend(ax: Any, cases: Sequence[str], extra: Sequence[Any] = ()) -> None:
    """The figure's one legend: the colour of each case (and any ``extra`` handles)."""
    handles = [
        Patch(facecolor=_CASE_COLORS.get(c, "tab:red"), alpha=0.8, label=c)
        for c in dict.fromkeys(cases)
    ]
    ax.legend(handles=[*handles, *extra], fontsize=8, loc="best")


def success_figure(rows: Sequence[dict[str, Any]], plan: Plan) -> Figure:
    fig = Figure(figsize=(max(7.0, 0.6 * len(rows) + 2.0), 4.5), layout="constrained")
    ax = _cell_axes(fig, plan, "success rate (fraction of runs completed)")
    x = np.arange(len(rows))
    rate = np.array([r["success_rate"] for r in rows])
    err = np.array(
        [
            [r["success_rate"] - r["success_ci95_low"] for r in rows],
            [r["success_ci95_high"] - r["success_rate"] for r in rows],
        ]
    )
    colors = [_CASE_COLORS.get(r["case"], "tab:red") for r in rows]
    ax.bar(x, rate, color=colors, yerr=err, capsize=3)
    ax.set_ylim(0.0, 1.05)
    interval = Line2D([], [], color="k", marker="_", ms=8, label="95 % Wilson interval")
    _case_legend(ax, [r["case"] for r in rows], [interval])
    ax.set_title(
        f"{plan.spec.name}: success rate per cell ({plan.spec.samples} runs per cell, 95 % CI)"
    )
    return fig


def distribution_figure(
    results: pa.Table, plan: Plan, column: str, ylabel: str, title: str
) -> Figure:
    fig = Figure(figsize=(max(7.0, 0.6 * len(plan.cells) + 2.0), 4.5), layout="constrained")
    ax = _cell_axes(fig, plan, ylabel)
    cell_idx = _column(results, "cell_index")
    ok = _column(results, "success").astype(bool)
    values = _column(results, column).astype(np.float64)
    data, positions, colors = [], [], []
    for cell in plan.cells:
        v = _finite(values[(cell_idx == cell.index) & ok])
        # how many completed runs each box summarises (of the cell's samples)
        ax.annotate(
            f"n = {v.size}/{plan.spec.samples}",
            (cell.index, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, -10),
            textcoords="offset points",
            ha="center",
            fontsize=7,
        )
        if v.size:
            data.append(v)
            positions.append(cell.index)
            colors.append(_CASE_COLORS.get(cell.case, "tab:red"))
    if data:
        # manage_ticks=False: keep the cell labels of _cell_axes (not the bare positions)
        parts = ax.boxplot(
            data, positions=positions, widths=0.6, patch_artist=True, manage_ticks=False
        )
        for patch, color in zip(parts["boxes"], colors, strict=True):
            patch.set_facecolor(color)
            patch.set_alpha(0.6)
        if all(float(np.min(d)) > 0.0 for d in data):
            ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no completed run", transform=ax.transAxes, ha="center")
    box = Patch(
        facecolor="white", edgecolor="k", label="box: quartiles, line: median (n: completed runs)"
    )
    _case_legend(ax, [c.case for c in plan.cells], [box])
    ax.set_title(title)
    return fig


def _save(fig: Figure, directory: Path, name: str) -> list[Path]:
    paths = []
    for fmt in ("png", "pdf"):
        path = directory / f"{name}.{fmt}"

        def write(tmp: Path, fmt: str = fmt) -> None:
            # No creation date in the PDF: the same results give the same file.
            metadata = {"CreationDate": None} if fmt == "pdf" else None
            fig.savefig(tmp, format=fmt, metadata=metadata)

        atomic_write(path, write)
        paths.append(path)
    return paths


def to_json(rows: Sequence[dict[str, Any]], plan: Plan) -> str:
    """The per-cell rows as strict JSON (a value that does not exist is null)."""

    def plain(value: Any) -> Any:
        if isinstance(value, float) and not math.isfinite(value):
            return None
        return value.item() if isinstance(value, np.generic) else value

    doc = {
        "experiment": "sweep",
        "name": plan.spec.name,
        "runs": plan.total_runs,
        "cells": [{k: plain(v) for k, v in row.items()} for row in rows],
    }
    return json.dumps(doc, indent=2, allow_nan=False, ensure_ascii=False) + "\n"


def write_summary(results: pa.Table, plan: Plan, out: Path, figures: bool = True) -> SummaryFiles:
    """Writes ``metrics.md`` and ``metrics.json`` (the per-cell rows, as every command's
    metrics files), ``summary.csv`` and (``figures``) ``figures/*.png|pdf``."""
    rows = summary_rows(results, plan)
    md = out / "metrics.md"
    json_path = out / "metrics.json"
    csv_path = out / "summary.csv"
    atomic_write_text(md, to_markdown(rows, plan.spec.name, plan.spec.description))
    atomic_write_text(json_path, to_json(rows, plan))
    atomic_write_text(csv_path, to_csv(rows))
    if not figures:
        return SummaryFiles(md, json_path, csv_path, ())
    fig_dir = out / "figures"
    remove_stale_temporaries(fig_dir)
    paths = [
        *_save(success_figure(rows, plan), fig_dir, "success_rate"),
        *_save(
            distribution_figure(
                results,
                plan,
                "final_error_inf",
                r"$\|e\|_\infty$ at the last sample (rad)",
                "Final tracking error of the completed runs",
            ),
            fig_dir,
            "tracking_error",
        ),
        *_save(
            distribution_figure(
                results,
                plan,
                "beta_error_final",
                r"$\|\hat\beta - \beta\|_2$ at the last sample (kg)",
                "Final parameter error of the completed runs",
            ),
            fig_dir,
            "parameter_error",
        ),
    ]
    return SummaryFiles(md, json_path, csv_path, tuple(paths))
