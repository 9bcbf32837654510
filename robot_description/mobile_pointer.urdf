<?xml version="1.0"?>
<!--
  mobile-pointer: the 5-DoF mobile manipulator of Gomes & Ferreira,
  "Manipulator control on a mobile robot" (Table 2).

  Chain: world -> platform_x (prismatic, world x) -> platform_y (prismatic,
  world y) -> platform_heading (continuous, world z) -> platform
  -> pan (continuous, platform z) -> tilt (revolute, elevation) -> arm -> arm_tip.

  The three platform joints are prescribed (driven from path coordinates
  s(t), heading(t); see mobile_pointer/platform.py); only pan and tilt are
  actuated by our controller. Every number below is listed with its source
  in robot_description/README.md. SI units, radians.

  Frames: the platform frame sits on the ground, under the wheel-axle
  midpoint (the platform reference point), x forward, z up. The pan and
  tilt axes meet at the pivot, 0.45 m above that point. The arm frame has
  x along the arm axis; the tilt axis is -y so that positive tilt is
  elevation (arm tip up).
-->
<robot name="mobile_pointer">
  <material name="body_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="wheel_black"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="turret_blue"><color rgba="0.12 0.35 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.45 0.05 1"/></material>
  <material name="lens_red"><color rgba="0.85 0.05 0.10 1"/></material>

  <link name="world"/>

  <!-- Prescribed platform joints (path coordinates integrated to x, y). -->
  <link name="platform_x_carriage"/>
  <link name="platform_y_carriage"/>

  <joint name="platform_x" type="prismatic">
    <parent link="world"/>
    <child link="platform_x_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10000" upper="10000" effort="1000" velocity="5"/>
  </joint>

  <joint name="platform_y" type="prismatic">
    <parent link="platform_x_carriage"/>
    <child link="platform_y_carriage"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10000" upper="10000" effort="1000" velocity="5"/>
  </joint>

  <joint name="platform_heading" type="continuous">
    <parent link="platform_y_carriage"/>
    <child link="platform"/>
    <axis xyz="0 0 1"/>
    <limit effort="200" velocity="5"/>
  </joint>

  <!-- Platform: M_plat = 50 kg, I_plat = 1.417 kg m^2 about z (Table 2).
       Ixx, Iyy: a uniform 0.5 x 0.3 x 0.15 m box (its Izz is 1.4167). -->
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <mass value="50.0"/>
      <inertia ixx="0.46875" ixy="0" ixz="0" iyy="1.13542" iyz="0" izz="1.417"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><box size="0.5 0.24 0.15"/></geometry>
      <material name="body_grey"/>
    </visual>
    <!-- Drive wheels: radius R_w = 0.10 m (Table 2); centres 0.30 m apart
         (b = 0.30 m of Table 2 read as the track). Cylinder axis along y. -->
    <visual name="wheel_left">
      <origin xyz="0 0.15 0.10" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual name="wheel_right">
      <origin xyz="0 -0.15 0.10" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual name="caster_front">
      <origin xyz="0.2 0 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual name="caster_rear">
      <origin xyz="-0.2 0 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
  </link>

  <!-- Pan joint at the pivot, above the platform reference point. -->
  <joint name="pan" type="continuous">
    <parent link="platform"/>
    <child link="pan_link"/>
    <origin xyz="0 0 0.45" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="10"/>
  </joint>

  <!-- Link 1 (turret): M1 = 3.5 kg, I1 = 0.0175 kg m^2 about the pan axis
       (Table 2) = a solid cylinder of radius 0.1 m; 0.1 m tall, its centre
       0.15 m below the pivot; Ixx = Iyy = M1 (3 r^2 + h^2) / 12. -->
  <link name="pan_link">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0116667" ixy="0" ixz="0" iyy="0.0116667" iyz="0" izz="0.0175"/>
    </inertial>
    <visual name="turret">
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.10"/></geometry>
      <material name="turret_blue"/>
    </visual>
    <visual name="yoke">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.06 0.10 0.10"/></geometry>
      <material name="turret_blue"/>
    </visual>
  </link>

  <!-- Tilt: elevation, positive up. Limits: -0.5 rad keeps the arm tip
       above the platform body; +pi/2 is straight up (beyond it the same
       direction is reached with pan + pi). -->
  <joint name="tilt" type="revolute">
    <parent link="pan_link"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="1.5707963267948966" effort="30" velocity="10"/>
  </joint>

  <!-- Link 2 (arm): M2 = 4 kg, I2 = 0.030 kg m^2 about both transverse
       axes, centre of mass at C = 0.15 m on the arm axis (Table 2): a
       uniform 0.30 m rod (M2 l^2 / 12 = 0.030). Axial inertia 0.00125 kg m^2
       (a 0.025 m radius rod, 0.5 M2 r^2), our choice; the paper neglects it. -->
  <link name="arm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00125" ixy="0" ixz="0" iyy="0.030" iyz="0" izz="0.030"/>
    </inertial>
    <visual name="barrel">
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.30"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <visual name="lens">
      <origin xyz="0.29 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.07 0.07"/></geometry>
      <material name="lens_red"/>
    </visual>
  </link>

  <!-- End effector (D-H frame 5 origin): the arm tip, l = 0.30 m from the pivot. -->
  <joint name="arm_tip_mount" type="fixed">
    <parent link="arm"/>
    <child link="arm_tip"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_tip"/>
</robot>
