// Sensor error models and their random source: GaussianSource (fixed,
// portable streams), IMU white noise and bias random walk, motion-capture
// position/attitude noise through the delay line, rotor feedback noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel/sim/imu_sensor.hpp"
#include "kestrel/sim/motion_capture.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/random.hpp"
#include "kestrel/sim/rotor_feedback_sensor.hpp"
#include "kestrel/common/so3.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
using kestrel::GaussianSource;
using kestrel::ImuNoiseParams;
using kestrel::ImuReading;
using kestrel::ImuSensor;

constexpr double kDt = 1e-3;

bool hasError(const kestrel::ParamCheck& c, const std::string& field) {
  for (const auto& e : c.errors())
    if (e.find(field) != std::string::npos) return true;
  return false;
}

// ---------------------------------------------------------------- random

TEST(Random, SplitMix64MatchesTheReferenceOutputs) {
  // Reference values of SplitMix64 started from 0 (Vigna's splitmix64.c).
  uint64_t s = 0;
  const uint64_t expected[4] = {0xe220a8397b1dcdafULL, 0x6e789e6aa1b965f4ULL, 0x06c45d188009454fULL,
                                0xf88bb8a8724c81ecULL};
  for (int i = 0; i < 4; ++i) {
    const uint64_t got = kestrel::splitMix64(s);
    EXPECT_EQ(got, expected[i]) << "output " << i << ": got " << std::hex << got << ", expected " << expected[i];
  }
}

TEST(Random, StreamIsFixedAcrossMachines) {
  // Golden values computed independently (Python, same algorithms): any
  // change of generator, seeding or normal method shows up here.
  GaussianSource r(42);
  const uint64_t u[3] = {0x15780b2e0c2ec716ULL, 0x6104d9866d113a7eULL, 0xae17533239e499a1ULL};
  for (int i = 0; i < 3; ++i) {
    const uint64_t got = r.nextU64();
    EXPECT_EQ(got, u[i]) << "xoshiro256** output " << i << ": got " << std::hex << got << ", expected " << u[i];
  }
  r.reseed(42);
  const double g[6] = {-1.859871514548262, -0.08782921926608306, 0.7223823698546106,
                       1.70398180390361,   1.0139326901173653,   0.8867275604037972};
  for (int i = 0; i < 6; ++i) {
    const double got = r.gaussian();
    EXPECT_DOUBLE_EQ(got, g[i]) << "normal " << i;
  }
  GaussianSource r2(12345);
  for (int i = 0; i < 999; ++i) r2.gaussian();
  EXPECT_DOUBLE_EQ(r2.gaussian(), -0.4862374284735396) << "normal 1000 of seed 12345";
}

TEST(Random, NormalHistogramAndTailsMatchTheGaussian) {
  // The ziggurat's three paths (rectangles, wedges, the tail beyond
  // R = 3.4426) together: counts in 0.25-wide bins over [-4.5, 4.5] plus the
  // two tails against the normal CDF, Pearson chi-square with 37 degrees of
  // freedom (below 80: p < 1e-4 for a correct sampler), and the share beyond
  // +-R alone (5.8e-4 of the draws).
  GaussianSource r(2024);
  const int n = 2000000;
  const double lo = -4.5, width = 0.25;
  const int bins = 36;
  std::vector<double> count(bins + 2, 0.0);
  double beyond_r = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = r.gaussian();
    ASSERT_TRUE(std::isfinite(x));
    if (std::abs(x) > 3.442619855899) beyond_r += 1.0;
    const int b = x < lo ? 0 : x >= -lo ? bins + 1 : 1 + static_cast<int>((x - lo) / width);
    count[static_cast<size_t>(std::min(b, bins))] += 1.0;
  }
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double chi2 = 0.0;
  for (int b = 0; b < bins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : lo + (b - 1) * width;
    const double c = b == bins + 1 ? INFINITY : lo + b * width;
    const double expected = n * (cdf(c) - cdf(a));
    chi2 += (count[static_cast<size_t>(b)] - expected) * (count[static_cast<size_t>(b)] - expected) / expected;
  }
  EXPECT_LT(chi2, 80.0) << "Pearson chi-square over " << bins + 2 << " bins";
  const double p_tail = 2.0 * (1.0 - cdf(3.442619855899));
  EXPECT_NEAR(beyond_r, n * p_tail, 5.0 * std::sqrt(n * p_tail)) << "draws beyond the ziggurat's tail start R";
}

