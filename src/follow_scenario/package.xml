<?xml version="1.0"?>
<package format="3">
  <name>follow_scenario</name>
  <version>0.1.0</version>
  <description>Worlds and scenarios: Gazebo SDF worlds through libsdformat (static solids, lights, actors and their scripts), YAML scenario files, trajectory shapes.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_episode</depend>
  <depend>follow_scenarios</depend>
  <depend>sdformat</depend>
  <depend>yaml-cpp</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
