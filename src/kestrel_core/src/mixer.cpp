#include "kestrel/mixer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

namespace kestrel {

Mixer::Mixer(const VehicleParams& p, double min_rotor_thrust, double max_rotor_thrust)
    : lo_(min_rotor_thrust), hi_(max_rotor_thrust) {
  const Eigen::Index n = static_cast<Eigen::Index>(p.rotors.size());
  A_.resize(4, n);
  const double yaw_per_thrust = p.torque_coefficient / p.thrust_coefficient;
  for (Eigen::Index i = 0; i < n; ++i) {
    const RotorGeometry& r = p.rotors[static_cast<size_t>(i)];
    A_(0, i) = 1.0;
    A_(1, i) = r.position.y();   // tau_x = sum y_i T_i
    A_(2, i) = -r.position.x();  // tau_y = -sum x_i T_i
    A_(3, i) = -r.spin * yaw_per_thrust;
  }
  A_pinv_ = A_.completeOrthogonalDecomposition().pseudoInverse();
}

AllocationResult Mixer::allocate(const Eigen::Vector4d& u) const {
  const Eigen::Index n = A_.cols();
  const Eigen::VectorXd c = A_pinv_.col(0);  // torque-free thrust direction
  const Eigen::VectorXd rp = A_pinv_.col(1) * u[1] + A_pinv_.col(2) * u[2];
  const Eigen::VectorXd yaw = A_pinv_.col(3) * u[3];

  // 1. Roll/pitch: largest k in [0, 1] for which some collective fits k*rp
  //    between the limits (pairwise condition on the collective interval).
  double k = 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double a = rp[j] / c[j] - rp[i] / c[i];
      const double b = hi_ / c[j] - lo_ / c[i];
      if (a > 0.0) k = std::min(k, std::max(0.0, b / a));
    }
  const Eigen::VectorXd base = k * rp;

  // 2. Collective: as close as possible to the demand within the interval left.
  double f_lo = -std::numeric_limits<double>::infinity();
  double f_hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    f_lo = std::max(f_lo, (lo_ - base[i]) / c[i]);
    f_hi = std::min(f_hi, (hi_ - base[i]) / c[i]);
  }
  const double f = f_lo <= f_hi ? std::clamp(u[0], f_lo, f_hi) : 0.5 * (f_lo + f_hi);
  Eigen::VectorXd t = base + f * c;

  // 3. Yaw: the largest share of the demand that still fits.
  double s = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (yaw[i] > 0.0) s = std::min(s, std::max(0.0, (hi_ - t[i]) / yaw[i]));
    if (yaw[i] < 0.0) s = std::min(s, std::max(0.0, (lo_ - t[i]) / yaw[i]));
  }
  t += s * yaw;

  AllocationResult r;
  r.rotor_thrusts = t.cwiseMax(lo_).cwiseMin(hi_);
  r.achieved = A_ * r.rotor_thrusts;
  r.unallocated = u - r.achieved;
  r.saturated = k < 1.0 || s < 1.0 || f != u[0];
  return r;
}

}  // namespace kestrel
