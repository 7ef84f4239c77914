// Plain data exchanged between the loops of the hierarchy. The LCM types
// carry exactly these fields (plus tick and time), so the multi-process
// chain and the in-process chain move the same numbers.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

// Position controller -> attitude controller (over the uplink).
struct AttitudeSetpoint {
  double stamp{0.0};  // time it was issued [s]
  bool armed{false};
  double thrust{0.0};  // collective [N]
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};  // feed-forward, body [rad/s]
};

// Attitude controller -> ESCs.
struct RotorThrustSetpoint {
  bool armed{false};
  Eigen::VectorXd thrust;  // per rotor [N]
  Eigen::Vector4d unallocated{Eigen::Vector4d::Zero()};
};

// Predictor -> position controller.
struct StateEstimate {
  bool valid{false};
  double stamp{0.0};    // time the state is for [s]
  double horizon{0.0};  // prediction horizon [s]
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
};

}  // namespace kestrel
