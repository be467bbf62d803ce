<?xml version="1.0"?>
<package format="3">
  <name>follow_bag</name>
  <version>0.1.0</version>
  <description>Episodes as ROS 2 bags in MCAP: an MCAP writer from the public specification, ros2msg schemas from our IDL, rosbag2's metadata.yaml; and bag_recorder, the node that records an environment's topics over DDS.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>follow_cmake</build_depend>
  <depend>follow_interfaces</depend>
  <depend>follow_dds</depend>
  <depend>follow_node</depend>
  <depend>cli11</depend>
  <depend>zlib</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
