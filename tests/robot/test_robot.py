"""The URDF, its loading, and the parameters read from it."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from support.arm import arm_matrices

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path, to_pinocchio

# Table 2 of the paper, as printed (the independent reference).
TABLE_2 = {
    "platform_mass": 50.0,
    "platform_yaw_inertia": 1.417,
    "pan_link_mass": 3.5,
    "pan_link_yaw_inertia": 0.0175,
    "arm_mass": 4.0,
    "arm_transverse_inertia": 0.030,
    "track": 0.30,
    "arm_com_distance": 0.15,
    "wheel_radius": 0.10,
}


def _xml() -> ET.Element:
    return ET.parse(default_urdf_path()).getroot()


def _link(root: ET.Element, name: str) -> ET.Element:
    return next(link for link in root.iter("link") if link.get("name") == name)


def test_parameters_match_table_2(params):
    for name, value in TABLE_2.items():
        assert getattr(params, name) == pytest.approx(value, rel=1e-12), name


def test_parameters_match_the_raw_urdf_text(params):
    """Our reader against a plain XML parse of the same file."""
    root = _xml()
    inertial = {
        name: _link(root, name).find("inertial")
        for name in ("platform", "pan_link", "arm")
    }
    mass = {k: float(v.find("mass").get("value")) for k, v in inertial.items()}
    inertia = {k: v.find("inertia").attrib for k, v in inertial.items()}
    assert params.platform_mass == mass["platform"]
    assert params.pan_link_mass == mass["pan_link"]
    assert params.arm_mass == mass["arm"]
    assert params.platform_yaw_inertia == pytest.approx(
        float(inertia["platform"]["izz"]), rel=1e-12
    )
    assert params.arm_axial_inertia == pytest.approx(
        float(inertia["arm"]["ixx"]), rel=1e-12
    )
    com = [float(v) for v in inertial["arm"].find("origin").get("xyz").split()]
    assert params.arm_com_distance == pytest.approx(com[0], rel=1e-12)
    joints = {j.get("name"): j for j in root.iter("joint")}
    pan_origin = [float(v) for v in joints["pan"].find("origin").get("xyz").split()]
    assert params.pivot_height == pytest.approx(pan_origin[2], rel=1e-12)
    tip = [float(v) for v in joints["arm_tip_mount"].find("origin").get("xyz").split()]
    assert params.arm_length == pytest.approx(tip[0], rel=1e-12)
    wheels = {v.get("name"): v for v in _link(root, "platform").iter("visual")}
    left = [float(v) for v in wheels["wheel_left"].find("origin").get("xyz").split()]
    right = [float(v) for v in wheels["wheel_right"].find("origin").get("xyz").split()]
    assert params.track == pytest.approx(left[1] - right[1], rel=1e-12)
    radius = float(wheels["wheel_left"].find("geometry/cylinder").get("radius"))
    assert params.wheel_radius == pytest.approx(radius, rel=1e-12)


def test_table_2_inertias_are_those_of_simple_solids(robot, params):
    """The shapes we infer from Table 2 (robot_description/README.md)."""
    # Link 2: a uniform rod of length l with its centre of mass at l / 2.
    assert params.arm_transverse_inertia == pytest.approx(
        params.arm_mass * params.arm_length**2 / 12.0, rel=1e-12
    )
    assert params.arm_com_distance == pytest.approx(0.5 * params.arm_length, rel=1e-12)
    # Link 1: a solid cylinder, radius = the turret visual's.
    turret = robot.urdf.link_map["pan_link"].visuals[0].geometry.cylinder
    assert params.pan_link_yaw_inertia == pytest.approx(
        0.5 * params.pan_link_mass * turret.radius**2, rel=1e-12
    )
    # Platform: a uniform 0.5 m x 0.3 m box, to the 4 digits Table 2 prints.
    box = params.platform_mass * (0.5**2 + 0.3**2) / 12.0
    assert params.platform_yaw_inertia == pytest.approx(box, rel=5e-4)


def test_gravity_is_pinocchio_standard(robot, params):
    np.testing.assert_allclose(robot.model.gravity.linear, [0, 0, -params.gravity])
    assert params.gravity == pytest.approx(9.81, rel=1e-12)


def test_arm_joint_limits(robot):
    pan, tilt = robot.arm_limits.pan, robot.arm_limits.tilt
    assert math.isinf(pan.lower) and math.isinf(pan.upper)
    assert tilt.lower == pytest.approx(-0.5) and tilt.upper == pytest.approx(
        math.pi / 2
    )
    joints = {j.get("name"): j.find("limit") for j in _xml().iter("joint")}
    for name, limit in (("pan", pan), ("tilt", tilt)):
        assert limit.effort == float(joints[name].get("effort"))
        assert limit.velocity == float(joints[name].get("velocity"))
    assert (pan.effort, pan.velocity, tilt.effort, tilt.velocity) == (30, 10, 30, 10)


def test_every_body_inertia_is_physical(robot):
    for joint_id in range(1, robot.model.njoints):
        inertia = robot.model.inertias[joint_id]
        if inertia.mass == 0.0:
            continue
        eigenvalues = np.linalg.eigvalsh(inertia.inertia)
        assert np.all(eigenvalues > 0)
        a, b, c = eigenvalues
        assert a + b >= c  # triangle inequality of principal moments


def test_pinocchio_configuration_round_trip(robot):
    q = np.array([1.0, -2.0, 2.5, -3.0, 0.4])
    q_pin = to_pinocchio(q)
    assert q_pin.shape == (robot.model.nq,)
    np.testing.assert_allclose(
        pin_difference(robot, q_pin), np.zeros(robot.model.nv), atol=1e-15
    )
    assert math.atan2(q_pin[3], q_pin[2]) == pytest.approx(2.5, abs=1e-15)
    assert math.atan2(q_pin[5], q_pin[4]) == pytest.approx(-3.0, abs=1e-15)


def pin_difference(robot, q_pin):
    import pinocchio as pin

    return pin.difference(robot.model, q_pin, pin.normalize(robot.model, q_pin))


def test_unknown_frame_is_named(robot):
    with pytest.raises(mp.RobotDescriptionError, match="no_such_frame"):
        robot.frame_in_world(np.zeros(5), "no_such_frame")


# --- bad robot descriptions -------------------------------------------------


def _edited_urdf(tmp_path: Path, old: str, new: str) -> Path:
    text = default_urdf_path().read_text()
    assert old in text, old
    path = tmp_path / "edited.urdf"
    path.write_text(text.replace(old, new, 1))
    return path


def test_missing_file_is_named(tmp_path):
    missing = tmp_path / "nope.urdf"
    with pytest.raises(mp.RobotDescriptionError, match="nope.urdf.*not found"):
        mp.load_robot(missing)


def test_malformed_file_is_named(tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(mp.RobotDescriptionError, match="broken.urdf"):
        mp.load_robot(path)


def test_missing_link_is_named(tmp_path):
    path = _edited_urdf(tmp_path, '<link name="arm_tip"/>', "")
    with pytest.raises(mp.RobotDescriptionError, match="arm_tip"):
        mp.load_robot(path)


def test_wrong_joint_type_is_named(tmp_path):
    path = _edited_urdf(
        tmp_path,
        '<joint name="tilt" type="revolute">',
        '<joint name="tilt" type="continuous">',
    )
    with pytest.raises(mp.RobotDescriptionError, match="'tilt'.*continuous.*revolute"):
        mp.load_robot(path)


def test_wrong_joint_axis_is_named(tmp_path):
    path = _edited_urdf(tmp_path, '<axis xyz="0 -1 0"/>', '<axis xyz="0 1 0"/>')
    with pytest.raises(mp.RobotDescriptionError, match="'tilt'.*axis"):
        mp.load_robot(path)


def test_offset_pan_axis_is_rejected(tmp_path):
    path = _edited_urdf(
        tmp_path,
        '<origin xyz="0 0 0.45" rpy="0 0 0"/>',
        '<origin xyz="0.1 0 0.45" rpy="0 0 0"/>',
    )
    with pytest.raises(mp.RobotDescriptionError, match="'pan'.*above"):
        mp.load_robot(path)


def test_missing_wheel_is_named(tmp_path):
    path = _edited_urdf(tmp_path, 'visual name="wheel_right"', 'visual name="wheel_r"')
    with pytest.raises(mp.RobotDescriptionError, match="wheel_right"):
        mp.load_robot(path)


def test_asymmetric_arm_loads_but_refuses_the_hand_model(tmp_path):
    path = _edited_urdf(
        tmp_path, 'iyy="0.030" iyz="0" izz="0.030"', 'iyy="0.030" iyz="0" izz="0.031"'
    )
    robot = mp.load_robot(path)  # Pinocchio handles any rigid body
    with pytest.raises(mp.ModelAssumptionError, match="'arm'.*symmetric"):
        robot.require_hand_model()


def test_default_robot_satisfies_the_hand_model(robot):
    """The raw URDF has the layout Eqs. 15-17 assume (arm inertia symmetric
    about its axis, no products of inertia, centre of mass on the axis), the
    check accepts it, and the hand model built on it is Pinocchio's."""
    inertial = _link(_xml(), "arm").find("inertial")
    inertia = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
    assert inertia["iyy"] == inertia["izz"] > inertia["ixx"] > 0.0
    assert inertia["ixy"] == inertia["ixz"] == inertia["iyz"] == 0.0
    com = [float(v) for v in inertial.find("origin").get("xyz").split()]
    assert com[0] > 0.0 and com[1:] == [0.0, 0.0]
    assert robot.require_hand_model() is None
    q, v, a = np.array([0, 0, 0.3, 0.4, 0.5]), np.array([0, 0, 0, 1, 2.0]), np.zeros(3)
    m_pin, h_pin = arm_matrices(robot, q, v, a)
    m_hand, h_hand = arm_matrices(robot, q, v, a, method="analytic")
    np.testing.assert_allclose(m_hand, m_pin, rtol=0, atol=1e-15)
    np.testing.assert_allclose(h_hand, h_pin, rtol=0, atol=1e-14)


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        ('<mass value="4.0"/>', '<mass value="nan"/>', "'arm'.*finite mass > 0"),
        ('<mass value="4.0"/>', '<mass value="-4.0"/>', "'arm'.*finite mass > 0"),
        (
            '<origin xyz="0.15 0 0" rpy="0 0 0"/>\n      <mass value="4.0"/>',
            '<origin xyz="0 0 0" rpy="0 0 0"/>\n      <mass value="4.0"/>',
            "C = 0",
        ),
        (
            '<cylinder radius="0.10" length="0.05"/>',
            '<cylinder radius="0" length="0.05"/>',
            "wheel_left.*R_w > 0",
        ),
    ],
)
def test_unphysical_parameters_are_named(tmp_path, old, new, match):
    path = _edited_urdf(tmp_path, old, new)
    with pytest.raises(mp.RobotDescriptionError, match=match):
        mp.load_robot(path)


