"""``arcbiped.certify`` on the paper's setup against docs/theorem1.md, the typed certificate, its
JSON round trip, the gain scan and the errors."""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np
import pytest

import arcbiped
from arcbiped import (
    ArcError,
    Certificate,
    CertificateOptions,
    InvalidParameterError,
    ShapeError,
    SimulationError,
    _native,
    certify,
    scan_gains,
)
from arcbiped.certificate import gains_with
from arcbiped.config import FailureLimits, InitialCondition, RunBudget, SimulationSetup


@pytest.fixture(scope="module")
def cert() -> Certificate:
    """The paper's ARC setup, 3 steps (≈ 1 s in release)."""
    return certify()


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def test_paper_setup_c5_holds_c6_fails_under_both_bounds(cert: Certificate) -> None:
    assert cert.outcome == "completed"
    assert cert.steps == 3
    assert cert.c5
    assert cert.paper.c5
    assert cert.composite.c5
    assert not cert.paper.c6
    assert not cert.composite.c6
    assert not cert.paper_coordinates.c6
    assert not cert.holds
    assert not cert.holds_as_printed
    assert not cert.holds_corrected
    # δ_max ≫ 1, so there is no ultimate bound
    for rc in (cert.paper, cert.composite):
        assert rc.bounds.delta_max > 1.0
        assert rc.bounds.ultimate_bound is None
        assert rc.margin < 0.0


def test_numbers_agree_with_theorem1_md(cert: Certificate) -> None:
    # paper coordinates, Q = I (docs/model.md §6.2)
    assert rel(cert.k1, 0.02524) < 1e-3
    assert rel(cert.k2, 2.625) < 1e-3
    assert rel(cert.k3, 0.3810) < 1e-3
    # sampled mass bounds, within a few %
    assert rel(cert.k_m, 2.266e-3) < 0.03
    assert rel(cert.k_M, 4.257) < 0.03
    assert rel(cert.lambda_xi, 18.79) < 0.03
    assert cert.omega_c == 10.0
    assert cert.k_xi == 40.0
    assert cert.eps_max == 45.0
    assert rel(cert.beta_m, 18.76) < 1e-3
    assert len(cert.durations) == 3
    assert rel(cert.dt_min, 0.3140) < 1e-3
    assert rel(cert.dt_max, 0.4304) < 1e-3
    pc = cert.paper_coordinates
    assert rel(pc.c6_margin, -64.5) < 0.02
    assert pc.required_dt_min is not None
    assert rel(pc.required_dt_min, 53.0) < 0.03
    # best searched points
    p, c = cert.paper, cert.composite
    assert rel(p.margin, -41.4) < 0.02
    assert rel(c.margin, -41.6) < 0.02
    assert rel(p.bounds.kt3, 3.447) < 0.02
    assert rel(c.bounds.kt3, 4.027) < 0.02
    assert c.lambda_w is not None
    assert rel(c.lambda_w, 8.59) < 0.02
    assert p.lambda_w is None
    assert p.bounds.required_dt_min is not None
    assert rel(p.bounds.required_dt_min, 4.08) < 0.03
    assert rel(p.l_t.max, 5.20) < 0.03
    assert rel(p.k_t.max, 2.45) < 0.03
    assert rel(p.l_x.max, 5.75) < 0.03
    assert p.l_t.min <= p.l_t.median <= p.l_t.max
    assert p.l_t.n == cert.jump_samples == 9
    assert cert.nominal_residual_max < 1e-12


def test_step_45_and_trace(cert: Certificate) -> None:
    for rc in (cert.paper, cert.composite):
        assert len(rc.steps_45) == 3
        assert rc.violations_45 == 0
        assert all(s.holds and s.v_next <= s.rhs for s in rc.steps_45)
        assert rc.continuous.violations == 0
        assert rc.continuous_no_eps.violations > 0  # the decrease relies on the ε term
        tr = rc.trace
        n = len(tr.t)
        assert n > 1000
        assert tr.v.shape == tr.v_z.shape == tr.v_xi.shape == tr.step.shape == (n,)
        np.testing.assert_allclose(tr.v, tr.v_z + tr.v_xi, rtol=1e-12)
        assert len(tr.post_impact_t) == len(tr.post_impact_v) == 4
        assert len(tr.pre_impact_t) == 3
        np.testing.assert_array_equal(tr.post_impact_t[1:], tr.pre_impact_t)
        # the (45) check used exactly these post-impact values
        np.testing.assert_array_equal([s.v_k for s in rc.steps_45], tr.post_impact_v[:-1])
        np.testing.assert_array_equal([s.v_next for s in rc.steps_45], tr.post_impact_v[1:])
        t_b, v_b = rc.bound_45
        np.testing.assert_array_equal(t_b, tr.pre_impact_t)
        assert np.all(v_b >= tr.post_impact_v[1:])
        assert rc.final_post_impact_mismatch is not None
        assert rc.final_post_impact_mismatch < 1e-9
    # V_t(T_k⁺) under the paper bound's Lyapunov function (docs/theorem1.md)
    np.testing.assert_allclose(
        cert.paper.trace.post_impact_v, [7.19e-3, 3.99e-4, 1.08e-5, 1.15e-5], rtol=0.02
    )


def test_report_and_markdown_carry_the_same_numbers(cert: Certificate) -> None:
    r: dict[str, Any] = dict(cert.report)
    assert r["k_m"] == cert.k_m
    assert r["k_M"] == cert.k_M
    assert r["holds_as_printed"] is cert.holds_as_printed
    assert r["holds_corrected"] is cert.holds_corrected
    assert r["paper"]["bounds"]["c6_margin"] == cert.paper.margin
    assert r["composite"]["violations_45"] == cert.composite.violations_45
    assert r["paper_coordinates"] == {"k1": cert.k1, "k2": cert.k2, "k3": cert.k3}
    md = cert.to_markdown()
    assert md.startswith("## Theorem 1 certificate")
    assert "does not hold" in md
    assert "(45), step by step (0 violations of 3)" in md


