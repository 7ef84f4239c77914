<?xml version="1.0"?>
<package format="2">
  <name>kestrel_log</name>
  <version>0.1.0</version>
  <description>The per-tick CSV flight log, written by the simulator node and the batch runner alike so that their logs of one scenario compare column by column.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
</package>
