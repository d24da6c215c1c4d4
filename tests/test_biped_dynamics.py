"""The biped's dynamics against Pinocchio (on the URDF from ``Biped.to_urdf()``) and MuJoCo,
at seeded random states of both stance sides: M, G, C(q, q̇) and C q̇, RNEA, the Slotine–Li
identity Y β + f0 = M q̈_r + C q̇_r + G with Pinocchio's M, C, G, the full regressor against
``computeJointTorqueRegressor``, the swing foot; batched calls equal single calls."""

from __future__ import annotations

import numpy as np
import pytest

import arcbiped
from conftest import assert_close
from mujoco_oracle import MujocoOracle
from pin_oracle import PinOracle

SIDES = ["left", "right"]
STATES = 20


def random_states(rng: np.random.Generator, count: int) -> list[tuple[np.ndarray, ...]]:
    """(q, q̇, q̇_r, q̈_r) in and beyond the walking range (|q| ≤ 1 rad, rates ≤ 3 rad/s)."""
    return [
        (
            rng.uniform(-1.0, 1.0, 9),
            rng.uniform(-3.0, 3.0, 9),
            rng.uniform(-3.0, 3.0, 9),
            rng.uniform(-10.0, 10.0, 9),
        )
        for _ in range(count)
    ]


@pytest.fixture(params=SIDES)
def robot(request: pytest.FixtureRequest) -> tuple[arcbiped.Biped, PinOracle]:
    biped = arcbiped.Biped(stance=request.param)
    oracle = PinOracle(biped.to_urdf())
    assert oracle.joint_names() == biped.joint_names, "URDF joint order must equal q order"
    return biped, oracle


def test_mass_gravity_coriolis_match_pinocchio(
    robot: tuple[arcbiped.Biped, PinOracle], rng: np.random.Generator
) -> None:
    biped, pin = robot
    for q, qd, _, qdd in random_states(rng, STATES):
        assert_close(biped.mass_matrix(q), pin.mass_matrix(q), "M")
        assert_close(biped.gravity(q), pin.gravity(q), "G")
        assert_close(biped.coriolis_matrix(q, qd), pin.coriolis_matrix(q, qd), "C matrix")
        assert_close(biped.coriolis_matrix(q, qd) @ qd, pin.coriolis_times_v(q, qd), "C q̇")
        assert_close(biped.inverse_dynamics(q, qd, qdd), pin.rnea(q, qd, qdd), "RNEA")


def test_slotine_li_regressor_identity_with_pinocchio_terms(
    robot: tuple[arcbiped.Biped, PinOracle], rng: np.random.Generator
) -> None:
    biped, pin = robot
    for q, qd, qdr, qddr in random_states(rng, STATES):
        y, f0 = biped.regressor(q, qd, qdr, qddr)
        assert y.shape == (9, 3)
        assert f0.shape == (9,)
        assert np.all(f0 == 0.0), "f0 ≡ 0: every inertia scales with its body's mass"
        expected = pin.mass_matrix(q) @ qddr + pin.coriolis_matrix(q, qd) @ qdr + pin.gravity(q)
        assert_close(y @ biped.beta + f0, expected, "Y β + f0")
        assert_close(biped.slotine_li(q, qd, qdr, qddr), expected, "Slotine–Li torque")


def test_full_regressor_matches_pinocchio(
    robot: tuple[arcbiped.Biped, PinOracle], rng: np.random.Generator
) -> None:
    biped, pin = robot
    assert_close(biped.parameters(), pin.parameters(), "π (10 per body, Pinocchio order)")
    for q, qd, _, qdd in random_states(rng, STATES):
        # with q̇_r = q̇ the Slotine–Li regressor is the classical one
        assert_close(biped.full_regressor(q, qd, qd, qdd), pin.regressor(q, qd, qdd), "Y_π")


def test_swing_foot_matches_pinocchio_frame(
    robot: tuple[arcbiped.Biped, PinOracle], rng: np.random.Generator
) -> None:
    biped, pin = robot
    for q, qd, _, _ in random_states(rng, STATES):
        assert_close(biped.swing_foot_position(q), pin.frame_position(q, "swing_foot"), "p_sw")
        v = pin.point_jacobian(q, "swing_foot") @ qd
        assert_close(biped.swing_foot_velocity(q, qd), v, "ṗ_sw")


