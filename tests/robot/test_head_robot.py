"""Real heads from example-robot-data: TIAGo and PR2 on a prescribed base."""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest
from support.heads import mast_urdf

import mobile_pointer as mp
from mobile_pointer.robot.head import HeadRobot, _base_model, load_head_robot
from mobile_pointer.robot.spec import CONFIGS, load_spec


@pytest.fixture(scope="module", params=["tiago", "pr2"])
def head(request):
    return load_head_robot(request.param)


def test_tiago_limits_come_from_its_urdf():
    robot = load_head_robot("tiago")
    pan, tilt = robot.arm_limits.pan, robot.arm_limits.tilt
    assert (pan.lower, pan.upper) == (-1.308996939, 1.308996939)
    assert (tilt.lower, tilt.upper) == (-1.0471975512, 0.785398163397)
    assert (pan.effort, tilt.effort, pan.velocity) == (5.197, 2.77, 3.0)
    # Wheels: the collision cylinders' radius, the joints' separation.
    assert robot.wheel_radius == 0.0985
    assert robot.track == pytest.approx(2 * 0.2022, abs=1e-12)


def test_the_reduced_model_has_the_paper_layout(head):
    names = list(head.model.names)
    assert names[1:4] == ["platform_x", "platform_y", "platform_heading"]
    assert names[4:] == [head.spec.pan_joint, head.spec.tilt_joint]
    assert head.model.nv == 5


def test_reduced_rnea_equals_the_full_models_with_the_held_joints(head):
    """Every other joint held at its posture, with zero rate and acceleration:
    the reduced model's pan/tilt torques are the full model's."""
    spec = head.spec
    full = pin.buildModelFromUrdf(str(spec.urdf))
    base, frame = _base_model()
    whole = pin.appendModel(base, full, frame, pin.SE3.Identity())
    data, reduced_data = whole.createData(), head.model.createData()
    rng = np.random.default_rng(4)
    pan_id, tilt_id = (whole.getJointId(j) for j in (spec.pan_joint, spec.tilt_joint))
    for _ in range(20):
        x, y, heading, pan, tilt = rng.uniform(-1, 1, 5)
        v5 = rng.uniform(-1, 1, 5)
        a5 = rng.uniform(-1, 1, 5)
        q = pin.neutral(whole)
        for joint, value in spec.posture.items():
            q[whole.joints[whole.getJointId(joint)].idx_q] = value
        q[0], q[1], q[2], q[3] = x, y, math.cos(heading), math.sin(heading)
        v, a = np.zeros(whole.nv), np.zeros(whole.nv)
        v[:3], a[:3] = v5[:3], a5[:3]
        for k, jid in ((3, pan_id), (4, tilt_id)):
            joint = whole.joints[jid]
            q[joint.idx_q] = (pan, tilt)[k - 3]
            v[joint.idx_v], a[joint.idx_v] = v5[k], a5[k]
        tau = pin.rnea(whole, data, q, v, a)
        qr = head.to_pinocchio([x, y, heading, pan, tilt])
        tau_r = pin.rnea(head.model, reduced_data, qr, v5, a5)
        for k, jid in ((3, pan_id), (4, tilt_id)):
            assert tau_r[k] == pytest.approx(tau[whole.joints[jid].idx_v], abs=1e-10)


def _edited(tmp_path, **changes):
    text = (CONFIGS / "tiago.toml").read_text()
    for key, value in changes.items():
        text = text.replace(
            next(line for line in text.splitlines() if line.startswith(f"{key} =")),
            f'{key} = "{value}"',
        )
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return path


def test_a_joint_that_does_not_exist_is_named(tmp_path):
    path = _edited(tmp_path, pan_joint="head_7_joint")
    with pytest.raises(mp.RobotDescriptionError, match="pan_joint.*head_7_joint"):
        HeadRobot(load_spec(path))


def test_a_tilt_axis_parallel_to_the_pan_axis_is_named(tmp_path):
    """Both about the vertical: the tilt could never raise the camera."""
    config = mast_urdf(tmp_path, (0.0, 0.0, 1.0), (0.0, 0.0, 1.0))
    with pytest.raises(mp.RobotDescriptionError, match="tilt_joint.*pan axis"):
        HeadRobot(load_spec(config))


def test_a_prismatic_joint_is_no_tilt_joint(tmp_path):
    # TIAGo's torso lifts: it is below the head, and no rotation.
    path = _edited(tmp_path, pan_joint="torso_lift_joint", tilt_joint="head_2_joint")
    with pytest.raises(mp.RobotDescriptionError, match="must be revolute"):
        HeadRobot(load_spec(path))


def test_unknown_config_names_and_keys_are_refused(tmp_path):
    with pytest.raises(mp.RobotConfigError, match="shipped.*tiago"):
        load_spec("tiag0")
    path = tmp_path / "r.toml"
    path.write_text("colour = 'red'\n" + (CONFIGS / "tiago.toml").read_text())
    with pytest.raises(mp.RobotConfigError, match="colour.*unknown key") as info:
        load_spec(path)
    assert info.value.name == f"{path}: colour"


@pytest.mark.parametrize(
    ("line", "named", "valid"),
    [
        ("wheel_radius = -0.1", "wheel_radius", "[0.0001, 100] m"),
        ("pointing_axis = 'up'", "pointing_axis", "'+z'"),
        ("wheels = ['a']", "wheels", "a list of 0 or 2 joint names"),
        ("track = 'wide'", "track", "a number in [0.0001, 100] m"),
    ],
)
def test_config_values_are_checked_by_their_key(tmp_path, line, named, valid):
    """The bound written once in RobotConfigFile makes the message."""
    text = (CONFIGS / "tiago.toml").read_text()
    if re.search(rf"^{named} = ", text, re.M):
        text = re.sub(rf"^{named} = .*$", line, text, flags=re.M)
    else:
        text = text.replace("[posture]", f"{line}\n[posture]")
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises(mp.RobotConfigError) as info:
        load_spec(path)
    assert info.value.name == f"{path}: {named}"
    assert valid in info.value.valid


def test_a_config_without_a_required_key_names_it(tmp_path):
    text = (
        (CONFIGS / "tiago.toml").read_text().replace('pan_joint = "head_1_joint"\n', "")
    )
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises(mp.RobotConfigError, match="pan_joint.*missing"):
        load_spec(path)


@pytest.mark.parametrize("special", ["/dev/zero", "fifo"])
def test_a_config_that_is_no_regular_file_is_refused_unread(tmp_path, special):
    import os

    if special == "fifo":
        special = str(tmp_path / "fifo.toml")
        os.mkfifo(special)
    with pytest.raises(mp.RobotConfigError, match="not a regular file"):
        load_spec(special)