def test_json_round_trip(cert: Certificate) -> None:
    text = cert.to_json()

    def no_constants(name: str) -> Any:
        raise AssertionError(f"non-strict JSON constant {name}")

    d = json.loads(text, parse_constant=no_constants)
    assert d["paper"]["bounds"]["ultimate_bound"] is None
    assert d["paper"]["lambda_w"] is None
    assert d["report"]["k_M"] == cert.k_M
    back = Certificate.from_json(text)
    assert back == cert
    assert back.to_dict() == cert.to_dict()
    assert back.paper.trace == cert.paper.trace
    assert back.paper.trace != cert.composite.trace
    with pytest.raises(dataclasses.FrozenInstanceError):
        cert.c5 = False  # type: ignore[misc]


def test_public_surface() -> None:
    for name in ("certify", "scan_gains", "Certificate", "CertificateOptions", "GainScan"):
        assert name in arcbiped.__all__
        assert hasattr(arcbiped, name)


def test_options_reach_the_core() -> None:
    opts = CertificateOptions(
        segment_points=1, stride=50, perturbations=0, sigma=(0.04, 1.0), refine_iterations=0
    )
    c = certify(steps=1, options=opts)
    assert c.steps == 1
    assert c.jump_samples == 1
    assert c.mass.stride == 50
    assert c.mass.perturbations == 0
    assert [s for s, _ in c.paper.sigma_profile] == [0.04, 1.0]
    assert c.mass.reference_points * 1 == c.mass.evaluations


def test_gain_scan_finds_the_nearby_gains() -> None:
    scan = scan_gains(steps=2, omegas=(10.0, 120.0), k_xis=(160.0,))
    assert scan.outcome == "completed"
    assert scan.steps == 2
    assert [(p.omega, p.k_xi) for p in scan.points] == [(10.0, 160.0), (120.0, 160.0)]
    low, high = scan.points
    assert not low.passes
    assert low.paper_margin < -30.0
    assert high.passes
    assert high.paper_margin > 10.0
    assert high.composite_margin > 10.0
    assert scan.best() == high
    assert scan.point(120.0, 160.0) == high
    assert "| 120 | 160 |" in scan.to_markdown()


def test_nearby_gains_certify_on_their_own_run() -> None:
    # small initial error: the paper's 0.2 rad start at ω_c = 120 is a stiff transient (~30 s)
    base = arcbiped.paper_setup("arc")
    sim = dataclasses.replace(base.simulation, initial=InitialCondition(0.15, 0.02, 0.03))
    c = certify(gains_with(base.replace(simulation=sim), 120.0, 160.0), steps=2)
    assert c.omega_c == 120.0
    assert c.k_xi == 160.0
    assert c.holds
    assert c.holds_as_printed
    assert c.composite.bounds.ultimate_bound is not None
    assert math.isfinite(c.composite.bounds.ultimate_bound)
    assert c.composite.violations_45 == 0


def _with_gains(**changes: Any) -> SimulationSetup:
    base = arcbiped.paper_setup("arc")
    gains = dataclasses.replace(base.controller.gains, **changes)
    return base.replace(controller=dataclasses.replace(base.controller, gains=gains))


def test_invalid_setups_raise_the_right_errors() -> None:
    with pytest.raises(InvalidParameterError, match=r"controller\.gains\.phi"):
        certify(_with_gains(phi=-1.0))
    with pytest.raises(ShapeError):
        certify(_with_gains(k_xi=((1.0, 0.0), (0.0, 1.0))))
    diag = tuple(tuple(40.0 + i if i == j else 0.0 for j in range(9)) for i in range(9))
    with pytest.raises(InvalidParameterError, match="multiple of I"):
        certify(_with_gains(k_xi=diag))
    with pytest.raises(InvalidParameterError, match="ARC law"):
        certify(arcbiped.paper_setup("rc"))
    with pytest.raises(InvalidParameterError, match=r"options\.sigma"):
        certify(options=CertificateOptions(sigma=(-1.0,)))
    with pytest.raises(InvalidParameterError, match=r"options\.segment_points"):
        certify(options=CertificateOptions(segment_points=0))
    with pytest.raises(InvalidParameterError, match="omegas"):
        scan_gains(omegas=())
    with pytest.raises(InvalidParameterError, match=r"k_xis\[1\]"):
        scan_gains(k_xis=(40.0, 0.0))
    with pytest.raises(InvalidParameterError, match=r"options\.coupling\[0\]"):
        certify(options=CertificateOptions(coupling=(1.0,)))
    with pytest.raises(InvalidParameterError, match="sigmas"):
        _native.certify(arcbiped.paper_setup("arc").to_dict(), {"sigmas": [1.0]})


def test_a_run_without_an_impact_is_a_simulation_error() -> None:
    base = arcbiped.paper_setup("arc")
    # 1.5 rad on every joint starts the hip near the ground: with the fall guard off (it could
    # never fire there) and a small budget the run ends inside its first step
    sim = dataclasses.replace(
        base.simulation,
        initial=InitialCondition(0.15, 1.5, 0.3),
        limits=FailureLimits(min_hip_height=-1.0),
        budget=RunBudget(rhs_evals_per_step=50_000),
    )
    with pytest.raises(SimulationError, match="completed no step") as info:
        certify(base.replace(simulation=sim))
    assert isinstance(info.value, ArcError)
