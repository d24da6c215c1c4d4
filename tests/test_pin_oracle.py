"""The Pinocchio and MuJoCo oracles agree with the closed-form dynamics of a planar two-link
arm (M, C, G, RNEA), and with each other on a 9-DOF chain with massless links, so later tests
of the biped can trust them. The impact oracle's post-impact velocity satisfies the plastic
contact conditions and matches an independent KKT solve."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import assert_close
from mujoco_oracle import MujocoOracle
from pin_oracle import PinOracle
from urdf_models import TwoLinkArm, chain_urdf

ARM = TwoLinkArm()


@pytest.fixture(scope="module")
def arm_pin() -> PinOracle:
    return PinOracle(ARM.urdf())


def states(rng: np.random.Generator, n: int, count: int = 5) -> list[tuple[np.ndarray, ...]]:
    return [tuple(rng.uniform(-2.0, 2.0, n) for _ in range(3)) for _ in range(count)]


def test_arm_dynamics_match_closed_form(arm_pin: PinOracle, rng: np.random.Generator) -> None:
    for q, v, a in states(rng, 2):
        m, c, g = ARM.mass_matrix(q), ARM.coriolis_matrix(q, v), ARM.gravity(q)
        assert_close(arm_pin.mass_matrix(q), m, "M")
        assert_close(arm_pin.gravity(q), g, "G")
        assert_close(arm_pin.coriolis_matrix(q, v), c, "C")
        assert_close(arm_pin.coriolis_times_v(q, v), c @ v, "C q̇")
        assert_close(arm_pin.rnea(q, v, a), m @ a + c @ v + g, "RNEA")


def test_arm_regressor_reproduces_rnea(arm_pin: PinOracle, rng: np.random.Generator) -> None:
    pi = arm_pin.parameters()
    assert pi.shape == (20,)
    # π_1 = [m, m c_x, m c_y, m c_z, …] about the joint-1 frame origin
    assert_close(pi[:4], np.array([ARM.m1, ARM.m1 * ARM.lc1, 0.0, 0.0]), "π_1 head")
    for q, v, a in states(rng, 2):
        y = arm_pin.regressor(q, v, a)
        assert y.shape == (2, 20)
        assert_close(y @ pi, arm_pin.rnea(q, v, a), "Y π")


def test_chain_mass_matrix_derivative_gives_skew(rng: np.random.Generator) -> None:
    """Ṁ − 2C is skew-symmetric for pinocchio's C (central differences, h = 1e-6)."""
    oracle = PinOracle(chain_urdf(9, massless=(0, 1, 4)))
    h = 1e-6
    for q, v, _ in states(rng, 9, 3):
        m_dot = (oracle.mass_matrix(q + h * v) - oracle.mass_matrix(q - h * v)) / (2 * h)
        n = m_dot - 2 * oracle.coriolis_matrix(q, v)
        assert_close(n + n.T, np.zeros((9, 9)), "Ṁ − 2C + (Ṁ − 2C)ᵀ", rtol=1e-6)


def test_translation_root_adds_three_prismatic_dofs(rng: np.random.Generator) -> None:
    oracle = PinOracle(ARM.urdf(), root="translation")
    assert (oracle.nq, oracle.nv) == (5, 5)
    q = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-2, 2, 2)])
    m = oracle.mass_matrix(q)
    assert_close(m[:3, :3], (ARM.m1 + ARM.m2) * np.eye(3), "M root block = total mass")
    assert_close(m[3:, 3:], ARM.mass_matrix(q[3:]), "M joint block")
    assert_close(oracle.gravity(q)[:3], np.array([0.0, 0.0, (ARM.m1 + ARM.m2) * ARM.g]), "G root")


def test_point_jacobian_matches_finite_differences(rng: np.random.Generator) -> None:
    oracle = PinOracle(ARM.urdf(), root="translation")
    q = rng.uniform(-1, 1, 5)
    h = 1e-6
    fd = np.column_stack(
        [
            (oracle.frame_position(q + h * e, "tip") - oracle.frame_position(q - h * e, "tip"))
            / (2 * h)
            for e in np.eye(5)
        ]
    )
    assert_close(oracle.point_jacobian(q, "tip"), fd, "J_tip", rtol=1e-6)


def test_plastic_impact(rng: np.random.Generator) -> None:
    oracle = PinOracle(ARM.urdf(), root="translation")
    for _ in range(5):
        q = rng.uniform(-1, 1, 5)
        v_minus = rng.uniform(-2, 2, 5)
        v_plus, impulse = oracle.impulse(q, v_minus, "tip")
        v_kkt, impulse_kkt = oracle.impulse_kkt(q, v_minus, "tip")
        m, jac = oracle.mass_matrix(q), oracle.point_jacobian(q, "tip")
        assert_close(jac @ v_plus, np.zeros(3), "tip velocity after impact")
        assert_close(m @ (v_plus - v_minus), jac.T @ impulse, "M Δv = Jᵀ Λ")
        assert_close(v_plus, v_kkt, "impulseDynamics vs KKT")
        assert_close(impulse, impulse_kkt, "impulse vs KKT")
        assert v_plus @ m @ v_plus <= v_minus @ m @ v_minus + 1e-12, "impact gained energy"


def test_mujoco_matches_closed_form_on_arm(rng: np.random.Generator) -> None:
    oracle = MujocoOracle(ARM.urdf())
    assert oracle.nv == 2
    dofs = oracle.dofs_for(["joint1", "joint2"])
    for q, v, _ in states(rng, 2):
        m = oracle.mass_matrix(q)[np.ix_(dofs, dofs)]
        assert_close(m, ARM.mass_matrix(q), "MuJoCo M")
        expected = ARM.coriolis_matrix(q, v) @ v + ARM.gravity(q)
        assert_close(oracle.bias(q, v)[dofs], expected, "MuJoCo qfrc_bias")


def test_mujoco_matches_pinocchio_on_chain_with_massless_links(rng: np.random.Generator) -> None:
    urdf = chain_urdf(9, massless=(0, 1, 4))
    pin_o, mj_o = PinOracle(urdf), MujocoOracle(urdf)
    dofs = mj_o.dofs_for(pin_o.joint_names())
    for q, v, _ in states(rng, 9, 3):
        assert_close(mj_o.mass_matrix(q)[np.ix_(dofs, dofs)], pin_o.mass_matrix(q), "M")
        assert_close(mj_o.bias(q, v)[dofs], pin_o.rnea(q, v, np.zeros(9)), "bias")
