<?xml version="1.0"?>
<package format="3">
  <name>follow_cmake</name>
  <version>0.1.0</version>
  <description>Shared CMake module of the person-following workspace: build defaults, warnings, targets, tests and IDL generation.</description>
  <maintainer email="maintainers@person-following.invalid">Person-following workspace maintainers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
