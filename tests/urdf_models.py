"""Small hand-written URDF models for the oracle tests and the benchmarks (test-only).

Floats are written with ``repr`` so the URDF text round-trips every value exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# URDF "continuous" joints load into Pinocchio as unbounded revolute joints with nq = 2
# (cos, sin), so every joint is "revolute" with limits wide enough never to matter.
LIMIT = '<limit lower="-100" upper="100" effort="1000" velocity="1000"/>'


@dataclass(frozen=True)
class TwoLinkArm:
    """A planar two-link arm in the world x–z plane, hanging from a fixed base at the origin.

    Both joints turn about the world −y axis, so q = 0 points the arm along +x and a positive
    angle lifts it towards +z (against gravity g = −9.81 ẑ). Link i has length ``l_i``, mass
    ``m_i`` at distance ``lc_i`` from its joint on the link axis, and rotational inertia
    ``i_i`` about its centre of mass and the joint axis. A massless frame ``tip`` sits at the
    end of link 2.
    """

    m1: float = 1.3
    m2: float = 0.7
    l1: float = 0.9
    l2: float = 0.6
    lc1: float = 0.4
    lc2: float = 0.25
    i1: float = 0.11
    i2: float = 0.05
    g: float = 9.81

    def urdf(self, *, mujoco_compiler: bool = True) -> str:
        """The URDF text. ``mujoco_compiler`` adds the ``<mujoco>`` block MuJoCo reads."""

        # Small but valid inertias about the other two axes (they do not enter the planar
        # dynamics, and MuJoCo rejects a zero principal moment).
        def link(name: str, m: float, lc: float, i: float) -> str:
            return f"""
  <link name="{name}">
    <inertial>
      <origin xyz="{lc!r} 0 0" rpy="0 0 0"/>
      <mass value="{m!r}"/>
      <inertia ixx="{i / 10!r}" ixy="0" ixz="0" iyy="{i!r}" iyz="0" izz="{i!r}"/>
    </inertial>
  </link>"""

        compiler = (
            '\n  <mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>'
            if mujoco_compiler
            else ""
        )
        link1 = link("link1", self.m1, self.lc1, self.i1)
        link2 = link("link2", self.m2, self.lc2, self.i2)
        return f"""<?xml version="1.0"?>
<robot name="two_link_arm">{compiler}
  <link name="base"/>{link1}{link2}
  <link name="tip"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>{LIMIT}
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="{self.l1!r} 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>{LIMIT}
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/>
    <origin xyz="{self.l2!r} 0 0" rpy="0 0 0"/>
  </joint>
</robot>
"""

    # Closed forms (Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §7.4.2).
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) of the arm."""
        c2 = np.cos(q[1])
        m11 = (
            self.i1
            + self.i2
            + self.m1 * self.lc1**2
            + self.m2 * (self.l1**2 + self.lc2**2 + 2 * self.l1 * self.lc2 * c2)
        )
        m12 = self.i2 + self.m2 * (self.lc2**2 + self.l1 * self.lc2 * c2)
        m22 = self.i2 + self.m2 * self.lc2**2
        return np.array([[m11, m12], [m12, m22]])

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The Christoffel C(q, q̇) (Ṁ − 2C skew); unique for two joints."""
        h = -self.m2 * self.l1 * self.lc2 * np.sin(q[1])
        return np.array([[h * v[1], h * (v[0] + v[1])], [-h * v[0], 0.0]])

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q) = ∂V/∂q with V = Σ m_i g z_i."""
        c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
        g1 = (self.m1 * self.lc1 + self.m2 * self.l1) * self.g * c1
        g1 += self.m2 * self.lc2 * self.g * c12
        g2 = self.m2 * self.lc2 * self.g * c12
        return np.array([g1, g2])


def _num(x: float) -> str:
    """An exact decimal spelling of a float (numpy scalars would print as ``np.float64(…)``)."""
    return repr(float(x))


def _vec(v: np.ndarray) -> str:
    return " ".join(_num(x) for x in v)


def chain_urdf(n: int, *, seed: int = 0, massless: tuple[int, ...] = ()) -> str:
    """A serial chain of ``n`` revolute joints with axes cycling z, x, y and random offsets,
    rotations, masses, centres of mass and inertias (seeded). Links whose index is in
    ``massless`` have no ``<inertial>`` (virtual links of a compound joint, as in the biped).
    A massless frame ``tip`` ends the chain.
    """
    rng = np.random.default_rng(seed)
    axes = ["0 0 1", "1 0 0", "0 1 0"]
    parts = [
        '<?xml version="1.0"?>',
        f'<robot name="chain{n}">',
        '  <mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>',
        '  <link name="base"/>',
    ]
    for i in range(n):
        if i in massless:
            parts.append(f'  <link name="link{i}"/>')
        else:
            mass = rng.uniform(0.5, 3.0)
            com = rng.uniform(-0.1, 0.1, 3) + np.array([0.0, 0.0, 0.15])
            # principal moments that satisfy the triangle inequality
            moments = rng.uniform(0.01, 0.05, 3)
            moments[2] = min(moments[2], moments[0] + moments[1] - 1e-3)
            parts.append(
                f'  <link name="link{i}"><inertial>'
                f'<origin xyz="{_vec(com)}" rpy="0 0 0"/><mass value="{_num(mass)}"/>'
                f'<inertia ixx="{_num(moments[0])}" ixy="0" ixz="0" iyy="{_num(moments[1])}" '
                f'iyz="0" izz="{_num(moments[2])}"/></inertial></link>'
            )
        parent = "base" if i == 0 else f"link{i - 1}"
        offset = rng.uniform(-0.05, 0.05, 3) + np.array([0.0, 0.0, 0.0 if i == 0 else 0.3])
        rpy = rng.uniform(-0.3, 0.3, 3)
        parts.append(
            f'  <joint name="joint{i}" type="revolute"><parent link="{parent}"/>'
            f'<child link="link{i}"/><origin xyz="{_vec(offset)}" rpy="{_vec(rpy)}"/>'
            f'<axis xyz="{axes[i % 3]}"/>{LIMIT}</joint>'
        )
    parts += [
        '  <link name="tip"/>',
        f'  <joint name="tip_joint" type="fixed"><parent link="link{n - 1}"/>'
        '<child link="tip"/><origin xyz="0 0 0.3" rpy="0 0 0"/></joint>',
        "</robot>",
        "",
    ]
    return "\n".join(parts)
