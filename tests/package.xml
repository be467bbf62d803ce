<?xml version="1.0"?>
<package format="3">
  <name>follow_tests</name>
  <version>0.1.0</version>
  <description>Tests that cross processes: interoperability with Cyclone DDS (the vendor behind rmw_cyclonedds) on ROS 2 topics, and, as the graph grows, whole episodes and faults.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_interfaces</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_deploy</depend>
  <test_depend>reward_monitor</test_depend>
  <test_depend>actor_driver</test_depend>
  <test_depend>sim_bridge</test_depend>
  <test_depend>follow_policies</test_depend>
  <test_depend>orchestrator</test_depend>
  <test_depend>a2c_agent</test_depend>
  <test_depend>follow_bag</test_depend>
  <test_depend>nodejs</test_depend>
  <test_depend>cyclonedds</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
