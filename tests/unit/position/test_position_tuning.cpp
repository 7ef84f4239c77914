// Live tuning of the position law (PdPositionParams::tunableFields,
// PdPositionCore::retune, PositionLoop::retune): a request is checked by the
// YAML's own limits, and an accepted one changes the gains without touching
// the law's integral (bumpless) or the disturbance filter's state.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/common/field_values.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/position/position_loop.hpp"
#include "kestrel_config/config.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::FieldValue;
using kestrel::PdPositionParams;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::ChainConfig ardrone() {
  return kestrel_config::loadChain(kConfigDir + "/vehicles/ardrone.yaml", kConfigDir + "/controllers/ardrone.yaml",
                                   kConfigDir + "/links.yaml");
}

bool request(const PdPositionParams& now, const std::vector<FieldValue>& values, PdPositionParams& out,
             std::string& error) {
  kestrel::ParamCheck c("position");
  const bool ok = kestrel::tunedCopy(
      PdPositionParams::tunableFields(), now, values, [](PdPositionParams& p, kestrel::ParamCheck& k) { p.validate(k); },
      out, c);
  error = c.summary();
  return ok;
}

FieldValue number(const std::string& name, double v) { return FieldValue::ofNumber(name, v); }

TEST(PositionLiveTuning, RequestsAreCheckedAgainstTheYamlLimits) {
  const PdPositionParams now = ardrone().position;
  PdPositionParams out;
  std::string error;
  EXPECT_FALSE(request(now, {number("natural_frequency_x", 80.0)}, out, error));
  EXPECT_EQ(error, "position.natural_frequency.x: must be in [0.05, 50] (got 80)");
  EXPECT_FALSE(request(now, {number("damping_z", NAN)}, out, error));
  EXPECT_NE(error.find("position.damping.z: must be a finite number"), std::string::npos) << error;
  EXPECT_FALSE(request(now, {number("max_tilt_deg", 20.0)}, out, error)) << "the limits are not tunable";
  EXPECT_NE(error.find("max_tilt_deg: is not a tunable field"), std::string::npos) << error;
  ASSERT_TRUE(request(now, {number("natural_frequency_x", 1.1), FieldValue::ofFlag("disturbance_compensation", false)},
                      out, error))
      << error;
  EXPECT_EQ(out.natural_frequency.x(), 1.1);
  EXPECT_FALSE(out.disturbance_compensation);
  EXPECT_EQ(kestrel::describeChanges(PdPositionParams::tunableFields(), now, out),
            "natural_frequency_x 2.2 -> 1.1, disturbance_compensation true -> false");
}

// Every tunable number: its table limit is accepted, just past it refused,
// so the reconfigure check is the YAML's declaration, field by field.
TEST(PositionLiveTuning, EveryTunableNumberRefusedJustPastItsDeclaredLimit) {
  const PdPositionParams now = ardrone().position;
  const auto table = PdPositionParams::tunableFields();
  int checked = 0;
  for (const FieldValue& v : kestrel::fieldValues(table, now)) {
    if (v.kind != FieldValue::Kind::kNumber) continue;
    double lo = 0, hi = 0;
    ASSERT_TRUE(kestrel::fieldLimits(table, v.name, lo, hi)) << v.name;
    PdPositionParams out;
    std::string error;
    EXPECT_TRUE(request(now, {number(v.name, hi)}, out, error)) << v.name << " = " << hi << ": " << error;
    EXPECT_FALSE(request(now, {number(v.name, hi * 1.01 + 1e-6)}, out, error)) << v.name << " past " << hi;
    EXPECT_NE(error.find("must be in [" ), std::string::npos) << v.name << ": " << error;
    EXPECT_FALSE(request(now, {number(v.name, lo - 1e-3)}, out, error)) << v.name << " below " << lo;
    ++checked;
  }
  EXPECT_EQ(checked, 15) << "natural_frequency, damping, integral_gain, integral_limit (x, y, z) and three disturbance_";
}

