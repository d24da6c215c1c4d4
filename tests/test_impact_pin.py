"""The impact map against Pinocchio's ``impulseDynamics`` on the URDF with a translating root
(q_e = [p_a; q], v_e = [0; q̇]), at seeded walking-like pre-impact states of both sides."""

from __future__ import annotations

import numpy as np
import pytest

import arcbiped
from conftest import PIN_RTOL, assert_close
from pin_oracle import PinOracle


def pre_impact_states(stance: str, rng: np.random.Generator, n: int = 6) -> list[tuple]:
    """Planned pre-impact states of a step of ``stance`` plus small seeded perturbations,
    kept when the swing foot is near the ground (|z| < 2 cm) and descending."""
    gait = arcbiped.Gait()
    if gait.stance != stance:
        gait.on_impact(gait.period, arcbiped.paper_setup().controller.gains.beta_hat0)
    t_end = gait.planned_step_start + gait.period
    q0, qd0, _ = gait.sample(t_end)
    biped = arcbiped.Biped(stance=stance)
    states = []
    while len(states) < n:
        q = q0 + rng.normal(scale=0.01, size=9)
        qd = qd0 + rng.normal(scale=0.1, size=9)
        z = biped.swing_foot_position(q)[2]
        vz = biped.swing_foot_velocity(q, qd)[2]
        if abs(z) < 0.02 and vz < 0:
            states.append((q, qd))
    return states


@pytest.mark.parametrize("stance", ["left", "right"])
@pytest.mark.parametrize("masses", [None, (2.7, 2.1, 10.8)])
def test_impact_matches_pinocchio(
    stance: str, masses: tuple[float, ...] | None, rng: np.random.Generator
) -> None:
    biped = arcbiped.Biped(masses, stance=stance)
    oracle = PinOracle(biped.to_urdf(), root="translation")
    assert oracle.nv == 12
    worst = 0.0
    for q, qd in pre_impact_states(stance, rng):
        d = biped.impact_details(q, qd)
        q_e = np.concatenate([np.zeros(3), q])
        v_e = np.concatenate([np.zeros(3), qd])
        v_plus, impulse = oracle.impulse(q_e, v_e, "swing_foot")
        assert_close(d["qd_extended_plus"], v_plus, "extended post-impact velocity")
        assert_close(d["impulse"], impulse, "impulse")
        scale = max(1.0, float(np.abs(v_plus).max()), float(np.abs(impulse).max()))
        worst = max(
            worst,
            float(np.abs(d["qd_extended_plus"] - v_plus).max()) / scale,
            float(np.abs(d["impulse"] - impulse).max()) / scale,
        )
        # plastic: the landing foot is at rest after the impact
        foot_v = oracle.point_jacobian(q_e, "swing_foot") @ d["qd_extended_plus"]
        assert_close(foot_v, np.zeros(3), "landing foot velocity after the impact")
        assert d["normal_impulse"] == d["impulse"][2] > 0
        assert d["kinetic_energy_after"] <= d["kinetic_energy_before"]
        assert np.allclose(d["swing_foot_velocity_before"], biped.swing_foot_velocity(q, qd))
        assert np.array_equal(d["old_stance_foot_velocity"], d["qd_extended_plus"][:3])
    assert worst <= PIN_RTOL
    print(f"{stance} masses={masses}: max relative error vs pinocchio {worst:.2e}")


@pytest.mark.parametrize("stance", ["left", "right"])
def test_impact_map_returns_the_other_sides_state(stance: str, rng: np.random.Generator) -> None:
    biped = arcbiped.Biped(stance=stance)
    other = "right" if stance == "left" else "left"
    after = arcbiped.Biped(stance=other)
    for q, qd in pre_impact_states(stance, rng, n=3):
        q_plus, qd_plus, impulse = biped.impact_map(q, qd)
        d = biped.impact_details(q, qd)
        assert d["stance_plus"] == other
        assert np.array_equal(q_plus, d["q_plus"])
        assert np.array_equal(qd_plus, d["qd_plus"])
        assert np.array_equal(impulse, d["impulse"])
        # the new stance ankle (the landing point) is at rest: in the new coordinates the old
        # stance foot is the swing foot, at the old ankle, moving with the extended ṗ_a
        landing = d["landing_point"]
        foot_after = after.swing_foot_position(q_plus)
        assert_close(foot_after, -landing, "old stance ankle seen from the new stance ankle")
        v_old = after.swing_foot_velocity(q_plus, qd_plus)
        assert_close(v_old, d["old_stance_foot_velocity"], "old stance foot velocity", 1e-9)
        # kinetic energy after the impact is the 9-DOF energy of the relabeled state
        assert_close(
            np.array(after.kinetic_energy(q_plus, qd_plus)),
            np.array(d["kinetic_energy_after"]),
            "kinetic energy",
            1e-9,
        )
