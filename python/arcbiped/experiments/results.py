"""``arcbiped results``: runs every experiment and writes ``docs/results.md``, which says with
the numbers how each of the paper's five qualitative claims (docs/model.md §5) holds or does not.

Nothing in the document is typed by hand: every number and every verdict is computed here from
the runs (three steps as in the paper, and long walks), whose files stay under ``--work``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from arcbiped import __version__
from arcbiped.config import Sampled
from arcbiped.experiments.common import (
    IMPACT_WINDOW,
    metrics_markdown,
    metrics_record,
    write_json,
    write_text,
)
from arcbiped.experiments.compare import CompareConfig, run_compare
from arcbiped.experiments.fig3 import Fig3Config, run_fig3
from arcbiped.experiments.fig4 import Fig4Config, run_fig4
from arcbiped.experiments.plant_comparison import plant_section, run_plant_comparison
from arcbiped.experiments.rates import RatesConfig, rates_section, run_rates
from arcbiped.experiments.runner import run_all

__all__ = ["claims", "write_results"]

Record = Mapping[str, Any]


def _last(values: list[float | None]) -> float:
    finite = [v for v in values if v is not None]
    return finite[-1] if finite else math.nan


def _later_peak(r: Record) -> float:
    """The largest per-step peak torque after step 1 (step 1 starts with the initial error)."""
    peaks = [p for p in r["u_peak_per_step"][1:] if p is not None]
    return max(peaks) if peaks else math.nan


def _verdict(ok: bool, partly: bool = False) -> str:
    return "holds" if ok else ("holds in part" if partly else "does not hold")


def claims(
    fig3: Mapping[str, Any], compare: Mapping[str, Any], fig4: Mapping[str, Any], beta0_error: float
) -> list[dict[str, str]]:
    """The five claims with their evidence and verdict, from the experiments' metrics."""
    cases = compare["cases"]
    arc = cases["Case 4 ARC"]
    others = {k: v for k, v in cases.items() if k != "Case 4 ARC"}
    completed = {k: v for k, v in cases.items() if v["outcome"] == "completed"}
    arc_final = _last(arc["e_final_inf"])
    best_final = min(_last(v["e_final_inf"]) for v in completed.values()) if completed else math.nan
    out = []
    # 1. final accuracy and transient
    ok1 = arc["outcome"] == "completed" and arc_final < 0.01 and arc_final <= 1.5 * best_final
    out.append({
        "claim": "1. ARC reaches good final tracking accuracy with relatively fast transient "
        "convergence.",
        "evidence": f"ARC: ‖e‖∞ at the end of each step {_list(arc['e_final_inf'], 6)} rad; "
        f"‖e‖∞ first below 0.01 rad after {_num(arc['time_to_threshold'])} s; best final error "
        f"of the completed cases {best_final:.3g} rad ("
        + "; ".join(_outcome_and_final(k, v) for k, v in others.items())
        + ").",
        "verdict": _verdict(ok1, partly=arc["outcome"] == "completed"),
    })  # fmt: skip
    # 2. torque level: ARC reasonable, AC not
    ac = cases.get("Case 2 AC")
    arc_peak = _later_peak(arc)
    ac_peak = _later_peak(ac) if ac else math.nan
    ok2 = ac is not None and ac_peak > 1.5 * arc_peak
    out.append({
        "claim": "2. ARC needs a reasonable torque level; AC (unbounded estimate) does not.",
        "evidence": f"peak |u| after step 1: ARC {arc_peak:.3g} N·m, AC {ac_peak:.3g} N·m "
        f"(ratio {ac_peak / arc_peak:.2f}); peak including the initial reset: ARC "
        f"{_num(arc['u_peak'])}, AC {_num(ac['u_peak'] if ac else None)} N·m (the same "
        "instant: right after the t = 0 reset, where u = Y β̂(0) with the heavy initial "
        f"estimate); RMS ‖u‖: ARC {_num(arc['u_rms'])}, AC {_num(ac['u_rms'] if ac else None)}.",
        "verdict": _verdict(ok2),
    })  # fmt: skip
    # 3. chattering mostly right after impacts
    after, rest = arc["chattering_after_impacts"], arc["chattering_rest_of_steps"]
    ok3 = after is not None and rest is not None and after > 2.0 * rest
    out.append({
        "claim": "3. ARC shows some chattering, mostly right after each impact.",
        "evidence": f"total variation of u per second, summed over joints, in the first "
        f"{IMPACT_WINDOW:.0%} of each step after an impact: {_num(after)} N·m/s; in the rest "
        f"of the steps: {_num(rest)} N·m/s (ratio {_ratio(after, rest)}); after the initial "
        f"reset: {_num(arc['chattering_after_initial_reset'])} N·m/s.",
        "verdict": _verdict(ok3),
    })  # fmt: skip
    # 4. parameter error small without large torques
    final_beta = arc["beta_error_final"]
    ok4 = final_beta is not None and final_beta < 0.2 * beta0_error
    out.append({
        "claim": "4. The parameter estimation error becomes small without overly large "
        "torques.",
        "evidence": f"‖β̂_π − β‖: {beta0_error:.3g} kg at t = 0, {_num(final_beta)} kg at the "
        f"end (β̂_π = {_list(arc['beta_hat_final'])} kg, true [0.4, 0.8, 4.8]); torques as in "
        "claim 2. Estimates that touch β_min ± ε_β are held there by the smooth projection.",
        "verdict": _verdict(ok4, partly=final_beta is not None and final_beta < beta0_error),
    })  # fmt: skip
    # 5. extra nonlinearity: close to the nominal case
    variants = fig4["cases"]
    main = fig4["main_variant"]
    nominal = variants.get("nominal")
    main_final = _last(variants[main]["e_final_inf"])
    nominal_final = _last(nominal["e_final_inf"]) if nominal else math.nan
    ok5 = variants[main]["outcome"] == "completed" and main_final <= 2.0 * nominal_final
    out.append({
        "claim": "5. With the extra nonlinearity, ARC tracking stays close to the nominal case.",
        "evidence": "‖e‖∞ at the last step end: "
        + "; ".join(_outcome_and_final(k, v) for k, v in variants.items())
        + ".",
        "verdict": _verdict(ok5),
    })  # fmt: skip
    return out


