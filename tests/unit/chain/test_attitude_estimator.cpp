// The onboard attitude estimator in the whole chain (InProcessChain, no
// ROS): hovering with IMU noise and gyro bias on and motion capture (noise,
// 10 ms delay, forwarded over the 5 ms uplink), the complementary filter
// stays within 1 degree of the truth and its bias estimate converges within
// 10 s; without the motion-capture attitude the yaw bias is not observable.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "attitude_test_helpers.hpp"
#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel_config/config.hpp"

namespace {

using attitude_test::angleBetween;
using Eigen::Vector3d;
constexpr double kDeg = M_PI / 180.0;
const std::string kConfigDir = KESTREL_CONFIG_DIR;
const Vector3d kBias(0.02, -0.015, 0.01);  // [rad/s], about 1 deg/s

kestrel::ChainConfig noisyHover(kestrel::AttitudeSource source) {
  kestrel::ChainConfig c = kestrel_config::loadChain(kConfigDir + "/vehicles/ardrone.yaml",
                                                     kConfigDir + "/controllers/ardrone.yaml", kConfigDir + "/links.yaml");
  c.imu.enabled = true;  // the sensor model's noise densities and bias random walk
  c.imu.gyro_bias_initial = kBias;
  c.mocap.position_noise_sigma = 0.0005;
  c.mocap.attitude_noise_sigma = 0.1 * kDeg;
  c.estimator.source = source;
  if (source == kestrel::AttitudeSource::kImu) {
    // Without motion capture the accelerometer is the only attitude
    // reference: the imu-only tuning (k_p 0.5, critically damped bias loop).
    c.estimator.k_p = 0.5;
    c.estimator.k_i = 0.2;
  }
  return c;
}

struct HoverRun {
  double worst_after_2s_deg{0.0};
  double bias_error_at_10s{0.0};  // |b_hat - b| [rad/s]
  Vector3d bias_at_10s;
};

HoverRun hover(kestrel::AttitudeSource source, double seconds) {
  kestrel::InProcessChain c(noisyHover(source));
  EXPECT_TRUE(c.position().supervisor().takeoff(1.0).accepted);
  HoverRun r;
  const long n = std::lround(seconds / 1e-3);
  for (long k = 0; k < n; ++k) {
    c.step();
    const double t = (k + 1) * 1e-3;
    if (t > 2.0)
      r.worst_after_2s_deg =
          std::max(r.worst_after_2s_deg, angleBetween(c.attitude().estimator().attitude(), c.sim().state().attitude) / kDeg);
    if (k + 1 == 10000) {
      // The sensor's bias drifts (random walk) from its initial value.
      const Vector3d truth_bias = c.world().imuSensor().gyroBias();
      r.bias_at_10s = c.attitude().estimator().gyroBias();
      r.bias_error_at_10s = (r.bias_at_10s - truth_bias).norm();
    }
  }
  return r;
}

TEST(AttitudeEstimator, WithinOneDegreeInHoverAndBiasConvergesIn10s) {
  const HoverRun r = hover(kestrel::AttitudeSource::kImuMocap, 15.0);
  std::printf("imu_mocap: worst attitude error after 2 s %.3f deg; bias at 10 s (%.4f %.4f %.4f), error %.4f rad/s\n",
              r.worst_after_2s_deg, r.bias_at_10s.x(), r.bias_at_10s.y(), r.bias_at_10s.z(), r.bias_error_at_10s);
  EXPECT_LT(r.worst_after_2s_deg, 1.0) << "estimate vs truth, hover with IMU noise and a 1 deg/s gyro bias";
  EXPECT_LT(r.bias_error_at_10s, 0.1 * kBias.norm()) << "bias estimate within 10 % of the true bias after 10 s";
}

TEST(AttitudeEstimator, WithoutMotionCaptureYawBiasIsNotObservable) {
  const HoverRun r = hover(kestrel::AttitudeSource::kImu, 12.0);
  EXPECT_NEAR(r.bias_at_10s.x(), kBias.x(), 0.1 * kBias.norm()) << "roll bias from gravity";
  EXPECT_NEAR(r.bias_at_10s.y(), kBias.y(), 0.1 * kBias.norm()) << "pitch bias from gravity";
  EXPECT_LT(std::abs(r.bias_at_10s.z()), 0.3 * std::abs(kBias.z())) << "yaw bias: nothing sees it";
}

}  // namespace
