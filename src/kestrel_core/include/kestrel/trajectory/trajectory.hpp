// A reference trajectory for the position loop: position and its first four
// derivatives (what differential flatness needs for thrust, attitude, body
// rate and angular acceleration, [multicopter_tutorial]) and yaw with two derivatives, as
// functions of the time since the trajectory started. Every trajectory holds
// its end state after duration().
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>

namespace kestrel {

struct FlatReference {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};
  Eigen::Vector3d jerk{Eigen::Vector3d::Zero()};
  Eigen::Vector3d snap{Eigen::Vector3d::Zero()};
  double yaw{0.0}, yaw_rate{0.0}, yaw_acceleration{0.0};
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual FlatReference at(double t) const = 0;  // t since the start [s]
  virtual double duration() const = 0;           // [s]; infinity for an open-ended one
  virtual const char* name() const = 0;
};

}  // namespace kestrel