def _outcome_and_final(name: str, r: Record) -> str:
    return f"{name}: {r['outcome']}, last {_num(_last(r['e_final_inf']))} rad"


def _num(v: Any) -> str:
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.3g}"


def _list(values: list[Any], limit: int = 0) -> str:
    """``[a, b, c]``; with a limit, a long list shows its first entries, its last and the
    largest of the rest."""
    if limit and len(values) > limit:
        rest = [v for v in values[3:] if v is not None]
        shown = ", ".join(_num(v) for v in values[:3])
        return f"[{shown}, …, {_num(values[-1])}] (steps 4–{len(values)}: max {_num(max(rest))})"
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _ratio(a: float | None, b: float | None) -> str:
    return "–" if a is None or b is None or b == 0 else f"{a / b:.2f}"


def _sampled_runs(steps: int) -> dict[str, Record]:
    """ARC under a zero-order hold at 1 kHz and 10 kHz (docs/model.md §4.3 warns of instability)."""
    base = Fig3Config().run_setup().with_steps(steps)
    setups = {
        f"ARC, ZOH {1 / p:g} Hz": base.replace(
            simulation=dataclasses.replace(
                base.simulation,
                timing=Sampled(
                    control_period=p,
                    discretization="zoh_explicit",
                    computation_delay=False,
                    prediction_scale=1.0,
                ),
            )
        )
        for p in (1e-3, 1e-4)
    }
    results = run_all(list(setups.values()), "sampled")
    return {name: metrics_record(r) for name, r in zip(setups, results, strict=True)}


