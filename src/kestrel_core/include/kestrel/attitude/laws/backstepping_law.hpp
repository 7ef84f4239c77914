// Backstepping on Euler angles ([mishra2017] section 3.3, [ardrone_backstepping] section 5.4,
// gains k1..k6 of [ardrone_backstepping] table 3). Per axis, with x1 the angle, x2 its rate:
//   z1 = x1d - x1,  z2 = x2 - x1d_dot - c1 z1
//   x2_dot_cmd = x1d_ddot + c1 z1_dot + z1 - c2 z2
// which makes V = 1/2 (z1^2 + z2^2) decrease as -c1 z1^2 - c2 z2^2. The
// seeds write the input as (1/b)(x2_dot_cmd - gyroscopic terms) under p ~
// phi_dot; here the torque comes from the exact Euler inverse dynamics, so
// the error dynamics hold at any attitude short of the gimbal lock.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct BacksteppingParams {
  Eigen::Vector3d c_angle{10.0, 10.0, 6.0};  // k1, k3, k5 [1/s] ([ardrone_backstepping] table 3, experimental)
  Eigen::Vector3d c_rate{3.0, 3.0, 2.0};     // k2, k4, k6 [1/s]
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<BacksteppingParams> fields();  // names, limits, units (field_table.hpp)
};

class BacksteppingLaw : public AttitudeLaw {
 public:
  BacksteppingLaw(const BacksteppingParams& p, const Eigen::Matrix3d& inertia) : p_(p), inertia_(inertia) {}
  AttitudeLawType type() const override { return AttitudeLawType::kBackstepping; }
  void retune(const BacksteppingParams& p) { p_ = p; }  // from the next update (live tuning)

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  BacksteppingParams p_;
  Eigen::Matrix3d inertia_;
};

}  // namespace kestrel
