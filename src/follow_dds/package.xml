<?xml version="1.0"?>
<package format="3">
  <name>follow_dds</name>
  <version>0.1.0</version>
  <description>The thin DDS layer of every node: participants in the ROS 2 domain, ROS topic names, ROS QoS presets, typed writers and readers, matching with timeouts, a shared-memory profile sized for camera frames; and the transport benchmark.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_interfaces</depend>
  <depend>fastrtps</depend>
  <depend>libssl-dev</depend>
  <test_depend>openssl</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
