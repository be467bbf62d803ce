<?xml version="1.0"?>
<package format="3">
  <name>follow_node</name>
  <version>0.1.0</version>
  <description>What every node shares on top of the DDS layer: conversions between ROS messages and plain values, the NodeStatus heartbeat, shutdown on SIGINT/SIGTERM, a node main's common flags and single catch, and env_link, a policy's side of one environment (steps paired by stamp, the episode's record, the command out).</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_dds</depend>
  <depend>follow_interfaces</depend>
  <depend>follow_episode</depend>
  <depend>cli11</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