TEST(Random, UniformAndNormalMoments) {
  GaussianSource r(7);
  const int n = 1000000;
  double su = 0, umin = 1, umax = 0, sg = 0, sg2 = 0, sg4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.uniform();
    su += x;
    umin = std::min(umin, x);
    umax = std::max(umax, x);
  }
  for (int i = 0; i < n; ++i) {
    const double x = r.gaussian();
    sg += x;
    sg2 += x * x;
    sg4 += x * x * x * x;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n)) << "uniform mean";
  EXPECT_NEAR(sg / n, 0.0, 5.0 / std::sqrt(n)) << "normal mean";
  EXPECT_NEAR(sg2 / n, 1.0, 5.0 * std::sqrt(2.0 / n)) << "normal variance";
  EXPECT_NEAR(sg4 / n, 3.0, 5.0 * std::sqrt(96.0 / n)) << "normal fourth moment (Gaussian: 3)";
}

// ---------------------------------------------------------------- IMU

ImuNoiseParams imuParams(uint64_t seed) {
  ImuNoiseParams p;
  p.enabled = true;
  p.gyro_noise_density = 2.0e-4;
  p.gyro_bias_random_walk = 0.0;
  p.gyro_bias_initial = {0.01, -0.02, 0.005};
  p.accel_noise_density = 4.0e-3;
  p.accel_bias_random_walk = 0.0;
  p.accel_bias_initial = {0.1, -0.05, 0.2};
  p.seed = seed;
  return p;
}

ImuReading someTruth(int64_t k) {
  ImuReading t;
  const double s = static_cast<double>(k) * kDt;
  t.gyro = {0.3 * std::sin(s), -0.2, 0.1 * std::cos(2 * s)};
  t.specific_force = {0.5 * std::cos(s), 0.2, 9.81 + 0.1 * std::sin(3 * s)};
  return t;
}

TEST(ImuSensor, ValidateNamesFieldAndLimit) {
  kestrel::ParamCheck ok;
  ImuNoiseParams().validate(ok, kDt);
  imuParams(1).validate(ok, kDt);
  EXPECT_TRUE(ok.ok()) << ok.summary();

  ImuNoiseParams p = imuParams(1);
  p.gyro_noise_density = -1e-4;
  p.accel_noise_density = 1.0;  // 31.6 m/s^2 per sample at 1 kHz
  p.gyro_bias_random_walk = std::nan("");
  p.accel_bias_initial.z() = 9.81;
  kestrel::ParamCheck c("imu_noise");
  p.validate(c, kDt);
  EXPECT_EQ(c.errors().size(), 4u) << c.summary();
  for (const char* f : {"imu_noise.gyro_noise_density", "imu_noise.accel_noise_density",
                        "imu_noise.gyro_bias_random_walk", "imu_noise.accel_bias_initial.z"})
    EXPECT_TRUE(hasError(c, f)) << "expected an error naming " << f << "; got: " << c.summary();
  EXPECT_TRUE(hasError(c, "must be in [-5, 5]")) << c.summary();

  kestrel::ParamCheck bad_dt("imu_noise");
  imuParams(1).validate(bad_dt, 0.0);
  EXPECT_TRUE(hasError(bad_dt, "imu_noise.dt")) << bad_dt.summary();
}

TEST(ImuSensor, DisabledIsExactTruth) {
  ImuNoiseParams p = imuParams(3);
  p.enabled = false;
  p.gyro_bias_random_walk = 1e-3;
  ImuSensor imu(p, kDt);
  for (int64_t k = 0; k < 1000; ++k) {
    const ImuReading t = someTruth(k);
    const ImuReading m = imu.measure(t);
    ASSERT_EQ(m.gyro, t.gyro) << "tick " << k << ": got " << m.gyro.transpose() << ", expected " << t.gyro.transpose();
    ASSERT_EQ(m.specific_force, t.specific_force) << "tick " << k;
  }
  EXPECT_EQ(imu.gyroBias(), Vector3d::Zero());
  EXPECT_EQ(imu.accelBias(), Vector3d::Zero());
}

