"""What every paper experiment shares: its configuration base (a dataclass saved next to the
results, loadable from TOML), the metrics record of a run, the convergence check (the same run
at a tenth of the tolerance, or half the step), Markdown tables and atomic output.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import tomli_w

from arcbiped._native import ArcError, InvalidParameterError
from arcbiped.config import Dopri5, Radau5, Rk4, SimulationSetup, paper_setup, write_atomic
from arcbiped.experiments.config_file import in_file, is_experiment_config, read_toml
from arcbiped.experiments.runner import run_all
from arcbiped.simulation import Plant, SimulationResult

__all__ = [
    "CONVERGENCE_TOLERANCE",
    "IMPACT_WINDOW",
    "ExperimentConfig",
    "convergence_report",
    "metrics_markdown",
    "metrics_record",
    "refined",
    "torque_windows",
    "write_json",
    "write_text",
]

#: A metric "has converged" when refining the integrator moves it by at most this (absolute,
#: in the metric's units: rad, s, N·m, kg). The measured changes are far smaller (≈1e-9 at
#: DOPRI5 rtol 1e-8 against 1e-9, ≈1e-7 at RADAU5 rtol 1e-8 against 1e-9,
#: docs/work-precision.md); this bound flags a real problem.
CONVERGENCE_TOLERANCE = 1e-6


Config = TypeVar("Config", bound="ExperimentConfig")


@dataclass(frozen=True)
class ExperimentConfig:
    """The common settings of an experiment: the setup and how long to walk.

    Saved as TOML with an ``[experiment]`` table (the fields below except ``setup`` and
    ``steps``) and a ``[setup]`` table (:class:`~arcbiped.config.SimulationSetup`'s dict). The
    step count has one home in the file, ``setup.simulation.steps``: ``steps`` and the
    setup's ``simulation.steps`` are kept equal (``steps`` wins on construction).
    """

    #: The experiment's base setup (default: the paper's Section V, ARC).
    setup: SimulationSetup = field(default_factory=lambda: paper_setup("arc"))
    #: Steps to walk (paper: 3).
    steps: int = 3
    #: Re-run at a tenth of the tolerance (half the step) and report how far metrics move.
    convergence_check: bool = True
    #: The plant: "biped-dyn" (arcbiped's hybrid model) or "rapier" (the independent plant).
    plant: str = "biped-dyn"
    #: rapier's step and control period (s), for ``plant = "rapier"``.
    rapier_dt: float = 1e-5

    def __post_init__(self) -> None:
        if isinstance(self.steps, int) and not isinstance(self.steps, bool):
            object.__setattr__(self, "setup", self.setup.with_steps(self.steps))

    def validate(self) -> None:
        """Checks every setting and the setup's ranges, before anything runs or is written.

        :raises InvalidParameterError: naming the key (``experiment.steps``,
            ``controller.gains.phi``, …) and what was expected.
        """
        steps = self.steps
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
            raise InvalidParameterError(f"experiment.steps: expected an integer ≥ 1, got {steps!r}")
        if not isinstance(self.convergence_check, bool):
            raise InvalidParameterError(
                f"experiment.convergence_check: expected true or false, got "
                f"{self.convergence_check!r}"
            )
        if self.plant not in ("biped-dyn", "rapier"):
            raise InvalidParameterError(
                f"experiment.plant: expected 'biped-dyn' or 'rapier', got {self.plant!r}"
            )
        dt = self.rapier_dt
        if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not 0.0 < dt < math.inf:
            raise InvalidParameterError(
                f"experiment.rapier_dt: expected a positive number of seconds, got {dt!r}"
            )
        self.setup.normalized()

    def run(self, setups: Sequence[SimulationSetup], label: str) -> list[SimulationResult]:
        """Runs the setups on this experiment's plant (in parallel, with progress)."""
        if self.plant not in ("biped-dyn", "rapier"):
            raise InvalidParameterError(
                f"plant: expected 'biped-dyn' or 'rapier', got {self.plant!r}"
            )
        plant: Plant = "rapier" if self.plant == "rapier" else "biped-dyn"
        return run_all(setups, label, plant=plant, rapier_dt=self.rapier_dt)

    def run_refined(
        self, setups: Sequence[SimulationSetup], label: str
    ) -> tuple[list[SimulationResult], list[SimulationResult]]:
        """Runs ``setups`` and each once more refined (a tenth of the RADAU5 or DOPRI5
        tolerance, half the RK4 step on biped-dyn; half of ``rapier_dt`` on rapier), all in one
        parallel batch on biped-dyn. Returns the results and the refined results, in order."""
        if self.plant == "rapier":
            finer = dataclasses.replace(self, rapier_dt=self.rapier_dt / 2)
            return self.run(setups, label), finer.run(setups, f"{label} (refined)")
        results = self.run([*setups, *(refined(s) for s in setups)], label)
        return results[: len(setups)], results[len(setups) :]

    def run_checked(
        self, setups: Sequence[SimulationSetup], check: SimulationSetup, label: str
    ) -> tuple[list[SimulationResult], SimulationResult | None]:
        """Runs ``setups`` and, with ``convergence_check``, ``check`` once more refined: a
        tenth of the RADAU5 or DOPRI5 tolerance (half the RK4 step) on biped-dyn, half of
        ``rapier_dt`` on rapier. Returns the results and the refined run (None without the
        check)."""
        if not self.convergence_check:
            return self.run(setups, label), None
        if self.plant == "rapier":
            finer = dataclasses.replace(self, rapier_dt=self.rapier_dt / 2)
            return self.run(setups, label), finer.run([check], f"{label} (refined)")[0]
        results = self.run([*setups, refined(check)], label)
        return results[:-1], results[-1]

    def experiment_dict(self) -> dict[str, Any]:
        """The ``[experiment]`` table (every field but ``setup`` and ``steps``, which is the
        setup's ``simulation.steps``)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            if f.name in ("setup", "steps"):
                continue
            value = getattr(self, f.name)
            out[f.name] = (
                [list(v) if isinstance(v, tuple) else v for v in value]
                if isinstance(value, tuple)
                else value
            )
        return out

    def to_toml(self, path: str | os.PathLike[str]) -> None:
        """Writes the configuration (experiment settings and setup) atomically."""
        data = {"experiment": self.experiment_dict(), "setup": self.setup.to_dict()}
        write_atomic(Path(path), tomli_w.dumps(_drop_none(data)).encode())

    @classmethod
    def from_mapping(cls: type[Config], data: Mapping[str, Any]) -> Config:
        """From ``{"experiment": {...}, "setup": {...}}``; a mapping without these tables is
        read as a plain setup. The steps are the setup's ``simulation.steps`` unless the
        ``[experiment]`` table gives ``steps``. Unknown experiment keys raise
        :class:`InvalidParameterError`."""
        if not is_experiment_config(data):
            setup = SimulationSetup.from_dict(data)
            return cls(setup=setup, steps=setup.simulation.steps)
        unknown = set(data) - {"experiment", "setup"}
        if unknown:
            raise InvalidParameterError(f"experiment config: unknown tables {sorted(unknown)}")
        names = {f.name for f in dataclasses.fields(cls)} - {"setup"}
        experiment = dict(data.get("experiment", {}))
        bad = set(experiment) - names
        if bad:
            raise InvalidParameterError(
                f"[experiment] {', '.join(sorted(bad))}: not settings of this experiment "
                f"(it knows {', '.join(sorted(names))}); a file written by another command "
                "needs those keys removed"
            )
        for f in dataclasses.fields(cls):
            if f.name in experiment and isinstance(getattr(cls(), f.name), tuple):
                experiment[f.name] = tuple(
                    tuple(v) if isinstance(v, list) else v for v in experiment[f.name]
                )
        setup = SimulationSetup.from_dict(data.get("setup", {}))
        experiment.setdefault("steps", setup.simulation.steps)
        return cls(setup=setup, **experiment)

    @classmethod
    def from_toml(cls: type[Config], path: str | os.PathLike[str]) -> Config:
        """Reads a configuration written by any command (:meth:`to_toml`, or a plain setup)
        and checks it (:meth:`validate`).

        :raises ConfigFileError: naming the file, then the key and what was expected.
        """
        data = read_toml(path)
        try:
            config = cls.from_mapping(data)
            config.validate()
            return config
        except ArcError as err:
            raise in_file(path, err) from None
        except TypeError as err:  # a wrong type in [experiment] reaching the dataclass
            raise in_file(path, InvalidParameterError(f"experiment: {err}")) from None

    def run_setup(self) -> SimulationSetup:
        """The setup with this experiment's step count."""
        return self.setup.with_steps(self.steps)


def _drop_none(d: Mapping[str, Any]) -> dict[str, Any]:
    return {
        k: _drop_none(v) if isinstance(v, Mapping) else v for k, v in d.items() if v is not None
    }


def refined(setup: SimulationSetup) -> SimulationSetup:
    """The same setup with a tenth of the DOPRI5 or RADAU5 tolerances, or half the RK4 step
    (as Rust's ``IntegratorChoice::refined``)."""
    integrator = setup.simulation.integrator

    def clean(x: float) -> float:  # 1e-10 / 10 is 1.0000000000000001e-11 in binary
        return float(f"{x:.12g}")

    finer: Dopri5 | Radau5 | Rk4
    if isinstance(integrator, Rk4):
        finer = Rk4(dt=clean(integrator.dt / 2))
    else:
        finer = type(integrator)(rtol=clean(integrator.rtol / 10), atol=clean(integrator.atol / 10))
    return setup.replace(simulation=dataclasses.replace(setup.simulation, integrator=finer))


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


#: The window after each impact in which chattering is measured separately, as a fraction of
#: the step period (docs/model.md §5 claim 3: chattering "mostly right after each impact").
IMPACT_WINDOW = 0.1


def _total_variation_rate(t: np.ndarray, u: np.ndarray) -> float:
    """Σ_joints Σ_k |u(t_{k+1}) − u(t_k)| / duration (N·m/s) on the recorded grid."""
    if len(t) < 2 or t[-1] <= t[0]:
        return math.nan
    return float(np.abs(np.diff(u, axis=0)).sum() / (t[-1] - t[0]))


def torque_windows(result: SimulationResult) -> dict[str, Any]:
    """Per-step peak |u| (N·m, the largest over the joints of the run metrics' per-step peak,
    taken at every computed instant, not only the recorded rows), and the chattering index
    (total variation of u per second on the recorded rows, summed over joints) in the first
    ``IMPACT_WINDOW``·T_s after each impact against the rest of the steps (step 1 starts at
    the initial reset, not at an impact, and is reported apart)."""
    period = result.setup.gait.step_period
    after, rest, first = [], [], math.nan
    peaks = [max(s["u_peak"]) for s in result.metrics["steps"]]
    for rec in result.steps:
        mask = result.step == rec.index
        t, u = result.t[mask], result.u[mask]
        window = t <= rec.start + IMPACT_WINDOW * period
        head, tail = (
            _total_variation_rate(t[window], u[window]),
            _total_variation_rate(t[~window], u[~window]),
        )
        if rec.index == 1:
            first = head
        else:
            after.append(head)
        rest.append(tail)
    return {
        "u_peak_per_step": [_finite(p) for p in peaks],
        "chattering_after_impacts": _finite(float(np.nanmean(after))) if after else None,
        "chattering_rest_of_steps": _finite(float(np.nanmean(rest))) if rest else None,
        "chattering_after_initial_reset": _finite(first),
    }


def metrics_record(result: SimulationResult) -> dict[str, Any]:
    """The metrics of one run as JSON-ready data (None for undefined values).

    Per case at least ``outcome``, ``steps_completed``, ``e_final_inf`` (rad, per step: ‖e‖∞
    just before each touchdown), ``u_peak`` (N·m, the largest |u_i| over all joints) and
    ``beta_hat_final`` (kg); plus per-step RMS error (‖RMS per joint‖₂, rad), time until
    ‖e‖∞ < 0.01 rad and settling time (s), RMS torque (‖per-joint RMS‖₂, N·m), the chattering
    index (Σ over joints of the total variation of u per second, N·m/s), ‖β̂_π − β‖ at the end
    (kg), step durations (s), the largest ‖f̃‖, the integrator and the wall time; and
    :func:`torque_windows` (per-step peak torque, chattering after impacts against the rest).
    """
    m = result.metrics
    steps = m["steps"]
    return {
        "outcome": result.outcome.kind,
        "failure": None if result.outcome.ok else result.outcome.message,
        "steps_completed": int(m["steps_completed"]),
        "e_final_inf": [_finite(s["final_error_inf"]) for s in steps],
        "rms_error": [float(np.linalg.norm(s["rms_error"])) for s in steps],
        "step_durations": [float(s["duration"]) for s in steps],
        "time_to_threshold": _finite(m["time_to_threshold"]),
        "settling_time": _finite(m["settling_time"]),
        "final_error_inf": _finite(m["final_error_inf"]),
        "u_peak": _finite(max(m["u_peak"])),
        "u_peak_per_joint": [_finite(u) for u in m["u_peak"]],
        "u_rms": _finite(float(np.linalg.norm(m["u_rms"]))),
        "chattering": _finite(float(np.sum(m["chattering"]))),
        "beta_hat_final": [_finite(b) for b in m["beta_hat_final"]],
        "beta_error_final": _finite(m["beta_error_final"]),
        "unmodeled_norm_max": _finite(m["unmodeled_norm_max"]),
        **torque_windows(result),
        "integrator": result.integrator,
        "rhs_evals": result.stats.rhs_evals,
        "wall_time": result.wall_time,
    }


def _max_abs_diff(a: Sequence[float | None], b: Sequence[float | None]) -> float | None:
    pairs = [(x, y) for x, y in zip(a, b, strict=False) if x is not None and y is not None]
    if len(a) != len(b):
        return math.inf
    return max((abs(x - y) for x, y in pairs), default=0.0)


def convergence_report(base: SimulationResult, finer: SimulationResult) -> dict[str, Any]:
    """How far the metrics move when the integrator is refined (absolute changes)."""
    a, b = metrics_record(base), metrics_record(finer)
    changes = {
        "impact_times": _max_abs_diff(list(base.impact_times), list(finer.impact_times)),
        "e_final_inf": _max_abs_diff(a["e_final_inf"], b["e_final_inf"]),
        "u_peak": _max_abs_diff([a["u_peak"]], [b["u_peak"]]),
        "beta_hat_final": _max_abs_diff(a["beta_hat_final"], b["beta_hat_final"]),
        "final_error_inf": _max_abs_diff([a["final_error_inf"]], [b["final_error_inf"]]),
    }
    worst = max((v for v in changes.values() if v is not None), default=0.0)
    return {
        "integrator": base.integrator,
        "refined_integrator": finer.integrator,
        "same_outcome": a["outcome"] == b["outcome"]
        and a["steps_completed"] == b["steps_completed"],
        "max_change": changes,
        "tolerance": CONVERGENCE_TOLERANCE,
        "converged": bool(a["outcome"] == b["outcome"] and worst <= CONVERGENCE_TOLERANCE),
    }


def _fmt(v: Any) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, list) and len(v) > 6:
        later = [x for x in v[3:] if x is not None]
        tail = f" (steps 4–{len(v)}: max {_fmt(max(later))})" if later else ""
        return ", ".join(_fmt(x) for x in v[:3]) + f", …, {_fmt(v[-1])}" + tail
    if isinstance(v, list):
        return ", ".join(_fmt(x) for x in v)
    return str(v)