def write_results(
    out: str | os.PathLike[str], *, work: str | os.PathLike[str], long_steps: int = 50
) -> Path:
    """Runs fig3, fig4, compare (3 steps), the long walks, the sampled-data runs and ARC on
    both plants (10 steps) into ``work`` and writes the Markdown document to ``out``."""
    work_dir = Path(work)
    fig3 = run_fig3(work_dir / "fig3", Fig3Config())
    fig4 = run_fig4(work_dir / "fig4", Fig4Config(convergence_check=False))
    compare = run_compare(work_dir / "compare", CompareConfig())
    fig3_long = run_fig3(work_dir / "fig3_long", Fig3Config(steps=long_steps))
    compare_long = run_compare(work_dir / "compare_long", CompareConfig(steps=long_steps))
    fig4_long = run_fig4(
        work_dir / "fig4_long", Fig4Config(steps=long_steps, convergence_check=False)
    )
    sampled = _sampled_runs(3)
    plants = run_plant_comparison(work_dir / "plants")
    rates = run_rates(work_dir / "rates", RatesConfig(steps=long_steps))
    setup = Fig3Config().setup
    beta0_error = float(
        np.linalg.norm(np.subtract(setup.controller.gains.beta_hat0, setup.robot.masses))
    )
    short = claims(fig3, compare, fig4, beta0_error)
    long = claims(fig3_long, compare_long, fig4_long, beta0_error)
    text = _document(
        fig3,
        fig3_long,
        compare,
        compare_long,
        fig4,
        fig4_long,
        sampled,
        short,
        long,
        long_steps,
        plant_section(plants),
        rates_section(rates),
    )
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, text)
    # the files every command writes, for the results command itself: the claims' verdicts
    write_json(
        work_dir / "metrics.json",
        {
            "experiment": "results",
            "document": str(path),
            "claims": {"3 steps": short, f"{long_steps} steps": long},
        },
    )
    write_text(
        work_dir / "metrics.md",
        f"# The paper's claims ({path})\n\n## 3 steps\n\n{_claims_table(short)}\n"
        f"## {long_steps} steps\n\n{_claims_table(long)}",
    )
    write_text(
        work_dir / "config.toml",
        f"[results]\nout = {json.dumps(str(path))}\nlong_steps = {long_steps}\n",
    )
    return path


def _convergence_line(doc: Mapping[str, Any]) -> str:
    c = doc["convergence"]
    changes = ", ".join(f"{k} {v:.1e}" for k, v in c["max_change"].items() if v is not None)
    verdict = "converged" if c["converged"] else "NOT converged"
    return (
        f"{c['integrator']} against {c['refined_integrator']}: {verdict} (largest changes: "
        f"{changes}; tolerance {c['tolerance']:.0e})"
    )


def _claims_table(rows: list[dict[str, str]]) -> str:
    lines = ["| claim | verdict | evidence |", "|---|---|---|"]
    lines += [f"| {r['claim']} | **{r['verdict']}** | {r['evidence']} |" for r in rows]
    return "\n".join(lines) + "\n"


def _document(
    fig3: Mapping[str, Any],
    fig3_long: Mapping[str, Any],
    compare: Mapping[str, Any],
    compare_long: Mapping[str, Any],
    fig4: Mapping[str, Any],
    fig4_long: Mapping[str, Any],
    sampled: Mapping[str, Record],
    short: list[dict[str, str]],
    long: list[dict[str, str]],
    long_steps: int,
    plants: str,
    rates: str,
) -> str:
    return f"""# Results: the paper's claims, reproduced

Generated by `arcbiped results` (arcbiped {__version__}) from the runs it makes; do not edit by
hand. Setup: the paper's Section V as reconstructed in docs/model.md §4.2–§4.4 (true masses
[0.4, 0.8, 4.8] kg, β̂(0) = [2.7, 2.1, 10.8] kg, the paper's gains, the baseline unmodeled term
f̃_i = 5 sin(2πt + i) + 4 tanh(q̇_i/0.1), initial errors 0.2 rad and 0.3 rad/s on every joint,
starting at phase 0.15; `arcbiped.paper_setup`). The paper reports no numbers, only plots over
three steps and five qualitative claims (docs/model.md §5); each is checked below against the
metrics, first over the paper's three steps, then over {long_steps} steps.

Integrator and convergence (ARC): 3 steps: {_convergence_line(fig3)}; {long_steps} steps:
{_convergence_line(fig3_long)}.

## The five claims over three steps

{_claims_table(short)}
## The five claims over {long_steps} steps

{_claims_table(long)}
## Cases 1–4, three steps

{metrics_markdown(compare["cases"])}
## Cases 1–4, {long_steps} steps

{metrics_markdown(compare_long["cases"])}
## ARC with the extra nonlinearity (Fig. 4), three steps

The printed term "10·(−1)^(d/2)" is garbled (docs/model.md §6.3 erratum 17); it is read as a square
wave on every joint, with the variants below.

{metrics_markdown(fig4["cases"])}
## ARC with the extra nonlinearity, {long_steps} steps

{metrics_markdown(fig4_long["cases"])}
## Sampled-data control (zero-order hold), three steps

docs/model.md §4.3 warns that the paper's gains are hard to realise with a zero-order hold: the
robust term's transition slope and the smallest eigenvalue of M give local rates near
1e6 s⁻¹.

{metrics_markdown(sampled)}
{rates}
{plants}
Files (figures, metrics.json, metrics.md, config.toml of every run) are under the `--work`
directory of the command that generated this page.
"""
