cmake_minimum_required(VERSION 3.10)
project(kestrel_runner CXX)

find_package(catkin REQUIRED COMPONENTS kestrel_core kestrel_config kestrel_eval kestrel_log)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)  # Debian: nlohmann-json3-dev (header-only)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_runner
  CATKIN_DEPENDS kestrel_core kestrel_config kestrel_eval kestrel_log
)

add_library(kestrel_runner src/batch_run.cpp src/esc_benchmark.cpp)
target_include_directories(kestrel_runner PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(kestrel_runner PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(kestrel_runner PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(kestrel_batch src/batch_main.cpp)
target_link_libraries(kestrel_batch kestrel_runner nlohmann_json::nlohmann_json)

# The bench programs scripts/bench runs; they read the shipped config/.
foreach(bench rig helix predictor esc flight_quality)
  add_executable(kestrel_${bench}_bench src/${bench}_bench_main.cpp)
  target_link_libraries(kestrel_${bench}_bench kestrel_runner nlohmann_json::nlohmann_json)
  target_compile_definitions(kestrel_${bench}_bench PRIVATE KESTREL_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config")
endforeach()
