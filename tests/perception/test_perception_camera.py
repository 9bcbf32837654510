"""The pinhole camera: its settings, projection, image and mounting."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.heads import mast_urdf

import mobile_pointer as mp
from mobile_pointer.errors import InvalidInputError, RobotDescriptionError
from mobile_pointer.perception import OPTICAL, CameraModel, mounting


@pytest.mark.parametrize(
    ("key", "value", "valid"),
    [
        ("rate", 0.0, "> 0 Hz"),
        ("rate", -30.0, "> 0 Hz"),
        ("rate", math.nan, "> 0 Hz"),
        ("rate", math.inf, "> 0 Hz"),
        ("rate", "30", "> 0 Hz"),
        ("rate", True, "> 0 Hz"),
        ("latency", -0.01, ">= 0 s"),
        ("latency", math.inf, ">= 0 s"),
        ("image_size", (0, 480), "two integers > 0 px"),
        ("image_size", (640,), "two integers > 0 px"),
        ("image_size", (640.5, 480), "two integers > 0 px"),
        ("image_size", (True, 480), "two integers > 0 px"),
        ("image_size", "ab", "two integers > 0 px"),
        ("focal_length", math.nan, "> 0 px"),
        ("focal_length", 0.0, "> 0 px"),
        ("focal_length", math.inf, "> 0 px"),
        ("pixel_noise", -1.0, ">= 0 px"),
        ("pixel_noise", math.inf, ">= 0 px"),
        ("depth_noise", -1e-3, "or inf (bearing-only)"),
        ("depth_noise", math.nan, "or inf (bearing-only)"),
        ("dropout", -0.1, "[0, 1]"),
        ("dropout", 1.1, "[0, 1]"),
        ("dropout", math.nan, "[0, 1]"),
        ("mounting", (1, 0, 0, 0, 1, 0, 0, 0, -1), "determinant +1"),
        ("mounting", (1, 0, 0, 0, 1, 0), "a rotation"),
        ("mounting", (2, 0, 0, 0, 1, 0, 0, 0, 1), "orthonormal"),
    ],
)
def test_a_bad_setting_is_named_with_its_range(key, value, valid):
    with pytest.raises(InvalidInputError) as caught:
        CameraModel(**{key: value})
    assert caught.value.name == key
    assert valid in str(caught.value)


def test_settings_are_normalised_and_the_field_of_view_derived():
    camera = CameraModel(
        rate=15, image_size=np.array([640, 480]), focal_length=525, depth_noise=math.inf
    )
    assert camera.rate == 15.0 and isinstance(camera.rate, float)
    assert camera.image_size == (640, 480)
    assert camera.bearing_only and camera.period == pytest.approx(1 / 15)
    assert camera.principal_point == (320.0, 240.0)
    # Independent: the image's right edge is the ray at half the field of view.
    half = camera.field_of_view / 2
    u, v = camera.project(np.array([3.0 * math.tan(half), 0.0, 3.0]))
    assert u == pytest.approx(640.0, abs=1e-9) and v == pytest.approx(240.0)
    _, v = camera.project(
        np.array([0.0, 3.0 * math.tan(camera.vertical_field_of_view / 2), 3.0])
    )
    assert v == pytest.approx(480.0, abs=1e-9)
    assert math.degrees(camera.field_of_view) == pytest.approx(62.7, abs=0.05)


def test_project_and_back_project_are_inverse():
    camera = CameraModel(image_size=(800, 600), focal_length=610.0)
    rng = np.random.default_rng(0)
    points = rng.uniform([-3, -2, 0.2], [3, 2, 9], size=(500, 3))
    u, v = camera.project(points)
    np.testing.assert_allclose(
        camera.back_project(u, v, points[:, 2]), points, rtol=0, atol=1e-12
    )
    pixels = rng.uniform([0, 0], [800, 600], size=(500, 2))
    depth = rng.uniform(0.3, 8.0, size=500)
    again = camera.project(camera.back_project(pixels[:, 0], pixels[:, 1], depth))
    np.testing.assert_allclose(np.column_stack(again), pixels, rtol=0, atol=1e-9)


def test_the_optical_axis_is_the_image_centre_and_the_axes_are_right_down():
    camera = CameraModel(image_size=(640, 480), focal_length=525.0)
    assert camera.project(np.array([0.0, 0.0, 2.5])) == (320.0, 240.0)
    u, v = camera.project(np.array([[0.1, 0.0, 2.0], [0.0, 0.1, 2.0]]))
    assert u[0] > 320.0 and v[0] == 240.0  # +x: right
    assert u[1] == 320.0 and v[1] > 240.0  # +y: down


def test_in_view_is_in_front_and_inside_the_image():
    camera = CameraModel(image_size=(640, 480), focal_length=525.0)
    edge = 320.0 / 525.0  # x/z of the right edge
    points = np.array(
        [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],  # behind
            [0.0, 0.0, 0.0],  # at the centre of projection
            [edge * 0.999, 0.0, 1.0],
            [edge * 1.001, 0.0, 1.0],
            [-edge * 1.001, 0.0, 1.0],
            [0.0, 240.0 / 525.0 * 1.001, 1.0],
        ]
    )
    np.testing.assert_array_equal(
        camera.in_view(points), [True, False, False, True, False, False, False]
    )
    u, _ = camera.project(points[1])
    assert math.isnan(u)


def test_the_paper_robot_sees_an_upright_image_at_pan_and_tilt_zero():
    robot = mp.load_robot("paper")
    camera = CameraModel(mounting=mounting(robot))
    for heading in (0.0, 1.0, -2.5):
        q = np.array([[0.7, -0.4, heading, 0.0, 0.0]])
        frames = robot.pointing_frames(q)
        origin, rotation = frames.origin[0], frames.rotation[0]
        ahead = origin + 3.0 * (rotation @ robot.pointing_axis)
        left = np.array([-math.sin(heading), math.cos(heading), 0.0])
        u, v = camera.project(
            camera.to_camera(
                origin, rotation, np.stack([ahead, ahead + np.array([0.0, 0.0, 0.3])])
            )
        )
        assert u[1] == pytest.approx(320.0, abs=1e-9) and v[1] < 240.0  # up is up
        u, v = camera.project(camera.to_camera(origin, rotation, ahead + 0.3 * left))
        assert u < 320.0 and v == pytest.approx(240.0, abs=1e-9)  # left is left


@pytest.mark.parametrize("name", ["tiago", "pr2"])
def test_an_optical_pointing_frame_is_mounted_as_it_is(name):
    np.testing.assert_allclose(
        mounting(mp.load_robot(name)), OPTICAL, rtol=0, atol=1e-12
    )


def test_a_pointing_axis_vertical_at_home_has_no_upright_image(tmp_path):
    looking_up = mp.load_robot(mast_urdf(tmp_path, camera_rpy=(0.0, 0.0, 0.0)))
    with pytest.raises(RobotDescriptionError, match="vertical"):
        mounting(looking_up)


def test_a_mast_camera_is_upright_at_home(tmp_path):
    robot = mp.load_robot(mast_urdf(tmp_path))
    camera = CameraModel(mounting=mounting(robot))
    frames = robot.pointing_frames(np.zeros((1, 5)))
    origin, rotation = frames.origin[0], frames.rotation[0]
    ahead = origin + 2.0 * (rotation @ robot.pointing_axis)
    u, v = camera.project(
        camera.to_camera(origin, rotation, ahead + np.array([0.0, 0.0, 0.2]))
    )
    assert u == pytest.approx(320.0, abs=1e-9) and v < 240.0
