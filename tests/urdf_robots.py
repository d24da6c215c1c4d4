"""URDFs nobody here wrote, from the PyPI package example-robot-data (test-only), and Pinocchio
models of them indexed the way arcbiped orders q.

Pinocchio orders joints by its own traversal and gives continuous joints two configuration
coordinates (cos θ, sin θ); :class:`PinRobot` maps an arcbiped state (q in
``Robot.joint_names`` order) to Pinocchio's q and v by joint name. A floating base is compared
in arcbiped's own coordinates: the URDF is given a ``world`` link and the six joints of
``arc_core::urdf::floating`` (prismatic x, y, z, revolute z, y, x through massless links), so
Pinocchio's fixed-base model of that text has exactly arcbiped's q.
"""

from __future__ import annotations

import importlib.metadata
import re
from pathlib import Path

import numpy as np
import pinocchio as pin

FLOATING_JOINTS = [
    ("floating_base_x", "prismatic", "1 0 0"),
    ("floating_base_y", "prismatic", "0 1 0"),
    ("floating_base_z", "prismatic", "0 0 1"),
    ("floating_base_yaw", "continuous", "0 0 1"),
    ("floating_base_pitch", "continuous", "0 1 0"),
    ("floating_base_roll", "continuous", "1 0 0"),
]


def robots_dir() -> Path:
    """The ``robots`` directory of the installed example-robot-data."""
    dist = importlib.metadata.distribution("example-robot-data")
    return Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))


def urdf_path(relative: str) -> Path:
    return robots_dir() / relative


def root_link(xml: str) -> str:
    links = re.findall(r'<link\s+name="([^"]+)"', xml)
    children = set(re.findall(r'<child\s+link="([^"]+)"', xml))
    roots = [link for link in links if link not in children]
    assert len(roots) == 1, roots
    return roots[0]


def with_floating_chain(xml: str) -> str:
    """The URDF with a world link and the six floating-base joints ahead of its root."""
    root = root_link(xml)
    parts = ['<link name="world"/>']
    parent = "world"
    for k, (name, kind, axis) in enumerate(FLOATING_JOINTS):
        child = root if k == len(FLOATING_JOINTS) - 1 else f"{name}_link"
        if child != root:
            parts.append(f'<link name="{child}"/>')
        limit = (
            '<limit lower="-10" upper="10" effort="0" velocity="0"/>' if kind == "prismatic" else ""
        )
        parts.append(
            f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="0 0 0" rpy="0 0 0"/>'
            f'<axis xyz="{axis}"/>{limit}</joint>'
        )
        parent = child
    head, tail = xml.rsplit("</robot>", 1)
    return head + "\n".join(parts) + "\n</robot>" + tail


class PinRobot:
    """Pinocchio's dynamics of a URDF, evaluated at arcbiped states (q in arcbiped's order)."""

    def __init__(self, xml: str, joint_names: list[str]) -> None:
        self.model = pin.buildModelFromXML(xml)
        self.data = self.model.createData()
        ids = [self.model.getJointId(name) for name in joint_names]
        assert all(0 < i < self.model.njoints for i in ids), "every arcbiped joint is in pinocchio"
        self.idx_v = np.array([self.model.idx_vs[i] for i in ids])
        self.idx_q = [self.model.idx_qs[i] for i in ids]
        self.nq_of = [self.model.nqs[i] for i in ids]
        self.joint_ids = ids
        assert self.model.nv == len(ids)

    def q(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.model.nq)
        for k, (i, nq) in enumerate(zip(self.idx_q, self.nq_of, strict=True)):
            if nq == 2:
                out[i : i + 2] = [np.cos(q[k]), np.sin(q[k])]
            else:
                out[i] = q[k]
        return out

    def v(self, v: np.ndarray) -> np.ndarray:
        out = np.zeros(self.model.nv)
        out[self.idx_v] = v
        return out

    def back(self, x: np.ndarray) -> np.ndarray:
        """A pinocchio v-indexed vector (or square matrix) in arcbiped's order."""
        if x.ndim == 1:
            return np.asarray(x[self.idx_v])
        return np.asarray(x[np.ix_(self.idx_v, self.idx_v)])

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        upper = np.triu(pin.crba(self.model, self.data, self.q(q)))
        return self.back(upper + np.triu(upper, 1).T)

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return self.back(
            np.array(pin.computeCoriolisMatrix(self.model, self.data, self.q(q), self.v(v)))
        )

    def gravity(self, q: np.ndarray) -> np.ndarray:
        return self.back(np.array(pin.computeGeneralizedGravity(self.model, self.data, self.q(q))))

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return self.back(np.array(pin.rnea(self.model, self.data, self.q(q), self.v(v), self.v(a))))

    def aba(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return self.back(
            np.array(pin.aba(self.model, self.data, self.q(q), self.v(v), self.v(tau)))
        )

    def slotine_li(
        self, q: np.ndarray, v: np.ndarray, vr: np.ndarray, ar: np.ndarray
    ) -> np.ndarray:
        """M q̈_r + C(q, q̇) q̇_r + G."""
        m, c, g = self.mass_matrix(q), self.coriolis_matrix(q, v), self.gravity(q)
        return np.asarray(m @ ar + c @ vr + g)

    def frame_jacobian(self, q: np.ndarray, frame: str) -> np.ndarray:
        """(6, n) rows (ω; ṗ), world-aligned at the frame origin, arcbiped's column order."""
        fid = self.model.getFrameId(frame, pin.BODY)
        j = pin.computeFrameJacobian(
            self.model, self.data, self.q(q), fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        return np.vstack([j[3:6, self.idx_v], j[0:3, self.idx_v]])

    def frame_placement(self, q: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
        fid = self.model.getFrameId(frame, pin.BODY)
        pin.framesForwardKinematics(self.model, self.data, self.q(q))
        placement = self.data.oMf[fid]
        return np.array(placement.rotation), np.array(placement.translation)
