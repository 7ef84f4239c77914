cmake_minimum_required(VERSION 3.10)
project(kestrel_lcm)

find_package(catkin REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED lcm)

# Generated headers go to devel/include/kestrel_lcm/*.hpp.
set(KESTREL_LCM_GEN_DIR ${CATKIN_DEVEL_PREFIX}/include)
file(MAKE_DIRECTORY ${KESTREL_LCM_GEN_DIR}/kestrel_lcm)

set(LCM_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/lcm/kestrel_lcm.lcm)
set(LCM_TYPES imu_t mocap_t rotor_feedback_t state_estimate_t attitude_setpoint_t rotor_thrust_setpoint_t motor_command_t)
set(LCM_HEADERS)
foreach(t ${LCM_TYPES})
  list(APPEND LCM_HEADERS ${KESTREL_LCM_GEN_DIR}/kestrel_lcm/${t}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${KESTREL_LCM_GEN_DIR} ${LCM_SOURCE}
  DEPENDS ${LCM_SOURCE}
  COMMENT "lcm-gen: C++ headers for kestrel_lcm")
add_custom_target(kestrel_lcm_gen ALL DEPENDS ${LCM_HEADERS})

catkin_package(
  INCLUDE_DIRS ${KESTREL_LCM_GEN_DIR}
  CFG_EXTRAS kestrel_lcm-extras.cmake
)
