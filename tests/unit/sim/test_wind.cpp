// Wind model: constant + step ([mishra2017]: 5, 5, 5 m/s at t = 25 s) + first-order
// Dryden-type turbulence discretised exactly (stationary sigma, lag-one
// autocorrelation exp(-V dt / L), stationary start, reproducible streams).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "kestrel/common/param_check.hpp"
#include "kestrel/sim/wind.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::WindModel;
using kestrel::WindParams;

constexpr double kDt = 1e-3;

bool hasError(const kestrel::ParamCheck& c, const std::string& field) {
  for (const auto& e : c.errors())
    if (e.find(field) != std::string::npos) return true;
  return false;
}

WindParams turbulent(uint64_t seed) {
  WindParams p;
  p.turbulence.enabled = true;
  p.turbulence.sigma = {0.8, 0.5, 0.3};
  p.turbulence.length_scale = {1.0, 1.5, 0.5};
  p.turbulence.airspeed = 10.0;  // tau = 0.1, 0.15, 0.05 s
  p.seed = seed;
  return p;
}

TEST(Wind, DefaultsValidateAndBadValuesNameTheField) {
  kestrel::ParamCheck ok;
  WindParams().validate(ok);
  turbulent(1).validate(ok);
  EXPECT_TRUE(ok.ok()) << ok.summary();

  WindParams p = turbulent(1);
  p.constant.y() = std::nan("");
  p.step_time = INFINITY;
  p.turbulence.sigma.z() = -0.1;
  p.turbulence.length_scale.x() = 0.0;
  p.turbulence.airspeed = -1.0;
  kestrel::ParamCheck c("wind");
  p.validate(c);
  EXPECT_EQ(c.errors().size(), 5u) << c.summary();
  for (const char* f : {"wind.constant.y", "wind.step_time", "wind.turbulence.sigma.z",
                        "wind.turbulence.length_scale.x", "wind.turbulence.airspeed"})
    EXPECT_TRUE(hasError(c, f)) << "expected an error naming " << f << "; got: " << c.summary();
  EXPECT_TRUE(hasError(c, "must be in [0, 20]")) << "the limit is named: " << c.summary();
}

TEST(Wind, ConstantIsExact) {
  WindParams p;
  p.constant = {1.25, -0.5, 0.1};
  WindModel w(p, kDt);
  for (int64_t k = 0; k < 10000; ++k) {
    const Vector3d v = w.update(static_cast<double>(k) * kDt);
    ASSERT_EQ(v, p.constant) << "tick " << k << ": got " << v.transpose() << ", expected " << p.constant.transpose();
  }
  EXPECT_EQ(w.turbulence(), Vector3d::Zero()) << "turbulence " << w.turbulence().transpose();
}

TEST(Wind, Mishra2017StepSwitchesExactlyAt25s) {
  WindParams p;
  p.step = {5.0, 5.0, 5.0};
  p.step_time = 25.0;
  WindModel w(p, kDt);
  int64_t first_on = -1;
  for (int64_t k = 0; k <= 30000; ++k) {
    const double t = static_cast<double>(k) * kDt;  // the simulator's clock: tick * dt
    const Vector3d v = w.update(t);
    const Vector3d expected = k < 25000 ? Vector3d::Zero() : Vector3d(5.0, 5.0, 5.0);
    ASSERT_EQ(v, expected) << "tick " << k << " (t = " << t << " s): got " << v.transpose() << ", expected "
                           << expected.transpose();
    if (first_on < 0 && v.x() != 0.0) first_on = k;
  }
  EXPECT_EQ(first_on, 25000) << "the step must switch on at the tick whose time is 25 s";
}

