<?xml version="1.0"?>
<package format="2">
  <name>kestrel_record</name>
  <version>0.1.0</version>
  <description>Recording the fast path: lcm_recorder writes every LCM link of a chain into one LCM event log (the format lcm-logger writes); kestrel_lcm_to_csv converts such a log into one CSV per link and a summary of its ticks (docs/recording.md).</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>kestrel_config</depend>
  <depend>kestrel_lcm</depend>
  <depend>kestrel_nodes</depend>
  <exec_depend>rosbag</exec_depend>
</package>