@pytest.mark.parametrize("stance", SIDES)
def test_mass_matrix_and_bias_match_mujoco(stance: str, rng: np.random.Generator) -> None:
    biped = arcbiped.Biped(stance=stance)
    mj = MujocoOracle(biped.to_urdf())
    dofs = mj.dofs_for(biped.joint_names)
    for q, qd, _, _ in random_states(rng, STATES):
        q_mj, qd_mj = np.zeros(mj.nv), np.zeros(mj.nv)
        q_mj[dofs], qd_mj[dofs] = q, qd
        m = mj.mass_matrix(q_mj)[np.ix_(dofs, dofs)]
        # MuJoCo gives massless links 1e-12 kg (see mujoco_oracle): 1e-10 still holds
        assert_close(biped.mass_matrix(q), m, "M vs MuJoCo")
        bias = mj.bias(q_mj, qd_mj)[dofs]
        expected = biped.coriolis_matrix(q, qd) @ qd + biped.gravity(q)
        assert_close(expected, bias, "C q̇ + G vs MuJoCo")


def test_skew_symmetry_and_energy_in_python(rng: np.random.Generator) -> None:
    biped = arcbiped.Biped()
    h = 1e-6
    for q, qd, _, _ in random_states(rng, 5):
        mdot = (biped.mass_matrix(q + h * qd) - biped.mass_matrix(q - h * qd)) / (2 * h)
        n = mdot - 2.0 * biped.coriolis_matrix(q, qd)
        assert float(np.max(np.abs(n + n.T))) < 1e-6 * max(1.0, float(np.max(np.abs(mdot))))
        ke = biped.kinetic_energy(q, qd)
        assert ke == pytest.approx(0.5 * qd @ biped.mass_matrix(q) @ qd, rel=1e-12)


def test_batches_equal_single_calls(rng: np.random.Generator) -> None:
    biped = arcbiped.Biped(masses=[0.5, 1.0, 5.0], stance="right")
    states = random_states(rng, 33)
    qs, qds, qdrs, qddrs = (np.array([s[k] for s in states]) for k in range(4))
    ys, f0s = biped.regressor_batch(qs, qds, qdrs, qddrs)
    ms = biped.mass_matrix_batch(qs)
    cs = biped.coriolis_matrix_batch(qs, qds)
    gs = biped.gravity_batch(qs)
    taus = biped.inverse_dynamics_batch(qs, qds, qddrs)
    qdds = biped.forward_dynamics_batch(qs, qds, taus)
    feet = biped.swing_foot_position_batch(qs)
    assert ys.shape == (33, 9, 3)
    assert f0s.shape == (33, 9)
    assert ms.shape == (33, 9, 9)
    assert feet.shape == (33, 3)
    for k, (q, qd, qdr, qddr) in enumerate(states):
        y, f0 = biped.regressor(q, qd, qdr, qddr)
        np.testing.assert_array_equal(ys[k], y)
        np.testing.assert_array_equal(f0s[k], f0)
        np.testing.assert_array_equal(ms[k], biped.mass_matrix(q))
        np.testing.assert_array_equal(cs[k], biped.coriolis_matrix(q, qd))
        np.testing.assert_array_equal(gs[k], biped.gravity(q))
        np.testing.assert_array_equal(taus[k], biped.inverse_dynamics(q, qd, qddr))
        np.testing.assert_array_equal(feet[k], biped.swing_foot_position(q))
    assert_close(qdds, qddrs, "forward ∘ inverse dynamics", rtol=1e-9)


def test_mirror_maps_left_to_right(rng: np.random.Generator) -> None:
    left, right = arcbiped.Biped(stance="left"), arcbiped.Biped(stance="right")
    d = np.diag([-1.0, -1.0, 1, 1, 1, -1, -1, 1, 1])
    for q, _, _, _ in random_states(rng, 5):
        qm = arcbiped.mirror(q)
        np.testing.assert_array_equal(qm, d @ q)
        assert_close(right.mass_matrix(qm), d @ left.mass_matrix(q) @ d, "mirrored M")
        foot = left.swing_foot_position(q)
        assert_close(right.swing_foot_position(qm), foot * [1, -1, 1], "mirrored foot")
