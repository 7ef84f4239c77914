// Control allocation built from the rotor geometry ([multicopter_tutorial]'s Gamma matrix
// in thrust form): [T, tau_x, tau_y, tau_z] = A * [T_1 .. T_N].
// Saturation priority, in order: roll/pitch torque, collective thrust, yaw
// torque. What could not be allocated is reported so that integrators can
// stop winding up against it.
// The 1 kHz loop allocates into a result it keeps (allocate(wrench, out)):
// with the per-rotor vectors sized once, allocating never touches the heap.
#pragma once
#include <Eigen/Core>
#include <string>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

// kPriority: the collective thrust as demanded (flight). kMinimumThrust:
// [ardrone_backstepping]'s allocation for the constrained rig (eq. 20-23), where the
// collective is free: the least total thrust that produces the torques with
// every rotor at or above its minimum.
enum class AllocationMode { kPriority, kMinimumThrust };
inline constexpr EnumNames<AllocationMode, 2> kAllocationModeNames{{{{AllocationMode::kPriority, "priority"}, {AllocationMode::kMinimumThrust, "minimum_thrust"}}}};
inline const char* toString(AllocationMode m) { return kAllocationModeNames.toString(m); }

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
  // Into out (every field set; no allocation once out.rotor_thrusts has
  // one entry per rotor).
  void allocate(const Eigen::Vector4d& wrench, AllocationResult& out) const;
  AllocationResult allocate(const Eigen::Vector4d& wrench) const;
  // [ardrone_backstepping] eq. 23: T_i = U1/4 + Ubar_i with U1 chosen so that the smallest
  // rotor runs at the minimum rotor thrust. (The seed writes
  // U1 = 4 |min Ubar_i| + T_min, which leaves the smallest rotor at T_min / 4,
  // below the motor's minimum; the minimum here is per rotor.) wrench[0] is
  // ignored; torques beyond the rotors' range are cut as in allocate().
  void allocateMinimumThrust(const Eigen::Vector4d& wrench, AllocationResult& out) const;
  AllocationResult allocateMinimumThrust(const Eigen::Vector4d& wrench) const;

  const Eigen::MatrixXd& allocationMatrix() const { return A_; }
  const Eigen::MatrixXd& inverse() const { return A_pinv_; }

 private:
  void achieved(AllocationResult& r) const;  // r.achieved = A r.rotor_thrusts

  Eigen::MatrixXd A_;       // 4 x N
  Eigen::MatrixXd A_pinv_;  // N x 4
  Eigen::VectorXd c_;       // A_pinv_ column 0: unit collective, torque-free
  Eigen::VectorXd yaw_;     // A_pinv_ column 3: unit yaw torque
  // Scratch of the saturated path and the minimum-thrust collective, sized
  // at construction (a const allocation may still write them).
  mutable Eigen::VectorXd rp_;
  mutable Eigen::VectorXd torque_part_;
  double lo_;
  double hi_;
};

}  // namespace kestrel
