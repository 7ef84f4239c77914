// The predictor's alpha-beta-gamma gains from a noise model (predictor.gains:
// kalman): the steady-state Kalman filter of one axis with state
// (position, velocity, disturbance acceleration), sampled at the motion
// capture's interval T, driven by a white jerk of the disturbance (spectral
// density q) and measured in position with white noise sigma:
//   F = [1 T T^2/2; 0 1 T; 0 0 1],  H = [1 0 0],  R = sigma^2,
//   Q = q [T^5/20 T^4/8 T^3/6; T^4/8 T^3/3 T^2/2; T^3/6 T^2/2 T]
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking
// and Navigation", 2001, sec. 6.3.3, the white-noise jerk model). The
// Riccati recursion is iterated to its fixed point; with the steady gain
// K = (k1, k2, k3) the predictor's update (predictor.cpp) is
//   p += alpha e, v += beta / T e, b += gamma / T^2 e,
// so alpha = k1, beta = k2 T, gamma = k3 T^2. One figure, the tracking index
// lambda = sqrt(q T^5) / sigma, sets all three: a noisier sensor or a
// steadier disturbance gives smaller gains.
#pragma once
#include <Eigen/Core>

namespace kestrel {

struct TrackerGains {
  double alpha{0.0};
  double beta{0.0};
  double gamma{0.0};
};

// The model's F and Q for interval T [s] and jerk spectral density q.
struct TrackerModel {
  Eigen::Matrix3d transition;
  Eigen::Matrix3d process_noise;
};
TrackerModel whiteJerkModel(double interval_s, double jerk_psd);

// interval_s: T [s]; position_sigma_m: sigma [m]; jerk_psd: q [m^2/s^5].
// All > 0 (std::invalid_argument otherwise).
TrackerGains steadyStateTrackerGains(double interval_s, double position_sigma_m, double jerk_psd);

}  // namespace kestrel
