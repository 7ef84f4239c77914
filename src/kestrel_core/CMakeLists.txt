cmake_minimum_required(VERSION 3.10)
project(kestrel_core CXX)

# Catkin is used only to export the library to the other packages of the
# workspace; the code itself depends on Eigen alone.
find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_core
  DEPENDS EIGEN3
)

add_library(kestrel_core
  src/param_check.cpp
  src/vehicle_params.cpp
  src/rigid_body.cpp
  src/motor_model.cpp
  src/aerodynamics.cpp
  src/rotor_forces.cpp
  src/simulator.cpp
  src/motion_capture.cpp
  src/random.cpp
  src/wind.cpp
  src/imu_sensor.cpp
  src/rotor_feedback_sensor.cpp
  src/so3.cpp
  src/mixer.cpp
  src/attitude_estimator.cpp
  src/quaternion_pd_law.cpp
  src/attitude_law.cpp
  src/loop_messages.cpp
  src/attitude_laws.cpp
  src/euler_angles.cpp
  src/euler_pid_law.cpp
  src/backstepping_law.cpp
  src/sliding_mode_law.cpp
  src/geometric_law.cpp
  src/reduced_attitude_law.cpp
  src/position_control.cpp
  src/esc_speed_loop.cpp
  src/esc_thrust_loop.cpp
  src/rotor_inflow.cpp
  src/rotor_thrust_estimator.cpp
  src/rotor_test_stand.cpp
  src/esc_stand_test.cpp
  src/static_thrust_test.cpp
  src/rig_experiment.cpp
  src/polynomial.cpp
  src/polynomial_trajectories.cpp
  src/periodic_trajectories.cpp
  src/tracking_metrics.cpp
  src/predictor.cpp
  src/vehicle_response_model.cpp
  src/latency_estimator.cpp
  src/flight_supervisor.cpp
  src/mission.cpp
  src/step_metrics.cpp
  src/attitude_loop.cpp
  src/esc_bank.cpp
  src/position_loop.cpp
  src/disturbance_filter.cpp
  src/predictor_loop.cpp
  src/simulated_world.cpp
  src/in_process_chain.cpp
  src/truth_perturbation.cpp
  src/flight_metrics.cpp
)
target_include_directories(kestrel_core PUBLIC include)
target_link_libraries(kestrel_core PUBLIC Eigen3::Eigen)
set_target_properties(kestrel_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS kestrel_core ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

# Unit tests (tests/unit/) are registered by kestrel_config, which loads the
# shipped YAML files for them.