TEST(ImuSensor, WhiteNoiseSigmaIsDensityOverRootDtAndMeanIsTheBias) {
  const ImuNoiseParams p = imuParams(11);
  ImuSensor imu(p, kDt);
  const double sg = p.gyro_noise_density / std::sqrt(kDt);
  const double sa = p.accel_noise_density / std::sqrt(kDt);
  EXPECT_DOUBLE_EQ(imu.gyroNoiseSigma(), sg);
  EXPECT_DOUBLE_EQ(imu.accelNoiseSigma(), sa);
  const int n = 200000;
  Vector3d g1 = Vector3d::Zero(), g2 = Vector3d::Zero(), a1 = Vector3d::Zero(), a2 = Vector3d::Zero();
  for (int64_t k = 0; k < n; ++k) {
    const ImuReading t = someTruth(k);
    const ImuReading m = imu.measure(t);
    const Vector3d eg = m.gyro - t.gyro, ea = m.specific_force - t.specific_force;
    g1 += eg;
    g2 += eg.cwiseProduct(eg);
    a1 += ea;
    a2 += ea.cwiseProduct(ea);
  }
  EXPECT_EQ(imu.gyroBias(), p.gyro_bias_initial) << "no random walk: the bias stays put";
  for (int i = 0; i < 3; ++i) {
    const double gm = g1[i] / n, am = a1[i] / n;
    const double gs = std::sqrt(g2[i] / n - gm * gm), as = std::sqrt(a2[i] / n - am * am);
    EXPECT_NEAR(gs / sg, 1.0, 0.03) << "gyro axis " << i << ": std " << gs << ", expected " << sg;
    EXPECT_NEAR(as / sa, 1.0, 0.03) << "accel axis " << i << ": std " << as << ", expected " << sa;
    EXPECT_NEAR(gm, p.gyro_bias_initial[i], 5.0 * sg / std::sqrt(n))
        << "gyro axis " << i << ": mean error " << gm << ", expected the bias " << p.gyro_bias_initial[i];
    EXPECT_NEAR(am, p.accel_bias_initial[i], 5.0 * sa / std::sqrt(n))
        << "accel axis " << i << ": mean error " << am << ", expected the bias " << p.accel_bias_initial[i];
  }
}

TEST(ImuSensor, BiasRandomWalkVarianceGrowsAsRwSquaredT) {
  const double rw_g = 1.0e-3, rw_a = 2.0e-2;  // exaggerated for the test
  const double T = 1.0;
  const int64_t steps = std::llround(T / kDt);  // samples at t = 0, dt, ..., T
  const int m = 2000;                           // independent seeds
  Vector3d sg = Vector3d::Zero(), sg2 = Vector3d::Zero(), sa = Vector3d::Zero(), sa2 = Vector3d::Zero();
  for (int s = 0; s < m; ++s) {
    ImuNoiseParams p = imuParams(50000 + static_cast<uint64_t>(s));
    p.gyro_bias_random_walk = rw_g;
    p.accel_bias_random_walk = rw_a;
    ImuSensor imu(p, kDt);
    ImuReading truth;
    const ImuReading first = imu.measure(truth);
    (void)first;
    if (s == 0) {
      EXPECT_EQ(imu.gyroBias(), p.gyro_bias_initial) << "the first sample carries the initial bias";
    }
    for (int64_t k = 1; k <= steps; ++k) imu.measure(truth);
    const Vector3d dg = imu.gyroBias() - p.gyro_bias_initial, da = imu.accelBias() - p.accel_bias_initial;
    sg += dg;
    sg2 += dg.cwiseProduct(dg);
    sa += da;
    sa2 += da.cwiseProduct(da);
  }
  const double vg = rw_g * rw_g * T, va = rw_a * rw_a * T;
  for (int i = 0; i < 3; ++i) {
    // Relative standard error of a variance from m samples: sqrt(2 / m) = 3.2 %.
    EXPECT_NEAR(sg2[i] / m / vg, 1.0, 0.15) << "gyro axis " << i << ": bias variance " << sg2[i] / m
                                            << " after " << T << " s, expected rw^2 T = " << vg;
    EXPECT_NEAR(sa2[i] / m / va, 1.0, 0.15) << "accel axis " << i << ": bias variance " << sa2[i] / m
                                            << ", expected " << va;
    EXPECT_NEAR(sg[i] / m, 0.0, 5.0 * std::sqrt(vg / m)) << "gyro axis " << i << ": mean drift";
    EXPECT_NEAR(sa[i] / m, 0.0, 5.0 * std::sqrt(va / m)) << "accel axis " << i << ": mean drift";
  }
}

