<?xml version="1.0"?>
<package format="2">
  <name>kestrel_tests</name>
  <version>0.1.0</version>
  <description>Registers the unit tests of tests/unit/ (gtest, no ROS master; one folder per library, each test linked to the library of its folder) and the shell integration tests tests/integration/*.sh.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
  <depend>kestrel_config</depend>
  <depend>kestrel_eval</depend>
  <depend>kestrel_runner</depend>
  <depend>kestrel_nodes</depend>
  <depend>kestrel_record</depend>
</package>
