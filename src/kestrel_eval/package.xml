<?xml version="1.0"?>
<package format="2">
  <name>kestrel_eval</name>
  <version>0.1.0</version>
  <description>Evaluation of flights and test stands: flight, tracking and step metrics, the constrained-rig experiment, the ESC test stand. Used by the batch runner, the benchmarks and the tests; flight code (the nodes, the control libraries) never links it.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>kestrel_core</depend>
</package>
