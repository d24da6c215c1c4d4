"""MuJoCo as a second test oracle (test-only; written against mujoco 4.0.1).

``mujoco.MjModel.from_xml_string`` accepts URDF. What needs care:

* MuJoCo reads a ``<mujoco><compiler …/></mujoco>`` block inside ``<robot>``. By default it
  fuses static bodies (``fusestatic``), so a massless link on a fixed joint (a ``tip`` frame)
  disappears; our URDFs set ``fusestatic="false"`` to keep every link as a body.
* The URDF root link becomes a static body of the world: the model is fixed-base. A
  translating root has no URDF spelling; the Pinocchio oracle covers that case.
* MuJoCo rejects every massless *moving* body ("mass and inertia of moving bodies must be
  larger than mjMINVAL"), even one with massive descendants such as the biped's virtual
  ankle and hip links. The oracle therefore sets ``boundmass``/``boundinertia`` to
  ``MASSLESS_BOUND`` = 1e-12 on the ``<compiler>``: a massless link gets 1e-12 kg and
  1e-12 kg·m², which moves M by ~1e-12 relative (measured 4e-13 on a 9-DOF chain), far below
  the 1e-10 cross-check tolerance; massive links are untouched.
* Joint order follows MuJoCo's body tree, so :meth:`MujocoOracle.dofs_for` maps URDF joint
  names to MuJoCo DOF indices instead of assuming the order matches Pinocchio's.
* ``qfrc_bias`` = C(q, q̇) q̇ + G(q) (from ``mj_forward``); passive forces (damping, springs)
  are in ``qfrc_passive`` and are zero for URDFs without ``<dynamics>``.
* The dense mass matrix comes from ``mujoco.mj_fullM(m, d, dst)`` (4.0 signature: the data, not
  ``d.qM``).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import mujoco
import numpy as np

#: Mass (kg) and inertia (kg·m²) given to massless moving links; see the module docstring.
MASSLESS_BOUND = 1e-12


def with_mass_bound(urdf: str, bound: float = MASSLESS_BOUND) -> str:
    """The URDF with ``boundmass``/``boundinertia`` set on its MuJoCo ``<compiler>`` (adding a
    ``<mujoco><compiler fusestatic="false"/></mujoco>`` block if it has none)."""
    attrs = f'boundmass="{bound!r}" boundinertia="{bound!r}"'
    if "<compiler" in urdf:
        return urdf.replace("<compiler", f"<compiler {attrs}", 1)
    block = f'<mujoco><compiler {attrs} fusestatic="false"/></mujoco>'
    return re.sub(r"(<robot\b[^>]*>)", lambda m: m.group(1) + block, urdf, count=1)


class MujocoOracle:
    """M and the bias forces of one fixed-base URDF model computed by MuJoCo."""

    def __init__(self, urdf: str) -> None:
        self.model = mujoco.MjModel.from_xml_string(with_mass_bound(urdf))
        self.data = mujoco.MjData(self.model)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def dofs_for(self, joint_names: Sequence[str]) -> np.ndarray:
        """MuJoCo DOF index of each named (single-DOF) joint, in the given order."""
        out = []
        for name in joint_names:
            jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise KeyError(name)
            out.append(int(self.model.jnt_dofadr[jid]))
        return np.array(out, dtype=np.intp)

    def _set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        self.data.qpos[:] = q
        self.data.qvel[:] = v
        mujoco.mj_forward(self.model, self.data)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Dense M(q) in MuJoCo's DOF order."""
        self._set_state(q, np.zeros(self.nv))
        dense = np.zeros((self.nv, self.nv))
        mujoco.mj_fullM(self.model, self.data, dense)
        return dense

    def bias(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``qfrc_bias`` = C q̇ + G in MuJoCo's DOF order."""
        self._set_state(q, v)
        return np.array(self.data.qfrc_bias)
