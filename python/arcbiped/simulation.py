"""Running walking simulations from Python: :func:`simulate`, :func:`simulate_many` and the
typed :class:`SimulationResult`, plus the reference :class:`Gait` of a setup.

Each call is one native call (Rust, GIL released; ``simulate_many`` runs in parallel). A
physical failure (fall, scuff, divergence, …) is the result's :attr:`SimulationResult.outcome`,
never an exception; invalid settings raise an :class:`~arcbiped.ArcError` before anything runs.

Result arrays (N recorded rows: every ``record_period`` on the global clock plus each impact
instant twice, the pre- and the post-impact row; q in the stance coordinates of its row's
step, docs/conventions.md):

========================  ==========  ==============================================
``t``                     (N,)        time, s
``q``, ``q_des``          (N, 9)      joint angles and their reference, rad
``qd``, ``qd_des``        (N, 9)      joint rates and their reference, rad/s
``u``                     (N, 9)      applied torque, N·m
``controller_state``      (N, m)      the controller's internal state (m = 0 for PD)
``beta_hat``              (N, 3)      the estimate the law uses, kg (NaN if none): β̂_π
                                      for ARC, the raw β̂ for AC, β̂(0) for RC and IO-PD
``beta_hat_raw``          (N, 3)      the raw adaptation state β̂, kg (ARC and AC only;
                                      a property reading ``controller_state``)
``unmodeled_norm``        (N,)        ‖f̃‖ acting on the plant, N·m
``side``                  (N,)        stance leg, 0 left / 1 right (int8)
``step``                  (N,)        step index k, 1-based (int64)
========================  ==========  ==============================================
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from arcbiped import _native
from arcbiped._native import InvalidParameterError, NonFiniteError, TypeMismatchError
from arcbiped.config import ControllerCase, SimulationSetup, paper_setup

__all__ = [
    "Gait",
    "IntegratorStats",
    "Outcome",
    "SimulationResult",
    "StepRecord",
    "simulate",
    "simulate_many",
]

FloatArray = NDArray[np.float64]

#: Joints (q, u, x_c) and uncertain parameters (β̂) of the biped.
NDOF = 9
NPARAMS = 3
#: The controller cases whose state carries an adapted β̂ (the last NPARAMS entries).
ADAPTING_CASES: tuple[ControllerCase, ...] = ("ac", "arc")

#: The outcome kinds ("completed" or a failure), from Rust's ``FailureKind``.
OUTCOME_KINDS: tuple[str, ...] = tuple(_native.outcome_kinds())


@dataclass(frozen=True)
class Outcome:
    """How a run ended. For a completed run, ``t``, ``q``, ``qd`` are the last recorded
    sample and ``step`` the number of completed steps."""

    #: "completed", "fell", "scuffed", "step_too_long", "step_too_short", "invalid_impact",
    #: "diverged" or "model_failure".
    kind: str
    #: When, s.
    t: float
    #: The step during which it happened (1-based; steps completed for "completed").
    step: int
    #: The state then: q (9,), rad.
    q: FloatArray
    #: q̇ (9,), rad/s.
    qd: FloatArray
    #: Details (empty for "completed").
    message: str

    @property
    def ok(self) -> bool:
        """Whether every requested step was completed."""
        return self.kind == "completed"

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Outcome:
        """From the native outcome dict."""
        return cls(
            kind=str(d["kind"]),
            t=float(d["t"]),
            step=int(d["step"]),
            q=np.asarray(d["q"], dtype=np.float64),
            qd=np.asarray(d["qd"], dtype=np.float64),
            message=str(d["message"]),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "kind": self.kind,
            "ok": self.ok,
            "t": self.t,
            "step": self.step,
            "q": self.q.tolist(),
            "qd": self.qd.tolist(),
            "message": self.message,
        }


@dataclass(frozen=True)
class StepRecord:
    """One completed step, ended by an impact (docs/model.md §2.2)."""

    #: Step index k (1-based).
    index: int
    #: Its stance leg.
    side: Literal["left", "right"]
    #: Actual start T_k, s.
    start: float
    #: Planned start τ_k = (k − 1) T_s, s.
    planned_start: float
    #: Touchdown time T_{k+1}, s.
    end: float
    #: Planned end τ_{k+1}, s.
    planned_end: float
    #: Pre-impact q⁻ (9,), rad, this step's coordinates.
    q_minus: FloatArray
    #: Pre-impact q̇⁻ (9,), rad/s.
    qd_minus: FloatArray
    #: Post-impact q⁺ (9,), rad, next step's coordinates.
    q_plus: FloatArray
    #: Post-impact q̇⁺ (9,), rad/s.
    qd_plus: FloatArray
    #: Impulse of the ground on the landing foot (3,), N·s, world.
    impulse: FloatArray
    #: |F_xy| / F_z.
    friction_ratio: float
    #: Post-impact vertical velocity of the old stance foot, m/s (≥ 0: lift-off).
    old_foot_vertical_velocity: float
    #: Swing foot velocity just before touchdown (3,), m/s, world.
    touchdown_velocity: FloatArray
    #: Kinetic energy before and after the impact (2,), J.
    kinetic_energy: FloatArray
    #: The estimate β̂_π handed to the planner at the impact (3,), kg.
    beta_hat: FloatArray
    #: Whether a planning mass was floored at this replan.
    planning_mass_floored: bool

    @property
    def duration(self) -> float:
        """T_{k+1} − T_k, s."""
        return self.end - self.start

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> StepRecord:
        """From a native step dict."""
        kw: dict[str, Any] = {}
        for f in dataclasses.fields(cls):
            v = d[f.name]
            kw[f.name] = np.asarray(v, dtype=np.float64) if isinstance(v, np.ndarray) else v
        return cls(**kw)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            f.name: (v.tolist() if isinstance(v := getattr(self, f.name), np.ndarray) else v)
            for f in dataclasses.fields(self)
        }


@dataclass(frozen=True)
class IntegratorStats:
    """Integrator statistics summed over all continuous phases."""

    #: Accepted steps.
    accepted: int
    #: Rejected step attempts (0 for RK4).
    rejected: int
    #: Right-hand-side evaluations.
    rhs_evals: int
    #: Event-function evaluations.
    event_evals: int
    #: Jacobian evaluations (RADAU5; each costs 30 rhs evaluations, counted in ``rhs_evals``).
    jac_evals: int
    #: LU factorisations of the iteration matrices (RADAU5: one real and one complex each).
    lu_decomps: int
    #: Solves with a factorised iteration matrix (RADAU5).
    linear_solves: int


@dataclass(frozen=True)
class SimulationResult:
    """Everything one run produced (arrays: see the module doc)."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    q_des: FloatArray
    qd_des: FloatArray
    u: FloatArray
    controller_state: FloatArray
    beta_hat: FloatArray
    unmodeled_norm: FloatArray
    side: NDArray[np.int8]
    step: NDArray[np.int64]
    #: The completed steps.
    steps: list[StepRecord]
    #: How the run ended.
    outcome: Outcome
    #: The integrator and tolerance, e.g. "RADAU5 rtol=1e-8 atol=1e-10".
    integrator: str
    #: Integrator statistics.
    stats: IntegratorStats
    #: The setup that produced this result.
    setup: SimulationSetup
    #: The run's metrics, computed in Rust against the true masses (the same numbers
    #: :func:`run_summaries` returns): ``outcome``, ``steps_completed``, ``time_to_threshold``,
    #: ``settling_time`` (s), ``final_error_inf`` (rad), ``u_peak`` (9, N·m, over every
    #: computed instant: each accepted integrator step, not only the recorded rows), ``u_rms``
    #: (9, N·m), ``chattering`` (9, N·m/s: total variation of u per second on the recorded
    #: rows), ``beta_hat_final`` (3, kg), ``beta_error_final`` (kg), ``unmodeled_norm_max``,
    #: ``duration`` (s) and ``steps`` (per step: ``rms_error`` (9, rad), ``final_error_inf``,
    #: ``duration``, ``planned_duration``, ``error_jump`` and ``rate_error_jump``
    #: (before/after the impact), ``u_peak`` (9, N·m, over the step's computed instants)).
    metrics: dict[str, Any]
    #: The plant: None for arcbiped's own (biped-dyn) plant; for ``plant="rapier"`` a dict with
    #: ``name``, ``dt``, per-step ``slip``/``sink`` (m) and ``touchdowns`` (rapier's post-impact
    #: rates and impulses next to arcbiped's impact map at rapier's pre-impact state).
    plant: dict[str, Any] | None = None
    #: Wall-clock time of the native call, s (0 inside a batch: see ``simulate_many``).
    wall_time: float = 0.0

    @classmethod
    def from_native(
        cls, d: Mapping[str, Any], setup: SimulationSetup, wall_time: float = 0.0
    ) -> SimulationResult:
        """From the dict of ``_native.simulate``."""
        stats = d["stats"]
        return cls(
            t=d["t"],
            q=d["q"],
            qd=d["qd"],
            q_des=d["q_des"],
            qd_des=d["qd_des"],
            u=d["u"],
            controller_state=d["controller_state"],
            beta_hat=d["beta_hat"],
            unmodeled_norm=d["unmodeled_norm"],
            side=d["side"],
            step=d["step"],
            steps=[StepRecord.from_dict(s) for s in d["steps"]],
            outcome=Outcome.from_dict(d["outcome"]),
            integrator=str(d["integrator"]),
            stats=IntegratorStats(
                accepted=int(stats["accepted"]),
                rejected=int(stats["rejected"]),
                rhs_evals=int(stats["rhs_evals"]),
                event_evals=int(stats["event_evals"]),
                jac_evals=int(stats["jac_evals"]),
                lu_decomps=int(stats["lu_decomps"]),
                linear_solves=int(stats["linear_solves"]),
            ),
            setup=setup,
            metrics=dict(d["metrics"]),
            plant=None if d.get("plant") is None else dict(d["plant"]),
            wall_time=wall_time,
        )

    @property
    def error(self) -> FloatArray:
        """Tracking error q − q_d (N, 9), rad."""
        return self.q - self.q_des

    @property
    def beta_hat_raw(self) -> FloatArray | None:
        """The raw adaptation state β̂ (N, 3), kg, of an adapting law (ARC, AC), else None.

        An adapting law's state is x_ctrl = [x_c (9); β̂ (3)] (``arc_core::control::sliding``);
        ARC uses its smooth projection β̂_π (:attr:`beta_hat`), AC uses β̂ itself.
        """
        width = NDOF + NPARAMS
        if self.setup.controller.case not in ADAPTING_CASES:
            return None
        if self.controller_state.ndim != 2 or self.controller_state.shape[1] != width:
            return None
        return np.asarray(self.controller_state[:, NDOF:width], dtype=np.float64)

    @property
    def rate_error(self) -> FloatArray:
        """q̇ − q̇_d (N, 9), rad/s."""
        return self.qd - self.qd_des

    @property
    def error_norm(self) -> FloatArray:
        """‖q − q_d‖ per row (N,), rad."""
        return np.asarray(np.linalg.norm(self.error, axis=1), dtype=np.float64)

    @property
    def impact_times(self) -> FloatArray:
        """Touchdown instants T_2, T_3, … (one per completed step), s."""
        return np.array([s.end for s in self.steps], dtype=np.float64)

    @property
    def step_durations(self) -> FloatArray:
        """Duration of each completed step, s."""
        return np.array([s.duration for s in self.steps], dtype=np.float64)

    def step_mask(self, k: int) -> NDArray[np.bool_]:
        """Rows of step k (1-based)."""
        return np.asarray(self.step == k)

    def arrays(self) -> dict[str, NDArray[Any]]:
        """The sample arrays plus per-step arrays (``steps_<field>``), for ``np.savez``."""
        out: dict[str, NDArray[Any]] = {
            name: np.asarray(getattr(self, name))
            for name in (
                "t",
                "q",
                "qd",
                "q_des",
                "qd_des",
                "u",
                "controller_state",
                "beta_hat",
                "unmodeled_norm",
                "side",
                "step",
            )
        }
        for f in dataclasses.fields(StepRecord):
            values = [getattr(s, f.name) for s in self.steps]
            out[f"steps_{f.name}"] = np.asarray(values)
        return out

    def save_npz(self, path: str | os.PathLike[str]) -> None:
        """Writes :meth:`arrays` to a compressed ``.npz``, atomically."""
        import io

        from arcbiped.config import write_atomic

        buffer = io.BytesIO()
        np.savez_compressed(buffer, **self.arrays())  # type: ignore[arg-type]
        write_atomic(Path(path), buffer.getvalue())

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary: outcome, integrator, stats, steps and their durations."""
        return {
            "outcome": self.outcome.to_dict(),
            "integrator": self.integrator,
            "stats": dataclasses.asdict(self.stats),
            "wall_time_s": self.wall_time,
            "steps_completed": len(self.steps),
            "step_durations_s": self.step_durations.tolist(),
            "max_abs_tracking_error_rad": float(np.max(np.abs(self.error), initial=0.0)),
            "steps": [s.to_dict() for s in self.steps],
        }


#: What the entry points take as a setup: the typed setup, a setup dict (read as a TOML file
#: is, through the one native reader) or None (the paper's ARC setup).
SetupLike = SimulationSetup | Mapping[str, Any] | None


def as_setup(setup: SetupLike) -> SimulationSetup:
    """The typed setup of ``setup`` (see :data:`SetupLike`).

    :raises TypeMismatchError: neither a setup, a dict nor None.
    :raises InvalidParameterError: an invalid dict (the key path named).
    """
    if setup is None:
        return paper_setup("arc")
    if isinstance(setup, SimulationSetup):
        return setup
    if isinstance(setup, Mapping):
        return SimulationSetup.from_dict(setup)
    raise TypeMismatchError(
        f"setup: expected a SimulationSetup, a dict or None, got {type(setup).__name__}"
    )


def _finite_time(t: float) -> float:
    """``t`` as a float; :raises NonFiniteError: a NaN or infinite time."""
    value = float(t)
    if not np.isfinite(value):
        raise NonFiniteError(f"t: expected a finite time (s), got {value}")
    return value


def _resolve(setup: SetupLike, steps: int | None) -> SimulationSetup:
    s = as_setup(setup)
    return s if steps is None else s.with_steps(steps)


Plant = Literal["biped-dyn", "rapier"]


def simulate(
    setup: SetupLike = None,
    *,
    steps: int | None = None,
    case: ControllerCase | None = None,
    plant: Plant = "biped-dyn",
    rapier_dt: float = 1e-5,
) -> SimulationResult:
    """Runs one hybrid walking simulation.

    :param setup: the experiment: a :class:`SimulationSetup`, a setup dict, or None
        (:func:`~arcbiped.config.paper_setup` ``("arc")``).
    :param steps: overrides ``setup.simulation.steps``.
    :param case: overrides the controller case (keeping the setup's gains).
    :param plant: ``"biped-dyn"`` (arcbiped's hybrid model: exact impact map, the setup's
        integrator) or ``"rapier"`` (the independent rapier plant: free root, contact
        impacts, a held stance foot; the controller still uses arcbiped's own model).
    :param rapier_dt: rapier's step and the control period there (s); the paper's gains need
        ≤ 2e-5 s for an impact close to the rigid map (at 5e-5 it still walks, with
        post-impact rates off by up to 4 rad/s; at 1e-4 it fails, as on the ideal plant).
    :raises InvalidParameterError: invalid settings, unbuildable gains or gait.
    :raises ShapeError: a list or matrix of the wrong length.
    """
    s = _resolve(setup, steps)
    if case is not None:
        s = s.replace(controller=dataclasses.replace(s.controller, case=case))
    start = time.perf_counter()
    if plant == "rapier":
        d = _native.simulate_rapier(s.to_dict(), rapier_dt)
    elif plant == "biped-dyn":
        d = _native.simulate(s.to_dict())
    else:
        raise InvalidParameterError(f"plant: expected 'biped-dyn' or 'rapier', got {plant!r}")
    return SimulationResult.from_native(d, s, time.perf_counter() - start)


def simulate_many(setups: Sequence[SimulationSetup | Mapping[str, Any]]) -> list[SimulationResult]:
    """Runs several simulations in parallel (one native call, rayon threads, GIL released).

    Every setup is checked before anything runs (an invalid one raises naming its index,
    ``setups[i]: …``); each run's physical failure is its own outcome. ``wall_time`` of each
    result is the wall time of the whole batch.
    """
    resolved = [as_setup(s) for s in setups]
    start = time.perf_counter()
    results = _native.simulate_batch([s.to_dict() for s in resolved])
    wall = time.perf_counter() - start
    return [
        SimulationResult.from_native(d, s, wall) for s, d in zip(resolved, results, strict=True)
    ]


def run_summaries(setups: Sequence[SimulationSetup | Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Runs many simulations in parallel and returns only their metrics (one dict per run, in
    order): the sweep's workhorse, where whole trajectories would not fit in memory.

    Every setup is checked first (an invalid one raises naming its index); a physical failure
    is the run's ``outcome`` with ``failure_t`` and ``message``. The keys are those of
    :attr:`SimulationResult.metrics` plus ``failure_t``, ``message`` and ``rhs_evals``.
    """
    return _native.run_summaries([as_setup(s).to_dict() for s in setups])


class Gait:
    """The planned reference gait of a setup (docs/model.md §3.2), on the global clock.

    The reference is planned from the setup's robot geometry and gait with the initial
    estimate β̂(0) (the true masses for ``computed_torque``); :meth:`on_impact` replans the
    next step with the real impact map and a given mass estimate.

    :param setup: a :class:`SimulationSetup`, a setup dict, or None
        (:func:`~arcbiped.config.paper_setup` ``("arc")``).
    """

    def __init__(self, setup: SetupLike = None) -> None:
        self.setup = as_setup(setup)
        self._native = _native.Gait(self.setup.to_dict())

    def sample(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(q_d, q̇_d, q̈_d) at time ``t`` (s), each (9,), active step's coordinates."""
        return self._native.sample(_finite_time(t))

    def phase(self, t: float) -> float:
        """The phase s = (t − τ_k)/T_s of the active step."""
        return self._native.phase(_finite_time(t))

    @property
    def step_index(self) -> int:
        """The active step k (1-based)."""
        return self._native.step_index

    @property
    def stance(self) -> str:
        """The active step's stance leg."""
        return self._native.stance

    @property
    def period(self) -> float:
        """T_s, s."""
        return self._native.period

    @property
    def planned_step_start(self) -> float:
        """τ_k, s."""
        return self._native.planned_step_start

    @property
    def actual_step_start(self) -> float:
        """T_k, s."""
        return self._native.actual_step_start

    def coefficients(self) -> FloatArray:
        """The active step's Bezier coefficients (M + 1, 9), rad."""
        return self._native.coefficients()

    def on_impact(self, t: float, beta_hat: ArrayLike) -> dict[str, Any]:
        """Replans at an impact at ``t`` (s) with the estimate ``beta_hat`` (3,) kg; advances
        the step. Returns the replan report."""
        return self._native.on_impact(t, beta_hat)

    def swing_foot_reference(self, s: float) -> tuple[FloatArray, FloatArray]:
        """Planned swing-foot position (m) and velocity (m/s) at phase ``s``, world frame."""
        return self._native.swing_foot_reference(s)

    def __repr__(self) -> str:
        return repr(self._native)
