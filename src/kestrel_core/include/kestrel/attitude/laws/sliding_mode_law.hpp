// First-order sliding mode on Euler angles ([mishra2017] section 3.2):
//   e = eta - eta_c,  s = e_dot + lambda e,
//   eta_ddot_cmd = eta_c_ddot - lambda e_dot - K sat(s / phi)
// so s_dot = -K sat(s / phi): s reaches zero in finite time and e then
// decays at lambda. The seed uses sign(s), whose switching chatters (its
// figure 3.12); boundary_layer phi > 0 replaces sign by the saturation
// sat(s / phi), continuous inside |s| < phi (phi = 0: the seed's sign).
// Torque from the exact Euler inverse dynamics (the seed's
// u2 = I(-alpha + v) with p ~ phi_dot).
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct SlidingModeParams {
  Eigen::Vector3d lambda{8.0, 8.0, 4.0};           // sliding surface slope [1/s]
  Eigen::Vector3d gain{30.0, 30.0, 10.0};          // K [rad/s^2]
  Eigen::Vector3d boundary_layer{0.5, 0.5, 0.5};   // phi [rad/s]; 0 = sign(s)
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<SlidingModeParams> fields();  // names, limits, units (field_table.hpp)
};

class SlidingModeLaw : public AttitudeLaw {
 public:
  SlidingModeLaw(const SlidingModeParams& p, const Eigen::Matrix3d& inertia) : p_(p), inertia_(inertia) {}
  AttitudeLawType type() const override { return AttitudeLawType::kSlidingMode; }
  void retune(const SlidingModeParams& p) { p_ = p; }  // from the next update (live tuning)

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  SlidingModeParams p_;
  Eigen::Matrix3d inertia_;
};

}  // namespace kestrel
