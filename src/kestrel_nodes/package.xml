<?xml version="1.0"?>
<package format="2">
  <name>kestrel_nodes</name>
  <version>0.1.0</version>
  <description>The five roscpp + LCM nodes of the Kestrel flight stack (simulator, ESC, attitude controller, position controller, predictor): thin wrappers around kestrel_core. Also the integration test nodes.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>kestrel_core</depend>
  <depend>kestrel_config</depend>
  <depend>kestrel_log</depend>
  <depend>kestrel_lcm</depend>
  <depend>kestrel_msgs</depend>
  <test_depend>rostest</test_depend>
  <exec_depend>rviz</exec_depend>
</package>
