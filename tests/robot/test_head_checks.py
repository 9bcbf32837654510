"""A robot config is checked as a head: its chain, its joints' axes, its URDF.

The pointing is checked independently: the camera's axis, by Pinocchio's
forward kinematics of the IK's solution, passes through the target.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from support.heads import mast_urdf

import mobile_pointer as mp
from mobile_pointer.motion import PlatformState
from mobile_pointer.pointing import HeadPointingIK
from mobile_pointer.robot.spec import CONFIGS


def _config(tmp_path: Path, **changes: str) -> Path:
    """TIAGo's config with some keys changed."""
    lines = []
    for line in (CONFIGS / "tiago.toml").read_text().splitlines():
        key = line.split(" = ", 1)[0]
        lines.append(f'{key} = "{changes.pop(key)}"' if key in changes else line)
    path = tmp_path / "robot.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _pointing_error(robot: mp.Robot, target: np.ndarray, q: np.ndarray) -> float:
    """Angle between the pointing axis (FK of q) and the line to the target."""
    pose = pin.SE3(robot.frame_in_world(q))
    axis = pose.rotation @ robot.pointing_axis
    to_target = target - pose.translation
    # atan2, not acos: acos(1 - 1 ulp) is 2e-8, above the tests' 1e-9.
    return math.atan2(np.linalg.norm(np.cross(axis, to_target)), axis @ to_target)


def test_a_tilt_joint_beside_the_pan_joint_is_refused(tmp_path):
    """It ran and reported tolerance_met before: a wheel is no tilt joint."""
    path = _config(tmp_path, tilt_joint="wheel_left_joint")
    with pytest.raises(mp.RobotDescriptionError, match="moved by the pan joint"):
        mp.load_robot(path)


def test_a_pointing_frame_off_the_head_is_refused(tmp_path):
    path = _config(tmp_path, pointing_frame="base_link")
    with pytest.raises(mp.RobotDescriptionError, match="moved by the tilt joint"):
        mp.load_robot(path)


def test_a_fixed_joint_named_as_a_wheel_is_called_so(tmp_path):
    text = (
        (CONFIGS / "tiago.toml")
        .read_text()
        .replace('"wheel_left_joint"', '"base_imu_joint"')
    )
    path = tmp_path / "robot.toml"
    path.write_text(text)
    with pytest.raises(mp.RobotDescriptionError, match="a fixed joint, not a moving"):
        mp.load_robot(path)


@pytest.mark.parametrize(
    ("pan_axis", "tilt_axis"),
    [
        ((0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),  # tilt along -y: "not revolute" before
        ((0.01, 0.0, 1.0), (0.0, 1.0, 0.0)),  # pan a little off the vertical
        ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0)),  # pan clockwise
    ],
)
def test_heads_of_any_revolute_axes_load_and_point(tmp_path, pan_axis, tilt_axis):
    robot = mp.load_robot(mast_urdf(tmp_path, pan_axis, tilt_axis))
    ik = HeadPointingIK(robot, [4.0, 3.0, 2.5])
    target = np.array([4.0, 3.0, 2.5])
    for heading in (0.0, 1.2, -2.5):
        platform = PlatformState(0.0, 0.5, -0.3, heading, 0.0, 0.0, 0.0, 0.0)
        q = ik.solve(platform, target).copy()
        assert _pointing_error(robot, target, q) < 1e-9


def test_a_horizontal_pan_axis_is_refused(tmp_path):
    """A TALOS-like head_1_joint about y pans nothing: the vertical is needed."""
    with pytest.raises(mp.RobotDescriptionError, match="from the vertical"):
        mp.load_robot(mast_urdf(tmp_path, (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)))


@pytest.mark.parametrize(
    "content", [Path("/etc/passwd").read_bytes(), bytes(range(256)) * 8, b"<a/>"]
)
def test_a_urdf_that_is_no_urdf_is_refused(tmp_path, content):
    (tmp_path / "bad.urdf").write_bytes(content)
    text = (CONFIGS / "tiago.toml").read_text()
    text = "\n".join(
        'urdf = "bad.urdf"' if line.startswith("urdf = ") else line
        for line in text.splitlines()
    )
    path = tmp_path / "robot.toml"
    path.write_text(text + "\n")
    with pytest.raises(mp.RobotDescriptionError, match="not a URDF"):
        mp.load_robot(path)
