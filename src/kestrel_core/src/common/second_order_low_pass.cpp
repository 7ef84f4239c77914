#include "kestrel/common/second_order_low_pass.hpp"

#include <Eigen/LU>

namespace kestrel {

void SecondOrderLowPass3::reset(const Eigen::Vector3d& value) {
  x_ = value;
  v_.setZero();
}

// Phi = exp(A dt), Gamma = A^-1 (Phi - I) B for A = [0 1; -wf^2 -2 zeta wf],
// B = [0; wf^2]: a Taylor series of exp (|A dt| < 1 within the limits, 24
// terms reach machine precision), A invertible (det = wf^2 > 0).
void SecondOrderLowPass3::discretise(double dt) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -wf_ * wf_, -2.0 * zeta_ * wf_;
  const Eigen::Matrix2d ad = a * dt;
  Eigen::Matrix2d term = Eigen::Matrix2d::Identity(), sum = Eigen::Matrix2d::Identity();
  for (int k = 1; k < 24; ++k) {
    term = (term * ad) / static_cast<double>(k);
    sum += term;
  }
  phi_ = sum;
  gamma_ = a.inverse() * (phi_ - Eigen::Matrix2d::Identity()) * Eigen::Vector2d(0.0, wf_ * wf_);
  dt_ = dt;
}

void SecondOrderLowPass3::update(const Eigen::Vector3d& u, double dt) {
  if (dt != dt_) discretise(dt);
  const Eigen::Vector3d x = phi_(0, 0) * x_ + phi_(0, 1) * v_ + gamma_(0) * u;
  v_ = phi_(1, 0) * x_ + phi_(1, 1) * v_ + gamma_(1) * u;
  x_ = x;
}

}  // namespace kestrel
