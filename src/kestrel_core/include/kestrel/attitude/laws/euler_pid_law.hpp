// PID on Euler angles ([ardrone_backstepping] eq. 26, gains of its table 2), torque out:
//   U = Kp e + Ki int(e) + Kd (eta_dot_d - eta_dot),  e = wrap(eta_d - eta)
// Derivative on the measurement (plus the reference's own rate as a
// feed-forward), so a setpoint step gives no derivative kick. U is applied
// as the Euler acceleration J^-1 U through the exact inverse dynamics: the
// torque equals U at small angles ([ardrone_backstepping]'s law) and the PID's error
// dynamics hold at large ones. The integral is
// clamped per axis and frozen on an axis while the mixer reports that axis's
// torque as not allocated in the direction the integral pushes.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct EulerPidParams {
  Eigen::Vector3d kp{0.1, 0.1, 0.09};             // [N m/rad] roll, pitch, yaw ([ardrone_backstepping] experimental)
  Eigen::Vector3d ki{0.06, 0.06, 0.05};           // [N m/(rad s)]
  Eigen::Vector3d kd{0.05, 0.05, 0.05};           // [N m s/rad]
  Eigen::Vector3d integral_limit{0.5, 0.5, 0.5};  // |int e| <= [rad s]
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<EulerPidParams> fields();  // names, limits, units (field_table.hpp)
};

class EulerPidLaw : public AttitudeLaw {
 public:
  EulerPidLaw(const EulerPidParams& p, const Eigen::Matrix3d& inertia) : p_(p), inertia_(inertia) {}
  AttitudeLawType type() const override { return AttitudeLawType::kEulerPid; }
  void reset() override { integral_.setZero(); }
  // New gains from the next update (live tuning); the integral is kept
  // (the new integral_limit bounds it from its next step).
  void retune(const EulerPidParams& p) { p_ = p; }
  const Eigen::Vector3d& integral() const { return integral_; }

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  EulerPidParams p_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d integral_{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
