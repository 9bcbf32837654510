<?xml version="1.0"?>
<!--
  A camera mast on a differential-drive vehicle, written by hand for
  docs/robots.md ("Adding your own robot"). Primitive geometry only (boxes,
  cylinders, a sphere); every inertia is the solid shape's about its centre:
    box a x b x c, mass m:     I = m/12 (b^2 + c^2), m/12 (a^2 + c^2), m/12 (a^2 + b^2)
    cylinder r, h (axis z):    I = m/12 (3 r^2 + h^2) twice, m r^2 / 2 about the axis
    sphere r:                  I = 2/5 m r^2
  (tests/test_robot_mast.py recomputes them from the shapes.)

  base_footprint (on the ground, midway between the wheels)
    chassis           40 kg box 0.70 x 0.46 x 0.25 m, 5 cm ground clearance
      wheel_left/right   2 kg cylinders r 0.10 m, 0.05 m wide, 0.56 m apart
      caster             0.5 kg sphere r 0.04 m, at the front
      mast               6 kg tube r 0.04 m, 1.20 m tall, at the chassis' rear
        mast_pan_joint   about z, +-170 deg, 15 N m, 2 rad/s
          pan_motor      1.5 kg cylinder r 0.06 m, 0.10 m tall
            mast_tilt_joint   about -y (positive looks up), 4 cm ahead of the
                              pan axis and 14 cm above the pan joint;
                              -60..+80 deg, 10 N m, 2 rad/s
              tilt_bracket    0.8 kg box 0.08 x 0.16 x 0.10 m
                camera_link   0.4 kg box 0.05 x 0.12 x 0.05 m, 10 cm ahead of
                              and 6 cm above the tilt axis (x forward)
                  camera_optical_frame   +z forward, x right, y down
-->
<robot name="mast">
  <material name="olive"><color rgba="0.42 0.45 0.30 1"/></material>
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="grey"><color rgba="0.60 0.62 0.65 1"/></material>
  <material name="orange"><color rgba="0.95 0.50 0.10 1"/></material>

  <link name="base_footprint"/>

  <joint name="chassis_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="chassis"/>
    <origin xyz="0.10 0 0.175" rpy="0 0 0"/>
  </joint>
  <link name="chassis">
    <inertial>
      <mass value="40.0"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.913667" ixy="0" ixz="0" iyy="1.841667" iyz="0" izz="2.338667"/>
    </inertial>
    <visual>
      <geometry><box size="0.70 0.46 0.25"/></geometry>
      <material name="olive"/>
    </visual>
    <collision>
      <geometry><box size="0.70 0.46 0.25"/></geometry>
    </collision>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_left"/>
    <origin xyz="-0.10 0.28 -0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="30.0" velocity="12.0"/>
  </joint>
  <link name="wheel_left">
    <inertial>
      <mass value="2.0"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.005417" ixy="0" ixz="0" iyy="0.010000" iyz="0" izz="0.005417"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_right"/>
    <origin xyz="-0.10 -0.28 -0.075" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="30.0" velocity="12.0"/>
  </joint>
  <link name="wheel_right">
    <inertial>
      <mass value="2.0"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.005417" ixy="0" ixz="0" iyy="0.010000" iyz="0" izz="0.005417"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="caster_joint" type="fixed">
    <parent link="chassis"/>
    <child link="caster"/>
    <origin xyz="0.26 0 -0.135" rpy="0 0 0"/>
  </joint>
  <link name="caster">
    <inertial>
      <mass value="0.5"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.000320" ixy="0" ixz="0" iyy="0.000320" iyz="0" izz="0.000320"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <joint name="mast_joint" type="fixed">
    <parent link="chassis"/>
    <child link="mast"/>
    <origin xyz="-0.25 0 0.125" rpy="0 0 0"/>
  </joint>
  <link name="mast">
    <inertial>
      <mass value="6.0"/>
      <origin xyz="0 0 0.60" rpy="0 0 0"/>
      <inertia ixx="0.722400" ixy="0" ixz="0" iyy="0.722400" iyz="0" izz="0.004800"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.60" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="1.20"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.60" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="1.20"/></geometry>
    </collision>
  </link>

  <joint name="mast_pan_joint" type="revolute">
    <parent link="mast"/>
    <child link="pan_motor"/>
    <origin xyz="0 0 1.20" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="15.0" velocity="2.0"/>
  </joint>
  <link name="pan_motor">
    <inertial>
      <mass value="1.5"/>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <inertia ixx="0.002600" ixy="0" ixz="0" iyy="0.002600" iyz="0" izz="0.002700"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
    </collision>
  </link>

  <joint name="mast_tilt_joint" type="revolute">
    <parent link="pan_motor"/>
    <child link="tilt_bracket"/>
    <origin xyz="0.04 0 0.14" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.0471975511965976" upper="1.3962634015954636" effort="10.0" velocity="2.0"/>
  </joint>
  <link name="tilt_bracket">
    <inertial>
      <mass value="0.8"/>
      <origin xyz="0.04 0 0.02" rpy="0 0 0"/>
      <inertia ixx="0.002373" ixy="0" ixz="0" iyy="0.001093" iyz="0" izz="0.002133"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.08 0.16 0.10"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.08 0.16 0.10"/></geometry>
    </collision>
  </link>

  <joint name="camera_joint" type="fixed">
    <parent link="tilt_bracket"/>
    <child link="camera_link"/>
    <origin xyz="0.10 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <inertial>
      <mass value="0.4"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.000563" ixy="0" ixz="0" iyy="0.000167" iyz="0" izz="0.000563"/>
    </inertial>
    <visual>
      <geometry><box size="0.05 0.12 0.05"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <geometry><box size="0.05 0.12 0.05"/></geometry>
    </collision>
  </link>

  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="camera_optical_frame"/>
</robot>
