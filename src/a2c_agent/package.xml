<?xml version="1.0"?>
<package format="3">
  <name>a2c_agent</name>
  <version>0.1.0</version>
  <description>The paper's conv-LSTM actor-critic in LibTorch, trained by synchronous batched A2C over DDS, and the deployed policy.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_episode</depend>
  <depend>follow_policies</depend>
  <depend>follow_interfaces</depend>
  <depend>cli11</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>libtorch-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
