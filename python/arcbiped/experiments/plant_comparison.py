"""ARC on the two plants, for ``docs/results.md``: the paper's setup walking on the independent
rapier plant (free root, rapier's contacts do the touchdown impact, the stance tip then held by
a spherical joint) and on arcbiped's hybrid model (rigid plastic impact map), over the same
number of steps.

Per touchdown it reports the foot slip, rapier's post-impact joint rates against arcbiped's
impact map evaluated at rapier's pre-impact state, and rapier's landing impulse (from the
robot's momentum balance over the contact steps) against the map's; and the tracking metrics of
both runs side by side, with rapier's convergence check (the same run at half the step).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from arcbiped.experiments.common import metrics_markdown
from arcbiped.experiments.fig3 import Fig3Config, run_fig3

__all__ = ["TouchdownRow", "plant_section", "run_plant_comparison", "touchdown_rows"]


@dataclass(frozen=True)
class TouchdownRow:
    """One touchdown of a rapier run against arcbiped's impact map."""

    #: The step this touchdown ended (1-based).
    step: int
    #: Largest drift of the held stance foot during the step (m).
    slip: float
    #: How long rapier's contact took to complete the impact (s).
    contact_time: float
    #: max_i abs(q̇⁺_rapier,i − q̇⁺_map,i) when the contact had completed the impact (rad/s).
    rate_gap: float
    #: The same ``impulse_window`` rapier steps later, the tip held (rad/s).
    rate_gap_window: float
    #: max_i abs(q̇⁺_map,i), the scale of the post-impact rates (rad/s).
    rate_scale: float
    #: rapier's landing impulse (N·s, world (x, y, z)).
    impulse: tuple[float, float, float]
    #: The map's impulse on the landing foot (N·s, world (x, y, z)).
    map_impulse: tuple[float, float, float]


def run_plant_comparison(work: Path, steps: int = 10, rapier_dt: float = 1e-5) -> dict[str, Any]:
    """Runs ARC (Fig. 3's setup) for ``steps`` steps on rapier (step ``rapier_dt``, with its
    half-step convergence run) and on biped-dyn, into ``work/rapier`` and ``work/biped-dyn``.
    Returns both metrics documents."""
    on_rapier = run_fig3(
        work / "rapier", Fig3Config(steps=steps, plant="rapier", rapier_dt=rapier_dt)
    )
    on_biped_dyn = run_fig3(work / "biped-dyn", Fig3Config(steps=steps))
    return {"rapier": on_rapier, "biped-dyn": on_biped_dyn, "steps": steps}


def touchdown_rows(plant: Mapping[str, Any]) -> list[TouchdownRow]:
    """The touchdowns of a rapier run's ``plant`` record (``SimulationResult.plant``)."""
    dt = float(plant["dt"])
    rows = []
    for td, slip in zip(plant["touchdowns"], plant["slip"], strict=False):
        qd_map = np.asarray(td["map_qd_plus"], dtype=float)
        rows.append(
            TouchdownRow(
                step=int(td["step"]),
                slip=float(slip),
                contact_time=td["contact_steps"] * dt,
                rate_gap=float(np.max(np.abs(np.asarray(td["qd_plus"]) - qd_map))),
                rate_gap_window=float(np.max(np.abs(np.asarray(td["qd_plus_window"]) - qd_map))),
                rate_scale=float(np.max(np.abs(qd_map))),
                impulse=_triple(td["contact_impulse"]),
                map_impulse=_triple(td["map_impulse"]),
            )
        )
    return rows


def _triple(v: Any) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return (x, y, z)


def _vec(v: tuple[float, float, float]) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def plant_section(docs: Mapping[str, Any]) -> str:
    """The Markdown section of ``docs/results.md`` for :func:`run_plant_comparison`'s runs."""
    rapier, biped_dyn, steps = docs["rapier"], docs["biped-dyn"], docs["steps"]
    plant = rapier["plant"]
    rows = touchdown_rows(plant)
    table = [
        "| touchdown | stance slip (m) | contact (ms) | max abs(q̇⁺ − q̇⁺_map) (rad/s): end of "
        "contact / 10 steps later, tip held | max abs(q̇⁺_map) (rad/s) | "
        "landing impulse rapier (N·s) | map (N·s) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        table.append(
            f"| {r.step} | {r.slip:.1e} | {r.contact_time * 1e3:.2f} | "
            f"{r.rate_gap:.3f} / {r.rate_gap_window:.3f} | {r.rate_scale:.2f} | "
            f"{_vec(r.impulse)} | {_vec(r.map_impulse)} |"
        )
    gaps = [r.rate_gap / r.rate_scale for r in rows]
    ratios = [r.impulse[2] / r.map_impulse[2] for r in rows]
    conv = rapier["convergence"]
    changes = ", ".join(f"{k} {v:.1e}" for k, v in conv["max_change"].items() if v is not None)
    records = {
        "ARC on rapier": rapier["cases"]["arc"],
        "ARC on biped-dyn": biped_dyn["cases"]["arc"],
    }
    summary = (
        f"median rate gap {np.median(gaps):.1%} of the post-impact rate scale (largest "
        f"{max(gaps):.1%}); vertical landing impulse rapier/map median {np.median(ratios):.2f} "
        f"(range {min(ratios):.2f}–{max(ratios):.2f})"
        if rows
        else "no touchdown"
    )
    steps_text = "1 step" if steps == 1 else f"{steps} steps"
    return f"""## The rapier plant against biped-dyn, {steps_text}

ARC (the paper's setup) on rapier3d-f64 as an independent plant (`plant="rapier"`,
docs/rapier.md): {rapier["cases"]["arc"]["integrator"]}. The touchdown impact is done by
rapier's contact (friction 1, restitution 0) until the foot's contact point no longer
approaches the ground nor slides, or the contact stops pushing; the controller's output is held
meanwhile, and the tip is then held by a spherical joint. Each touchdown
is compared with arcbiped's rigid plastic impact map evaluated at rapier's state just before
the contact. The stance slip measures the hold's drift. Summary: {summary}.

{chr(10).join(table)}

Tracking on the two plants:

{metrics_markdown(records)}
Convergence of the rapier run (rapier is first order and its contact soft, so metrics move
with the step): {conv["integrator"]} against {conv["refined_integrator"]}: largest changes
{changes}. The biped-dyn run: {biped_dyn["cases"]["arc"]["integrator"]}.
"""
