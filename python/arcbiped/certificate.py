"""Theorem 1 (paper Section IV) checked numerically on a simulated setup: :func:`certify`
returns a typed, frozen :class:`Certificate`; :func:`scan_gains` scans the compensator
frequency ω_c × K_ξ = k_ξ I.

The computation is Rust's ``biped_dyn::certificate`` (derivation, sampling choices and what the
certificate does and does not prove: ``docs/theorem1.md``). Two continuous-phase bounds are
evaluated side by side: the paper's as printed (``paper``: k_t3 = min(k3, λ_ξ), which drops the
coupling term 2zᵀP_zB_zξ, docs/model.md §6.3 erratum 8) and the corrected composite bound
(``composite``). Only the composite one is a valid argument, so :attr:`Certificate.holds` is
(C5) ∧ (C6) under it; :attr:`Certificate.holds_as_printed` is the paper's.

Non-finite numbers: a quantity that is undefined or infinite is None where the type says
``float | None`` (the ultimate bound when (C6) fails, λmin(W) for the paper's bound, ω_c of a
compensator that is not a double pole, …); :meth:`Certificate.to_json` writes None as null, so
the JSON is strict and :meth:`Certificate.from_json` gives back an equal certificate.

The records read the core's serialized report by their field types; their fields are checked
against the Rust types' schema (``_native.certificate_schema()``) by
``tests/test_certificate_types.py``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from arcbiped import _native
from arcbiped.config import SimulationSetup, paper_setup

__all__ = [
    "Certificate",
    "CertificateOptions",
    "ContinuousCheck",
    "GainPoint",
    "GainScan",
    "LyapunovTrace",
    "MassBounds",
    "RateCertificate",
    "Spread",
    "Step45",
    "TheoremBounds",
    "certify",
    "gains_with",
    "scan_gains",
]

FloatArray = NDArray[np.float64]

#: The ω_c and k_ξ grids of ``cargo run --example certificate`` (docs/theorem1.md).
SCAN_OMEGAS: tuple[float, ...] = (10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0)
SCAN_K_XIS: tuple[float, ...] = (40.0, 160.0, 640.0)
#: The nearby gain set of docs/theorem1.md that certifies (ω_c, k_ξ).
NEARBY_GAINS: tuple[float, float] = (120.0, 160.0)


# ---------------------------------------------------------------------------------------------
# number conversion (native floats may be inf/NaN; JSON has null)


def _f(x: Any) -> float:
    """A float field: None (JSON null) reads as NaN."""
    return math.nan if x is None else float(x)


def _opt(x: Any) -> float | None:
    """An optional float: None or a non-finite number is None."""
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def _out(x: float | None) -> float | None:
    """JSON-ready: a non-finite float is written as null."""
    return x if x is not None and math.isfinite(x) else None


def _jsonable(value: Any) -> Any:
    """Field values → JSON-ready values (records → dicts, tuples → lists, non-finite floats →
    None)."""
    if isinstance(value, float):
        return _out(value)
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if isinstance(value, (tuple, list)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_jsonable(float(v)) if value.dtype.kind == "f" else int(v) for v in value]
    if isinstance(value, Mapping):
        return dict(value)
    return value


def _read(tp: Any, x: Any) -> Any:
    """A native / JSON value as a field of type ``tp``: ``float`` (None reads as NaN),
    ``float | None`` (None or non-finite: None), ``int``, ``bool``, ``str``, tuples (fixed or
    ``tuple[T, ...]``), a record (its ``from_dict``), a mapping (a dict)."""
    if tp is float:
        return _f(x)
    if tp in (int, bool, str):
        return tp(x)
    if isinstance(tp, types.UnionType):
        return _opt(x)
    if typing.get_origin(tp) is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_read(args[0], v) for v in x)
        return tuple(_read(a, v) for a, v in zip(args, x, strict=True))
    if hasattr(tp, "from_dict"):
        return tp.from_dict(x)
    return dict(x)


def _value(d: Mapping[str, Any], key: str, tp: Any) -> Any:
    """``d[key]``; an optional field (``T | None``) may be missing (None)."""
    return d.get(key) if isinstance(tp, types.UnionType) else d[key]


_R = TypeVar("_R", bound="_Record")


class _Record:
    """A frozen dataclass read from the native / JSON dict by its field types (:func:`_read`;
    a missing optional key reads as None) and written back as a JSON-ready dict (every field,
    non-finite floats as None, nested records as dicts)."""

    @classmethod
    def from_dict(cls: type[_R], d: Mapping[str, Any]) -> _R:
        """From the native / JSON dict."""
        hints = typing.get_type_hints(cls)
        names = (f.name for f in dataclasses.fields(cls))  # type: ignore[arg-type]
        return cls(**{k: _read(hints[k], _value(d, k, hints[k])) for k in names})

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        fields = dataclasses.fields(self)  # type: ignore[arg-type]
        return {f.name: _jsonable(getattr(self, f.name)) for f in fields}


# ---------------------------------------------------------------------------------------------
# the typed certificate


@dataclass(frozen=True)
class Spread(_Record):
    """Spread of a sampled constant (the certificate uses ``max``)."""

    n: int
    min: float
    max: float
    mean: float
    median: float


@dataclass(frozen=True)
class TheoremBounds(_Record):
    """Every derived quantity of Theorem 1 under one continuous-phase bound."""

    #: "paper" (as printed) or "composite" (corrected).
    rate: str
    #: μ of V = V_z + μV_ξ (composite only).
    mu: float | None
    #: k1 = λmin(P_z′), k2 = λmax(P_z′), k3 = λmin(Q)/k2 (s⁻¹).
    k1: float
    k2: float
    k3: float
    #: λ_ξ = 2λmin(K_ξ)/k_M (s⁻¹).
    lambda_xi: float
    #: k_t1, k_t2, k_t3 (s⁻¹) of V_t.
    kt1: float
    kt2: float
    kt3: float
    #: ε used in the continuous-phase bound.
    eps: float
    #: L_Δx = 2(L_T k_T + L_x)².
    l_dx: float
    #: 2 k_t2 L_β² β_M², the parameter part of b_k.
    b_parameter: float
    #: ΔT_min, ΔT_max (s).
    dt_min: float
    dt_max: float
    #: δ_max = δ(ΔT_min).
    delta_max: float
    #: b_max = b(ΔT_max).
    b_max: float
    #: (C5): A_z Hurwitz.
    c5: bool
    #: (C6): δ_max < 1.
    c6: bool
    #: (C6) margin k_t3 − ln(k_t2 L_Δx/k_t1)/ΔT_min (s⁻¹); > 0 ⇔ (C6).
    c6_margin: float
    #: The smallest ΔT_min for which (C6) would hold (s); None if k_t3 ≤ 0.
    required_dt_min: float | None
    #: b_max/(1 − δ_max); None when (C6) fails (no ultimate bound).
    ultimate_bound: float | None

    @property
    def holds(self) -> bool:
        """(C5) and (C6)."""
        return self.c5 and self.c6


@dataclass(frozen=True)
class Step45(_Record):
    """One step of inequality (45): V_t(k+1)⁺ ≤ δ_k V_t(k)⁺ + b_k."""

    #: k (1-based).
    k: int
    #: ΔT_k = T_{k+1} − T_k (s).
    dt: float
    #: V_t(k)⁺.
    v_k: float
    #: V_t(k+1)⁺.
    v_next: float
    #: δ_k.
    delta: float
    #: b_k.
    b: float
    #: δ_k V_t(k)⁺ + b_k.
    rhs: float
    #: V_t(k+1)⁺ ≤ rhs.
    holds: bool
    #: V_t(T_{k+1}⁻), before the jump (None if not recorded).
    v_pre: float | None
    #: The continuous-phase bound e^{−k_t3ΔT}V(k)⁺ + (ε/k_t3)(1 − e^{−k_t3ΔT}) on V_t(T_{k+1}⁻).
    v_pre_bound: float


@dataclass(frozen=True)
class ContinuousCheck(_Record):
    """V(t+h) ≤ e^{−k_t3 h}V(t) + (ε/k_t3)(1 − e^{−k_t3 h}) on the sampled intervals."""

    intervals: int
    violations: int
    #: Largest V(t+h) − bound (0 without violations).
    worst_excess: float
    #: Its time (s); None without violations.
    worst_time: float | None


@dataclass(frozen=True, eq=False)
class LyapunovTrace:
    """V_t = V_z + V_ξ along the run under one bound's Lyapunov function (its σ, P_z′), and
    the sequences the (45) check used. Equality compares the arrays exactly."""

    #: Sample times (s), (N,).
    t: FloatArray
    #: Step index per sample (1-based), (N,) int64.
    step: NDArray[np.int64]
    #: V_z = z′ᵀP_z′z′, (N,).
    v_z: FloatArray
    #: V_ξ = ½ξᵀM(q)ξ, (N,).
    v_xi: FloatArray
    #: V_t = V_z + V_ξ, (N,).
    v: FloatArray
    #: T_k, k = 1..K+1 (s): the run start and the impact instants.
    post_impact_t: FloatArray
    #: V_t(T_k⁺) (from the jump map at the recorded pre-impact rows).
    post_impact_v: FloatArray
    #: T_{k+1}, k = 1..K (s).
    pre_impact_t: FloatArray
    #: V_t(T_{k+1}⁻).
    pre_impact_v: FloatArray

    _ARRAYS = (
        "t",
        "step",
        "v_z",
        "v_xi",
        "v",
        "post_impact_t",
        "post_impact_v",
        "pre_impact_t",
        "pre_impact_v",
    )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, LyapunovTrace):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k)) for k in self._ARRAYS)

    __hash__ = None  # type: ignore[assignment]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> LyapunovTrace:
        """From the native / JSON dict."""
        arrays: dict[str, Any] = {
            k: np.asarray([_f(x) for x in d[k]], dtype=np.float64)
            for k in cls._ARRAYS
            if k != "step"
        }
        arrays["step"] = np.asarray(d["step"], dtype=np.int64)
        return cls(**arrays)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (lists)."""
        return {k: _jsonable(getattr(self, k)) for k in self._ARRAYS}


