cmake_minimum_required(VERSION 3.10)
project(kestrel_log CXX)

find_package(catkin REQUIRED COMPONENTS kestrel_core)
find_package(Eigen3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_log
  CATKIN_DEPENDS kestrel_core
)

add_library(kestrel_log src/tick_log.cpp)
target_include_directories(kestrel_log PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(kestrel_log PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen)
set_target_properties(kestrel_log PROPERTIES POSITION_INDEPENDENT_CODE ON)
