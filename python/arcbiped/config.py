"""Typed configuration of one walking experiment, mirroring Rust's ``Setup``.

A :class:`SimulationSetup` is plain, frozen data: the true robot, the gait, the controller
case and gains, the plant's unmodeled term, sensor noise and the simulation settings. It
converts to and from a nested dict (:meth:`SimulationSetup.to_dict`, the form the native
core reads) and TOML (:meth:`SimulationSetup.to_toml`). :func:`paper_setup` is the paper's
Section V (``spec/MODEL.md`` §4.2–§4.4), field by field equal to Rust's ``Setup::paper``.

SI units throughout (m, kg, s, rad, N·m). Conventions: ``docs/conventions.md``.

Dict / TOML schema (every key optional; a missing key takes :func:`paper_setup`'s value for
the dict's ``controller.case``; an unknown key raises :class:`InvalidParameterError`)::

    [robot]        lower_limb_length upper_limb_length trunk_length hip_width masses=[m1,m2,mT]
                   lower_limb_radius upper_limb_radius trunk_depth trunk_width
                   trunk_com_height gravity
    [gait]         step_period step_length step_width(optional) pelvis_height pelvis_sway
                   swing_clearance touchdown_vertical_speed first_side bezier_degree
                   fit_samples check_samples min_swing_height phase_range=[min,max]
                   mass_floor guard_arm_fraction strict_checks
    [controller]   case kp kd torque_limit(optional)
    [controller.gains]  a_c b_c c_c d_c k_xi k_s (number = times I, or 9x9 nested list)
                   phi eps1 eps2 gamma (number or 3x3) beta_min beta_max eps_beta h_f beta_hat0
    [uncertainty]  baseline square_wave=[A,P](optional) friction=[Fc,vs,b](optional)
    [noise]        seed period sigma_q sigma_qd          (table absent / None: no noise)
    [simulation]   steps record_period
    [simulation.integrator]  method="dopri5" rtol atol | method="rk4" dt
    [simulation.timing]      mode="continuous" | mode="sampled" control_period
    [simulation.limits]      min_hip_height scuff_depth min_step_fraction
    [simulation.initial]     start_phase position_error velocity_error (number or 9-list)

TOML has no null: optional values that are None are omitted (which means None, the paper's
value for every optional field).
"""

from __future__ import annotations

import dataclasses
import os
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, TypeAlias, cast

import tomli_w

from arcbiped import _native
from arcbiped._native import InvalidParameterError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # the 3.10 backport (a dependency there)

__all__ = [
    "CASES",
    "Continuous",
    "ControllerCase",
    "ControllerSpec",
    "Dopri5",
    "FailureLimits",
    "GainsSpec",
    "GaitSpec",
    "InitialCondition",
    "Matrix",
    "NoiseSpec",
    "Rk4",
    "RobotSpec",
    "Sampled",
    "SimulationSetup",
    "SimulationSpec",
    "UncertaintySpec",
    "paper_setup",
]

#: A square matrix as nested tuples (row-major).
Matrix: TypeAlias = tuple[tuple[float, ...], ...]
#: A gain matrix: a number s (meaning s·I) or the full matrix.
Gain: TypeAlias = "float | Matrix"
#: A per-joint value: one number for all nine joints, or nine numbers.
PerJoint: TypeAlias = "float | tuple[float, ...]"

ControllerCase = Literal["io_pd", "ac", "rc", "arc", "computed_torque"]
#: The controller cases (MODEL.md §4.4, plus the exact-model reference).
CASES: tuple[ControllerCase, ...] = ("io_pd", "ac", "rc", "arc", "computed_torque")


def _tuple(values: Sequence[float] | float) -> tuple[float, ...] | float:
    if isinstance(values, (int, float)) and not isinstance(values, bool):
        return float(values)
    return tuple(float(v) for v in cast("Sequence[float]", values))


