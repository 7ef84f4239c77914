// Refusals the field tables give (kestrel/common/field_table.hpp through the
// loader's Section cursor): a key a table does not know, a value outside a
// table's limit in a scenario override, a choice outside an enum's name
// table. Each names the file, the full field path and the limit or the
// expected names; none of these was refused before the tables (a misspelt
// optional key silently meant "default", an override outside the few
// hand-read keys was ignored).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "kestrel/common/field_table.hpp"
#include "kestrel_config/scenario.hpp"
#include "vehicle_yaml_fixture.hpp"

namespace {

const std::string kConfig = KESTREL_CONFIG_DIR;

// The scenario `body` (a "scenario:" block with the shipped files) refused: the error text, "" if it loads.
std::string scenarioRefusal(std::string body) {
  body.insert(body.find("scenario:\n") + 10, "  vehicle: " + kConfig + "/vehicles/ardrone.yaml\n  controllers: " +
                                                 kConfig + "/controllers/ardrone.yaml\n  links: " + kConfig +
                                                 "/links.yaml\n  duration_s: 1\n");
  vehicle_yaml::TempYaml f("tables", body);
  try {
    kestrel_config::loadScenario(f.path);
  } catch (const kestrel_config::ConfigError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  const char* yaml;     // after "scenario:\n"
  const char* expect;   // substring of the refusal
};

class ScenarioRefusal : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioRefusal, NamesFileFieldAndLimit) {
  const Case& c = GetParam();
  const std::string e = scenarioRefusal(std::string("scenario:\n") + c.yaml);
  EXPECT_NE(e.find(c.expect), std::string::npos) << "expected a refusal containing '" << c.expect << "', got: '" << e
                                                 << "'";
  EXPECT_NE(e.find("/tmp/kestrel_test_tables_"), std::string::npos) << "the file is named: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Tables, ScenarioRefusal,
    ::testing::Values(
        Case{"  duraton_s: 2\n", "field 'scenario.duraton_s' is not known (expected one of duration_s, max_duration_s, initial_position"},
        Case{"  position: {max_tilt: 30}\n", "field 'scenario.position.max_tilt' is not known (expected one of law, natural_frequency"},
        Case{"  position: {natural_frequency: [100, 2, 2]}\n", "scenario.position.natural_frequency.x: must be in [0.05, 50] (got 100)"},
        Case{"  position: {max_tilt_deg: 85}\n", "scenario.position.max_tilt_deg: must be in [3, 80] (got 85)"},
        Case{"  predictor: {alpha: 2}\n", "scenario.predictor.alpha: must be in [0, 1] (got 2)"},
        Case{"  predictor: {mass: 2}\n", "field 'scenario.predictor.mass' is not known"},  // derived from the vehicle, never read
        Case{"  latency: {mocap_delay: 0.01}\n", "field 'scenario.latency.mocap_delay' is not known (expected one of mocap_rate_hz, mocap_delay_s"},
        Case{"  latency: {uplink_delay_jitter_s: 2}\n", "scenario.latency.uplink_delay_jitter_s: must be in [0, 1] (got 2)"},
        Case{"  wind: {gust: [1, 0, 0]}\n", "field 'scenario.wind.gust' is not known (expected one of constant, step, step_time_s, seed, turbulence)"},
        Case{"  wind: {turbulence: {sigma: [1, 1, 1], scale: 3}}\n", "field 'scenario.wind.turbulence.scale' is not known"},
        Case{"  truth: {masss: 1.1}\n", "field 'scenario.truth.masss' is not known (expected one of mass, inertia"},
        Case{"  sensors: {gps: {enabled: true}}\n", "field 'scenario.sensors.gps' is not known (expected one of imu, mocap, rotor_feedback)"},
        Case{"  sensors: {mocap: {rate_hz: 100}}\n", "field 'scenario.sensors.mocap.rate_hz' is not known (expected one of position_noise_sigma"},
        Case{"  sensors: {rotor_feedback: {speed_noise: 1}}\n", "field 'scenario.sensors.rotor_feedback.speed_noise' is not known"},
        Case{"  attitude_gains: {pid: {kp: [1, 1, 1]}}\n", "field 'scenario.attitude_gains.pid' is not known (expected one of quaternion_pd"},
        Case{"  motor_type: brushless\n", "field 'scenario.motor_type' must be one of ideal, first_order or electromechanical (got 'brushless')"},
        Case{"  attitude_gains: {geometric: {natural_frequency: [1, 1, 1], damping: [0, 1, 1]}}\n",
             "scenario.attitude.geometric.damping.roll: must be in [0.1, 5] (got 0)"}));

// The controllers file: blocks that were read key by key now refuse a key their table does not know.
TEST(ControllersRefusal, UnknownKeysInEveryBlockAreNamed) {
  using vehicle_yaml::controllersRefusal;
  struct {
    const char* from;
    const char* to;
    const char* expect;
  } cases[] = {
      {"supervisor:\n", "supervisor:\n  takeof_height: 1.0\n", "field 'supervisor.takeof_height' is not known (expected one of takeoff_height"},
      {"predictor:                    # latency compensation (offboard)\n",
       "predictor:\n  alhpa: 0.5\n", "field 'predictor.alhpa' is not known"},
      {"  rate_hz: 100.0\n", "  rate_hz: 100.0\n  rate: 50\n", "field 'position.rate' is not known (expected one of law"},
      {"  rate_hz: 100.0\n", "  rate_hz: 100.0\n  setpoint_mode: quaternion\n",
       "field 'position.setpoint_mode' must be one of attitude_thrust or thrust_vector_yaw (got 'quaternion')"},
  };
  for (const auto& c : cases) {
    const std::string e = controllersRefusal(c.from, c.to);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected '" << c.expect << "', got: '" << e << "'";
  }
}

// The table's own check: limits in the file's unit, vectors per axis.
TEST(FieldTable, ChecksLimitsInTheFilesUnitPerAxis) {
  struct P {
    double tilt{0.5};  // [rad], written in degrees
    Eigen::Vector3d gains{1.0, 1.0, 1.0};
  };
  const kestrel::FieldTable<P> t = kestrel::FieldTable<P>()
                                       .number("tilt_deg", &P::tilt, kestrel::between(0.0, 45.0), kestrel::Need::kRequired,
                                               kestrel::kDegrees)
                                       .vector("gains", &P::gains, kestrel::positive());
  P p;
  kestrel::ParamCheck ok("block");
  t.check(p, ok);
  EXPECT_TRUE(ok.ok()) << ok.summary();
  p.tilt = 1.0;  // 57.3 deg
  p.gains.z() = -1.0;
  kestrel::ParamCheck bad("block");
  t.check(p, bad);
  EXPECT_EQ(bad.errors().size(), 2u) << bad.summary();
  EXPECT_NE(bad.summary().find("block.tilt_deg: must be in [0, 45] (got 57.2958)"), std::string::npos) << bad.summary();
  EXPECT_NE(bad.summary().find("block.gains.z: must be > 0"), std::string::npos) << bad.summary();
  EXPECT_EQ(t.keys(), "tilt_deg, gains");
}

}  // namespace
