"""``arcbiped certify``: the Theorem 1 certificate of a setup, its V_t figure and (optionally)
a gain scan with the re-certification of a passing nearby gain set (docs/theorem1.md).

Files written into the output folder, each atomically (temporary file + rename):
``certificate.md`` (the Rust report), ``certificate.json`` (:meth:`Certificate.to_json`),
``lyapunov.png``/``.pdf``, ``metrics.json``/``metrics.md`` (the headline numbers per bound)
and ``config.toml``; with the scan also ``gain_scan.md``,
``gain_scan.json`` and, for a passing candidate, the same four files in ``recertified/``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from arcbiped._native import SimulationError
from arcbiped.certificate import (
    NEARBY_GAINS,
    Certificate,
    CertificateOptions,
    GainPoint,
    GainScan,
    RateCertificate,
    certify,
    gains_with,
    scan_gains,
)
from arcbiped.config import SimulationSetup, paper_setup, write_atomic
from arcbiped.plotting.lyapunov import LyapunovPanel, plot_lyapunov
from arcbiped.plotting.save import save_figure

__all__ = ["CertifyRun", "lyapunov_figure", "run_certify", "write_certificate"]

_LABELS = {
    "paper": r"paper's bound as printed ($k_{t3} = \min(k_3, \lambda_\xi)$)",
    "composite": "corrected composite bound",
}

_PLAIN_LABELS = {"paper": "paper's bound as printed", "composite": "corrected composite bound"}


def _word(ok: bool) -> str:
    return "holds" if ok else "does not hold"


def lyapunov_figure(cert: Certificate, title: str | None = None) -> Figure:
    """V_t over time under both bounds' Lyapunov functions, with the impacts, V_t(T_k⁺) and
    the (45) bounds (:func:`~arcbiped.plotting.lyapunov.plot_lyapunov`)."""
    panels = []
    for rc in (cert.paper, cert.composite):
        tr = rc.trace
        bound_t, bound_v = rc.bound_45
        panels.append(
            LyapunovPanel(
                label=f"{_LABELS.get(rc.name, rc.name)} — {_word(rc.holds)}\n"
                rf"$\sigma$ = {rc.sigma:.3g}, "
                rf"$k_{{t3}}$ = {rc.bounds.kt3:.3g} s$^{{-1}}$, "
                rf"$\delta_{{\max}}$ = {rc.bounds.delta_max:.3g}, "
                rf"(C6) margin {rc.margin:.3g} s$^{{-1}}$, "
                f"(45) violations {rc.violations_45}/{len(rc.steps_45)}",
                t=tr.t,
                v=tr.v,
                v_z=tr.v_z,
                v_xi=tr.v_xi,
                post_t=tr.post_impact_t,
                post_v=tr.post_impact_v,
                bound_t=bound_t,
                bound_v=bound_v,
                pre_bound_v=[s.v_pre_bound for s in rc.steps_45],
            )
        )
    if title is None:
        omega = "—" if cert.omega_c is None else f"{cert.omega_c:g}"
        title = (
            rf"Theorem 1: $V_t$ along the run ($\omega_c$ = {omega}, $k_\xi$ = {cert.k_xi:g}; "
            f"{cert.steps} steps, {cert.outcome.replace('_', ' ')})"
        )
    return plot_lyapunov(panels, cert.paper.trace.pre_impact_t, title)


def certificate_metrics(cert: Certificate) -> dict[str, Any]:
    """The certificate's headline numbers as ``metrics.json`` (docs/metrics.md, "The
    certificate"): the run, then per bound whether Theorem 1 holds and by what margin."""

    def bound(rc: RateCertificate) -> dict[str, Any]:
        return {
            "holds": rc.holds,
            "c5": rc.c5,
            "c6": rc.c6,
            "c6_margin": rc.margin,
            "sigma": rc.sigma,
            "kt3": rc.bounds.kt3,
            "delta_max": rc.bounds.delta_max,
            "violations_45": rc.violations_45,
            "steps_45": len(rc.steps_45),
        }

    return {
        "experiment": "certify",
        "outcome": cert.outcome,
        "steps_completed": cert.steps,
        "integrator": cert.integrator,
        "omega_c": cert.omega_c,
        "k_xi": cert.k_xi,
        "holds": cert.holds,
        "holds_as_printed": cert.holds_as_printed,
        "bounds": {"paper": bound(cert.paper), "composite": bound(cert.composite)},
    }


