<?xml version="1.0"?>
<!-- TIAGo's mobile base, torso (lowered) and head with its RGB camera, for following a
     person from the camera alone. Dimensions and limits after PAL Robotics' public
     specifications: a round differential-drive base 0.54 m across, top speed 1 m/s;
     an Asus Xtion-class RGB-D head camera, about 58 x 45 degrees field of view, here
     1.12 m above the floor with the torso down. Everything the simulator needs is read
     from this file: the footprint (base_link's collision cylinder), the speed limits
     (wheel radius x wheel joint velocity limit, per wheel), the camera's
     pose (the chain up to head_camera_rgb_optical_frame) and its image (the <gazebo>
     camera block). Edit them and the simulated robot changes with them. -->
<robot name="tiago_base">
  <material name="white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>

  <link name="base_footprint"/>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.14"/>
      <geometry><cylinder radius="0.27" length="0.26"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.14"/>
      <geometry><cylinder radius="0.27" length="0.26"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.14"/>
      <mass value="28.0"/>
      <inertia ixx="0.67" ixy="0" ixz="0" iyy="0.67" iyz="0" izz="1.02"/>
    </inertial>
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0"/>
  </joint>

  <!-- Differential drive: two wheels 0.4044 m apart, radius 0.0985 m; 10.15 rad/s
       gives the base's 1 m/s. -->
  <link name="wheel_left_link">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.0985" length="0.04"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.2022 0.0985"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="10.15"/>
  </joint>
  <link name="wheel_right_link">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.0985" length="0.04"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.2022 0.0985"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="10.15"/>
  </joint>

  <link name="torso_link">
    <visual>
      <origin xyz="0 0 0.3"/>
      <geometry><box size="0.22 0.28 0.6"/></geometry>
      <material name="white"/>
    </visual>
  </link>
  <!-- The torso lift, lowered. Raise its origin's z (up to +0.35 m) for a taller robot. -->
  <joint name="torso_lift_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso_link"/>
    <origin xyz="-0.062 0 0.27"/>
  </joint>

  <link name="head_link">
    <visual>
      <origin xyz="0.03 0 0.1"/>
      <geometry><box size="0.2 0.22 0.2"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="head_joint" type="fixed">
    <parent link="torso_link"/>
    <child link="head_link"/>
    <origin xyz="0.18 0 0.72"/>
  </joint>

  <link name="head_camera_link"/>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_link"/>
    <child link="head_camera_link"/>
    <origin xyz="0.107 0.0 0.13"/>
  </joint>
  <!-- The optical frame: z forward, x right, y down, as ROS cameras are. -->
  <link name="head_camera_rgb_optical_frame"/>
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera_link"/>
    <child link="head_camera_rgb_optical_frame"/>
    <origin rpy="-1.5708 0 -1.5708"/>
  </joint>

  <gazebo reference="head_camera_link">
    <sensor type="camera" name="head_camera">
      <update_rate>2.0</update_rate>
      <camera>
        <!-- 58 degrees horizontally; 45 degrees vertically follows at 4:3 -->
        <horizontal_fov>1.0123</horizontal_fov>
        <image>
          <width>128</width>
          <height>128</height>
          <format>R8G8B8</format>
        </image>
        <clip>
          <near>0.05</near>
          <far>20.0</far>
        </clip>
      </camera>
    </sensor>
  </gazebo>

</robot>
