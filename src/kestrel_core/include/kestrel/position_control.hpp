// Position controller: PD with gravity compensation and acceleration
// feed-forward (seed 000 sec. 4, seed 003), turned into a thrust vector, then
// into collective thrust and an attitude with the desired yaw. Limits keep
// vertical control first: horizontal acceleration is cut to respect the
// maximum tilt before the vertical demand is touched.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/param_check.hpp"

namespace kestrel {

struct PositionReference {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};
  double yaw{0.0};
};

struct PositionEstimate {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
};

struct PdPositionParams {
  Eigen::Vector3d natural_frequency{2.2, 2.2, 3.0};  // [rad/s] x, y, z
  Eigen::Vector3d damping{0.9, 0.9, 0.9};
  double max_horizontal_accel{6.0};  // [m/s^2]
  double max_up_accel{6.0};          // [m/s^2]
  double max_down_accel{5.0};        // [m/s^2]
  double max_tilt{0.6};              // [rad]
  void validate(ParamCheck& check) const;
};

struct ThrustCommand {
  double thrust{0.0};  // collective [N]
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d acceleration_cmd{Eigen::Vector3d::Zero()};  // world, after limits [m/s^2]
};

class PdPositionController {
 public:
  PdPositionController(const PdPositionParams& p, double mass, double gravity, double min_thrust, double max_thrust);

  ThrustCommand update(const PositionEstimate& x, const PositionReference& ref) const;

 private:
  PdPositionParams p_;
  double mass_;
  double gravity_;
  double min_thrust_;
  double max_thrust_;
  Eigen::Vector3d kp_;
  Eigen::Vector3d kd_;
};

}  // namespace kestrel
