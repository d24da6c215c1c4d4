"""Bad and unsupported URDFs given to ``arcbiped.Robot.from_urdf``: each raises an ArcError
subclass whose message names the offending link or joint and its line, and the biped's own
URDF (``Biped.to_urdf``) loads back into the same dynamics to 1e-12."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import arcbiped
from urdf_robots import urdf_path

INERTIAL = (
    '<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1"/>'
    '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
)


def arm(
    link1: str = INERTIAL, joint_type: str = "revolute", extra: str = "", axis2: str = ""
) -> str:
    """A two-link arm: line 4 is link1, line 5 link2, line 6 joint j1, line 11 joint j2."""
    return f"""<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="link1">{link1}</link>
  <link name="link2">{INERTIAL}</link>
  <joint name="j1" type="{joint_type}">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>{axis2}
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
{extra}</robot>
"""


BACK_JOINT = (
    '<joint name="j3" type="revolute"><parent link="link2"/><child link="base"/>'
    '<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
)
SECOND_PARENT = (
    '<joint name="j3" type="revolute"><parent link="base"/><child link="link2"/>'
    '<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
)

BAD = {
    "negative mass": (
        arm(INERTIAL.replace('mass value="1"', 'mass value="-1"')),
        ["link1", "line 4", "negative"],
    ),
    "zero mass": (
        arm(INERTIAL.replace('mass value="1"', 'mass value="0"')),
        ["link1", "line 4", "zero"],
    ),
    "inertia not PD": (
        arm(INERTIAL.replace('iyy="0.01"', 'iyy="-0.01"')),
        ["link1", "line 4", "not positive definite"],
    ),
    "missing inertia": (
        arm().replace(f'<link name="link2">{INERTIAL}</link>', '<link name="link2"/>'),
        ["link2", "j2", "line 5", "no inertia"],
    ),
    "unknown joint type": (arm(joint_type="hinge"), ["j1", "line 6", "hinge"]),
    "planar joint": (arm(joint_type="planar"), ["j1", "line 6", "planar"]),
    "floating joint": (arm(joint_type="floating"), ["j1", "line 6", "floating"]),
    "mimic joint": (arm(axis2='<mimic joint="j1"/>'), ["j2", "line 11", "mimic"]),
    "cycle": (arm(extra=BACK_JOINT), ["cycle", "line 3"]),
    "closed loop": (arm(extra=SECOND_PARENT), ["link2", "j2", "j3", "line 5", "closed loops"]),
    "missing parent": (
        arm().replace('<parent link="link1"/>', '<parent link="ghost"/>'),
        ["j2", "ghost", "line 11", "does not exist"],
    ),
    "not XML": ("<robot name='x'><link name='a'></robot>", ["not XML", "line 1"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_a_bad_urdf_raises_urdf_error_naming_what_and_where(case: str) -> None:
    xml, words = BAD[case]
    with pytest.raises(arcbiped.UrdfError) as info:
        arcbiped.Robot.from_urdf(xml)
    assert isinstance(info.value, arcbiped.ArcError)
    assert isinstance(info.value, ValueError)
    for word in words:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


def test_a_file_that_is_not_xml_is_named(tmp_path: Path) -> None:
    path = tmp_path / "robot.urdf"
    path.write_text("solid mesh\nfacet normal 0 0 1\n")
    with pytest.raises(arcbiped.UrdfError, match=r"robot\.urdf is not XML at line 1"):
        arcbiped.Robot.from_urdf(str(path))
    with pytest.raises(arcbiped.UrdfError, match="cannot read"):
        arcbiped.Robot.from_urdf(str(tmp_path / "missing.urdf"))


def test_the_panda_urdf_is_refused_for_its_mimic_finger_joint() -> None:
    path = urdf_path("panda_description/urdf/panda.urdf")
    with pytest.raises(arcbiped.UrdfError, match=r"'panda_finger_joint2' at line \d+.*mimic"):
        arcbiped.Robot.from_urdf(str(path))


def test_bad_arguments_are_invalid_parameter_errors() -> None:
    with pytest.raises(arcbiped.InvalidParameterError, match="unknown base 'wall'"):
        arcbiped.Robot.from_urdf(arm(), base="wall")
    robot = arcbiped.Robot.from_urdf(arm())
    with pytest.raises(arcbiped.InvalidParameterError, match="no link or frame named 'hand'"):
        robot.frame_position(np.zeros(2), "hand")
    with pytest.raises(arcbiped.InvalidParameterError, match="fixed to the base"):
        robot.with_uncertain([("link", "base")])
    with pytest.raises(arcbiped.InvalidParameterError, match="chosen twice"):
        robot.with_uncertain([("mass", "link1"), ("link", "link1")])
    with pytest.raises(arcbiped.InvalidParameterError, match="expected"):
        robot.with_uncertain([("elbow", "link1")])
    with pytest.raises(arcbiped.ShapeError):
        robot.mass_matrix(np.zeros(3))
    with pytest.raises(arcbiped.NonFiniteError):
        robot.gravity(np.array([0.0, np.nan]))


@pytest.mark.parametrize("stance", ["left", "right"])
def test_the_biped_urdf_loads_back_into_the_same_dynamics(stance: str) -> None:
    biped = arcbiped.Biped(stance=stance)
    robot = arcbiped.Robot.from_urdf(biped.to_urdf())
    assert robot.joint_names == biped.joint_names
    rng = np.random.default_rng(12)
    for _ in range(5):
        q, qd, qdr, qddr = (rng.uniform(-1.5, 1.5, 9) for _ in range(4))

        def close(a: np.ndarray, b: np.ndarray) -> None:
            assert float(np.max(np.abs(a - b))) <= 1e-12 * max(1.0, float(np.max(np.abs(b))))

        close(robot.mass_matrix(q), biped.mass_matrix(q))
        close(robot.coriolis_matrix(q, qd), biped.coriolis_matrix(q, qd))
        close(robot.gravity(q), biped.gravity(q))
        close(robot.inverse_dynamics(q, qd, qddr), biped.inverse_dynamics(q, qd, qddr))
        y, f0 = robot.regressor(q, qd, qdr, qddr)
        close(y @ robot.parameters + f0, biped.slotine_li(q, qd, qdr, qddr))
        close(robot.frame_position(q, "swing_foot"), biped.swing_foot_position(q))