TEST(ImuSensor, SameSeedSameNoiseOtherSeedDifferent) {
  ImuNoiseParams p = imuParams(77);
  p.gyro_bias_random_walk = 1e-4;
  p.accel_bias_random_walk = 1e-3;
  ImuSensor a(p, kDt), b(p, kDt);
  p.seed = 78;
  ImuSensor c(p, kDt);
  int differ = 0;
  for (int64_t k = 0; k < 1000; ++k) {
    const ImuReading t = someTruth(k);
    const ImuReading ma = a.measure(t), mb = b.measure(t), mc = c.measure(t);
    ASSERT_EQ(ma.gyro, mb.gyro) << "tick " << k;
    ASSERT_EQ(ma.specific_force, mb.specific_force) << "tick " << k;
    if (ma.gyro != mc.gyro && ma.specific_force != mc.specific_force) ++differ;
  }
  EXPECT_EQ(a.gyroBias(), b.gyroBias());
  EXPECT_EQ(differ, 1000);
}

// ---------------------------------------------------------------- motion capture

kestrel::RigidBodyState movingTruth(int64_t k) {
  kestrel::RigidBodyState s;
  const double t = static_cast<double>(k) * kDt;
  s.position = {std::sin(t), 0.5 * t, 1.0 + 0.2 * std::cos(3 * t)};
  s.attitude = Quaterniond(Eigen::AngleAxisd(0.7 * t, Vector3d(0.3, -0.4, 1.0).normalized()));
  return s;
}

TEST(MotionCaptureNoise, ValidateNamesFieldAndLimit) {
  kestrel::MotionCaptureParams p;
  kestrel::ParamCheck ok;
  p.validate(ok, kDt);
  EXPECT_TRUE(ok.ok()) << ok.summary();
  p.position_noise_sigma = -0.001;
  p.attitude_noise_sigma = 1.0;  // rad: 57 deg
  kestrel::ParamCheck c("mocap");
  p.validate(c, kDt);
  EXPECT_EQ(c.errors().size(), 2u) << c.summary();
  EXPECT_TRUE(hasError(c, "mocap.position_noise_sigma: must be in [0, 0.1]")) << c.summary();
  EXPECT_TRUE(hasError(c, "mocap.attitude_noise_sigma_deg: must be in [0, 11.4]")) << c.summary();
}

TEST(MotionCaptureNoise, ZeroSigmaIsExact) {
  kestrel::MotionCaptureParams p;
  p.seed = 12345;
  kestrel::MotionCaptureSensor mocap(p, kDt);
  int count = 0;
  for (int64_t k = 0; k < 2000; ++k) {
    const auto m = mocap.update(k, movingTruth(k));
    if (!m) continue;
    ++count;
    const kestrel::RigidBodyState s = movingTruth(k - mocap.delayTicks());
    ASSERT_EQ(m->position, s.position) << "tick " << k;
    ASSERT_EQ(m->attitude.coeffs(), s.attitude.coeffs()) << "tick " << k;
  }
  EXPECT_EQ(count, 398);
}