def _gain(value: Any) -> Gain:
    """A number or a nested sequence → the frozen form (float or tuple of tuples)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    return tuple(tuple(float(x) for x in row) for row in value)


def _gain_out(value: Gain) -> float | list[list[float]]:
    if isinstance(value, float):
        return value
    return [list(row) for row in value]


def _per_joint_out(value: PerJoint) -> float | list[float]:
    return value if isinstance(value, float) else list(value)


@dataclass(frozen=True)
class RobotSpec:
    """The true robot: geometry and masses (MODEL.md §1.4; the plant the simulation runs)."""

    #: l1, lower limb (ankle → knee), m. §1.4: 0.25.
    lower_limb_length: float = 0.25
    #: l2, upper limb (knee → hip), m. §1.4: 0.25.
    upper_limb_length: float = 0.25
    #: l3, trunk (pelvis centre → top), m. §1.4: 0.40.
    trunk_length: float = 0.40
    #: w, distance between the hip joint centres, m. §1.4: 0.15.
    hip_width: float = 0.15
    #: True β = [m1 lower limb, m2 upper limb (each leg), mT trunk], kg. §4.2: [0.4, 0.8, 4.8].
    masses: tuple[float, float, float] = (0.4, 0.8, 4.8)
    #: Lower-limb cylinder radius, m. §1.4: 0.02.
    lower_limb_radius: float = 0.02
    #: Upper-limb cylinder radius, m. §1.4: 0.025.
    upper_limb_radius: float = 0.025
    #: Trunk box depth (x), m. §1.4: 0.10.
    trunk_depth: float = 0.10
    #: Trunk box width (y), m. §1.4: 0.15.
    trunk_width: float = 0.15
    #: Trunk CoM height above the pelvis centre, m. §1.4: 0.20.
    trunk_com_height: float = 0.20
    #: Gravitational acceleration, m/s². §1.4: 9.81.
    gravity: float = 9.81

    def to_dict(self) -> dict[str, Any]:
        """The ``robot`` section."""
        d = dataclasses.asdict(self)
        d["masses"] = list(self.masses)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> RobotSpec:
        """From a complete ``robot`` section."""
        kw = dict(d)
        kw["masses"] = tuple(float(m) for m in kw["masses"])
        return cls(**kw)


@dataclass(frozen=True)
class GaitSpec:
    """The nominal task-space gait and its planning options (MODEL.md §3.2)."""

    #: T_s, step duration, s. Default 0.40.
    step_period: float = 0.40
    #: L, step length along x, m. Default 0.20 (0.5 m/s).
    step_length: float = 0.20
    #: W, lateral distance between the feet, m; None: the hip width w.
    step_width: float | None = None
    #: H, pelvis-centre height, m. Default 0.46.
    pelvis_height: float = 0.46
    #: a, peak lateral pelvis sway toward the stance foot, m. Default 0.01.
    pelvis_sway: float = 0.01
    #: h_c, peak swing-tip height at mid-step, m. Default 0.04.
    swing_clearance: float = 0.04
    #: v_td, desired vertical swing-tip speed at touchdown, m/s (< 0). Default −0.15.
    touchdown_vertical_speed: float = -0.15
    #: Stance leg of step 1.
    first_side: Literal["left", "right"] = "left"
    #: Bezier degree M (≥ 4). §3.2: 6.
    bezier_degree: int = 6
    #: Number of IK samples of the nominal step (≥ M + 1). Default 41.
    fit_samples: int = 41
    #: Phase samples of the swing-height plan check. Default 400.
    check_samples: int = 400
    #: Smallest admissible desired swing height inside a step, m. Default 0.
    min_swing_height: float = 0.0
    #: Allowed phase range (min ≤ 0, max ≥ 1) for extrapolation after early/late impacts.
    phase_range: tuple[float, float] = (-0.25, 1.25)
    #: Floor of each planning mass, kg (> 0). Default 0.05.
    mass_floor: float = 0.05
    #: Fraction of T_s after the actual step start before the touchdown guard arms, [0, 1).
    guard_arm_fraction: float = 0.2
    #: Whether a failed plan check at a replan is an error (True) or only recorded.
    strict_checks: bool = True

    def to_dict(self) -> dict[str, Any]:
        """The ``gait`` section (``step_width`` None: the hip width)."""
        d = dataclasses.asdict(self)
        d["phase_range"] = list(self.phase_range)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> GaitSpec:
        """From a complete ``gait`` section."""
        kw = dict(d)
        kw["phase_range"] = tuple(float(x) for x in kw["phase_range"])
        return cls(**kw)


@dataclass(frozen=True)
class GainsSpec:
    """The ARC gains (MODEL.md §4.1, values §4.2; ``arc_core::control::ArcGains``).

    Matrix gains are a number s (meaning s·I) or a full nested tuple (9 × 9; Γ 3 × 3).
    """

    #: A_c of the compensator ẋ_c = A_c x_c + B_c e (9 × 9). §4.2: 0.
    a_c: Gain = 0.0
    #: B_c (9 × 9). §4.2: 100 I.
    b_c: Gain = 100.0
    #: C_c of y_c = C_c x_c + D_c e (9 × 9, invertible). §4.2: I.
    c_c: Gain = 1.0
    #: D_c (9 × 9). §4.2: 20 I.
    d_c: Gain = 20.0
    #: K_ξ, linear feedback on ξ (9 × 9, SPD). §4.2: 40 I (60 I for Case 2, §4.4).
    k_xi: Gain = 40.0
    #: K_s, boundary-layer gain of eq. (12) (9 × 9, SPD). §4.2: 20 I.
    k_s: Gain = 20.0
    #: φ > 0 of eq. (12). §4.2: 30.
    phi: float = 30.0
    #: ε1 > 0 of eq. (12). §4.2: 1.
    eps1: float = 1.0
    #: ε2 > 0 of eq. (12). §4.2: 0.5.
    eps2: float = 0.5
    #: Γ, adaptation gain (3 × 3, SPD). §4.2: 40 I.
    gamma: Gain = 40.0
    #: β_min, kg. §4.2: [−1.1, −0.4, −1.2].
    beta_min: tuple[float, float, float] = (-1.1, -0.4, -1.2)
    #: β_max, kg. §4.2: [3.4, 2.3, 16.8].
    beta_max: tuple[float, float, float] = (3.4, 2.3, 16.8)
    #: ε_β, projection margins, kg (> 0). §4.3 [D]: 0.01 each.
    eps_beta: tuple[float, float, float] = (0.01, 0.01, 0.01)
    #: h_f ≥ 0, assumed bound on ‖f̃‖, N·m. §4.3 [D]: 30.
    h_f: float = 30.0
    #: β̂(0), initial estimate, kg. §4.2: [2.7, 2.1, 10.8].
    beta_hat0: tuple[float, float, float] = (2.7, 2.1, 10.8)

    def to_dict(self) -> dict[str, Any]:
        """The ``controller.gains`` section."""
        return {
            f.name: (
                _gain_out(getattr(self, f.name))
                if f.name in _MATRIX_GAINS
                else (list(v) if isinstance(v := getattr(self, f.name), tuple) else v)
            )
            for f in dataclasses.fields(self)
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> GainsSpec:
        """From a complete ``controller.gains`` section."""
        kw: dict[str, Any] = {}
        for key, value in d.items():
            if key in _MATRIX_GAINS:
                kw[key] = _gain(value)
            elif key in ("beta_min", "beta_max", "beta_hat0", "eps_beta"):
                if isinstance(value, (int, float)):
                    value = [value] * 3
                kw[key] = tuple(float(x) for x in value)
            else:
                kw[key] = float(value)
        return cls(**kw)


_MATRIX_GAINS = frozenset({"a_c", "b_c", "c_c", "d_c", "k_xi", "k_s", "gamma"})


@dataclass(frozen=True)
class ControllerSpec:
    """The controller case and its gains (MODEL.md §4.4)."""

    #: "io_pd" (Case 1: IO linearization + PD on β̂(0)), "ac" (Case 2), "rc" (Case 3),
    #: "arc" (Case 4, the paper's law), "computed_torque" (exact masses + PD, not in the paper).
    case: ControllerCase = "arc"
    #: Gains of the ARC family (AC and RC use the subset they need).
    gains: GainsSpec = field(default_factory=GainsSpec)
    #: K_p of Case 1 and computed torque (scalar · I). Default 100 (poles −10, −10).
    kp: float = 100.0
    #: K_d (scalar · I). Default 20.
    kd: float = 20.0
    #: Per-joint torque limit |u_i| ≤ u_max, N·m; None: unlimited.
    torque_limit: float | None = None

    @classmethod
    def paper(cls, case: ControllerCase = "arc") -> ControllerSpec:
        """The paper's gains for ``case``; Case 2 ("ac") uses K_ξ = 60 I (§4.4)."""
        gains = GainsSpec(k_xi=60.0) if case == "ac" else GainsSpec()
        return cls(case=case, gains=gains)

    def to_dict(self) -> dict[str, Any]:
        """The ``controller`` section (``torque_limit`` None: unlimited)."""
        d: dict[str, Any] = {
            "case": self.case,
            "gains": self.gains.to_dict(),
            "kp": self.kp,
            "kd": self.kd,
        }
        d["torque_limit"] = self.torque_limit
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ControllerSpec:
        """From a complete ``controller`` section."""
        tl = d.get("torque_limit")
        return cls(
            case=d["case"],
            gains=GainsSpec.from_dict(d["gains"]),
            kp=float(d["kp"]),
            kd=float(d["kd"]),
            torque_limit=None if tl is None else float(tl),
        )


