"""A small pan/tilt mast on a two-wheeled base, written as URDF for the tests.

Its axes and layout are parameters, so a test can make the heads a real
robot may have: an axis along -y, a pan axis a little off the vertical,
offsets between the axes and the camera, a camera looking sideways.
"""

from __future__ import annotations

import math
from pathlib import Path

HALF_PI = math.pi / 2


def _vector(values: tuple[float, float, float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def mast_urdf(
    folder: Path,
    pan_axis: tuple[float, float, float] = (0.0, 0.0, 1.0),
    tilt_axis: tuple[float, float, float] = (0.0, 1.0, 0.0),
    camera_rpy: tuple[float, float, float] = (
        -1.5707963267948966,
        0.0,
        -1.5707963267948966,
    ),
    tilt_offset: tuple[float, float, float] = (0.05, 0.0, 0.12),
    name: str = "mast",
) -> Path:
    """Write ``folder/<name>.urdf`` and ``folder/<name>.toml``; return the config.

    The camera's optical frame looks along its +z (as ROS cameras do); with
    the default ``camera_rpy`` that is the tilt link's +x, ahead at rest.
    """
    urdf = folder / f"{name}.urdf"
    inertial = (
        '<inertial><mass value="{m}"/><origin xyz="{c}"/>'
        '<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>'
    )

    def link(
        link_name: str, mass: float, centre: str = "0 0 0", shape: str = ""
    ) -> str:
        visual = f"<visual>{shape}</visual>" if shape else ""
        body = inertial.format(m=mass, c=centre, i=0.01 * mass)
        return f'<link name="{link_name}">{body}{visual}</link>'

    wheel = '<geometry><cylinder radius="0.1" length="0.04"/></geometry>'
    urdf.write_text(
        f"""<?xml version="1.0"?>
<robot name="{name}">
  <link name="base_footprint"/>
  {link("base_link", 20.0, "0 0 0.2", '<geometry><box size="0.6 0.4 0.3"/></geometry>')}
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.1"/>
  </joint>
  {link("wheel_left_link", 1.0, shape=wheel)}
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_left_link"/>
    <origin xyz="0 0.2 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="10" velocity="20"/>
  </joint>
  {link("wheel_right_link", 1.0, shape=wheel)}
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_right_link"/>
    <origin xyz="0 -0.2 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="10" velocity="20"/>
  </joint>
  {link("mast_link", 2.0, "0 0 0.4")}
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/><child link="mast_link"/><origin xyz="-0.1 0 0.15"/>
  </joint>
  {link("pan_link", 0.8, "0.02 0 0.05")}
  <joint name="pan_joint" type="revolute">
    <parent link="mast_link"/><child link="pan_link"/>
    <origin xyz="0 0 0.8"/><axis xyz="{_vector(pan_axis)}"/>
    <limit lower="-2.8" upper="2.8" effort="6" velocity="3"/>
  </joint>
  {link("tilt_link", 0.6, "0.06 0 0.02")}
  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/><child link="tilt_link"/>
    <origin xyz="{_vector(tilt_offset)}"/><axis xyz="{_vector(tilt_axis)}"/>
    <limit lower="-1.2" upper="1.2" effort="4" velocity="3"/>
  </joint>
  <link name="camera_link"/>
  <joint name="camera_joint" type="fixed">
    <parent link="tilt_link"/><child link="camera_link"/><origin xyz="0.08 0.02 0.03"/>
  </joint>
  <link name="camera_optical_frame"/>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/><child link="camera_optical_frame"/>
    <origin rpy="{_vector(camera_rpy)}"/>
  </joint>
</robot>
"""
    )
    config = folder / f"{name}.toml"
    config.write_text(
        f"""name = "{name}"
urdf = "{urdf.name}"
pan_joint = "pan_joint"
tilt_joint = "tilt_joint"
pointing_frame = "camera_optical_frame"
pointing_axis = "+z"
base_link = "base_footprint"
wheels = ["wheel_left_joint", "wheel_right_joint"]
"""
    )
    return config