class Retune : public ::testing::Test {
 protected:
  Retune() : chain(ardrone()) {}
  kestrel::PdPositionController make(const PdPositionParams& p) const {
    const auto& v = chain.nominal;
    return kestrel::PdPositionController(p, v.mass, v.gravity, 4.0 * v.minRotorThrust(), 4.0 * v.maxRotorThrust());
  }
  kestrel::ChainConfig chain;
};

TEST_F(Retune, KeepsTheIntegralBumplessAndChangesOnlyTheGains) {
  PdPositionParams p = chain.position;  // integral_gain z = 3
  kestrel::PdPositionController a = make(p), b = make(p);
  kestrel::PositionEstimate below;
  below.position = Vector3d(0.0, 0.0, 0.9);  // 10 cm low: the z integral builds
  kestrel::PositionReference ref;
  ref.position = Vector3d(0.0, 0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    a.update(below, ref, 0.01);
    b.update(below, ref, 0.01);
  }
  ASSERT_GT(a.integral().z(), 0.09);
  PdPositionParams q = p;
  q.integral_gain.z() = 6.0;
  q.natural_frequency = Vector3d(1.1, 1.2, 1.5);
  b.retune(q);
  EXPECT_NEAR(b.integral().z(), a.integral().z() * 3.0 / 6.0, 1e-15) << "Ki int(e) kept: int scaled by old / new Ki";
  EXPECT_EQ(b.params().natural_frequency, q.natural_frequency);
  EXPECT_EQ(b.params().max_tilt, p.max_tilt) << "limits are not retuned";
  // At the reference (no error) the command is the same: nothing jumped.
  kestrel::PositionEstimate at;
  at.position = ref.position;
  const kestrel::ThrustCommand ca = a.update(at, ref, 0.0), cb = b.update(at, ref, 0.0);
  EXPECT_NEAR(cb.thrust, ca.thrust, 1e-12) << "expected the same collective at zero error after the retune";
  // With an error, the difference is the proportional gain's change times the error.
  kestrel::PositionEstimate off;
  off.position = Vector3d(0.05, 0.0, 1.0);
  const kestrel::ThrustCommand da = a.update(off, ref, 0.0), db = b.update(off, ref, 0.0);
  EXPECT_NEAR(db.acceleration_cmd.x() - da.acceleration_cmd.x(), -(1.1 * 1.1 - 2.2 * 2.2) * 0.05, 1e-12);
}

TEST_F(Retune, LoopKeepsTheDisturbanceFilterState) {
  const auto& v = chain.nominal;
  PdPositionParams p = chain.position;
  kestrel::PositionLoop a(v, p, chain.supervisor, chain.sim.dt, 10), b(v, p, chain.supervisor, chain.sim.dt, 10);
  kestrel::StateEstimate x;
  x.valid = true;
  x.external_acceleration = Vector3d(0.5, -0.2, 0.0);
  ASSERT_TRUE(a.supervisor().takeoff(0.0).accepted);
  ASSERT_TRUE(b.supervisor().takeoff(0.0).accepted);
  for (int64_t k = 0; k < 500; ++k) {
    x.stamp = static_cast<double>(k) * chain.sim.dt;
    a.update(k, x);
    b.update(k, x);
  }
  b.retune(p);  // the same parameters: a retune that reset anything would show
  for (int64_t k = 500; k < 1000; ++k) {
    x.stamp = static_cast<double>(k) * chain.sim.dt;
    const kestrel::AttitudeSetpoint sa = a.update(k, x), sb = b.update(k, x);
    ASSERT_TRUE(sa.armed && sa.thrust > 0.0) << "tick " << k << ": expected the law flying";
    ASSERT_EQ(sa.thrust, sb.thrust) << "tick " << k;
    ASSERT_EQ(sa.attitude.coeffs(), sb.attitude.coeffs()) << "tick " << k;
  }
}

}  // namespace
