// Live tuning of the attitude laws (AttitudeLawParams::tunableFields,
// AttitudeLoop::retune): a request is checked by the YAML's own limits, an
// accepted one gives the flying law its new gains and keeps its state
// (integrals, filters, the estimator), whichever law flies.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/common/field_values.hpp"
#include "kestrel_config/config.hpp"
#include "shipped_config.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using kestrel::AttitudeLawParams;
using kestrel::AttitudeLawType;
using kestrel::FieldValue;

bool request(const AttitudeLawParams& now, const std::vector<FieldValue>& values, AttitudeLawParams& out,
             std::string& error) {
  kestrel::ParamCheck c("attitude");
  const bool ok = kestrel::tunedCopy(
      AttitudeLawParams::tunableFields(), now, values,
      [](AttitudeLawParams& p, kestrel::ParamCheck& k) { p.validate(k); }, out, c);
  error = c.summary();
  return ok;
}

FieldValue number(const std::string& name, double v) { return FieldValue::ofNumber(name, v); }

TEST(AttitudeLiveTuning, RequestsAreCheckedAgainstTheYamlLimits) {
  const AttitudeLawParams now = shipped::ardroneChain().attitude;
  AttitudeLawParams out;
  std::string error;
  EXPECT_FALSE(request(now, {number("quaternion_pd_natural_frequency_roll", 250.0)}, out, error));
  EXPECT_EQ(error, "attitude.quaternion_pd.natural_frequency.roll: must be in [0.1, 200] (got 250)");
  EXPECT_FALSE(request(now, {number("euler_pid_kp_yaw", NAN)}, out, error));
  EXPECT_NE(error.find("attitude.euler_pid.kp.yaw: must be a finite number"), std::string::npos) << error;
  EXPECT_FALSE(request(now, {number("indi_filter_frequency", 40.0)}, out, error)) << "indi's filter is not tunable";
  EXPECT_NE(error.find("indi_filter_frequency: is not a tunable field"), std::string::npos) << error;
  ASSERT_TRUE(request(now, {number("quaternion_pd_natural_frequency_roll", 14.0)}, out, error)) << error;
  EXPECT_EQ(out.quaternion_pd.natural_frequency.x(), 14.0);
  EXPECT_EQ(kestrel::describeChanges(AttitudeLawParams::tunableFields(), now, out),
            "quaternion_pd_natural_frequency_roll 18 -> 14");
}

TEST(AttitudeLiveTuning, EveryTunableNumberRefusedJustPastItsDeclaredLimit) {
  const AttitudeLawParams now = shipped::ardroneChain().attitude;
  const auto table = AttitudeLawParams::tunableFields();
  int checked = 0;
  for (const FieldValue& v : kestrel::fieldValues(table, now)) {
    double lo = 0, hi = 0;
    ASSERT_TRUE(kestrel::fieldLimits(table, v.name, lo, hi)) << v.name;
    AttitudeLawParams out;
    std::string error;
    if (std::isfinite(hi)) {
      EXPECT_TRUE(request(now, {number(v.name, hi)}, out, error)) << v.name << " = " << hi << ": " << error;
      EXPECT_FALSE(request(now, {number(v.name, hi * 1.01 + 1e-6)}, out, error)) << v.name << " past " << hi;
    }
    EXPECT_FALSE(request(now, {number(v.name, lo - 1e-3)}, out, error)) << v.name << " below " << lo;
    EXPECT_FALSE(request(now, {number(v.name, INFINITY)}, out, error)) << v.name << " infinite";
    ++checked;
  }
  EXPECT_EQ(checked, 3 * 3 + 4 * 3 + 2 * 3 + 3 * 3 + 2 * 3 + (2 + 2 * 3) + 3 * 3);
}

class EveryLaw : public ::testing::TestWithParam<AttitudeLawType> {};

