cmake_minimum_required(VERSION 3.10)
project(kestrel_record CXX)

# Its own package, not a sixth node in kestrel_nodes: the recorder takes no
# part in the loop (it only listens), and the converter needs no ROS at
# run time. Both reuse kestrel_nodes' shared code (kestrel_node_common):
# the node start-up (links file, vehicle prefix, slot, lcm_interface) and
# the udpm socket the nodes read with; the converter its wire shapes.
find_package(catkin REQUIRED COMPONENTS roscpp kestrel_config kestrel_lcm kestrel_nodes)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED lcm)
find_package(nlohmann_json 3.2 REQUIRED)
# The allocation counter replaces malloc for an executable that links it
# (kestrel_nodes/alloc_counter.hpp): for the five nodes' loops, not these.
list(FILTER catkin_LIBRARIES EXCLUDE REGEX "kestrel_alloc_counter")

# kestrel_record is exported for the unit tests (tests/unit/record/).
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_record
  CATKIN_DEPENDS roscpp kestrel_config kestrel_lcm kestrel_nodes)

include_directories(include ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})

add_library(kestrel_record src/checked_log_reader.cpp src/decoded_message.cpp src/link_recorder.cpp
            src/log_to_csv.cpp src/tick_account.cpp)
target_link_libraries(kestrel_record ${catkin_LIBRARIES} ${LCM_LIBRARIES} nlohmann_json::nlohmann_json)
add_dependencies(kestrel_record ${catkin_EXPORTED_TARGETS})

add_executable(lcm_recorder src/recorder_node.cpp)
target_link_libraries(lcm_recorder kestrel_record)

add_executable(kestrel_lcm_to_csv src/lcm_to_csv_main.cpp)
target_link_libraries(kestrel_lcm_to_csv kestrel_record)
