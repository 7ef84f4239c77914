// A second-order low-pass on a 3-vector that also gives the derivative of
// its output (the INDI law's filtered angular acceleration; the attitude
// loop's thrust increment).
#pragma once
#include <Eigen/Core>

namespace kestrel {

// x'' = wf^2 (u - x) - 2 zeta wf x' per component, discretised exactly for a
// held input (zero-order hold, the transition computed once per dt):
// value() is the low-passed input, rate() its derivative.
class SecondOrderLowPass3 {
 public:
  SecondOrderLowPass3(double frequency, double damping) : wf_(frequency), zeta_(damping) {}
  void reset(const Eigen::Vector3d& value);
  void update(const Eigen::Vector3d& input, double dt);
  const Eigen::Vector3d& value() const { return x_; }
  const Eigen::Vector3d& rate() const { return v_; }

 private:
  void discretise(double dt);
  double wf_, zeta_;
  double dt_{0.0};
  Eigen::Matrix2d phi_{Eigen::Matrix2d::Identity()};
  Eigen::Vector2d gamma_{Eigen::Vector2d::Zero()};
  Eigen::Vector3d x_{Eigen::Vector3d::Zero()}, v_{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
