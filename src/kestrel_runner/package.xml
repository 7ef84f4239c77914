<?xml version="1.0"?>
<package format="2">
  <name>kestrel_runner</name>
  <version>0.1.0</version>
  <description>The in-process batch runner (no ROS master, no LCM): runs a scenario YAML through the core library as fast as the CPU allows, writes a per-tick CSV log and a metrics JSON; open-loop replay of rotor-speed commands. Also the tick log of kestrel_log, shared with the simulator node.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
  <depend>kestrel_config</depend>
  <depend>kestrel_eval</depend>
  <depend>kestrel_log</depend>
</package>
