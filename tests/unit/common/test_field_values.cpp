// Live tuning's view of a FieldTable (field_values.hpp): flat names, values
// in the file's unit, writes through the table, the changes named.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/field_values.hpp"

namespace {

enum class Mode { kSlow, kFast };
constexpr kestrel::EnumNames<Mode, 2> kModeNames{{{{Mode::kSlow, "slow"}, {Mode::kFast, "fast"}}}};

struct Demo {
  double gain{2.0};
  double tilt{0.5};  // [rad], written in degrees
  Eigen::Vector3d rate{1.0, 2.0, 3.0};
  bool on{true};
  Mode mode{Mode::kSlow};
  static kestrel::FieldTable<Demo> fields() {
    using P = Demo;
    return kestrel::FieldTable<P>()
        .number("gain", &P::gain, kestrel::between(0.5, 10.0))
        .number("tilt_deg", &P::tilt, kestrel::between(3.0, 80.0), kestrel::Need::kRequired, kestrel::kDegrees)
        .vector("rate", &P::rate, kestrel::positive(), kestrel::Need::kRequired, kestrel::Axes::kRollPitchYaw)
        .flag("on", &P::on)
        .choice("mode", &P::mode, kModeNames);
  }
};

TEST(FieldValues, NamesEveryValueInTheFilesUnit) {
  const auto v = kestrel::fieldValues(Demo::fields(), Demo{});
  ASSERT_EQ(v.size(), 7u);
  const char* names[] = {"gain", "tilt_deg", "rate_roll", "rate_pitch", "rate_yaw", "on", "mode"};
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i].name, names[i]) << "value " << i;
  EXPECT_NEAR(v[1].number, 0.5 * 180.0 / M_PI, 1e-12) << "tilt_deg in degrees";
  EXPECT_EQ(v[3].number, 2.0);
  EXPECT_TRUE(v[5].flag);
  EXPECT_EQ(v[6].text, "slow");
}

TEST(FieldValues, LimitsAreTheTables) {
  double lo = 0, hi = 0;
  ASSERT_TRUE(kestrel::fieldLimits(Demo::fields(), "gain", lo, hi));
  EXPECT_EQ(lo, 0.5);
  EXPECT_EQ(hi, 10.0);
  ASSERT_TRUE(kestrel::fieldLimits(Demo::fields(), "rate_yaw", lo, hi));
  EXPECT_EQ(lo, 0.0);
  EXPECT_TRUE(std::isinf(hi));
  EXPECT_FALSE(kestrel::fieldLimits(Demo::fields(), "rate", lo, hi)) << "a vector's values are named per axis";
}

TEST(FieldValues, WritesThroughTheTableAndRefusesWhatItDoesNotKnow) {
  Demo d;
  kestrel::ParamCheck c("demo");
  kestrel::setFieldValues(Demo::fields(),
                          {kestrel::FieldValue::ofNumber("tilt_deg", 30.0),
                           kestrel::FieldValue::ofNumber("rate_pitch", 7.0),
                           kestrel::FieldValue::ofFlag("on", false),
                           kestrel::FieldValue::ofText("mode", "fast")},
                          d, c);
  EXPECT_TRUE(c.ok()) << c.summary();
  EXPECT_NEAR(d.tilt, 30.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(d.rate, Eigen::Vector3d(1.0, 7.0, 3.0));
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.mode, Mode::kFast);

  Demo e;
  kestrel::ParamCheck bad("demo");
  kestrel::setFieldValues(Demo::fields(),
                          {kestrel::FieldValue::ofNumber("speed", 1.0),
                           kestrel::FieldValue::ofText("mode", "turbo"),
                           kestrel::FieldValue::ofFlag("gain", true)},
                          e, bad);
  ASSERT_EQ(bad.errors().size(), 3u) << bad.summary();
  EXPECT_EQ(bad.errors()[0], "demo.speed: is not a tunable field (expected one of gain, tilt_deg, rate, on, mode)");
  EXPECT_EQ(bad.errors()[1], "demo.mode: 'turbo' is not one of slow or fast");
  EXPECT_EQ(bad.errors()[2], "demo.gain: must be a number");
  EXPECT_EQ(e.mode, Mode::kSlow);
  EXPECT_EQ(e.gain, 2.0);
}

TEST(FieldValues, TunedCopyIsCheckedByTheValidatorAndDescribesTheChange) {
  const Demo now;
  auto validate = [](Demo& d, kestrel::ParamCheck& c) { Demo::fields().check(d, c); };
  Demo out;
  kestrel::ParamCheck refused("demo");
  EXPECT_FALSE(kestrel::tunedCopy(Demo::fields(), now, {kestrel::FieldValue::ofNumber("gain", 11.0)}, validate,
                                  out, refused));
  EXPECT_EQ(refused.summary(), "demo.gain: must be in [0.5, 10] (got 11)");
  kestrel::ParamCheck nan("demo");
  EXPECT_FALSE(kestrel::tunedCopy(Demo::fields(), now, {kestrel::FieldValue::ofNumber("rate_roll", NAN)},
                                  validate, out, nan));
  EXPECT_NE(nan.summary().find("demo.rate.roll"), std::string::npos) << nan.summary();
  kestrel::ParamCheck ok("demo");
  ASSERT_TRUE(kestrel::tunedCopy(Demo::fields(), now, {kestrel::FieldValue::ofNumber("gain", 10.0)}, validate,
                                 out, ok))
      << ok.summary();
  EXPECT_EQ(out.gain, 10.0);
  EXPECT_EQ(kestrel::describeChanges(Demo::fields(), now, out), "gain 2 -> 10");
  EXPECT_EQ(kestrel::describeChanges(Demo::fields(), now, now), "");
}

}  // namespace
