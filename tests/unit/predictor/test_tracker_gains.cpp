// The predictor's gains from its noise model (tracker_gains.hpp): they are
// the steady-state Kalman gains, i.e. on data drawn from that very model
// (white-jerk disturbance, white position noise) no other alpha-beta-gamma
// filter has a smaller position error; they grow with the tracking index.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "kestrel/common/random.hpp"
#include "kestrel/predictor/tracker_gains.hpp"

namespace {

using kestrel::TrackerGains;

// Mean squared position error after each update of an alpha-beta-gamma
// filter (the predictor's update form) on n samples of the model.
double filterMse(const TrackerGains& g, double T, double sigma, double q, int n) {
  const kestrel::TrackerModel model = kestrel::whiteJerkModel(T, q);
  const Eigen::Matrix3d& F = model.transition;
  const Eigen::Matrix3d L = model.process_noise.llt().matrixL();
  const double T2 = T * T;
  kestrel::GaussianSource rng(7);
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), est = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    x = F * x + L * rng.gaussian3();
    const double z = x[0] + sigma * rng.gaussian();
    est = F * est;
    const double e = z - est[0];
    est[0] += g.alpha * e;
    est[1] += g.beta / T * e;
    est[2] += g.gamma / T2 * e;
    if (k > 1000) sum += (est[0] - x[0]) * (est[0] - x[0]);
  }
  return sum / (n - 1001);
}

TEST(TrackerGains, NoOtherGainsTrackTheirModelBetter) {
  const double T = 0.005, sigma = 0.0005, q = 1000.0;
  const TrackerGains g = kestrel::steadyStateTrackerGains(T, sigma, q);
  const int n = 200000;
  const double best = filterMse(g, T, sigma, q, n);
  for (double f : {0.7, 1.3}) {
    for (int which = 0; which < 3; ++which) {
      TrackerGains h = g;
      (which == 0 ? h.alpha : which == 1 ? h.beta : h.gamma) *= f;
      const double mse = filterMse(h, T, sigma, q, n);
      EXPECT_GT(mse, best) << "gain " << "abc"[which] << " x " << f << ": MSE " << mse << " m^2 against "
                           << best << " m^2 with the Kalman gains";
    }
  }
  EXPECT_LT(best, sigma * sigma) << "the filter must beat the raw measurement [m^2]";
}

TEST(TrackerGains, TheShippedNoiseModelGivesTheGainsItsCommentsQuote) {
  const TrackerGains g = kestrel::steadyStateTrackerGains(0.005, 0.0005, 1000.0);
  EXPECT_NEAR(g.alpha, 0.618, 5e-4);
  EXPECT_NEAR(g.beta, 0.292, 5e-4);
  EXPECT_NEAR(g.gamma, 0.069, 5e-4);
}

TEST(TrackerGains, GainsGrowWithTheTrackingIndex) {
  const TrackerGains quiet = kestrel::steadyStateTrackerGains(0.005, 0.001, 10.0);
  const TrackerGains busy = kestrel::steadyStateTrackerGains(0.005, 0.0002, 1e4);
  EXPECT_LT(quiet.alpha, busy.alpha);
  EXPECT_LT(quiet.beta, busy.beta);
  EXPECT_LT(quiet.gamma, busy.gamma);
  EXPECT_GT(quiet.alpha, 0.0);
  EXPECT_LT(busy.alpha, 1.0);
}

TEST(TrackerGains, RefusesFiguresThatAreNotPositive) {
  EXPECT_THROW(kestrel::steadyStateTrackerGains(0.0, 0.001, 1.0), std::invalid_argument);
  EXPECT_THROW(kestrel::steadyStateTrackerGains(0.005, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(kestrel::steadyStateTrackerGains(0.005, 0.001, std::nan("")), std::invalid_argument);
}

}  // namespace