TEST(MotionCaptureNoise, PositionAndAttitudeStatisticsAndDelay) {
  kestrel::MotionCaptureParams p;
  p.rate_hz = 200.0;
  p.delay_s = 0.010;
  p.position_noise_sigma = 0.002;
  p.attitude_noise_sigma = 0.01;
  p.seed = 31;
  kestrel::MotionCaptureSensor mocap(p, kDt);
  ASSERT_EQ(mocap.periodTicks(), 5);
  ASSERT_EQ(mocap.delayTicks(), 10);
  const int64_t ticks = 500010;
  Vector3d p1 = Vector3d::Zero(), p2 = Vector3d::Zero(), r1 = Vector3d::Zero(), r2 = Vector3d::Zero();
  int64_t n = 0, last_release = -1;
  double max_norm_error = 0.0;
  for (int64_t k = 0; k < ticks; ++k) {
    const auto m = mocap.update(k, movingTruth(k));
    if (!m) continue;
    // The delay still holds: released delay ticks after its stamp, stamp = sample time.
    ASSERT_DOUBLE_EQ(m->stamp, static_cast<double>(k - 10) * kDt) << "released at tick " << k;
    if (last_release >= 0) {
      ASSERT_EQ(k - last_release, 5) << "released at tick " << k;
    } else {
      EXPECT_EQ(k, 10) << "first release";
    }
    last_release = k;
    const kestrel::RigidBodyState s = movingTruth(k - 10);
    const Vector3d ep = m->position - s.position;
    const Vector3d er = kestrel::attitudeError(s.attitude, m->attitude);  // body-frame rotation vector
    max_norm_error = std::max(max_norm_error, std::abs(m->attitude.norm() - 1.0));
    p1 += ep;
    p2 += ep.cwiseProduct(ep);
    r1 += er;
    r2 += er.cwiseProduct(er);
    ++n;
  }
  ASSERT_EQ(n, 100000);
  EXPECT_LT(max_norm_error, 1e-12) << "measured quaternions are unit";
  const double sp = p.position_noise_sigma, sr = p.attitude_noise_sigma;
  for (int i = 0; i < 3; ++i) {
    const double pm = p1[i] / n, ps = std::sqrt(p2[i] / n - pm * pm);
    EXPECT_NEAR(ps / sp, 1.0, 0.03) << "position axis " << i << ": std " << ps << ", expected " << sp;
    EXPECT_NEAR(pm, 0.0, 5.0 * sp / std::sqrt(n)) << "position axis " << i << ": mean " << pm;
    const double rm = r1[i] / n, rrms = std::sqrt(r2[i] / n);
    EXPECT_NEAR(rrms / sr, 1.0, 0.05) << "attitude axis " << i << ": rms " << rrms << ", expected " << sr;
    EXPECT_NEAR(rm, 0.0, 5.0 * sr / std::sqrt(n)) << "attitude axis " << i << ": mean " << rm;
  }
}

TEST(MotionCaptureNoise, SameSeedSameSamplesOtherSeedDifferent) {
  kestrel::MotionCaptureParams p;
  p.position_noise_sigma = 0.001;
  p.attitude_noise_sigma = 0.005;
  p.seed = 8;
  kestrel::MotionCaptureSensor a(p, kDt), b(p, kDt);
  p.seed = 9;
  kestrel::MotionCaptureSensor c(p, kDt);
  int released = 0, differ = 0;
  for (int64_t k = 0; k < 1000; ++k) {
    const auto s = movingTruth(k);
    const auto ma = a.update(k, s), mb = b.update(k, s), mc = c.update(k, s);
    ASSERT_EQ(ma.has_value(), mb.has_value());
    ASSERT_EQ(ma.has_value(), mc.has_value());
    if (!ma) continue;
    ++released;
    ASSERT_EQ(ma->position, mb->position) << "tick " << k;
    ASSERT_EQ(ma->attitude.coeffs(), mb->attitude.coeffs()) << "tick " << k;
    if (ma->position != mc->position && ma->attitude.coeffs() != mc->attitude.coeffs()) ++differ;
  }
  EXPECT_EQ(released, 198);
  EXPECT_EQ(differ, released);
}

// ---------------------------------------------------------------- rotor feedback

TEST(RotorFeedback, ValidateNamesFieldAndLimit) {
  kestrel::RotorFeedbackParams p;
  kestrel::ParamCheck ok;
  p.validate(ok);
  EXPECT_TRUE(ok.ok()) << ok.summary();
  p.speed_noise_sigma = -1.0;
  p.power_noise_sigma = INFINITY;
  kestrel::ParamCheck c("rotor_feedback");
  p.validate(c);
  EXPECT_EQ(c.errors().size(), 2u) << c.summary();
  EXPECT_TRUE(hasError(c, "rotor_feedback.speed_noise_sigma: must be in [0, 100]")) << c.summary();
  EXPECT_TRUE(hasError(c, "rotor_feedback.power_noise_sigma")) << c.summary();
}

TEST(RotorFeedback, DisabledIsExact) {
  kestrel::RotorFeedbackParams p;
  p.enabled = false;
  kestrel::RotorFeedbackSensor sensor(p);
  VectorXd w(4), pw(4), wo, po;
  w << 300.0, 310.5, 0.0, 450.25;
  pw << 5.0, 5.5, 0.0, 9.75;
  for (int k = 0; k < 100; ++k) {
    sensor.measure(w, pw, wo, po);
    ASSERT_EQ(wo, w) << "got " << wo.transpose() << ", expected " << w.transpose();
    ASSERT_EQ(po, pw) << "got " << po.transpose() << ", expected " << pw.transpose();
  }
}

