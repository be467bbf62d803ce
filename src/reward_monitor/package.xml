<?xml version="1.0"?>
<package format="3">
  <name>reward_monitor</name>
  <version>0.1.0</version>
  <description>The judge of every step: the paper's Eq. 1 reward, episode termination and following metrics, with the run's per-episode CSV.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_episode</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_interfaces</depend>
  <depend>cli11</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