def test_arm_without_axial_inertia_is_accepted(tmp_path):
    """The paper's own arm (no spin inertia) loads, and both models agree."""
    path = _edited_urdf(tmp_path, 'ixx="0.00125"', 'ixx="0"')
    robot = mp.load_robot(path)
    assert robot.parameters.arm_axial_inertia == 0.0
    q, v, a = (
        np.array([0, 0, 0.3, 0.4, 0.5]),
        np.array([0, 0, 0, 1.0, 2.0]),
        np.zeros(3),
    )
    m_pin, h_pin = arm_matrices(robot, q, v, a)
    m_hand, h_hand = arm_matrices(robot, q, v, a, method="analytic")
    np.testing.assert_allclose(m_pin, m_hand, atol=1e-14)
    np.testing.assert_allclose(h_pin, h_hand, atol=1e-12)
    # The edit took effect: m11 lost the axial inertia times sin^2(tilt).
    m_default, _ = arm_matrices(mp.load_robot(), q, v, a)
    assert m_default[0, 0] - m_pin[0, 0] == pytest.approx(
        0.00125 * math.sin(0.5) ** 2, rel=1e-12
    )


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        (
            '<limit lower="-0.5" upper="1.5707963267948966" effort="30" '
            'velocity="10"/>',
            '<limit lower="1.0" upper="0.5" effort="30" velocity="10"/>',
            "'tilt'.*lower limit 1.0",
        ),
        (
            '<limit effort="30" velocity="10"/>',
            '<limit velocity="10"/>',
            "'pan'.*effort",
        ),
        (
            '<geometry><box size="0.02 0.07 0.07"/></geometry>',
            '<geometry><mesh filename="missing.stl"/></geometry>',
            "edited.urdf",
        ),
    ],
)
def test_bad_limits_and_meshes_are_named(tmp_path, old, new, match):
    path = _edited_urdf(tmp_path, old, new)
    with pytest.raises(mp.RobotDescriptionError, match=match):
        mp.load_robot(path)
