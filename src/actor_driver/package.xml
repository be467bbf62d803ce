<?xml version="1.0"?>
<package format="3">
  <name>actor_driver</name>
  <version>0.1.0</version>
  <description>The walking person: plays a Gazebo actor script with Gazebo's semantics against the simulation clock, publishing the person's pose and gait; and follow_scenarios, which lists, validates and maps scenarios.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_scenario</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_interfaces</depend>
  <depend>cli11</depend>
  <depend>opencv</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