@dataclass(frozen=True)
class RateCertificate(_Record):
    """The certificate under one continuous-phase bound, at its best searched Q_z, σ."""

    #: "paper" (as printed) or "composite" (corrected).
    name: str
    #: σ of z′ = (σ x_c, e).
    sigma: float
    #: Q_z′ and P_z′ per-joint 2 × 2 blocks.
    q_block: tuple[tuple[float, float], tuple[float, float]]
    p_block: tuple[tuple[float, float], tuple[float, float]]
    #: Residual of the full 18 × 18 Lyapunov equation.
    full_residual: float
    #: λmin(W_μ) (composite only).
    lambda_w: float | None
    #: Reset-map constants in these coordinates (max used, spread over the samples).
    l_t: Spread
    k_t: Spread
    l_x: Spread
    l_beta: Spread
    #: Every constant and condition.
    bounds: TheoremBounds
    #: Best (C6) margin per searched σ: ((σ, margin), …).
    sigma_profile: tuple[tuple[float, float], ...]
    #: Margin evaluations of the search.
    evaluations: int
    #: (45) step by step.
    steps_45: tuple[Step45, ...]
    #: Number of (45) violations.
    violations_45: int
    #: Continuous-phase check with ε, and with ε = 0 (pure decay at k_t3).
    continuous: ContinuousCheck
    continuous_no_eps: ContinuousCheck
    #: Relative mismatch of the last V_t(T⁺) from the jump map vs the recorded row.
    final_post_impact_mismatch: float | None
    #: V_t along the run under this bound's Lyapunov function.
    trace: LyapunovTrace

    @property
    def c5(self) -> bool:
        """(C5): A_z Hurwitz."""
        return self.bounds.c5

    @property
    def c6(self) -> bool:
        """(C6): δ_max < 1."""
        return self.bounds.c6

    @property
    def holds(self) -> bool:
        """(C5) and (C6)."""
        return self.bounds.holds

    @property
    def margin(self) -> float:
        """(C6) margin (s⁻¹)."""
        return self.bounds.c6_margin

    @property
    def bound_45(self) -> tuple[FloatArray, FloatArray]:
        """(T_{k+1}, δ_k V_t(k)⁺ + b_k) for k = 1..K: the (45) bound on V_t(T_{k+1}⁺)."""
        t = self.trace.post_impact_t[1 : 1 + len(self.steps_45)]
        return t, np.array([s.rhs for s in self.steps_45], dtype=np.float64)


