// Live tuning of the predictor (PredictorParams::tunableFields, checkTuning,
// Predictor::retune): the YAML's limits and its rule that kalman gains are
// derived, and a retune that keeps the filter's state.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/common/field_values.hpp"
#include "kestrel/predictor/predictor.hpp"
#include "kestrel/predictor/tracker_gains.hpp"
#include "kestrel_config/config.hpp"
#include "shipped_config.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::FieldValue;
using kestrel::PredictorParams;

constexpr double kInterval = 1.0 / 200.0;  // the shipped motion capture's

bool request(const PredictorParams& now, const std::vector<FieldValue>& values, PredictorParams& out,
             std::string& error) {
  kestrel::ParamCheck c("predictor");
  const bool ok = kestrel::tunedCopy(
      PredictorParams::tunableFields(), now, values,
      [&now](PredictorParams& p, kestrel::ParamCheck& k) { p.checkTuning(now, kInterval, k); }, out, c);
  error = c.summary();
  return ok;
}

FieldValue number(const std::string& name, double v) { return FieldValue::ofNumber(name, v); }
FieldValue text(const std::string& name, const std::string& v) { return FieldValue::ofText(name, v); }

TEST(PredictorLiveTuning, LimitsAndDerivedGains) {
  const PredictorParams now = shipped::ardroneChain().predictor;  // gains: kalman
  ASSERT_EQ(now.gains, kestrel::PredictorGains::kKalman);
  PredictorParams out;
  std::string error;
  EXPECT_FALSE(request(now, {number("max_horizon_s", 6.0)}, out, error));
  EXPECT_EQ(error, "predictor.max_horizon_s: must be in [0.001, 5] (got 6)");
  EXPECT_FALSE(request(now, {number("measurement_sigma_m", NAN)}, out, error));
  EXPECT_NE(error.find("predictor.measurement_sigma_m: must be a finite number"), std::string::npos) << error;
  EXPECT_FALSE(request(now, {number("alpha", 0.5)}, out, error)) << "kalman gains are derived";
  EXPECT_NE(error.find("predictor.alpha: is derived with gains: kalman"), std::string::npos) << error;
  EXPECT_FALSE(request(now, {text("gains", "lqe")}, out, error));
  EXPECT_EQ(error, "predictor.gains: 'lqe' is not one of manual or kalman");
  // A new noise figure: the gains follow it, as from a file.
  ASSERT_TRUE(request(now, {number("measurement_sigma_m", 0.002)}, out, error)) << error;
  const kestrel::TrackerGains g = kestrel::steadyStateTrackerGains(kInterval, 0.002, now.disturbance_jerk_psd);
  EXPECT_EQ(out.alpha, g.alpha);
  EXPECT_EQ(out.gamma, g.gamma);
  EXPECT_LT(out.alpha, now.alpha) << "a noisier sensor gives a smaller gain";
  // Manual: alpha as given, in range.
  ASSERT_TRUE(request(now, {text("gains", "manual"), number("alpha", 0.5)}, out, error)) << error;
  EXPECT_EQ(out.alpha, 0.5);
  EXPECT_FALSE(request(out, {number("alpha", 1.5)}, out, error));
  EXPECT_EQ(error, "predictor.alpha: must be in [0, 1] (got 1.5)");
}

PredictorParams filter() {
  PredictorParams p = shipped::ardroneChain().predictor;
  return p;
}

// Two predictors fed alike; one retuned to what it has at 0.5 s, one to
// compensation off: the first predicts the same, the second hands on the
// filtered state (and its filter state is the same).
TEST(PredictorLiveTuning, RetuneKeepsTheFilterState) {
  const PredictorParams p = filter();
  kestrel::Predictor a(p), b(p), c(p);
  PredictorParams off = p;
  off.compensate = false;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * p.dt;
    kestrel::IssuedCommand cmd;
    cmd.stamp = t;
    cmd.thrust = p.mass * p.gravity * 1.02;
    for (kestrel::Predictor* x : {&a, &b, &c}) x->addCommand(cmd);
    if (k % 5 == 0 && t >= 0.01) {
      kestrel::PoseMeasurement m;
      m.stamp = t - 0.01;
      m.position = Vector3d(0.0, 0.0, 0.5 + 0.01 * m.stamp * m.stamp);
      for (kestrel::Predictor* x : {&a, &b, &c}) x->addMeasurement(m);
    }
    if (k == 500) {
      b.retune(p);
      c.retune(off);
    }
    kestrel::PredictedState sa, sb, sc;
    const auto ra = a.predict(t, sa), rb = b.predict(t, sb), rc = c.predict(t, sc);
    ASSERT_EQ(ra, rb);
    ASSERT_EQ(ra, rc);
    if (ra != kestrel::PredictorStatus::kOk) continue;
    EXPECT_LT((sa.position - sb.position).norm(), 1e-12) << "tick " << k;
    EXPECT_EQ(a.accelerationBias(), c.accelerationBias()) << "tick " << k << ": the filter runs on";
    if (k > 500) {
      EXPECT_FALSE(c.compensating());
      EXPECT_LT(sc.stamp, t) << "tick " << k << ": compensation off hands on the state at the measurement's stamp";
      EXPECT_GT(sa.stamp, t) << "tick " << k;
    }
  }
}

}  // namespace
