// Scenario files: the shipped ones load; truth perturbation, wind and sensor
// blocks reach the chain configuration; bad values are refused with the
// file and the field named.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "kestrel/eval/flight_metrics.hpp"
#include "kestrel/sim/truth_perturbation.hpp"
#include "kestrel_config/scenario.hpp"

namespace {

const std::string kConfig = KESTREL_CONFIG_DIR;

// Written to /tmp with absolute paths to the shipped files, so a crashed
// test leaves nothing behind in config/.
std::string writeScenario(const std::string& name, std::string body) {
  const std::string path = "/tmp/kestrel_test_scenario_" + name + ".yaml";
  if (body.find("vehicle:") == std::string::npos)
    body.insert(body.find("scenario:\n") + 10, "  vehicle: " + kConfig + "/vehicles/ardrone.yaml\n");
  body.insert(body.find("scenario:\n") + 10, "  controllers: " + kConfig + "/controllers/ardrone.yaml\n  links: " +
                                                  kConfig + "/links.yaml\n");
  std::ofstream(path) << body;
  return path;
}

struct Cleanup {
  std::string path;
  ~Cleanup() { std::remove(path.c_str()); }
};

std::string refusal(const std::string& body) {
  Cleanup c{writeScenario("bad", body)};
  try {
    kestrel_config::loadScenario(c.path);
  } catch (const kestrel_config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"demo", "full_stack"}) {
    const kestrel_config::Scenario s = kestrel_config::loadScenario(kConfig + "/scenarios/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_TRUE(s.mission.has_value()) << name;
    EXPECT_EQ(s.chain.truth.name, "ardrone");
  }
  const kestrel_config::Scenario f = kestrel_config::loadScenario(kConfig + "/scenarios/full_stack.yaml");
  EXPECT_DOUBLE_EQ(f.duration_s, 60.0);
  EXPECT_TRUE(f.chain.wind.turbulence.enabled);
  EXPECT_TRUE(f.chain.imu.enabled);
  EXPECT_DOUBLE_EQ(f.chain.mocap.position_noise_sigma, 0.0005);
  EXPECT_EQ(f.chain.wind.seed, 11u);
}

TEST(Scenario, TruthPerturbationScalesTruthOnly) {
  Cleanup c{writeScenario("truth", "scenario:\n  duration_s: 1\n  truth: {mass: 1.2, thrust_coefficient: 0.9, inertia: 1.1}\n")};
  const kestrel_config::Scenario s = kestrel_config::loadScenario(c.path);
  EXPECT_NEAR(s.chain.truth.mass, 1.2 * s.chain.nominal.mass, 1e-15);
  EXPECT_NEAR(s.chain.truth.thrust_coefficient, 0.9 * s.chain.nominal.thrust_coefficient, 1e-20);
  EXPECT_NEAR(s.chain.truth.inertia_diag.z(), 1.1 * s.chain.nominal.inertia_diag.z(), 1e-15);
  EXPECT_DOUBLE_EQ(s.chain.nominal.mass, 0.335) << "controllers keep the nominal vehicle";
  EXPECT_DOUBLE_EQ(s.chain.predictor.mass, 0.335) << "the predictor uses the nominal mass";
}

TEST(Scenario, WindStepOfMishra2017) {
  Cleanup c{writeScenario("wind", "scenario:\n  duration_s: 30\n  wind: {step: [5, 5, 5], step_time_s: 25}\n")};
  const kestrel_config::Scenario s = kestrel_config::loadScenario(c.path);
  EXPECT_EQ(s.chain.wind.step, Eigen::Vector3d(5, 5, 5));
  EXPECT_DOUBLE_EQ(s.chain.wind.step_time, 25.0);
  EXPECT_FALSE(s.chain.wind.turbulence.enabled);
}

TEST(Scenario, BadValuesAreRefusedNamingTheField) {
  std::string e = refusal("scenario:\n  duration_s: 1\n  truth: {mass: 0.0}\n");
  EXPECT_NE(e.find("truth.mass"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  dt: 0.5\n");
  EXPECT_NE(e.find("scenario.dt"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  wind: {constant: [1, .nan, 0]}\n");
  EXPECT_NE(e.find("wind"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  sensors: {imu: {enabled: true, gyro_noise_density: -1}}\n");
  EXPECT_NE(e.find("gyro_noise_density"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 0\n");
  EXPECT_NE(e.find("scenario.duration_s"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  vehicle: vehicles/does_not_exist.yaml\n");
  EXPECT_NE(e.find("does_not_exist"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  initial_position: [0, 0]\n");
  EXPECT_NE(e.find("scenario.initial_position"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  position: {max_tilt_deg: 85}\n");
  EXPECT_NE(e.find("position.max_tilt"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  position: {disturbance_time_constant: -0.1}\n");
  EXPECT_NE(e.find("position.disturbance_time_constant"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  position: {disturbance_compensation: maybe}\n");
  EXPECT_NE(e.find("scenario.position.disturbance_compensation"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  position: {disturbance_lead_s: 2.0}\n");
  EXPECT_NE(e.find("position.disturbance_lead_s"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  position: {integral_gain: [0, 0, -1]}\n");
  EXPECT_NE(e.find("position.integral_gain.z"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  predictor: {imu_telemetry: maybe}\n");
  EXPECT_NE(e.find("scenario.predictor.imu_telemetry"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  latency: {telemetry_delay_s: 0.0}\n");
  EXPECT_NE(e.find("latency.telemetry_delay_s"), std::string::npos) << e;
  e = refusal("scenario:\n  duration_s: 1\n  latency: {mocap_delay_jitter_s: -0.01}\n");
  EXPECT_NE(e.find("scenario.latency.mocap_delay_jitter_s"), std::string::npos) << e;
}

TEST(TruthPerturbation, RefusesFactorsOutOfRangeAndIdentityIsExact) {
  kestrel::TruthPerturbation t;
  EXPECT_TRUE(t.identity());
  kestrel::ParamCheck c;
  t.validate(c);
  EXPECT_TRUE(c.ok());
  t.mass = 10.0;
  kestrel::ParamCheck c2("truth");
  t.validate(c2);
  ASSERT_FALSE(c2.ok());
  EXPECT_NE(c2.summary().find("truth.mass"), std::string::npos) << c2.summary();
}

TEST(FlightMetrics, RmseMaxSettlingAndSaturationOnSyntheticRun) {
  // 2 s at 1 kHz: reference steps from 0 to 1 m in x at t = 0.5 s; the
  // position follows exactly 0.3 s later. Error: 1 m on (0.5, 0.8], else 0.
  kestrel::FlightMetrics m(0.05);
  const double dt = 0.001;
  const Eigen::VectorXd thrust = Eigen::VectorXd::Constant(4, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond q10(Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d ref(k >= 500 ? 1.0 : 0.0, 0, 1);
    const Eigen::Vector3d p(k >= 800 ? 1.0 : 0.0, 0, 1);
    m.add(t, dt, true, p, ref, q, k < 1000 ? q : q10, thrust, 0.8, k == 42);
  }
  const kestrel::FlightMetricsSummary s = m.summary();
  EXPECT_NEAR(s.duration, 2.0, 1e-9);
  EXPECT_NEAR(s.max_error, 1.0, 1e-12);
  EXPECT_NEAR(s.rmse, std::sqrt(0.3 / 2.0), 1e-9) << "1 m over 0.3 s of 2 s";
  EXPECT_NEAR(s.rmse_axis.x(), std::sqrt(0.3 / 2.0), 1e-9);
  EXPECT_NEAR(s.rmse_axis.y(), 0.0, 1e-15);
  EXPECT_NEAR(s.settling_time, 0.299, 1e-9) << "last tick outside the band (0.799 s) minus the step time (0.5 s)";
  EXPECT_NEAR(s.attitude_max_deg, 10.0, 1e-9);
  EXPECT_NEAR(s.attitude_rmse_deg, std::sqrt(100.0 / 2.0), 1e-6);
  EXPECT_NEAR(s.control_effort, 0.2, 1e-12);
  EXPECT_EQ(s.saturation_ticks, 1);
}

}  // namespace
