#include "kestrel/predictor/tracker_gains.hpp"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kestrel {

TrackerModel whiteJerkModel(double T, double q) {
  TrackerModel m;
  m.transition << 1.0, T, 0.5 * T * T, 0.0, 1.0, T, 0.0, 0.0, 1.0;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  m.process_noise << T5 / 20.0, T4 / 8.0, T3 / 6.0, T4 / 8.0, T3 / 3.0, T2 / 2.0, T3 / 6.0, T2 / 2.0, T;
  m.process_noise *= q;
  return m;
}

TrackerGains steadyStateTrackerGains(double T, double sigma, double q) {
  if (!(T > 0.0) || !(sigma > 0.0) || !(q > 0.0) || !std::isfinite(T) || !std::isfinite(sigma) || !std::isfinite(q))
    throw std::invalid_argument("steadyStateTrackerGains: interval " + std::to_string(T) + " s, sigma " +
                                std::to_string(sigma) + " m, jerk psd " + std::to_string(q) + ": each must be > 0");
  const TrackerModel model = whiteJerkModel(T, q);
  const Eigen::Matrix3d& F = model.transition;
  const Eigen::Matrix3d& Q = model.process_noise;
  const double R = sigma * sigma;
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * R;  // after an update
  Eigen::Vector3d K = Eigen::Vector3d::Zero();
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Matrix3d predicted = F * P * F.transpose() + Q;
    const Eigen::Vector3d k = predicted.col(0) / (predicted(0, 0) + R);
    Eigen::Matrix3d updated = predicted - k * predicted.row(0);
    updated = 0.5 * (updated + updated.transpose());
    const bool converged = (k - K).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + k.cwiseAbs().maxCoeff());
    K = k;
    P = updated;
    if (converged && i > 10) break;
  }
  return {K[0], K[1] * T, K[2] * (T * T)};
}

}  // namespace kestrel
