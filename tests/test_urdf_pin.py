"""arcbiped.Robot on URDFs nobody here wrote (example-robot-data) against Pinocchio: M, C (and
Ṁ − 2C skew), G, RNEA, ABA, frame placements and Jacobians, and the Slotine–Li regressor
Y β + f0 for several parameter choices, all ≤ 1e-10 relative at random states.

Robots: UR5 (an arm with four fixed joints to merge), a double pendulum with continuous joints,
and ANYmal C with a floating base (65 fixed joints merged into 13 bodies).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

import arcbiped
from urdf_robots import PinRobot, urdf_path, with_floating_chain

TOL = 1e-10


def assert_rel(actual: np.ndarray, expected: np.ndarray, what: str) -> None:
    scale = max(float(np.max(np.abs(expected), initial=0.0)), 1e-300)
    err = float(np.max(np.abs(actual - expected), initial=0.0))
    assert err <= TOL * scale or err == 0.0, f"{what}: max error {err:.3e}, scale {scale:.3e}"


@dataclass(frozen=True)
class Case:
    urdf: str
    base: str
    frames: tuple[str, ...]
    payload_frame: str
    link: str


CASES = {
    "ur5": Case(
        "ur_description/urdf/ur5_robot.urdf",
        "fixed",
        ("tool0", "ee_link", "wrist_3_link", "forearm_link", "base_link"),
        "tool0",
        "forearm_link",
    ),
    "double_pendulum": Case(
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        "fixed",
        ("link1", "link2"),
        "link2",
        "link1",
    ),
    "anymal": Case(
        "anymal_c_simple_description/urdf/anymal.urdf",
        "floating",
        ("LF_FOOT", "RH_FOOT", "base", "LH_shank_fixed", "imu_link"),
        "base",
        "RF_THIGH",
    ),
}


@dataclass
class Pair:
    arc: arcbiped.Robot
    pin: PinRobot
    case: Case


@pytest.fixture(scope="module", params=list(CASES))
def pair(request: pytest.FixtureRequest) -> Pair:
    case = CASES[request.param]
    path = urdf_path(case.urdf)
    arc = arcbiped.Robot.from_urdf(str(path), base=case.base)
    xml = path.read_text()
    if case.base == "floating":
        xml = with_floating_chain(xml)
    return Pair(arc, PinRobot(xml, arc.joint_names), case)


def states(n: int, floating: bool, seed: int = 14, count: int = 4) -> list[tuple[np.ndarray, ...]]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q = rng.uniform(-np.pi, np.pi, n)
        if floating:
            q[:3] = rng.uniform(-1.0, 1.0, 3)
            q[4] = rng.uniform(-1.2, 1.2)  # pitch away from the Euler singularity
        out.append((q, *(rng.uniform(-2.0, 2.0, n) for _ in range(3))))
    return out


def test_robots_load_with_the_expected_structure(pair: Pair) -> None:
    arc = pair.arc
    expected = {"ur5": 6, "double_pendulum": 2, "anymal": 18}
    name = next(k for k, c in CASES.items() if c is pair.case)
    assert arc.ndof == expected[name]
    assert pair.pin.model.nv == arc.ndof
    assert set(pair.case.frames) <= set(arc.frame_names)
    limits = arc.joint_limits
    assert limits.shape == (arc.ndof, 4)
    assert np.all(limits[:, 0] <= limits[:, 1])


def test_mass_coriolis_gravity_match_pinocchio(pair: Pair) -> None:
    arc, ref = pair.arc, pair.pin
    for q, qd, _, _ in states(arc.ndof, pair.case.base == "floating"):
        assert_rel(arc.mass_matrix(q), ref.mass_matrix(q), "M")
        assert_rel(arc.coriolis_matrix(q, qd), ref.coriolis_matrix(q, qd), "C")
        assert_rel(arc.gravity(q), ref.gravity(q), "G")


def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(pair: Pair) -> None:
    """Ṁ by a fourth-order central difference of M(q + t q̇) (h = 1e-3)."""
    arc = pair.arc
    h = 1e-3
    for q, qd, _, _ in states(arc.ndof, pair.case.base == "floating", seed=3, count=2):
        m = [arc.mass_matrix(q + k * h * qd) for k in (-2, -1, 1, 2)]
        m_dot = (m[0] - 8 * m[1] + 8 * m[2] - m[3]) / (12 * h)
        n = m_dot - 2 * arc.coriolis_matrix(q, qd)
        scale = float(np.max(np.abs(m_dot)))
        assert float(np.max(np.abs(n + n.T))) <= 1e-8 * scale, "Ṁ − 2C skew (finite-difference Ṁ)"
        # Ṁ = C + Cᵀ holds exactly for the Christoffel C: check against pinocchio's C
        c_ref = pair.pin.coriolis_matrix(q, qd)
        assert_rel(
            arc.coriolis_matrix(q, qd) + arc.coriolis_matrix(q, qd).T, c_ref + c_ref.T, "C + Cᵀ"
        )


def test_inverse_and_forward_dynamics_match_pinocchio(pair: Pair) -> None:
    arc, ref = pair.arc, pair.pin
    for q, qd, qdd, tau in states(arc.ndof, pair.case.base == "floating"):
        assert_rel(arc.inverse_dynamics(q, qd, qdd), ref.rnea(q, qd, qdd), "RNEA")
        assert_rel(arc.forward_dynamics(q, qd, tau), ref.aba(q, qd, tau), "ABA")


def test_frame_placements_and_jacobians_match_pinocchio(pair: Pair) -> None:
    arc, ref = pair.arc, pair.pin
    for q, _, _, _ in states(arc.ndof, pair.case.base == "floating"):
        for frame in pair.case.frames:
            r, p = arc.frame_placement(q, frame)
            r_ref, p_ref = ref.frame_placement(q, frame)
            assert_rel(r, r_ref, f"R of {frame}")
            assert_rel(p, p_ref, f"p of {frame}")
            assert_rel(arc.frame_position(q, frame), p_ref, f"position of {frame}")
            assert_rel(arc.frame_jacobian(q, frame), ref.frame_jacobian(q, frame), f"J of {frame}")


def test_regressor_of_every_link_reproduces_the_slotine_li_torque(pair: Pair) -> None:
    arc, ref = pair.arc, pair.pin
    beta = arc.parameters
    assert beta.shape == (arc.nparams,)
    assert arc.nparams % 10 == 0
    for q, qd, qdr, qddr in states(arc.ndof, pair.case.base == "floating"):
        y, f0 = arc.regressor(q, qd, qdr, qddr)
        assert y.shape == (arc.ndof, arc.nparams)
        assert_rel(y @ beta + f0, ref.slotine_li(q, qd, qdr, qddr), "Y β + f0 (every link)")


def link_placement_in_joint(model: pin.Model, link: str) -> tuple[int, pin.SE3]:
    frame = model.frames[model.getFrameId(link, pin.BODY)]
    return int(frame.parentJoint), frame.placement


def test_a_payload_and_a_link_choice_match_pinocchio_with_the_changed_inertia(pair: Pair) -> None:
    """β away from its nominal value: pinocchio's model is given the same change of inertia."""
    case = pair.case
    arc = pair.arc.with_uncertain(
        [("payload", case.payload_frame, (0.01, -0.02, 0.05)), ("link", case.link)]
    )
    assert arc.parameter_names[0] == f"payload@{case.payload_frame}.m"
    assert arc.parameter_names[1:3] == [f"{case.link}.m", f"{case.link}.h_x"]
    payload = 1.7
    delta = pin.Inertia(0.3, np.array([0.02, -0.01, 0.03]), np.diag([0.004, 0.005, 0.006]))
    beta = arc.parameters.copy()
    assert beta[0] == 0.0
    beta[0] = payload
    beta[1:] += delta.toDynamicParameters()
    # the same change in pinocchio: a point mass in the payload frame, δ in the link's frame
    changed = PinRobot.__new__(PinRobot)
    changed.__dict__.update(pair.pin.__dict__)
    changed.model = pair.pin.model.copy()
    joint, placement = link_placement_in_joint(changed.model, case.payload_frame)
    point = placement.act(np.array([0.01, -0.02, 0.05]))
    changed.model.inertias[joint] += pin.Inertia(payload, point, np.zeros((3, 3)))
    joint, placement = link_placement_in_joint(changed.model, case.link)
    changed.model.inertias[joint] += placement.act(delta)
    changed.data = changed.model.createData()
    for q, qd, qdr, qddr in states(arc.ndof, case.base == "floating", seed=5):
        y, f0 = arc.regressor(q, qd, qdr, qddr)
        assert_rel(y @ beta + f0, changed.slotine_li(q, qd, qdr, qddr), "Y β + f0 (payload, link)")


