"""The hand-written camera mast (``examples/mast/``): shapes, limits, pointing.

Everything is read from the URDF directly (XML, and Pinocchio on the whole
file) and compared with what the package makes of its robot config.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import mobile_pointer as mp

ROOT = Path(__file__).resolve().parents[1]
MAST = ROOT / "examples" / "mast"
URDF = MAST / "mast.urdf"
CONFIG = MAST / "mast.toml"
SCENARIO = ROOT / "examples" / "mast_scenario.toml"
TREE = ET.parse(URDF).getroot()


def _joint(name):
    (element,) = [j for j in TREE.iter("joint") if j.get("name") == name]
    return element


def _xyz(element, attribute="xyz"):
    return np.array([float(v) for v in element.get(attribute).split()])


def _shape_inertia(mass, geometry):
    """The solid shape's principal moments about its centre [kg m^2]."""
    if (box := geometry.find("box")) is not None:
        a, b, c = _xyz(box, "size")
        return mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    if (cylinder := geometry.find("cylinder")) is not None:
        r, h = float(cylinder.get("radius")), float(cylinder.get("length"))
        side = mass / 12 * (3 * r * r + h * h)
        return np.array([side, side, mass * r * r / 2])
    r = float(geometry.find("sphere").get("radius"))
    return np.full(3, 0.4 * mass * r * r)


@pytest.fixture(scope="module")
def mast():
    return mp.load_robot(CONFIG)


@pytest.fixture(scope="module")
def run(mast):
    scenario = mp.load_scenario(SCENARIO)
    return mp.simulate(mast, scenario, gains="optimal"), scenario


def test_every_inertia_is_its_shapes_at_its_centre():
    links = [link for link in TREE.iter("link") if link.find("inertial") is not None]
    assert len(links) == 8
    masses = {}
    for link in links:
        inertial = link.find("inertial")
        mass = float(inertial.find("mass").get("value"))
        masses[link.get("name")] = mass
        visual = link.find("visual")
        moments = _shape_inertia(mass, visual.find("geometry"))
        origin = visual.find("origin")
        rpy = _xyz(origin, "rpy") if origin is not None else np.zeros(3)
        if rpy[0]:  # a wheel: its cylinder turned about x, so its axis along y
            assert rpy[0] == pytest.approx(math.pi / 2)
            moments = moments[[0, 2, 1]]
        tensor = inertial.find("inertia")
        given = [float(tensor.get(k)) for k in ("ixx", "iyy", "izz")]
        np.testing.assert_allclose(given, moments, atol=5e-7, err_msg=link.get("name"))
        for k in ("ixy", "ixz", "iyz"):
            assert float(tensor.get(k)) == 0.0
        centre = inertial.find("origin")
        shape_centre = _xyz(origin) if origin is not None else np.zeros(3)
        np.testing.assert_allclose(_xyz(centre), shape_centre)
    assert masses["chassis"] == 40.0
    assert sum(masses.values()) == pytest.approx(53.2)


def test_the_config_gives_the_urdfs_joints_limits_and_wheels(mast):
    assert mast.name == "mast"
    assert tuple(mast.arm_joints) == ("mast_pan_joint", "mast_tilt_joint")
    for joint, limits in zip(mast.arm_joints, mast.arm_limits, strict=True):
        limit = _joint(joint).find("limit")
        assert limits.lower == float(limit.get("lower"))
        assert limits.upper == float(limit.get("upper"))
        assert limits.effort == float(limit.get("effort"))
        assert limits.velocity == float(limit.get("velocity"))
    pan, tilt = mast.arm_limits
    assert math.degrees(pan.upper) == pytest.approx(170.0)
    assert math.degrees(pan.lower) == pytest.approx(-170.0)
    assert math.degrees(tilt.lower) == pytest.approx(-60.0)
    assert math.degrees(tilt.upper) == pytest.approx(80.0)
    left, right = (
        _xyz(_joint(f"wheel_{side}_joint").find("origin")) for side in ("left", "right")
    )
    assert mast.track == pytest.approx(left[1] - right[1]) == pytest.approx(0.56)
    assert mast.wheel_radius == 0.10
    assert mast.wheel_speed_limit == 12.0


def test_the_axes_are_offset_and_the_camera_sits_ahead_and_above():
    """Pinocchio on the whole URDF: pan vertical, tilt across it and 4 cm ahead
    of it, the camera 10 cm ahead of and 6 cm above the tilt axis."""
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    pan = data.oMi[model.getJointId("mast_pan_joint")]
    tilt = data.oMi[model.getJointId("mast_tilt_joint")]
    camera = data.oMf[model.getFrameId("camera_optical_frame")]
    np.testing.assert_allclose(pan.translation, [-0.15, 0.0, 1.50], atol=1e-12)
    np.testing.assert_allclose(
        tilt.translation - pan.translation, [0.04, 0.0, 0.14], atol=1e-12
    )
    np.testing.assert_allclose(
        camera.translation - tilt.translation, [0.10, 0.0, 0.06], atol=1e-12
    )
    np.testing.assert_allclose(camera.rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-12)
    assert _xyz(_joint("mast_pan_joint").find("axis")).tolist() == [0, 0, 1]
    assert _xyz(_joint("mast_tilt_joint").find("axis")).tolist() == [0, -1, 0]