// Two loops flown alike; one is retuned with the gains it has at tick 300:
// anything a retune reset (an integral, a filter, the estimator) would
// show in the thrusts that follow.
TEST_P(EveryLaw, RetuneKeepsTheLoopsState) {
  const kestrel::ChainConfig c = shipped::ardroneChain();
  AttitudeLawParams laws = c.attitude;
  laws.law = GetParam();
  kestrel::AttitudeLoop a(c.nominal, c.estimator, laws, c.sim.dt), b(c.nominal, c.estimator, laws, c.sim.dt),
      d(c.nominal, c.estimator, laws, c.sim.dt);
  // Every tunable gain at 0.8 of its value, for loop d: the flying law must take them.
  const auto table = AttitudeLawParams::tunableFields();
  std::vector<FieldValue> scaled = kestrel::fieldValues(table, laws);
  for (FieldValue& v : scaled) v.number *= 0.8;
  AttitudeLawParams changed;
  std::string error;
  ASSERT_TRUE(request(laws, scaled, changed, error)) << error;
  bool differed = false;
  kestrel::ImuReading imu;
  imu.gyro = Vector3d(0.2, -0.1, 0.05);
  imu.specific_force = Vector3d(0.3, 0.1, 9.7);
  kestrel::AttitudeSetpoint sp;
  sp.armed = true;
  sp.thrust = c.nominal.mass * c.nominal.gravity;
  sp.attitude = Quaterniond(Eigen::AngleAxisd(0.2, Vector3d(1.0, 1.0, 0.0).normalized()));
  for (int k = 0; k < 600; ++k) {
    const double t = k * c.sim.dt;
    sp.stamp = t;
    if (k == 300) {
      b.retune(laws);
      d.retune(changed);
    }
    const kestrel::RotorThrustSetpoint& oa = a.update(imu, sp, t);
    const kestrel::RotorThrustSetpoint& ob = b.update(imu, sp, t);
    const kestrel::RotorThrustSetpoint& od = d.update(imu, sp, t);
    ASSERT_EQ(oa.thrust, ob.thrust) << kestrel::toString(GetParam()) << ", tick " << k;
    if (k < 300) ASSERT_EQ(oa.thrust, od.thrust) << "tick " << k << " (before the retune)";
    else differed = differed || oa.thrust != od.thrust;
  }
  EXPECT_TRUE(differed) << kestrel::toString(GetParam()) << ": expected the new gains to change the thrusts after tick 300";
}

INSTANTIATE_TEST_SUITE_P(Laws, EveryLaw, ::testing::ValuesIn(kestrel::allAttitudeLaws()),
                         [](const ::testing::TestParamInfo<AttitudeLawType>& i) {
                           return std::string(kestrel::toString(i.param));
                         });

TEST(AttitudeLiveTuning, NewGainsFlyAtOnceAndAStatefulLawKeepsItsIntegral) {
  const kestrel::ChainConfig c = shipped::ardroneChain();
  const Eigen::Matrix3d j = c.nominal.inertia();
  kestrel::AttitudeReference ref;
  ref.attitude = Quaterniond(Eigen::AngleAxisd(0.1, Vector3d::UnitX()));
  const Quaterniond q = Quaterniond::Identity();
  const Vector3d w(0.1, 0.0, 0.0);
  // quaternion_pd (stateless): retuned, it computes what a law built with the new gains does.
  kestrel::QuaternionPdParams p = c.attitude.quaternion_pd;
  kestrel::QuaternionPdLaw tuned(p, j);
  p.natural_frequency.x() = 12.0;
  tuned.retune(p);
  kestrel::QuaternionPdLaw fresh(p, j);
  EXPECT_EQ(tuned.update(q, w, ref, 0.001).torque, fresh.update(q, w, ref, 0.001).torque);
  // euler_pid: the integral built so far is kept.
  kestrel::EulerPidLaw pid(c.attitude.euler_pid, j);
  for (int i = 0; i < 100; ++i) pid.update(q, w, ref, 0.001);
  const Vector3d integral = pid.integral();
  ASSERT_GT(integral.x(), 0.0);
  kestrel::EulerPidParams e = c.attitude.euler_pid;
  e.kp *= 2.0;
  pid.retune(e);
  EXPECT_EQ(pid.integral(), integral) << "expected the integral kept through the retune";
  // The loop: a law switched in after a retune starts with the new gains.
  kestrel::AttitudeLoop loop(c.nominal, c.estimator, c.attitude, c.sim.dt);
  AttitudeLawParams laws = c.attitude;
  laws.geometric.natural_frequency = Vector3d(10.0, 10.0, 4.0);
  loop.retune(laws);
  loop.setLaw(AttitudeLawType::kGeometric);
  EXPECT_EQ(loop.lawParams().geometric.natural_frequency, Vector3d(10.0, 10.0, 4.0));
  EXPECT_EQ(loop.law(), AttitudeLawType::kGeometric);
}

}  // namespace
