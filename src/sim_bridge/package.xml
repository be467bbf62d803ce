<?xml version="1.0"?>
<package format="3">
  <name>sim_bridge</name>
  <version>0.1.0</version>
  <description>The simulator: the TIAGo base in Bullet and its head camera through OSMesa, stepped in lockstep with the policy or paced in real time, publishing image, odometry, clock, TF and contacts.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_description</depend>
  <depend>follow_scenario</depend>
  <depend>actor_driver</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>follow_policies</depend>
  <depend>follow_interfaces</depend>
  <depend>bullet</depend>
  <depend>urdfdom</depend>
  <depend>tinyxml2</depend>
  <depend>osmesa</depend>
  <depend>opencv</depend>
  <depend>cli11</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
