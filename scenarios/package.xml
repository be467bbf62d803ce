<?xml version="1.0"?>
<package format="3">
  <name>follow_scenarios</name>
  <version>0.1.0</version>
  <description>The paper's training and test cases: Gazebo SDF worlds and YAML scenario files.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
