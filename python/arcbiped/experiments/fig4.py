"""``arcbiped fig4``: the paper's Fig. 4 — ARC with the extra nonlinearity of the robustness
test, next to the nominal run. The printed term "10·(−1)^(d/2)" is garbled (docs/model.md §4.3,
§6.3 erratum 17); it is read as a square wave d_i(t) = A (−1)^⌊t/P⌋ on every joint, run in
variants: the main one (A = 10 N·m, P = 0.2 s, half a step; ‖f̃ + d‖ can exceed h_f = 30), one
scaled to stay inside the bound (A = 1: ‖f̃‖ ≤ 27, ‖d‖ = 3), and the literal P = 2 s.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from arcbiped._native import InvalidParameterError
from arcbiped.config import SimulationSetup
from arcbiped.experiments.common import (
    ExperimentConfig,
    convergence_report,
    metrics_markdown,
    metrics_record,
    write_json,
    write_text,
)
from arcbiped.experiments.compare import comparison_run
from arcbiped.experiments.fig3 import run_title, write_run_figures
from arcbiped.plotting import comparison_figure, save_figure

__all__ = ["Fig4Config", "run_fig4", "variant_setups"]

#: (name, amplitude N·m, period s); amplitude 0: no extra term (the nominal run).
Variant = tuple[str, float, float]


@dataclass(frozen=True)
class Fig4Config(ExperimentConfig):
    """Fig. 4: the base setup, steps, convergence check (of the main variant), variants."""

    #: The runs: the first with a square wave is the main one (its figures are drawn).
    variants: tuple[Variant, ...] = (
        ("nominal", 0.0, 0.0),
        ("square wave A=10 P=0.2 s", 10.0, 0.2),
        ("square wave A=1 P=0.2 s (inside h_f)", 1.0, 0.2),
        ("square wave A=10 P=2 s (literal)", 10.0, 2.0),
    )

    def validate(self) -> None:
        """As :meth:`ExperimentConfig.validate`, and each variant a [name, A ≥ 0, P ≥ 0]."""
        super().validate()
        for v in self.variants:
            ok = (
                isinstance(v, (tuple, list))
                and len(v) == 3
                and isinstance(v[0], str)
                and all(isinstance(x, (int, float)) and 0.0 <= x < math.inf for x in v[1:])
            )
            if not ok:
                raise InvalidParameterError(
                    "experiment.variants: expected entries [name, amplitude N·m ≥ 0, "
                    f"period s ≥ 0], got {v!r}"
                )


def variant_setups(cfg: Fig4Config) -> dict[str, SimulationSetup]:
    """One setup per variant (the base setup's baseline f̃ kept, the square wave added)."""
    base = cfg.run_setup()
    out = {}
    for name, amplitude, period in cfg.variants:
        wave = None if amplitude == 0.0 else (amplitude, period)
        out[name] = base.replace(
            uncertainty=dataclasses.replace(base.uncertainty, square_wave=wave)
        )
    return out


def run_fig4(out: str | os.PathLike[str], config: Fig4Config | None = None) -> dict[str, Any]:
    """Runs the variants and writes the main variant's figures, a comparison figure of all,
    ``metrics.json``, ``metrics.md`` and ``config.toml`` into ``out``."""
    cfg = Fig4Config() if config is None else config
    cfg.validate()
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    setups = variant_setups(cfg)
    names = list(setups)
    main = next((n for n in names if setups[n].uncertainty.square_wave is not None), names[0])
    results, finer = cfg.run_checked([setups[n] for n in names], setups[main], "fig4")
    by_name = dict(zip(names, results, strict=True))
    doc: dict[str, Any] = {
        "experiment": "fig4",
        "main_variant": main,
        "cases": {n: metrics_record(r) for n, r in by_name.items()},
    }
    if finer is not None:
        doc["convergence"] = convergence_report(by_name[main], finer)
    steps = cfg.steps
    write_run_figures(by_name[main], out_dir, run_title("Fig. 4", by_name[main], f"ARC, {main}"))
    curves = [comparison_run(r, n) for n, r in by_name.items()]
    save_figure(
        comparison_figure(
            curves, f"Fig. 4 — ARC with and without the extra nonlinearity, {steps} steps"
        ),
        out_dir / "variants",
    )
    write_json(out_dir / "metrics.json", doc)
    text = "# Fig. 4\n\n" + metrics_markdown(doc["cases"])
    write_text(out_dir / "metrics.md", text)
    cfg.to_toml(out_dir / "config.toml")
    return doc
