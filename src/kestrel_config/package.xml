<?xml version="1.0"?>
<package format="2">
  <name>kestrel_config</name>
  <version>0.1.0</version>
  <description>Loads and validates the YAML files under config/ into the core library's parameter structs (yaml-cpp, no ROS).</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
  <depend>yaml-cpp</depend>
</package>
