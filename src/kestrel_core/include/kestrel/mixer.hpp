// Control allocation built from the rotor geometry (seed 004's Gamma matrix
// in thrust form): [T, tau_x, tau_y, tau_z] = A * [T_1 .. T_N].
// Saturation priority, in order: roll/pitch torque, collective thrust, yaw
// torque. What could not be allocated is reported so that integrators can
// stop winding up against it.
#pragma once
#include <Eigen/Core>

#include "kestrel/vehicle_params.hpp"

namespace kestrel {

struct AllocationResult {
  Eigen::VectorXd rotor_thrusts;                              // [N], within limits
  Eigen::Vector4d achieved{Eigen::Vector4d::Zero()};          // thrust, torques actually produced
  Eigen::Vector4d unallocated{Eigen::Vector4d::Zero()};       // demanded - achieved
  bool saturated{false};
};

class Mixer {
 public:
  Mixer(const VehicleParams& nominal, double min_rotor_thrust, double max_rotor_thrust);

  // wrench = (collective thrust [N], tau_x, tau_y, tau_z [N m]) in body FLU.
  AllocationResult allocate(const Eigen::Vector4d& wrench) const;

  const Eigen::MatrixXd& allocationMatrix() const { return A_; }
  const Eigen::MatrixXd& inverse() const { return A_pinv_; }

 private:
  Eigen::MatrixXd A_;       // 4 x N
  Eigen::MatrixXd A_pinv_;  // N x 4
  double lo_;
  double hi_;
};

}  // namespace kestrel