@dataclass(frozen=True)
class MassBounds(_Record):
    """k_m, k_M over the sampled walking region and how they were sampled."""

    #: k_m = min λmin(M), k_M = max λmax(M) (kg·m²).
    k_m: float
    k_M: float
    #: Every ``stride``-th recorded row is a reference point; ``perturbations`` corners each.
    stride: int
    perturbations: int
    #: Envelope = factor × max |e_i| of the run; ``seed`` of the corner signs.
    envelope_factor: float
    seed: int
    #: The envelope per joint (rad), (9,).
    envelope: tuple[float, ...]
    reference_points: int
    evaluations: int
    #: Eigenvalue range of M on the recorded trajectory and on the reference alone.
    trajectory_range: tuple[float, float]
    reference_range: tuple[float, float]


@dataclass(frozen=True)
class Certificate(_Record):
    """Theorem 1 for one setup and its run (``biped_dyn::certificate::Certificate``).

    Per-bound constants (k_t1..3, L_T, k_T, L_x, L_β, δ_max, b_max, margin, …) are in
    :attr:`paper` and :attr:`composite`; the paper's own coordinates (σ = 1, Q_z = I) in
    :attr:`paper_coordinates`.
    """

    #: How the run ended ("completed" or a failure kind).
    outcome: str
    #: Completed steps (impacts analysed).
    steps: int
    #: The integrator of the run.
    integrator: str
    #: ω_c if B_c = ω_c² I, D_c = 2ω_c I (else None), and λmin(K_ξ).
    omega_c: float | None
    k_xi: float
    #: (C5): A_z Hurwitz.
    c5: bool
    #: Theorem 1 in the paper's coordinates (σ = 1, Q_z = I), paper's bound: k1, k2, k3 of
    #: docs/model.md §6.2 and everything derived.
    paper_coordinates: TheoremBounds
    #: k_m, k_M and their sampling.
    mass: MassBounds
    #: λ_ξ = 2λmin(K_ξ)/k_M (s⁻¹).
    lambda_xi: float
    #: Reset-map samples (impacts × segment points).
    jump_samples: int
    #: Observed |T − τ|/‖e⁻‖ per impact (s/rad).
    k_t_observed: tuple[float, ...]
    #: max ‖Δ_z(τ, 0, β̂_π)‖ (plan consistency, round-off).
    nominal_residual_max: float
    #: ‖β − β̂_π‖ per impact (kg).
    beta_errors: tuple[float, ...]
    #: Step durations (s).
    durations: tuple[float, ...]
    #: ΔT_min, ΔT_max used (s).
    dt_min: float
    dt_max: float
    #: Plan-side duration limits (s), reported only.
    plan_duration_limits: tuple[float, float]
    #: ε_max = (1 + ε2)φ and β_M.
    eps_max: float
    beta_m: float
    #: As printed in the paper (k_t3 = min(k3, λ_ξ)), best Q_z, σ.
    paper: RateCertificate
    #: Corrected composite bound, best Q_z, σ.
    composite: RateCertificate
    #: The Rust report (Markdown).
    markdown: str = dataclasses.field(repr=False)
    #: The Rust report (its JSON, parsed): every number of the report.
    report: Mapping[str, Any] = dataclasses.field(repr=False)

    @property
    def k1(self) -> float:
        """k1 in the paper's coordinates, Q_z = I."""
        return self.paper_coordinates.k1

    @property
    def k2(self) -> float:
        """k2 in the paper's coordinates, Q_z = I."""
        return self.paper_coordinates.k2

    @property
    def k3(self) -> float:
        """k3 in the paper's coordinates, Q_z = I (s⁻¹)."""
        return self.paper_coordinates.k3

    @property
    def k_m(self) -> float:
        """k_m (kg·m²)."""
        return self.mass.k_m

    @property
    def k_M(self) -> float:
        """k_M (kg·m²)."""
        return self.mass.k_M

    @property
    def holds_as_printed(self) -> bool:
        """(C5) and (C6) with the paper's continuous-phase bound as printed."""
        return self.paper.holds

    @property
    def holds_corrected(self) -> bool:
        """(C5) and (C6) with the corrected composite bound."""
        return self.composite.holds

    @property
    def holds(self) -> bool:
        """(C5) and (C6) under the corrected composite bound (the paper's printed bound is not
        established, docs/theorem1.md); see also :attr:`holds_as_printed`."""
        return self.holds_corrected

    def bound(self, name: str) -> RateCertificate:
        """:attr:`paper` or :attr:`composite` by name."""
        if name == "paper":
            return self.paper
        if name == "composite":
            return self.composite
        raise KeyError(name)

    def to_markdown(self) -> str:
        """The Rust report as Markdown."""
        return self.markdown

    def to_json(self, indent: int | None = None) -> str:
        """:meth:`to_dict` as strict JSON text."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False, ensure_ascii=False)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Certificate:
        """From :meth:`to_dict`'s dict or the native one (``report`` as JSON text)."""
        report = d["report"]
        return super().from_dict(
            {**d, "report": json.loads(report) if isinstance(report, str) else report}
        )

    @classmethod
    def from_json(cls, text: str) -> Certificate:
        """From :meth:`to_json`'s text."""
        return cls.from_dict(json.loads(text))

    def summary(self) -> str:
        """One line: whether it holds under both bounds, with the margins."""

        def word(ok: bool) -> str:
            return "holds" if ok else "does not hold"

        return (
            f"Theorem 1 certificate ({self.steps} steps, {self.outcome}): corrected (composite) "
            f"bound {word(self.holds_corrected)} (margin {self.composite.margin:.3f} s⁻¹); "
            f"as printed {word(self.holds_as_printed)} (margin {self.paper.margin:.3f} s⁻¹)"
        )