def certificate_metrics_markdown(metrics: Mapping[str, Any]) -> str:
    """``metrics.md``: one row per bound."""
    lines = [
        f"# Theorem 1 certificate — {metrics['steps_completed']} steps, {metrics['outcome']}\n",
        "| bound | holds | (C5) | (C6) | (C6) margin (s⁻¹) | σ | k_t3 (s⁻¹) | δ_max "
        "| (45) violations |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, b in metrics["bounds"].items():
        lines.append(
            f"| {_PLAIN_LABELS.get(name, name)} | {b['holds']} | {b['c5']} | {b['c6']} "
            f"| {b['c6_margin']:.3g} | {b['sigma']:.3g} | {b['kt3']:.3g} "
            f"| {b['delta_max']:.3g} | {b['violations_45']}/{b['steps_45']} |"
        )
    return "\n".join(lines) + "\n"


def write_certificate(
    out: str | os.PathLike[str], cert: Certificate, setup: SimulationSetup
) -> list[Path]:
    """Writes ``certificate.md``, ``certificate.json``, ``lyapunov.png``/``.pdf``,
    ``metrics.json``, ``metrics.md`` and ``config.toml`` into ``out`` (each atomically).
    :returns: the written paths."""
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    md = out_dir / "certificate.md"
    footer = (
        f"\n---\n{cert.summary()}.\n\n`holds` (Python) = (C5) ∧ (C6) under the corrected "
        "composite bound; the paper's printed bound is not established (docs/theorem1.md).\n"
    )
    write_atomic(md, (cert.to_markdown() + footer).encode())
    paths.append(md)
    js = out_dir / "certificate.json"
    write_atomic(js, (cert.to_json() + "\n").encode())
    paths.append(js)
    paths += save_figure(lyapunov_figure(cert), out_dir / "lyapunov")
    metrics = certificate_metrics(cert)
    write_atomic(out_dir / "metrics.json", (json.dumps(metrics, indent=2) + "\n").encode())
    write_atomic(out_dir / "metrics.md", certificate_metrics_markdown(metrics).encode())
    paths += [out_dir / "metrics.json", out_dir / "metrics.md"]
    cfg = out_dir / "config.toml"
    setup.to_toml(cfg)
    paths.append(cfg)
    return paths


@dataclass(frozen=True)
class CertifyRun:
    """What :func:`run_certify` computed and wrote."""

    #: The setup's certificate.
    certificate: Certificate
    #: The gain scan (None without ``scan``).
    scan: GainScan | None
    #: The candidate re-certified on its own run (ω_c, k_ξ), and its certificate.
    candidate: GainPoint | None
    recertified: Certificate | None
    #: Every written file.
    paths: list[Path]


def _candidate(scan: GainScan) -> GainPoint | None:
    """The example's nearby gain set if it passes the scan, else the best passing point."""
    nearby = scan.point(*NEARBY_GAINS)
    if nearby is not None and nearby.passes:
        return nearby
    best = scan.best()
    return best if best.passes else None


def run_certify(
    out: str | os.PathLike[str],
    setup: SimulationSetup | None = None,
    *,
    steps: int | None = None,
    scan: bool = False,
    options: CertificateOptions | None = None,
    quiet: bool = False,
) -> CertifyRun:
    """Certifies ``setup`` (None: the paper's ARC setup) and writes the files into ``out``;
    with ``scan`` also the gain scan and, if a candidate passes it, its re-certification
    (``out/recertified/``).

    :raises ArcError: as :func:`~arcbiped.certificate.certify` for the setup itself.
    """
    s = paper_setup("arc") if setup is None else setup
    if steps is not None:
        s = s.with_steps(steps)
    s.normalized()
    out_dir = Path(out)
    if not quiet:
        print(f"certifying: {s.controller.case}, {s.simulation.steps} steps", flush=True)
    cert = certify(s, options=options)
    paths = write_certificate(out_dir, cert, s)
    if not quiet:
        print(cert.summary())
    gain_scan: GainScan | None = None
    candidate: GainPoint | None = None
    recert: Certificate | None = None
    if scan:
        gain_scan = scan_gains(s)
        candidate = _candidate(gain_scan)
        lines = [
            "## Gain scan on this run's impacts\n",
            "Compensator double pole at −ω_c (A_c = 0, B_c = ω_c² I, C_c = I, D_c = 2ω_c I), "
            "K_ξ = k_ξ I; best (C6) margins (s⁻¹) over Q_z, σ, evaluated on the impacts and "
            f"walking region of the setup's run ({gain_scan.steps} steps, "
            f"{gain_scan.outcome}). A passing point must be re-certified on its own run.\n",
            gain_scan.to_markdown(),
        ]
        if candidate is None:
            best = gain_scan.best()
            lines.append(
                f"\nNo scanned gain set passes under both bounds (best composite margin "
                f"{best.composite_margin:.3f} s⁻¹ at ω_c = {best.omega:g}, k_ξ = {best.k_xi:g}).\n"
            )
        else:
            s2 = gains_with(s, candidate.omega, candidate.k_xi)
            head = (
                f"\n## Re-certification of ω_c = {candidate.omega:g}, k_ξ = {candidate.k_xi:g} "
                f"on its own run\n\n"
            )
            if not quiet:
                print(
                    f"re-certifying ω_c = {candidate.omega:g}, k_ξ = {candidate.k_xi:g} on its "
                    "own run",
                    flush=True,
                )
            try:
                recert = certify(s2, options=options)
            except SimulationError as err:
                lines.append(head + f"Its run cannot be certified: {err}\n")
            else:
                paths += write_certificate(out_dir / "recertified", recert, s2)
                lines.append(
                    head + f"{recert.summary()}. Files in `recertified/`.\n\n{recert.to_markdown()}"
                )
                if not quiet:
                    print(
                        f"re-certified ω_c = {candidate.omega:g}, k_ξ = {candidate.k_xi:g}: "
                        + recert.summary()
                    )
        md = out_dir / "gain_scan.md"
        write_atomic(md, "\n".join(lines).encode())
        js = out_dir / "gain_scan.json"
        payload = {
            **gain_scan.to_dict(),
            "candidate": None if candidate is None else [candidate.omega, candidate.k_xi],
            "recertified_holds": None if recert is None else recert.holds,
            "recertified_holds_as_printed": None if recert is None else recert.holds_as_printed,
        }
        write_atomic(js, (json.dumps(payload, indent=1, allow_nan=False) + "\n").encode())
        paths += [md, js]
    if not quiet:
        print(f"results in {out_dir}/: " + ", ".join(str(p.relative_to(out_dir)) for p in paths))
    return CertifyRun(
        certificate=cert, scan=gain_scan, candidate=candidate, recertified=recert, paths=paths
    )