def metrics_markdown(records: Mapping[str, Mapping[str, Any]]) -> str:
    """A Markdown table: one row per named run, the main metrics as columns."""
    columns = [
        ("outcome", "outcome"),
        ("steps", "steps_completed"),
        ("‖e‖∞ at step ends (rad)", "e_final_inf"),
        ("RMS ‖e‖ per step (rad)", "rms_error"),
        ("t(‖e‖∞<0.01) (s)", "time_to_threshold"),
        ("peak |u| (N·m)", "u_peak"),
        ("peak |u| per step (N·m)", "u_peak_per_step"),
        ("RMS ‖u‖ (N·m)", "u_rms"),
        ("chattering (N·m/s)", "chattering"),
        ("chattering after impacts / rest (N·m/s)", "chattering_split"),
        ("‖β̂−β‖ end (kg)", "beta_error_final"),
        ("β̂ end (kg)", "beta_hat_final"),
    ]
    lines = [
        "| run | " + " | ".join(c for c, _ in columns) + " |",
        "|---|" + "---|" * len(columns),
    ]
    for name, r in records.items():
        r = {
            **r,
            "chattering_split": [
                r.get("chattering_after_impacts"),
                r.get("chattering_rest_of_steps"),
            ],
        }
        lines.append(f"| {name} | " + " | ".join(_fmt(r.get(k)) for _, k in columns) + " |")
    return "\n".join(lines) + "\n"


def write_json(path: Path, data: Any) -> None:
    """Writes indented JSON atomically."""
    write_atomic(path, (json.dumps(data, indent=2) + "\n").encode())


def write_text(path: Path, text: str) -> None:
    """Writes UTF-8 text atomically."""
    write_atomic(path, text.encode())