# ---------------------------------------------------------------------------------------------
# options and entry points


@dataclass(frozen=True)
class CertificateOptions:
    """Sampling and search settings (Rust ``CertificateOptions``); None: Rust's default."""

    #: Points per impact on the nominal → actual segment for the reset-map Jacobians (≥ 1).
    segment_points: int | None = None
    #: k_m, k_M: every ``stride``-th recorded row (≥ 1), ``perturbations`` envelope corners.
    stride: int | None = None
    perturbations: int | None = None
    #: Envelope = factor × max |e_i| of the run.
    envelope_factor: float | None = None
    #: Seed of the corner signs.
    seed: int | None = None
    #: The Q_z / σ search grids: σ, Q's ratio r, coupling c ∈ (−1, 1), scale s.
    sigma: tuple[float, ...] | None = None
    ratio: tuple[float, ...] | None = None
    coupling: tuple[float, ...] | None = None
    scale: tuple[float, ...] | None = None
    #: Pattern-search iterations after the grid.
    refine_iterations: int | None = None

    @classmethod
    def coarse(cls) -> CertificateOptions:
        """The coarser search of the example's gain scan: 10 σ values in [1e-3, 1] (log),
        6 refinement iterations."""
        sigma = tuple(float(x) for x in np.logspace(-3.0, 0.0, 10))
        return cls(sigma=sigma, refine_iterations=6)

    def to_dict(self) -> dict[str, Any]:
        """The native options dict (set fields only)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if v is not None:
                out[f.name] = [float(x) for x in v] if isinstance(v, tuple) else v
        return out


def _resolve(setup: SimulationSetup | None, steps: int | None) -> SimulationSetup:
    s = paper_setup("arc") if setup is None else setup
    return s if steps is None else s.with_steps(steps)


def certify(
    setup: SimulationSetup | None = None,
    *,
    steps: int | None = None,
    options: CertificateOptions | None = None,
) -> Certificate:
    """Simulates ``setup`` (GIL released) and computes its Theorem 1 certificate in Rust.

    :param setup: the experiment (None: :func:`~arcbiped.config.paper_setup` ``("arc")``);
        the controller case must be ``"arc"`` with A_c, B_c, C_c, D_c, K_ξ scalar multiples
        of I.
    :param steps: overrides ``setup.simulation.steps``.
    :param options: sampling and search settings (None: Rust's defaults).
    :raises InvalidParameterError: invalid setup or options, another controller case,
        non-uniform gains.
    :raises ShapeError: a list or matrix of the wrong length.
    :raises SimulationError: the run completed no step (nothing to certify).
    """
    s = _resolve(setup, steps)
    opts = None if options is None else options.to_dict()
    return Certificate.from_dict(_native.certify(s.to_dict(), opts))


def gains_with(setup: SimulationSetup, omega: float, k_xi: float) -> SimulationSetup:
    """``setup`` with the paper's compensator structure at frequency ω (A_c = 0, B_c = ω² I,
    C_c = I, D_c = 2ω I: double pole at −ω) and K_ξ = k_ξ I (Rust ``gains_with``)."""
    tree = setup.to_dict()
    tree["controller"]["gains"].update(
        a_c=0.0, b_c=float(omega) ** 2, c_c=1.0, d_c=2.0 * float(omega), k_xi=float(k_xi)
    )
    return SimulationSetup.from_dict(tree, validate=False)


@dataclass(frozen=True)
class GainPoint(_Record):
    """One (ω_c, k_ξ) of a scan: best (C6) margins (s⁻¹), their σ and δ_max."""

    omega: float
    k_xi: float
    paper_margin: float
    paper_sigma: float
    paper_delta: float
    composite_margin: float
    composite_sigma: float
    composite_delta: float

    @property
    def passes(self) -> bool:
        """Positive (C6) margin under both bounds (on the scanned run's impacts)."""
        return self.paper_margin > 0.0 and self.composite_margin > 0.0


@dataclass(frozen=True)
class GainScan:
    """A gain scan on one run's impacts and walking region."""

    #: How the scanned run ended, and its completed steps.
    outcome: str
    steps: int
    #: ω_c-major.
    points: tuple[GainPoint, ...]
    #: The Rust Markdown table.
    markdown: str = dataclasses.field(repr=False)

    def best(self) -> GainPoint:
        """The point with the largest composite (corrected) margin."""
        return max(self.points, key=lambda p: p.composite_margin)

    def point(self, omega: float, k_xi: float) -> GainPoint | None:
        """The scanned point (ω_c, k_ξ), if scanned."""
        for p in self.points:
            if p.omega == omega and p.k_xi == k_xi:
                return p
        return None

    def to_markdown(self) -> str:
        """The Markdown table."""
        return self.markdown

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "outcome": self.outcome,
            "steps": self.steps,
            "points": [p.to_dict() for p in self.points],
        }


def scan_gains(
    setup: SimulationSetup | None = None,
    *,
    steps: int | None = None,
    omegas: Sequence[float] = SCAN_OMEGAS,
    k_xis: Sequence[float] = SCAN_K_XIS,
    options: CertificateOptions | None = None,
) -> GainScan:
    """Simulates ``setup`` once and scans ω_c × k_ξ (:func:`gains_with`) on its impacts and
    walking region: the best (C6) margins under both bounds. A passing point must be
    re-certified on its own run (:func:`certify` of ``gains_with(setup, ω, k)``).

    :param options: None: :meth:`CertificateOptions.coarse` (the example's scan search).
    """
    s = _resolve(setup, steps)
    opts = (CertificateOptions.coarse() if options is None else options).to_dict()
    d = _native.scan_gains(s.to_dict(), [float(w) for w in omegas], [float(k) for k in k_xis], opts)
    points = tuple(GainPoint.from_dict(p) for p in d["points"])
    return GainScan(
        outcome=str(d["outcome"]), steps=int(d["steps"]), points=points, markdown=d["markdown"]
    )
