# The fuzz targets, built with clang, libFuzzer and the address and undefined
# behaviour sanitizers (scripts/fuzz configures this folder on its own, out
# of the catkin build). The code under test is compiled here from the
# project's sources with the same instrumentation, so the fuzzer sees its
# coverage; the LCM types come from the catkin build (devel/include).
cmake_minimum_required(VERSION 3.10)
project(kestrel_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(KESTREL_LCM_INCLUDE ${ROOT}/devel/include CACHE PATH "where lcm-gen's kestrel_lcm/*.hpp are")
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
file(GLOB_RECURSE core_sources ${ROOT}/src/kestrel_core/src/*.cpp)
file(GLOB config_sources ${ROOT}/src/kestrel_config/src/*.cpp)
set(node_sources ${ROOT}/src/kestrel_nodes/src/lcm_codec.cpp ${ROOT}/src/kestrel_nodes/src/tick_scheduler.cpp
    ${ROOT}/src/kestrel_nodes/src/loop_timing.cpp ${ROOT}/src/kestrel_nodes/src/udpm_socket.cpp
    ${ROOT}/src/kestrel_nodes/src/loopback.cpp)
add_library(kestrel_fuzz_code STATIC ${core_sources} ${config_sources} ${node_sources} fuzz_targets.cpp)
target_include_directories(kestrel_fuzz_code PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${ROOT}/src/kestrel_core/include
    ${ROOT}/src/kestrel_config/include ${ROOT}/src/kestrel_nodes/include ${KESTREL_LCM_INCLUDE})
target_compile_definitions(kestrel_fuzz_code PUBLIC KESTREL_CONFIG_DIR="${ROOT}/config")
target_compile_options(kestrel_fuzz_code PUBLIC -g -O1 -fno-omit-frame-pointer ${sanitizers} -fsanitize=fuzzer-no-link)
target_link_libraries(kestrel_fuzz_code PUBLIC Eigen3::Eigen yaml-cpp ${sanitizers})

foreach(name imu mocap rotor_feedback state_estimate attitude_setpoint rotor_thrust_setpoint motor_command
             udpm_datagram config_yaml)
  add_executable(fuzz_${name} libfuzzer_entry.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE KESTREL_FUZZ_TARGET_NAME="${name}")
  target_link_libraries(fuzz_${name} kestrel_fuzz_code -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_seeds seeds_main.cpp)
target_link_libraries(fuzz_seeds kestrel_fuzz_code)
