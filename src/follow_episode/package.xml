<?xml version="1.0"?>
<package format="3">
  <name>follow_episode</name>
  <version>0.1.0</version>
  <description>What every node agrees on about an episode, with no middleware and no simulator: planar poses, the paper's action table, an episode's id, status and cause, the one rule for telling a new RESET from a repeat, the episode log a policy keeps, and per-component seeded randomness.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>nlohmann-json3-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
