// Plain data exchanged between the loops of the hierarchy. The LCM types
// carry exactly these fields (plus tick and time), so the multi-process
// chain and the in-process chain move the same numbers.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "kestrel/common/enum_names.hpp"
namespace kestrel {

// How the position controller states the attitude it wants: an attitude
// quaternion plus collective thrust, or a thrust vector (world) plus yaw,
// from which the onboard loop takes the attitude (body z along the vector,
// exact heading) and, as collective, the vector's component along its own
// current body z (so a tilt still in progress does not over-lift).
enum class AttitudeSetpointMode { kAttitudeThrust, kThrustVectorYaw };
inline constexpr EnumNames<AttitudeSetpointMode, 2> kAttitudeSetpointModeNames{{{{AttitudeSetpointMode::kAttitudeThrust, "attitude_thrust"}, {AttitudeSetpointMode::kThrustVectorYaw, "thrust_vector_yaw"}}}};
inline const char* toString(AttitudeSetpointMode m) { return kAttitudeSetpointModeNames.toString(m); }

// Position controller -> attitude controller (over the uplink).
struct AttitudeSetpoint {
  double stamp{0.0};  // time it was issued [s]
  bool armed{false};
  double thrust{0.0};  // collective [N] (attitude_thrust mode)
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};  // feed-forward, body [rad/s]
  Eigen::Vector3d angular_acceleration{Eigen::Vector3d::Zero()};  // feed-forward, body [rad/s^2]
  AttitudeSetpointMode mode{AttitudeSetpointMode::kAttitudeThrust};
  Eigen::Vector3d thrust_vector{Eigen::Vector3d::Zero()};  // world [N] (thrust_vector_yaw mode)
  double yaw{0.0};                                         // [rad] (thrust_vector_yaw mode)
  // The latest motion-capture attitude, forwarded to the vehicle for its
  // estimator (source imu_mocap), with the time the pose was true.
  bool mocap_valid{false};
  double mocap_stamp{0.0};
  Eigen::Quaterniond mocap_attitude{Eigen::Quaterniond::Identity()};
};

// The vehicle's echo of the uplink, in the telemetry it sends down: at
// onboard time t it flew the attitude setpoint issued at `stamp`, so
// t - stamp is that setpoint's age (the uplink delay when it has just
// arrived). Not valid before any setpoint has arrived (the vehicle then
// holds a disarmed default nobody issued). The predictor measures the
// uplink delay from it (predictor/latency_estimator.hpp).
struct UplinkEcho {
  double t{0.0};  // when it was flown (the onboard tick's time) [s]
  bool valid{false};
  double stamp{0.0};  // the flown setpoint's issue time [s]
};

// Attitude controller -> ESCs (and, as telemetry, the echo to the predictor).
struct RotorThrustSetpoint {
  bool armed{false};
  Eigen::VectorXd thrust;  // per rotor [N]
  Eigen::Vector4d unallocated{Eigen::Vector4d::Zero()};
  UplinkEcho echo;  // the setpoint flown this tick (set by the caller of AttitudeLoop: UplinkDelay::echo)
};

// Predictor -> position controller.
struct StateEstimate {
  bool valid{false};
  double stamp{0.0};    // time the state is for [s]
  double horizon{0.0};  // prediction horizon [s]
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  // The acceleration the predictor's model misses (its alpha-beta-gamma
  // model-error state: wind, mass or thrust-coefficient error) [m/s^2].
  Eigen::Vector3d external_acceleration{Eigen::Vector3d::Zero()};
  // The latest pose measurement as it came (not predicted), for the onboard
  // estimator: its attitude and the time it was true.
  bool measured_valid{false};
  double measured_stamp{0.0};
  Eigen::Quaterniond measured_attitude{Eigen::Quaterniond::Identity()};
};

// Onboard IMU sample (simulator -> attitude loop, and as telemetry to the predictor).
struct ImuReading {
  Eigen::Vector3d gyro{Eigen::Vector3d::Zero()};            // body rate [rad/s]
  Eigen::Vector3d specific_force{Eigen::Vector3d::Zero()};  // accelerometer, body [m/s^2]
};

// One motion-capture pose (simulator -> predictor).
struct PoseMeasurement {
  double stamp{0.0};  // time the pose was true [s]
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
};

// Supervisor -> position law: the reference at one instant.
struct PositionReference {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};
  Eigen::Vector3d jerk{Eigen::Vector3d::Zero()};  // for the flatness feed-forward
  Eigen::Vector3d snap{Eigen::Vector3d::Zero()};
  double yaw{0.0};
  double yaw_rate{0.0};
  double yaw_acceleration{0.0};
};

// Predictor -> position law: the state the law acts on.
struct PositionEstimate {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  // Estimated external acceleration (world) [m/s^2]: what acts on the
  // vehicle besides its thrust and gravity (the predictor's model error).
  Eigen::Vector3d external_acceleration{Eigen::Vector3d::Zero()};
  // Its rate of change [m/s^3]: the flatness feed-forward turns it into the
  // body rate that re-tilts with a changing disturbance, so the attitude
  // loop does not lag it (about 2 zeta / wn = 90 ms on the AR.Drone).
  Eigen::Vector3d external_jerk{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