PAN_AXIS, TILT_AXIS = '<axis xyz="0 0 1"/>', '<axis xyz="0 -1 0"/>'


@pytest.mark.parametrize(
    ("key", "value", "urdf_edit", "message"),
    [
        ("pointing_frame", "chassis", None, "must be moved by the tilt joint"),
        ("tilt_joint", "wheel_left_joint", None, "must be moved by the pan joint"),
        (None, None, (PAN_AXIS, '<axis xyz="1 0 0"/>'), "degrees from the vertical"),
        (None, None, (TILT_AXIS, PAN_AXIS), "turns about the pan axis"),
        ("base_link", "chassis", None, "must be the URDF's root link"),
    ],
)
def test_the_head_checks_refuse_a_wrong_mast(tmp_path, key, value, urdf_edit, message):
    """A wrong key in the config, or a pan axis that is not (near) vertical or
    a tilt axis along the pan's in the URDF, is refused by name."""
    urdf = URDF.read_text()
    if urdf_edit:  # each axis is written once in the URDF
        assert urdf.count(urdf_edit[0]) == 1
        urdf = urdf.replace(*urdf_edit)
    (tmp_path / "mast.urdf").write_text(urdf)
    lines = [
        f'{key} = "{value}"' if key and line.startswith(f"{key} =") else line
        for line in CONFIG.read_text().splitlines()
    ]
    wrong = tmp_path / "wrong.toml"
    wrong.write_text("\n".join(lines) + "\n")
    with pytest.raises(mp.RobotDescriptionError, match=message):
        mp.load_robot(wrong)


def _camera_rays(model, data, columns, pan, tilt):
    """The optical frame's origin and +z in the world, per sample."""
    frame = model.getFrameId("camera_optical_frame")
    q = pin.neutral(model)
    i_pan = model.joints[model.getJointId("mast_pan_joint")].idx_q
    i_tilt = model.joints[model.getJointId("mast_tilt_joint")].idx_q
    origins, axes = [], []
    for x, y, heading, p, t in zip(
        columns["x"], columns["y"], columns["heading"], pan, tilt, strict=True
    ):
        q[i_pan], q[i_tilt] = p, t
        pin.framesForwardKinematics(model, data, q)
        base = pin.SE3(pin.utils.rotate("z", heading), np.array([x, y, 0.0]))
        world = base * data.oMf[frame]
        origins.append(world.translation)
        axes.append(world.rotation[:, 2])
    return np.array(origins), np.array(axes)


def test_the_desired_angles_put_the_camera_axis_through_the_target(run):
    """FK of the IK result, by Pinocchio on the whole URDF, hits the target;
    and the run's line-of-sight error is the actual angles' miss."""
    result, scenario = run
    c = result.columns
    step = slice(None, None, 25)
    columns = {k: c[k][step] for k in ("x", "y", "heading")}
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    target = np.array(scenario.target.position)
    origins, axes = _camera_rays(
        model, data, columns, c["pan_des"][step], c["tilt_des"][step]
    )
    to_target = target - origins
    along = np.einsum("ij,ij->i", to_target, axes)
    miss = np.linalg.norm(to_target - along[:, None] * axes, axis=1)
    assert len(miss) == 41
    assert np.all(along > 6.0)  # towards the target: 9.7 m away at first, 6.1 at last
    assert miss.max() < 1e-9  # [m]
    origins, axes = _camera_rays(model, data, columns, c["pan"][step], c["tilt"][step])
    to_target = target - origins
    across = np.linalg.norm(np.cross(axes, to_target), axis=1)
    angle = np.arctan2(across, np.einsum("ij,ij->i", to_target, axes))
    np.testing.assert_allclose(
        angle, c["line_of_sight_error"][step], atol=1e-12, rtol=1e-6
    )
    assert result.unreachable_time == 0.0
    assert c["tilt_des"].min() > 0.2  # the camera looks up at the window


def test_the_example_run_stays_inside_the_masts_limits(run, mast):
    result, _ = run
    summary = mp.summarize(result)
    for joint in ("pan", "tilt"):
        limits = getattr(mast.arm_limits, joint)
        assert getattr(summary.peak_torque, joint) < 0.1 * limits.effort
        assert getattr(summary.peak_rate, joint) < 0.2 * limits.velocity
    assert summary.tolerance_met_at_tf
    assert result.platform.peak_wheel_speed < mast.wheel_speed_limit
