<?xml version="1.0"?>
<package format="3">
  <name>follow_policies</name>
  <version>0.1.0</version>
  <description>The non-learned followers, on plain poses and frames and off the simulator: the oracle on ground truth, the safe oracle that keeps clear of a world's walls and obstacles (the learner's teacher), the classical HOG vision follower, and baseline_policy, the node that runs any of them over DDS.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_episode</depend>
  <depend>follow_scenario</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>cli11</depend>
  <depend>libopencv-dev</depend>
  <test_depend>follow_scenarios</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