TEST(Wind, StepEdgeAndNoStep) {
  WindParams p;
  p.constant = {1.0, 0.0, 0.0};
  p.step = {0.0, 2.0, 0.0};
  p.step_time = 0.5;
  WindModel w(p, kDt);
  EXPECT_EQ(w.update(0.4999), Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(w.update(0.5), Vector3d(1.0, 2.0, 0.0));
  EXPECT_EQ(w.update(0.6), Vector3d(1.0, 2.0, 0.0));

  p.step_time = -1.0;  // negative: no step at all
  WindModel none(p, kDt);
  for (double t : {0.0, 1.0, 1e6}) EXPECT_EQ(none.update(t), p.constant) << "t = " << t;
}

TEST(Wind, TurbulenceDisabledIsExactlyConstantPlusStep) {
  WindParams p = turbulent(7);
  p.turbulence.enabled = false;
  p.constant = {0.3, -0.2, 0.05};
  p.step = {5.0, 5.0, 5.0};
  p.step_time = 1.0;
  WindModel w(p, kDt);
  for (int64_t k = 0; k < 3000; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const Vector3d expected = p.constant + (k >= 1000 ? p.step : Vector3d::Zero());
    const Vector3d v = w.update(t);
    ASSERT_EQ(v, expected) << "tick " << k << ": got " << v.transpose() << ", expected " << expected.transpose();
  }
  EXPECT_EQ(w.turbulence(), Vector3d::Zero());
}

TEST(Wind, TurbulenceStatisticsMatchDryden) {
  const WindParams p = turbulent(2024);
  WindModel w(p, kDt);
  const int64_t n = 4000000;  // 4000 s: >= 26000 correlation times per axis
  Vector3d sum = Vector3d::Zero(), sum2 = Vector3d::Zero(), lag = Vector3d::Zero();
  Vector3d prev = Vector3d::Zero();
  for (int64_t k = 0; k < n; ++k) {
    const Vector3d u = w.update(static_cast<double>(k) * kDt);
    ASSERT_EQ(u, w.turbulence()) << "no constant, no step: the wind is the turbulence";
    sum += u;
    sum2 += u.cwiseProduct(u);
    if (k > 0) lag += u.cwiseProduct(prev);
    prev = u;
  }
  for (int i = 0; i < 3; ++i) {
    const double sigma = p.turbulence.sigma[i];
    const double a = std::exp(-p.turbulence.airspeed * kDt / p.turbulence.length_scale[i]);
    EXPECT_DOUBLE_EQ(w.correlation()[i], a) << "axis " << i;
    const double mean = sum[i] / n;
    const double var = sum2[i] / n - mean * mean;
    const double std_dev = std::sqrt(var);
    // Standard error of the mean of an AR(1) series: sigma sqrt((1 + a) / ((1 - a) n)).
    const double se_mean = sigma * std::sqrt((1.0 + a) / ((1.0 - a) * n));
    EXPECT_NEAR(mean, 0.0, 5.0 * se_mean) << "axis " << i << ": mean " << mean << ", expected 0 +- " << 5 * se_mean;
    EXPECT_NEAR(std_dev / sigma, 1.0, 0.03) << "axis " << i << ": std " << std_dev << ", expected " << sigma;
    const double r1 = (lag[i] / (n - 1) - mean * mean) / var;
    EXPECT_NEAR(r1, a, 0.01) << "axis " << i << ": lag-one autocorrelation " << r1 << ", expected a = " << a;
    EXPECT_NEAR(r1, a, 1e-3) << "axis " << i << " (tighter: SE ~ 1e-4): " << r1 << " vs " << a;
  }
}

TEST(Wind, TurbulenceStartsFromItsStationaryDistribution) {
  // The first sample over many seeds: N(0, sigma^2), not zero.
  const int m = 20000;
  Vector3d sum = Vector3d::Zero(), sum2 = Vector3d::Zero();
  for (int s = 0; s < m; ++s) {
    WindModel w(turbulent(1000 + static_cast<uint64_t>(s)), kDt);
    const Vector3d u = w.update(0.0);
    EXPECT_EQ(u, w.turbulence());
    sum += u;
    sum2 += u.cwiseProduct(u);
  }
  const Vector3d sigma = turbulent(0).turbulence.sigma;
  for (int i = 0; i < 3; ++i) {
    const double rms = std::sqrt(sum2[i] / m);
    EXPECT_NEAR(sum[i] / m, 0.0, 5.0 * sigma[i] / std::sqrt(m)) << "axis " << i;
    EXPECT_NEAR(rms / sigma[i], 1.0, 0.03) << "axis " << i << ": initial rms " << rms << ", expected " << sigma[i];
  }
}

TEST(Wind, SameSeedSameSequenceOtherSeedDifferent) {
  WindParams p = turbulent(99);
  p.constant = {1.0, 2.0, 0.0};
  p.step = {5.0, 5.0, 5.0};
  p.step_time = 0.5;
  WindModel a(p, kDt), b(p, kDt);
  p.seed = 100;
  WindModel c(p, kDt);
  int differ = 0;
  for (int64_t k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const Vector3d va = a.update(t), vb = b.update(t), vc = c.update(t);
    ASSERT_EQ(va, vb) << "tick " << k << ": " << va.transpose() << " vs " << vb.transpose();
    if (va != vc) ++differ;
  }
  EXPECT_EQ(differ, 2000) << "another seed must give another sequence at every tick";
}

TEST(Wind, ZeroSigmaAxisStaysCalm) {
  WindParams p = turbulent(5);
  p.turbulence.sigma = {0.0, 0.4, 0.0};
  WindModel w(p, kDt);
  double max_y = 0.0;
  for (int64_t k = 0; k < 5000; ++k) {
    const Vector3d v = w.update(static_cast<double>(k) * kDt);
    ASSERT_EQ(v.x(), 0.0) << "tick " << k;
    ASSERT_EQ(v.z(), 0.0) << "tick " << k;
    max_y = std::max(max_y, std::abs(v.y()));
  }
  EXPECT_GT(max_y, 0.1) << "the y axis is turbulent";
}

}  // namespace