TEST(RotorFeedback, NoiseSigmaPerRotorAndNoReallocation) {
  kestrel::RotorFeedbackParams p;
  p.enabled = true;
  p.speed_noise_sigma = 3.0;
  p.power_noise_sigma = 0.2;
  p.seed = 4242;
  kestrel::RotorFeedbackSensor sensor(p);
  const int rotors = 4;
  VectorXd w(rotors), pw(rotors), wo(rotors), po(rotors);
  w << 300.0, 310.0, 320.0, 330.0;
  pw << 5.0, 6.0, 7.0, 8.0;
  const double* wo_data = wo.data();
  const double* po_data = po.data();
  const int n = 200000;
  VectorXd s1 = VectorXd::Zero(2 * rotors), s2 = VectorXd::Zero(2 * rotors);
  for (int k = 0; k < n; ++k) {
    sensor.measure(w, pw, wo, po);
    for (int i = 0; i < rotors; ++i) {
      const double ew = wo[i] - w[i], ep = po[i] - pw[i];
      s1[i] += ew;
      s2[i] += ew * ew;
      s1[rotors + i] += ep;
      s2[rotors + i] += ep * ep;
    }
  }
  EXPECT_EQ(wo.data(), wo_data) << "speed_out kept its buffer";
  EXPECT_EQ(po.data(), po_data) << "power_out kept its buffer";
  for (int j = 0; j < 2 * rotors; ++j) {
    const double sigma = j < rotors ? p.speed_noise_sigma : p.power_noise_sigma;
    const double mean = s1[j] / n, sd = std::sqrt(s2[j] / n - mean * mean);
    const char* what = j < rotors ? "speed" : "power";
    EXPECT_NEAR(sd / sigma, 1.0, 0.03) << what << " rotor " << j % rotors << ": std " << sd << ", expected " << sigma;
    EXPECT_NEAR(mean, 0.0, 5.0 * sigma / std::sqrt(n)) << what << " rotor " << j % rotors << ": mean " << mean;
  }
}

TEST(RotorFeedback, ResizesOutputsAndAllowsAliasing) {
  kestrel::RotorFeedbackParams p;
  p.enabled = true;
  p.seed = 5;
  kestrel::RotorFeedbackSensor a(p), b(p);
  VectorXd w = VectorXd::Constant(6, 400.0), pw = VectorXd::Constant(6, 7.0), wo, po;
  a.measure(w, pw, wo, po);
  ASSERT_EQ(wo.size(), 6);
  ASSERT_EQ(po.size(), 6);
  VectorXd w2 = w, p2 = pw;
  b.measure(w2, p2, w2, p2);  // in place
  EXPECT_EQ(w2, wo) << "in-place gives the same numbers: " << w2.transpose() << " vs " << wo.transpose();
  EXPECT_EQ(p2, po);
}

TEST(RotorFeedback, SameSeedSameNoiseOtherSeedDifferent) {
  kestrel::RotorFeedbackParams p;
  p.enabled = true;
  p.seed = 10;
  kestrel::RotorFeedbackSensor a(p), b(p);
  p.seed = 11;
  kestrel::RotorFeedbackSensor c(p);
  VectorXd w = VectorXd::Constant(4, 350.0), pw = VectorXd::Constant(4, 6.0);
  VectorXd wa, pa, wb, pb, wc, pc;
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    a.measure(w, pw, wa, pa);
    b.measure(w, pw, wb, pb);
    c.measure(w, pw, wc, pc);
    ASSERT_EQ(wa, wb) << "call " << k;
    ASSERT_EQ(pa, pb) << "call " << k;
    if (wa != wc && pa != pc) ++differ;
  }
  EXPECT_EQ(differ, 1000);
}

TEST(Sensors, StreamsAreIndependentOfEachOther) {
  // Each model owns its generator: running the IMU or not does not change the
  // motion-capture samples (same seed value on purpose).
  kestrel::MotionCaptureParams mp;
  mp.position_noise_sigma = 0.001;
  mp.seed = 1;
  ImuNoiseParams ip = imuParams(1);
  kestrel::MotionCaptureSensor alone(mp, kDt), with_imu(mp, kDt);
  ImuSensor imu(ip, kDt);
  for (int64_t k = 0; k < 500; ++k) {
    imu.measure(someTruth(k));
    const auto a = alone.update(k, movingTruth(k));
    const auto b = with_imu.update(k, movingTruth(k));
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
      ASSERT_EQ(a->position, b->position) << "tick " << k;
    }
  }
}

}  // namespace