def test_a_mass_choice_scales_the_link_at_fixed_geometry(pair: Pair) -> None:
    case = pair.case
    arc = pair.arc.with_uncertain([("mass", case.link)])
    (m0,) = arc.parameters
    full = pair.arc.with_uncertain([("link", case.link)])
    for q, qd, qdr, qddr in states(arc.ndof, case.base == "floating", seed=7, count=2):
        y, f0 = arc.regressor(q, qd, qdr, qddr)
        y_full, f0_full = full.regressor(q, qd, qdr, qddr)
        assert_rel(y[:, 0] * m0 + f0, y_full @ full.parameters + f0_full, "Y m0 + f0")
        scaled = y_full @ (1.5 * full.parameters) + f0_full
        assert_rel(y[:, 0] * 1.5 * m0 + f0, scaled, "Y (1.5 m0) + f0")


def test_batches_match_single_calls(pair: Pair) -> None:
    arc = pair.arc
    rows = states(arc.ndof, pair.case.base == "floating", count=3)
    qs, qds, qdrs, qddrs = (np.array([s[k] for s in rows]) for k in range(4))
    y_b, f0_b = arc.regressor_batch(qs, qds, qdrs, qddrs)
    tau_b = arc.inverse_dynamics_batch(qs, qds, qddrs)
    m_b = arc.mass_matrix_batch(qs)
    c_b = arc.coriolis_matrix_batch(qs, qds)
    g_b = arc.gravity_batch(qs)
    a_b = arc.forward_dynamics_batch(qs, qds, tau_b)
    for k, (q, qd, qdr, qddr) in enumerate(rows):
        y, f0 = arc.regressor(q, qd, qdr, qddr)
        np.testing.assert_array_equal(y_b[k], y)
        np.testing.assert_array_equal(f0_b[k], f0)
        np.testing.assert_array_equal(tau_b[k], arc.inverse_dynamics(q, qd, qddr))
        np.testing.assert_array_equal(m_b[k], arc.mass_matrix(q))
        np.testing.assert_array_equal(c_b[k], arc.coriolis_matrix(q, qd))
        np.testing.assert_array_equal(g_b[k], arc.gravity(q))
        assert_rel(a_b[k], qddr, "forward_dynamics_batch(inverse_dynamics_batch)")


