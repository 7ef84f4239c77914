cmake_minimum_required(VERSION 3.10)
project(kestrel_nodes CXX)

find_package(catkin REQUIRED COMPONENTS
  roscpp rosgraph_msgs std_msgs std_srvs geometry_msgs trajectory_msgs actionlib actionlib_msgs nav_msgs visualization_msgs sensor_msgs tf2_ros diagnostic_msgs
  dynamic_reconfigure kestrel_core kestrel_config kestrel_log kestrel_lcm kestrel_msgs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED lcm)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)

# Live tuning (live_tuning.hpp, docs/tuning.md): one dynamic_reconfigure
# server per controller node. The .cfg files name the tunable fields only;
# limits and values come from the core's FieldTables at start-up.
generate_dynamic_reconfigure_options(cfg/Attitude.cfg cfg/Position.cfg cfg/Predictor.cfg)

# kestrel_node_common is exported for the unit tests (tests/unit/nodes/),
# with what its headers include; kestrel_alloc_counter for the tests that
# count allocations.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_node_common kestrel_alloc_counter
  CATKIN_DEPENDS roscpp dynamic_reconfigure std_msgs geometry_msgs sensor_msgs trajectory_msgs actionlib actionlib_msgs nav_msgs visualization_msgs kestrel_core kestrel_config kestrel_lcm
                 kestrel_msgs)

include_directories(include ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})

# The receive side of an LCM udpm link, read by the caller's thread
# (udpm_socket.hpp): the nodes and the bench's relay use the same one.
add_library(kestrel_udpm_socket STATIC src/udpm_socket.cpp src/udpm_sender.cpp src/loopback.cpp)
set_target_properties(kestrel_udpm_socket PROPERTIES POSITION_INDEPENDENT_CODE ON)

# What the five nodes share: the LCM bus, the message codec, the tick
# scheduler, the loop timing, the rviz markers, the start-up configuration,
# the realtime scheduling and the ROS callback thread.
add_library(kestrel_node_common src/lcm_bus.cpp src/lcm_codec.cpp src/loop_timing.cpp src/node_setup.cpp
            src/network_containment.cpp src/realtime_setup.cpp src/ros_callback_thread.cpp src/tick_scheduler.cpp src/timing_output.cpp
            src/visualisation.cpp src/diagnostic_status.cpp)
target_link_libraries(kestrel_node_common kestrel_udpm_socket ${catkin_LIBRARIES} ${LCM_LIBRARIES} Eigen3::Eigen nlohmann_json::nlohmann_json)
add_dependencies(kestrel_node_common kestrel_lcm_gen ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# The allocation counter (alloc_counter.hpp): it replaces malloc & co. for
# the process, so it is static and linked into executables only (a shared
# library's definitions would not interpose for the executable's own calls).
# The linker keeps an archive member only when something references it: the
# --undefined on its anchor makes every executable that links the target pull
# the object, whether or not it calls the counter.
add_library(kestrel_alloc_counter STATIC src/alloc_counter.cpp)
set_target_properties(kestrel_alloc_counter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_options(kestrel_alloc_counter INTERFACE "LINKER:--undefined=kestrel_alloc_counter_anchor")

# bridge: the fast links republished as standard ROS messages (not one of the five loops).
foreach(node simulator esc attitude predictor position bridge)
  add_executable(${node}_node src/${node}_node.cpp)
  target_link_libraries(${node}_node kestrel_node_common kestrel_alloc_counter)
  add_dependencies(${node}_node kestrel_lcm_gen ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
endforeach()

# The bare five-process LCM ring scripts/bench measures the lockstep chain
# against (its `realtime` key, relay_rtf): LCM alone, no ROS, no project code.
add_executable(kestrel_lcm_relay bench/lcm_relay.cpp)
target_include_directories(kestrel_lcm_relay PRIVATE ${LCM_INCLUDE_DIRS})
target_link_libraries(kestrel_lcm_relay kestrel_udpm_socket ${LCM_LIBRARIES})
# The host's timing floor beside the realtime flights (scripts/bench): a
# bare 1 kHz timer loop with the simulator's scheduling, nothing else.
add_executable(kestrel_timer_floor bench/timer_floor.cpp)

# Nodes fly: they never reach the evaluation library or the batch runner
# (nor do the libraries they pick up through catkin).
foreach(lib IN LISTS catkin_LIBRARIES)
  if(lib MATCHES "kestrel_(eval|runner)")
    message(FATAL_ERROR "layering: the nodes would link ${lib} (find_package components of kestrel_nodes)")
  endif()
endforeach()
file(GLOB_RECURSE KESTREL_NODE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp)
foreach(f IN LISTS KESTREL_NODE_SOURCES)
  file(STRINGS ${f} bad REGEX "#include \"(kestrel/eval/|kestrel_runner/)")
  if(bad)
    message(FATAL_ERROR "layering: ${f} includes ${bad}: nodes may not use the evaluation library or the runner")
  endif()
endforeach()

# Integration tests: rostest files and their test nodes live in the
# workspace's top-level tests/integration/.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(KESTREL_IT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/integration)
  file(GLOB KESTREL_IT_NODES CONFIGURE_DEPENDS ${KESTREL_IT_DIR}/*_test_node.cpp)
  foreach(src ${KESTREL_IT_NODES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src})
    target_link_libraries(${name} kestrel_node_common kestrel_eval ${GTEST_LIBRARIES} nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE ${KESTREL_IT_DIR})
    add_dependencies(${name} kestrel_lcm_gen ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
    add_dependencies(tests ${name})
  endforeach()
  file(GLOB KESTREL_IT_TESTS CONFIGURE_DEPENDS ${KESTREL_IT_DIR}/*.test)
  list(SORT KESTREL_IT_TESTS)
  # Registered like add_rostest does, but named after the file alone (the
  # files live outside the package, so add_rostest would derive a name from
  # the "../.." path).
  foreach(t ${KESTREL_IT_TESTS})
    get_filename_component(name ${t} NAME_WE)
    set(cmd "${PYTHON_EXECUTABLE} /usr/bin/rostest --pkgdir=${PROJECT_SOURCE_DIR} --package=${PROJECT_NAME} --results-filename ${name}.xml --results-base-dir \"${CATKIN_TEST_RESULTS_DIR}\" ${t}")
    catkin_run_tests_target("rostest" ${name} "rostest-${name}.xml" COMMAND ${cmd} DEPENDENCIES tests)
  endforeach()
endif()
