"""Theorem 1 (paper Section IV) checked numerically on a simulated setup: :func:`certify`
returns a typed, frozen :class:`Certificate`; :func:`scan_gains` scans the compensator
frequency ω_c × K_ξ = k_ξ I.

The computation is Rust's ``biped_dyn::certificate`` (derivation, sampling choices and what the
certificate does and does not prove: ``docs/theorem1.md``). Two continuous-phase bounds are
evaluated side by side: the paper's as printed (``paper``: k_t3 = min(k3, λ_ξ), which drops the
coupling term 2zᵀP_zB_zξ, docs/model.md §6.3 erratum 8) and the corrected composite bound
(``composite``). Only the composite one is a valid argument, so :attr:`Certificate.holds` is
(C5) ∧ (C6) under it; :attr:`Certificate.holds_as_printed` is the paper's.

The report's records (:class:`Certificate`, :class:`RateCertificate`, :class:`TheoremBounds`,
…) are generated from the Rust report types (``arcbiped/certificate_types.py``, by
``python -m arcbiped._codegen``); their derived properties are in
``arcbiped/_certificate_records.py``. A quantity that is undefined or infinite is None where the
type says ``float | None`` (the ultimate bound when (C6) fails, λmin(W) for the paper's bound,
ω_c of a compensator that is not a double pole, …); :meth:`Certificate.to_json` writes None as
null, so the JSON is strict and :meth:`Certificate.from_json` gives back an equal certificate.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from arcbiped import _native
from arcbiped._certificate_records import LyapunovTrace
from arcbiped._native import InvalidParameterError
from arcbiped.certificate_types import (
    Certificate,
    ContinuousCheck,
    GainPoint,
    MassBounds,
    RateCertificate,
    Spread,
    Step45,
    TheoremBounds,
)
from arcbiped.config import SimulationSetup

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

#: The ω_c and k_ξ grids of ``cargo run --example certificate`` (docs/theorem1.md).
SCAN_OMEGAS: tuple[float, ...] = (10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0)
SCAN_K_XIS: tuple[float, ...] = (40.0, 160.0, 640.0)
#: The nearby gain set of docs/theorem1.md that certifies (ω_c, k_ξ).
NEARBY_GAINS: tuple[float, float] = (120.0, 160.0)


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
    from arcbiped.simulation import as_setup

    s = as_setup(setup)
    return s if steps is None else s.with_steps(steps)


def _grid(name: str, values: Sequence[float]) -> list[float]:
    """A scan axis as floats; :raises InvalidParameterError: an entry that is not a number."""
    try:
        return [float(v) for v in values]
    except (TypeError, ValueError):
        raise InvalidParameterError(
            f"{name}: expected a list of numbers, got {list(values)!r}"
        ) from None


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
    d = _native.scan_gains(s.to_dict(), _grid("omegas", omegas), _grid("k_xis", k_xis), opts)
    points = tuple(GainPoint.from_dict(p) for p in d["points"])
    return GainScan(
        outcome=str(d["outcome"]), steps=int(d["steps"]), points=points, markdown=d["markdown"]
    )
