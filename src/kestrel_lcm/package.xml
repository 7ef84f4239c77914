<?xml version="1.0"?>
<package format="2">
  <name>kestrel_lcm</name>
  <version>0.1.0</version>
  <description>LCM message types of the Kestrel fast path; C++ headers generated with lcm-gen at build time.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>lcm</build_depend>
</package>
