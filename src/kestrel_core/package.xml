<?xml version="1.0"?>
<package format="2">
  <name>kestrel_core</name>
  <version>0.1.0</version>
  <description>Kestrel core library: vehicle model, dynamics, sensors, estimators, controllers, allocation, ESC laws, predictor, supervisor, metrics. Pure C++ on Eigen: no ROS, no LCM.</description>
  <maintainer email="dev@kestrel.invalid">Kestrel developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
</package>
