"""What the generated certificate records (``arcbiped/certificate_types.py``) do beyond holding
their fields: reading the native / JSON dict by field types (:class:`Record`), the V_t trace the
bindings add as numpy arrays (:class:`LyapunovTrace`), and each record's derived properties (the
``<Record>Methods`` classes, which the generator uses as the base of the record of that name
instead of :class:`Record`).

Non-finite numbers: a field typed ``float | None`` (the schema's ``number | null``: the ultimate
bound when (C6) fails, ω_c of a compensator that is not a double pole, …) reads a non-finite or
missing value as None; a plain ``float`` reads JSON null as NaN. :meth:`Record.to_dict` writes
every non-finite float as None, so the JSON is strict and reads back equal.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from arcbiped.certificate_types import (
        ContinuousCheck,
        MassBounds,
        RateCertificate,
        Step45,
        TheoremBounds,
    )

FloatArray = NDArray[np.float64]


def _f(x: Any) -> float:
    """A float field: None (JSON null) reads as NaN."""
    return math.nan if x is None else float(x)


def _opt(x: Any) -> float | None:
    """An optional float: None or a non-finite number is None."""
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def _jsonable(value: Any) -> Any:
    """Field values → JSON-ready values (records → dicts, tuples → lists, non-finite floats →
    None)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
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
    ``float | None`` (None or non-finite: None), ``int | None``, ``int``, ``bool``, ``str``, a
    string literal, tuples (fixed or ``tuple[T, ...]``), a record (its ``from_dict``), a
    mapping (a dict; JSON text is parsed)."""
    if tp is float:
        return _f(x)
    if tp in (int, bool, str):
        return tp(x)
    if isinstance(tp, types.UnionType):
        inner = next(a for a in typing.get_args(tp) if a is not type(None))
        return _opt(x) if inner is float else (None if x is None else _read(inner, x))
    origin = typing.get_origin(tp)
    if origin is typing.Literal:
        return str(x)
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_read(args[0], v) for v in x)
        return tuple(_read(a, v) for a, v in zip(args, x, strict=True))
    if hasattr(tp, "from_dict"):
        return tp.from_dict(x)
    return dict(json.loads(x) if isinstance(x, str) else x)


def _value(d: Mapping[str, Any], key: str, tp: Any) -> Any:
    """``d[key]``; an optional field (``T | None``) may be missing (None)."""
    return d.get(key) if isinstance(tp, types.UnionType) else d[key]


_R = TypeVar("_R", bound="Record")


class Record:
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


@dataclass(frozen=True, eq=False)
class LyapunovTrace:
    """V_t = V_z + V_ξ along the run under one bound's Lyapunov function (its σ, P_z′), and
    the sequences the (45) check used; the bindings add it to each bound as numpy arrays.
    Equality compares the arrays exactly."""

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


class TheoremBoundsMethods(Record):
    """Derived from a :class:`~arcbiped.certificate_types.TheoremBounds`."""

    if TYPE_CHECKING:
        c5: bool
        c6: bool

    @property
    def holds(self) -> bool:
        """(C5) and (C6)."""
        return self.c5 and self.c6


class RateCertificateMethods(Record):
    """Derived from a :class:`~arcbiped.certificate_types.RateCertificate`."""

    if TYPE_CHECKING:
        bounds: TheoremBounds
        steps_45: tuple[Step45, ...]
        trace: LyapunovTrace
        continuous: ContinuousCheck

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


class CertificateMethods(Record):
    """Derived from a :class:`~arcbiped.certificate_types.Certificate`: the paper-coordinate
    constants by name, whether Theorem 1 holds under each bound, the report as Markdown or
    JSON."""

    if TYPE_CHECKING:
        steps: int
        outcome: str
        paper_coordinates: TheoremBounds
        mass: MassBounds
        paper: RateCertificate
        composite: RateCertificate
        markdown: str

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
    def from_json(cls: type[_R], text: str) -> _R:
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


class GainPointMethods(Record):
    """Derived from a :class:`~arcbiped.certificate_types.GainPoint`."""

    if TYPE_CHECKING:
        paper_margin: float
        composite_margin: float

    @property
    def passes(self) -> bool:
        """Positive (C6) margin under both bounds (on the scanned run's impacts)."""
        return self.paper_margin > 0.0 and self.composite_margin > 0.0
