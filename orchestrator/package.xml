<?xml version="1.0"?>
<package format="3">
  <name>orchestrator</name>
  <version>0.1.0</version>
  <description>The process users type at in place of roslaunch: spawns and supervises the nodes of an environment, sequences episodes, and writes the run directory.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_scenario</depend>
  <depend>reward_monitor</depend>
  <depend>sim_bridge</depend>
  <depend>actor_driver</depend>
  <depend>follow_policies</depend>
  <depend>a2c_agent</depend>
  <depend>cli11</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>follow_scenarios</depend>
  <depend>follow_bag</depend>
  <depend>libopencv-dev</depend>
  <exec_depend>follow_deploy</exec_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
