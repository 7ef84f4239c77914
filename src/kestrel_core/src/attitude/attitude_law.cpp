#include "kestrel/attitude/attitude_law.hpp"

#include <cmath>

namespace kestrel {

AttitudeLawOutput AttitudeLaw::update(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                      const AttitudeReference& ref, double dt, const Eigen::Vector3d& unallocated) {
  AttitudeLawOutput out;
  const bool given = achieved_given_;
  achieved_given_ = false;  // for this update only
  const bool finite = q.coeffs().allFinite() && w.allFinite() && ref.attitude.coeffs().allFinite() &&
                      ref.angular_velocity.allFinite() && ref.angular_acceleration.allFinite() &&
                      unallocated.allFinite() && std::isfinite(dt) && dt > 0.0 &&
                      (!given || !usesAchievedTorque() || achieved_.allFinite());
  if (!finite || std::abs(q.norm() - 1.0) > 1e-3 || std::abs(ref.attitude.norm() - 1.0) > 1e-3) {
    out.ok = false;
    return out;
  }
  achieved_given_ = given;  // compute() reads it through achievedTorque()
  out.torque = compute(q, w, ref, dt, unallocated);
  achieved_given_ = false;
  if (!out.torque.allFinite()) {  // a law's own numerical trouble never reaches the mixer
    out.torque.setZero();
    out.ok = false;
  }
  return out;
}

}  // namespace kestrel
