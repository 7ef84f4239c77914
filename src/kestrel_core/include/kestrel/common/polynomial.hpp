// A polynomial in t with its derivatives, the building block of the quintic
// and minimum-snap trajectories. Evaluating one allocates nothing (the
// trajectory is sampled every position-loop tick): its basis row lives on the
// stack, which bounds the coefficients to kMaxCoefficients.
#pragma once
#include <Eigen/Core>

namespace kestrel {

class Polynomial {
 public:
  static constexpr int kMaxCoefficients = 16;  // degree 15

  Polynomial() = default;
  // c0 + c1 t + ...; std::invalid_argument beyond kMaxCoefficients.
  explicit Polynomial(const Eigen::VectorXd& coefficients);

  // d-th derivative at t.
  double derivative(double t, int d) const;
  double operator()(double t) const { return derivative(t, 0); }
  const Eigen::VectorXd& coefficients() const { return c_; }
  // Row of the d-th derivative of [1, t, t^2, ...] (n coefficients) at t.
  static Eigen::RowVectorXd basis(double t, int d, int n);

 private:
  Eigen::VectorXd c_{Eigen::VectorXd::Zero(1)};
};

}  // namespace kestrel
