"""Pinocchio as a test oracle (test-only; written against pin 4.1).

Loads a URDF string with a fixed base or with a translating root (``pin.JointModelTranslation``:
three prismatic DOFs along the world axes ahead of the tree, as the biped's impact model uses)
and returns the quantities arcbiped computes, as plain float64 arrays (copies, never views into
``pin.Data``). Conventions: pinocchio orders q as the URDF depth-first joint order, gravity is
``model.gravity`` (−9.81 ẑ by default), and π_i = [m, mc, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] about the
body origin (``Inertia.toDynamicParameters``), the same order as ``docs/conventions.md``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pinocchio as pin

Root = Literal["fixed", "translation"]


class PinOracle:
    """Dynamics of one URDF model computed by Pinocchio."""

    def __init__(self, urdf: str, root: Root = "fixed") -> None:
        if root == "fixed":
            self.model = pin.buildModelFromXML(urdf)
        else:
            self.model = pin.buildModelFromXML(urdf, pin.JointModelTranslation())
        self.data = self.model.createData()

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def joint_names(self) -> list[str]:
        """Joint names in q order (without pinocchio's 'universe')."""
        return [str(name) for name in self.model.names[1:]]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) by ``pin.crba`` (which fills the upper triangle only), symmetrized."""
        upper = np.triu(pin.crba(self.model, self.data, q))
        return upper + np.triu(upper, 1).T

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q) by ``pin.computeGeneralizedGravity``."""
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, q))

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, q̇) by ``pin.computeCoriolisMatrix`` (Ṁ − 2C skew-symmetric)."""
        return np.array(pin.computeCoriolisMatrix(self.model, self.data, q, v))

    def coriolis_times_v(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, q̇) q̇ = ``pin.nonLinearEffects`` − G."""
        nle = np.array(pin.nonLinearEffects(self.model, self.data, q, v))
        return nle - self.gravity(q)

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """τ = M q̈ + C q̇ + G by ``pin.rnea``."""
        return np.array(pin.rnea(self.model, self.data, q, v, a))

    def regressor(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """The joint torque regressor Y (nv × 10·nb) with τ = Y π, by
        ``pin.computeJointTorqueRegressor``."""
        return np.array(pin.computeJointTorqueRegressor(self.model, self.data, q, v, a))

    def parameters(self) -> np.ndarray:
        """π (10·nb), body 1 first, from ``Inertia.toDynamicParameters``."""
        return np.concatenate(
            [np.asarray(inertia.toDynamicParameters()) for inertia in self.model.inertias[1:]]
        )

    def frame_id(self, frame: str) -> int:
        if not self.model.existFrame(frame):
            raise KeyError(frame)
        return int(self.model.getFrameId(frame))

    def frame_position(self, q: np.ndarray, frame: str) -> np.ndarray:
        """World position of a frame's origin."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return np.array(self.data.oMf[self.frame_id(frame)].translation)

    def point_jacobian(self, q: np.ndarray, frame: str) -> np.ndarray:
        """3 × nv Jacobian of a frame origin's world velocity (linear rows of the
        ``LOCAL_WORLD_ALIGNED`` frame Jacobian)."""
        jac = pin.computeFrameJacobian(
            self.model, self.data, q, self.frame_id(frame), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        return np.array(jac[:3, :])

    def impulse(
        self, q: np.ndarray, v_minus: np.ndarray, frame: str, restitution: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Post-impact velocity and contact impulse of a point contact at ``frame``, by
        ``pin.impulseDynamics(model, data, q, v_before, J, r_coeff, damping)``: solves
        M (v⁺ − v⁻) = Jᵀ Λ, J v⁺ = −e J v⁻. Returns (v⁺, Λ) with Λ in world axes."""
        jac = self.point_jacobian(q, frame)
        damping = 0.0
        v_plus = pin.impulseDynamics(self.model, self.data, q, v_minus, jac, restitution, damping)
        return np.array(v_plus), np.array(self.data.impulse_c)

    def impulse_kkt(
        self, q: np.ndarray, v_minus: np.ndarray, frame: str
    ) -> tuple[np.ndarray, np.ndarray]:
        """The same plastic impact by solving the KKT system directly:
        [[M, −Jᵀ], [J, 0]] [v⁺; Λ] = [M v⁻; 0] (an independent check of ``impulse``)."""
        m = self.mass_matrix(q)
        jac = self.point_jacobian(q, frame)
        k = jac.shape[0]
        kkt = np.block([[m, -jac.T], [jac, np.zeros((k, k))]])
        rhs = np.concatenate([m @ v_minus, np.zeros(k)])
        sol = np.linalg.solve(kkt, rhs)
        return sol[: self.nv], sol[self.nv :]
