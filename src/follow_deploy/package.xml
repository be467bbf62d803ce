<?xml version="1.0"?>
<package format="3">
  <name>follow_deploy</name>
  <version>0.1.0</version>
  <description>A trained policy on a real robot's ROS 2 topics, live (no lockstep, no reward), behind a safety layer: speed and acceleration limits, stale-frame stop, e-stop, person-lost search, zero on shutdown.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_episode</depend>
  <depend>follow_policies</depend>
  <depend>follow_interfaces</depend>
  <depend>follow_description</depend>
  <depend>sim_bridge</depend>
  <depend>a2c_agent</depend>
  <depend>cli11</depend>
  <depend>libopencv-dev</depend>
  <depend>libtorch-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
