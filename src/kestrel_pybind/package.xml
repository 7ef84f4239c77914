<?xml version="1.0"?>
<package format="2">
  <name>kestrel_pybind</name>
  <version>0.1.0</version>
  <description>The Python module kestrel_sim (pybind11 over the core library and the batch runner): load a scenario, step the plant or the whole hierarchy tick by tick, inject setpoints, read state and logs as numpy arrays, metrics as a dict. No ROS, no LCM.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
  <depend>kestrel_config</depend>
  <depend>kestrel_log</depend>
  <depend>kestrel_runner</depend>
</package>
