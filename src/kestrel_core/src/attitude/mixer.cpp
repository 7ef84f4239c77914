#include "kestrel/attitude/mixer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

namespace kestrel {

void Mixer::allocateMinimumThrust(const Eigen::Vector4d& u, AllocationResult& r) const {
  torque_part_.noalias() = A_pinv_.rightCols<3>() * u.tail<3>();
  const Eigen::VectorXd& c = c_;
  double f = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < c.size(); ++i) f = std::max(f, (lo_ - torque_part_[i]) / c[i]);
  Eigen::Vector4d w = u;
  w[0] = f;
  allocate(w, r);
}

AllocationResult Mixer::allocateMinimumThrust(const Eigen::Vector4d& u) const {
  AllocationResult r;
  allocateMinimumThrust(u, r);
  return r;
}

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
  c_ = A_pinv_.col(0);
  yaw_ = A_pinv_.col(3);
  rp_.setZero(n);
  torque_part_.setZero(n);
}

void Mixer::achieved(AllocationResult& r) const {
  r.achieved.setZero();
  for (Eigen::Index i = 0; i < A_.cols(); ++i) r.achieved += A_.col(i) * r.rotor_thrusts[i];
}

AllocationResult Mixer::allocate(const Eigen::Vector4d& u) const {
  AllocationResult r;
  allocate(u, r);
  return r;
}

void Mixer::allocate(const Eigen::Vector4d& u, AllocationResult& r) const {
  const Eigen::Index n = A_.cols();
  // Fast path, the common case: the exact allocation fits the limits.
  // The two products written out: a 4-wide product through Eigen's general
  // (dynamic-size) matrix-vector kernel cost more than the allocation
  // itself at 1 kHz; these sum in the kernel's order (column by column).
  r.rotor_thrusts.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    r.rotor_thrusts[i] = A_pinv_(i, 0) * u[0] + A_pinv_(i, 1) * u[1] + A_pinv_(i, 2) * u[2] + A_pinv_(i, 3) * u[3];
  r.saturated = false;
  if (r.rotor_thrusts.minCoeff() >= lo_ && r.rotor_thrusts.maxCoeff() <= hi_) {
    achieved(r);
    r.unallocated = u - r.achieved;
    return;
  }
  const Eigen::VectorXd& c = c_;
  const Eigen::VectorXd& yaw = yaw_;
  Eigen::VectorXd& rp = rp_;
  rp = A_pinv_.col(1) * u[1] + A_pinv_.col(2) * u[2];

  // 1. Roll/pitch: largest k in [0, 1] for which some collective fits k*rp
  //    between the limits (pairwise condition on the collective interval).
  double k = 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double a = rp[j] / c[j] - rp[i] / c[i];
      const double b = hi_ / c[j] - lo_ / c[i];
      if (a > 0.0) k = std::min(k, std::max(0.0, b / a));
    }
  Eigen::VectorXd& base = rp;  // k rp, in place
  base *= k;

  // 2. Collective: roll/pitch stay fixed; T = base + f c + s yaw must lie in
  //    the box, a convex polygon in (f, s). Its f-range comes from its
  //    vertices (intersections of the 2n constraint lines); yaw may be given
  //    up to reach the demanded collective.
  const double eps = 1e-9;
  auto feasible = [&](double f, double s) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double t = base[i] + f * c[i] + s * yaw[i];
      if (t < lo_ - eps || t > hi_ + eps) return false;
    }
    return true;
  };
  double f_lo = std::numeric_limits<double>::infinity();
  double f_hi = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    for (Eigen::Index j = i + 1; j < 2 * n; ++j) {
      const Eigen::Index ri = i / 2, rj = j / 2;
      const double bi = (i % 2 ? hi_ : lo_) - base[ri];
      const double bj = (j % 2 ? hi_ : lo_) - base[rj];
      const double det = c[ri] * yaw[rj] - c[rj] * yaw[ri];
      if (std::abs(det) < 1e-12) continue;
      const double f = (bi * yaw[rj] - bj * yaw[ri]) / det;
      const double s = (c[ri] * bj - c[rj] * bi) / det;
      if (feasible(f, s)) {
        f_lo = std::min(f_lo, f);
        f_hi = std::max(f_hi, f);
      }
    }
  if (f_lo > f_hi) {  // degenerate polygon: fall back to the yaw-free interval
    f_lo = -std::numeric_limits<double>::infinity();
    f_hi = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < n; ++i) {
      f_lo = std::max(f_lo, (lo_ - base[i]) / c[i]);
      f_hi = std::min(f_hi, (hi_ - base[i]) / c[i]);
    }
  }
  const double f = std::clamp(u[0], std::min(f_lo, f_hi), std::max(f_lo, f_hi));

  // 3. Yaw: the torque closest to the demand that the remaining room allows.
  double s_lo = -std::numeric_limits<double>::infinity();
  double s_hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = base[i] + f * c[i];
    if (yaw[i] > 0.0) {
      s_lo = std::max(s_lo, (lo_ - t) / yaw[i]);
      s_hi = std::min(s_hi, (hi_ - t) / yaw[i]);
    } else if (yaw[i] < 0.0) {
      s_lo = std::max(s_lo, (hi_ - t) / yaw[i]);
      s_hi = std::min(s_hi, (lo_ - t) / yaw[i]);
    }
  }
  const double s = s_lo <= s_hi ? std::clamp(u[3], s_lo, s_hi) : 0.0;

  r.rotor_thrusts = (base + f * c + s * yaw).cwiseMax(lo_).cwiseMin(hi_);
  achieved(r);
  r.unallocated = u - r.achieved;
  r.saturated = r.unallocated.cwiseAbs().maxCoeff() > 1e-9;
}

}  // namespace kestrel
