<?xml version="1.0"?>
<package format="3">
  <name>follow_description</name>
  <version>0.1.0</version>
  <description>The robot description: a URDF of the TIAGo base, torso and head camera.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
