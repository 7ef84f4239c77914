cmake_minimum_required(VERSION 3.10)
project(kestrel_pybind CXX)

# The Python module kestrel_sim (docs/python.md, "The simulation module"):
# pybind11 (Debian: pybind11-dev) over the core library and the batch
# runner's ScenarioRun, for the Python the ROS tools use (/usr/bin/python3,
# which catkin is given as PYTHON_EXECUTABLE). Built into the devel space's
# Python folder, so `source devel/setup.bash` (scripts/env.sh) puts it on
# the path.
find_package(catkin REQUIRED COMPONENTS kestrel_core kestrel_config kestrel_log kestrel_runner)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(pybind11 2.6 REQUIRED CONFIG)

catkin_package(CATKIN_DEPENDS kestrel_core kestrel_config kestrel_log kestrel_runner)

# The target is kestrel_sim_module (kestrel_sim is the core's simulator
# library); the file, and so the Python module, is kestrel_sim.
pybind11_add_module(kestrel_sim_module src/module.cpp src/log_buffer.cpp)
target_include_directories(kestrel_sim_module PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(kestrel_sim_module PRIVATE ${catkin_LIBRARIES} Eigen3::Eigen)
# Where Scenario.from_dict / from_yaml resolve relative file names by default.
get_filename_component(KESTREL_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../config ABSOLUTE)
target_compile_definitions(kestrel_sim_module PRIVATE KESTREL_CONFIG_DIR="${KESTREL_CONFIG_DIR}")
set_target_properties(kestrel_sim_module PROPERTIES OUTPUT_NAME kestrel_sim LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
add_dependencies(kestrel_sim_module ${catkin_EXPORTED_TARGETS})

install(TARGETS kestrel_sim_module LIBRARY DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})