def test_the_free_flyer_mass_matrix_is_the_euler_chart_pullback() -> None:
    """M_ours = Jᵀ M_ff J with v_ff = J q̇ (docs of arc_core::urdf::floating), on ANYmal."""
    path = urdf_path(CASES["anymal"].urdf)
    arc = arcbiped.Robot.from_urdf(str(path), base="floating")
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    ids = [model.getJointId(name) for name in arc.joint_names[6:]]
    idx_v = [model.idx_vs[i] for i in ids]
    for q, _, _, _ in states(arc.ndof, True, seed=11, count=2):
        yaw, pitch, roll = q[3:6]
        rz, ry, rx = (
            pin.rpy.rpyToMatrix(0, 0, yaw),
            pin.rpy.rpyToMatrix(0, pitch, 0),
            pin.rpy.rpyToMatrix(roll, 0, 0),
        )
        rot = rz @ ry @ rx
        q_ff = np.zeros(model.nq)
        q_ff[:3] = q[:3]
        q_ff[3:7] = pin.Quaternion(rot).coeffs()
        for k, i in enumerate(ids):
            q_ff[model.idx_qs[i]] = q[6 + k]
        jac = np.zeros((model.nv, arc.ndof))
        jac[0:3, 0:3] = rot.T
        e = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])
        jac[3:6, 3] = rx.T @ ry.T @ e[0]
        jac[3:6, 4] = rx.T @ e[1]
        jac[3:6, 5] = e[2]
        for k, iv in enumerate(idx_v):
            jac[iv, 6 + k] = 1.0
        upper = np.triu(pin.crba(model, data, q_ff))
        m_ff = upper + np.triu(upper, 1).T
        assert_rel(arc.mass_matrix(q), jac.T @ m_ff @ jac, "M = Jᵀ M_ff J")
        g_ff = np.array(pin.computeGeneralizedGravity(model, data, q_ff))
        assert_rel(arc.gravity(q), jac.T @ g_ff, "G = Jᵀ G_ff")