@dataclass(frozen=True)
class UncertaintySpec:
    """The plant's unmodeled term f̃ (MODEL.md §4.3): the sum of the enabled parts."""

    #: The paper's f̃_i = 5 sin(2πt + i) + 4 tanh(q̇_i/0.1), N·m (‖f̃‖ ≤ 27 < h_f).
    baseline: bool = True
    #: Square wave d_i(t) = A (−1)^⌊t/P⌋ on every joint: (A N·m, P s); None: off.
    square_wave: tuple[float, float] | None = None
    #: Smoothed joint friction F_c tanh(q̇/v_s) + b q̇: (F_c N·m, v_s rad/s, b N·m·s/rad).
    friction: tuple[float, float, float] | None = None

    @classmethod
    def none(cls) -> UncertaintySpec:
        """No unmodeled term at all."""
        return cls(baseline=False)

    def to_dict(self) -> dict[str, Any]:
        """The ``uncertainty`` section (a part that is off is None)."""
        return {
            "baseline": self.baseline,
            "square_wave": None if self.square_wave is None else list(self.square_wave),
            "friction": None if self.friction is None else list(self.friction),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> UncertaintySpec:
        """From a complete ``uncertainty`` section."""
        sq, fr = d.get("square_wave"), d.get("friction")
        return cls(
            baseline=bool(d["baseline"]),
            square_wave=None if sq is None else (float(sq[0]), float(sq[1])),
            friction=None if fr is None else (float(fr[0]), float(fr[1]), float(fr[2])),
        )


@dataclass(frozen=True)
class NoiseSpec:
    """Deterministic, piecewise-constant Gaussian noise on the controller's measurements."""

    #: Seed of the hash-based generator.
    seed: int = 0
    #: Hold period of each noise sample, s.
    period: float = 1e-3
    #: Standard deviation on q, rad.
    sigma_q: float = 0.0
    #: Standard deviation on q̇, rad/s.
    sigma_qd: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The ``noise`` section."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> NoiseSpec:
        """From a complete ``noise`` section."""
        return cls(
            seed=int(d["seed"]),
            period=float(d["period"]),
            sigma_q=float(d["sigma_q"]),
            sigma_qd=float(d["sigma_qd"]),
        )


@dataclass(frozen=True)
class Dopri5:
    """Adaptive Dormand–Prince 5(4), |err_i| ≤ atol + rtol |x_i| (docs/work-precision.md)."""

    #: Relative tolerance (> 0). Default 1e-8.
    rtol: float = 1e-8
    #: Absolute tolerance (> 0). Default 1e-10.
    atol: float = 1e-10

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.integrator`` section."""
        return {"method": "dopri5", "rtol": self.rtol, "atol": self.atol}


@dataclass(frozen=True)
class Rk4:
    """Classic fixed-step RK4."""

    #: Step, s (> 0).
    dt: float = 1e-4

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.integrator`` section."""
        return {"method": "rk4", "dt": self.dt}


@dataclass(frozen=True)
class Continuous:
    """The controller runs inside the ODE at every evaluation, as in the paper."""

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.timing`` section."""
        return {"mode": "continuous"}


@dataclass(frozen=True)
class Sampled:
    """The controller is sampled with a zero-order hold (restarted at every impact)."""

    #: Sample period, s (e.g. 1e-3 for 1 kHz).
    control_period: float = 1e-3

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.timing`` section."""
        return {"mode": "sampled", "control_period": self.control_period}


@dataclass(frozen=True)
class FailureLimits:
    """The limits beyond which a run is a failure (MODEL.md §3.2)."""

    #: Fallen when the stance hip is lower than this, m. Default 0.30 (negative: never).
    min_hip_height: float = 0.30
    #: Scuff when the swing foot is this far below ground before the guard arms, m.
    scuff_depth: float = 0.005
    #: A step shorter than this fraction of T_s is a failure, [0, 1). Default 0.5.
    min_step_fraction: float = 0.5

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.limits`` section."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class InitialCondition:
    """The start of a run: phase s0 of step 1 and the error added to the reference there."""

    #: s0 in [0, 1): the run starts at t0 = s0·T_s. §4.2 [D]: 0.15.
    start_phase: float = 0.15
    #: q(t0) − q_d(t0), rad: one value for all joints or nine. §V: 0.2.
    position_error: PerJoint = 0.2
    #: q̇(t0) − q̇_d(t0), rad/s: one value or nine. §V: 0.3.
    velocity_error: PerJoint = 0.3

    @classmethod
    def on_reference(cls, start_phase: float = 0.0) -> InitialCondition:
        """Start exactly on the reference."""
        return cls(start_phase=start_phase, position_error=0.0, velocity_error=0.0)

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation.initial`` section."""
        return {
            "start_phase": self.start_phase,
            "position_error": _per_joint_out(self.position_error),
            "velocity_error": _per_joint_out(self.velocity_error),
        }


@dataclass(frozen=True)
class SimulationSpec:
    """Steps, integrator, control timing, recording, failure limits, initial error."""

    #: Steps (impacts) to complete (≥ 1). §V: 3.
    steps: int = 3
    #: Integrator of the continuous phases.
    integrator: Dopri5 | Rk4 = field(default_factory=Dopri5)
    #: When the controller runs.
    timing: Continuous | Sampled = field(default_factory=Continuous)
    #: Period of the recorded samples, s. Default 1e-3.
    record_period: float = 1e-3
    #: Failure limits.
    limits: FailureLimits = field(default_factory=FailureLimits)
    #: Initial condition.
    initial: InitialCondition = field(default_factory=InitialCondition)

    def to_dict(self) -> dict[str, Any]:
        """The ``simulation`` section."""
        return {
            "steps": self.steps,
            "integrator": self.integrator.to_dict(),
            "timing": self.timing.to_dict(),
            "record_period": self.record_period,
            "limits": self.limits.to_dict(),
            "initial": self.initial.to_dict(),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SimulationSpec:
        """From a complete ``simulation`` section."""
        integ = d["integrator"]
        integrator: Dopri5 | Rk4 = (
            Rk4(dt=float(integ["dt"]))
            if integ["method"] == "rk4"
            else Dopri5(rtol=float(integ["rtol"]), atol=float(integ["atol"]))
        )
        tm = d["timing"]
        timing: Continuous | Sampled = (
            Sampled(control_period=float(tm["control_period"]))
            if tm["mode"] == "sampled"
            else Continuous()
        )
        ini = d["initial"]
        lim = d["limits"]

        def per_joint(v: Any) -> PerJoint:
            if isinstance(v, (int, float)):
                return float(v)
            return tuple(float(x) for x in v)

        return cls(
            steps=int(d["steps"]),
            integrator=integrator,
            timing=timing,
            record_period=float(d["record_period"]),
            limits=FailureLimits(
                min_hip_height=float(lim["min_hip_height"]),
                scuff_depth=float(lim["scuff_depth"]),
                min_step_fraction=float(lim["min_step_fraction"]),
            ),
            initial=InitialCondition(
                start_phase=float(ini["start_phase"]),
                position_error=per_joint(ini["position_error"]),
                velocity_error=per_joint(ini["velocity_error"]),
            ),
        )


def _without_none(d: Mapping[str, Any]) -> dict[str, Any]:
    """``d`` with every None value dropped, recursively (TOML has no null; absent = None)."""
    return {
        k: _without_none(v) if isinstance(v, Mapping) else v for k, v in d.items() if v is not None
    }


def _merge(base: dict[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """``over`` on top of ``base``; sub-dicts merge, except tagged unions (an integrator with
    a ``method``, a timing with a ``mode``), which replace."""
    out = dict(base)
    for key, value in over.items():
        old = out.get(key)
        tagged = isinstance(value, Mapping) and ("method" in value or "mode" in value)
        if isinstance(value, Mapping) and isinstance(old, dict) and not tagged:
            out[key] = _merge(old, value)
        else:
            out[key] = value
    return out


@dataclass(frozen=True)
class SimulationSetup:
    """A whole experiment (Rust ``Setup``). The default is :func:`paper_setup` ``("arc")``."""

    #: The true robot.
    robot: RobotSpec = field(default_factory=RobotSpec)
    #: The nominal gait and its planning options.
    gait: GaitSpec = field(default_factory=GaitSpec)
    #: The controller.
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    #: The plant's unmodeled term.
    uncertainty: UncertaintySpec = field(default_factory=UncertaintySpec)
    #: Sensor noise; None: exact measurements.
    noise: NoiseSpec | None = None
    #: Steps, integrator, timing, limits, initial error.
    simulation: SimulationSpec = field(default_factory=SimulationSpec)

    def to_dict(self) -> dict[str, Any]:
        """The nested dict the native core reads, every key present (an optional part that is
        off is None, so the dict spells out the whole schema)."""
        return {
            "robot": self.robot.to_dict(),
            "gait": self.gait.to_dict(),
            "controller": self.controller.to_dict(),
            "uncertainty": self.uncertainty.to_dict(),
            "noise": None if self.noise is None else self.noise.to_dict(),
            "simulation": self.simulation.to_dict(),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SimulationSetup:
        """From a (possibly partial) setup dict: missing keys take :func:`paper_setup`'s
        values for ``controller.case``.

        :raises InvalidParameterError: unknown key, wrong type, value out of range (the key
            path is named, e.g. ``controller.gains.phi``).
        :raises ShapeError: a list or matrix of the wrong length.
        """
        if not isinstance(d, Mapping):
            raise InvalidParameterError(f"setup: expected a dict, got {type(d).__name__}")
        _native.normalize_setup(dict(d))  # strict validation, errors name the key path
        controller = d.get("controller", {})
        case = controller.get("case", "arc") if isinstance(controller, Mapping) else "arc"
        full = _merge(paper_setup(cast("ControllerCase", case)).to_dict(), d)
        noise = full.get("noise")
        if noise is not None:
            noise = _merge(NoiseSpec().to_dict(), noise)
        return cls(
            robot=RobotSpec.from_dict(full["robot"]),
            gait=GaitSpec.from_dict(full["gait"]),
            controller=ControllerSpec.from_dict(full["controller"]),
            uncertainty=UncertaintySpec.from_dict(full["uncertainty"]),
            noise=None if noise is None else NoiseSpec.from_dict(noise),
            simulation=SimulationSpec.from_dict(full["simulation"]),
        )

    def normalized(self) -> dict[str, Any]:
        """The full explicit dict as the native core reads it (every matrix expanded)."""
        return _native.normalize_setup(self.to_dict())

    def to_toml(self, path: str | os.PathLike[str]) -> None:
        """Writes the setup as TOML, atomically (temporary file + rename)."""
        write_atomic(Path(path), tomli_w.dumps(_without_none(self.to_dict())).encode())

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> SimulationSetup:
        """Reads a TOML setup (strict, as :meth:`from_dict`)."""
        with open(path, "rb") as f:
            return cls.from_dict(tomllib.load(f))

    def replace(self, **changes: Any) -> SimulationSetup:
        """A copy with some top-level sections replaced (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    def with_steps(self, steps: int) -> SimulationSetup:
        """A copy that walks ``steps`` steps."""
        return dataclasses.replace(
            self, simulation=dataclasses.replace(self.simulation, steps=steps)
        )


def paper_setup(case: ControllerCase = "arc") -> SimulationSetup:
    """The paper's Section V for ``case`` (MODEL.md §4.2–§4.4): true masses [0.4, 0.8, 4.8]
    kg, the gains of §4.2 (K_ξ = 60 I for "ac"), the baseline f̃, no noise, 3 steps from
    0.2 rad / 0.3 rad/s initial errors at s0 = 0.15, DOPRI5 rtol 1e-8 / atol 1e-10.
    Equal field by field to Rust's ``Setup::paper``.

    :raises InvalidParameterError: for an unknown case.
    """
    if case not in CASES:
        raise InvalidParameterError(
            f"case: unknown controller case {case!r} (expected one of: {', '.join(CASES)})"
        )
    return SimulationSetup(controller=ControllerSpec.paper(case))


def write_atomic(path: Path, data: bytes) -> None:
    """Writes ``data`` to ``path`` through a temporary file in the same folder + rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; use the usual file mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
