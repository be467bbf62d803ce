<?xml version="1.0"?>
<package format="3">
  <name>follow_msgs</name>
  <version>0.1.0</version>
  <description>The person-following workspace's own messages (episode control, step reward, episode metrics, node status) as a ROS 2 interface package, from the same IDL files the workspace builds with fastddsgen.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
