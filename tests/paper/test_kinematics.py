"""D-H chain (Table 1, Eqs. 1-3) against Pinocchio and yourdfpy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mobile_pointer.paper.dh import (
    WORLD_FROM_DH_BASE,
    dh_end_effector_in_world,
    dh_table,
    dh_transform,
    tip_in_world_from_dh,
)
from mobile_pointer.robot import CONFIGURATION_NAMES, PLATFORM_JOINTS


def _random_configurations(count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-50.0, 50.0, count),
            rng.uniform(-50.0, 50.0, count),
            rng.uniform(-4 * math.pi, 4 * math.pi, count),
            rng.uniform(-4 * math.pi, 4 * math.pi, count),
            rng.uniform(-0.5, 0.5 * math.pi, count),
        ]
    )


def test_dh_transform_is_eq_1():
    """Eq. 1 as the product of its four elementary motions."""
    a, alpha, d, theta = 0.7, -1.1, 0.3, 2.2

    def rot(axis, angle):
        c, s = math.cos(angle), math.sin(angle)
        m = np.eye(4)
        i, j = {"x": (1, 2), "z": (0, 1)}[axis]
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m

    def trans(axis, dist):
        m = np.eye(4)
        m["xyz".index(axis), 3] = dist
        return m

    expected = rot("z", theta) @ trans("z", d) @ trans("x", a) @ rot("x", alpha)
    np.testing.assert_allclose(dh_transform(a, alpha, d, theta), expected, atol=1e-15)


def test_first_two_rows_bring_the_base_frame_parallel_to_the_world(params):
    q = np.array([3.0, -4.0, 0.0, 0.0, 0.0])
    rows = dh_table(q, params)
    frame_2 = WORLD_FROM_DH_BASE @ dh_transform(*rows[0]) @ dh_transform(*rows[1])
    expected = np.eye(4)
    expected[:3, 3] = [3.0, -4.0, 0.0]
    np.testing.assert_allclose(frame_2, expected, atol=1e-15)


def test_dh_equals_pinocchio_and_yourdfpy(robot, params):
    """>= 200 random configurations, to 1e-12."""
    names = (*PLATFORM_JOINTS, "pan", "tilt")
    assert len(names) == len(CONFIGURATION_NAMES)
    for q in _random_configurations(250, seed=1):
        dh = tip_in_world_from_dh(q, params)
        pin_pose = robot.frame_in_world(q, "arm_tip")
        robot.urdf.update_cfg(dict(zip(names, q, strict=True)))
        urdf_pose = robot.urdf.get_transform("arm_tip", "world")
        np.testing.assert_allclose(dh, pin_pose, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dh, urdf_pose, rtol=0, atol=1e-12)


def test_dh_tool_frame_axes(params):
    """Frame 5: x along the arm (elevation tilt), z along the tilt axis (right)."""
    q = np.array([0.0, 0.0, 0.0, 0.0, 0.3])
    pose = dh_end_effector_in_world(q, params)
    np.testing.assert_allclose(
        pose[:3, 0], [math.cos(0.3), 0, math.sin(0.3)], atol=1e-15
    )
    np.testing.assert_allclose(pose[:3, 2], [0, -1, 0], atol=1e-15)
    expected_tip = [
        params.arm_length * math.cos(0.3),
        0.0,
        params.pivot_height + params.arm_length * math.sin(0.3),
    ]
    np.testing.assert_allclose(pose[:3, 3], expected_tip, atol=1e-15)


@pytest.mark.parametrize("pan", [0.0, 1.0, -2.5])
def test_pan_is_relative_to_heading(params, pan):
    q = np.array([1.0, 2.0, 0.7, pan, 0.0])
    direction = dh_end_effector_in_world(q, params)[:3, 0]
    np.testing.assert_allclose(
        direction, [math.cos(0.7 + pan), math.sin(0.7 + pan), 0.0], atol=1e-15
    )
