// Geometric tracking on SO(3) ([multicopter_tutorial], "attitude control"): with the group
// error R~ = R*^T R and the rate error W~ = W - R~^T W* (the reference's rate
// carried into the current body frame),
//   tau = J (R~^T W*_dot - W^ R~^T W*) + W x J W + u2,
//   u2  = -kP/2 vrp(R~ - R~^T) - kD W~,
// the feed-forward of the desired body rate and angular acceleration plus
// [multicopter_tutorial]'s proportional-derivative action; L = kP tr(I - R~) + 1/2 W~^T J W~
// decreases as -kD |W~|^2 (almost-global: only the 180-degree set is not
// attracted). kP = J wn^2 and kD = J 2 zeta wn per axis.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct GeometricParams {
  Eigen::Vector3d natural_frequency{16.0, 16.0, 6.0};  // [rad/s]
  Eigen::Vector3d damping{0.9, 0.9, 0.9};
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<GeometricParams> fields();  // names, limits, units (field_table.hpp)
};

class GeometricLaw : public AttitudeLaw {
 public:
  GeometricLaw(const GeometricParams& p, const Eigen::Matrix3d& inertia);
  AttitudeLawType type() const override { return AttitudeLawType::kGeometric; }
  void retune(const GeometricParams& p);  // from the next update (live tuning)

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d kp_, kd_;  // per axis, inertia included [N m/rad], [N m s/rad]
};

}  // namespace kestrel
