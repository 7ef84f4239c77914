// The batch runner: an open-loop replay with ideal motors is the rigid body
// alone (closed form), the per-tick log and the metrics JSON are written, a
// malformed replay file is refused with its line named, and a scenario run
// gives the same numbers every time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/links/uplink_delay.hpp"
#include "kestrel_config/config.hpp"
#include "kestrel_runner/batch_run.hpp"

namespace {

const std::string kConfig = KESTREL_CONFIG_DIR;

std::vector<std::vector<double>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    std::vector<double> r;
    while (std::getline(ss, c, ',')) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

TEST(Replay, IdealMotorsClimbIsTheClosedFormRigidBody) {
  kestrel::VehicleParams v = kestrel_config::loadVehicle(kConfig + "/vehicles/ardrone.yaml");
  v.motor.type = kestrel::MotorType::kIdeal;
  const double w = 420.0;  // rad/s on all rotors: constant upward acceleration
  const double a = 4.0 * v.thrust_coefficient * w * w / v.mass - v.gravity;
  ASSERT_GT(a, 0.0);
  const std::string csv = "/tmp/kestrel_test_replay.csv", log = "/tmp/kestrel_test_replay_log.csv";
  {
    std::ofstream f(csv);
    f << "t,w1,w2,w3,w4\n0," << w << "," << w << "," << w << "," << w << "\n";
  }
  kestrel::SimulatorOptions sim;
  const kestrel_runner::BatchResult r = kestrel_runner::replay(v, sim, csv, 2.0, {log, ""});
  EXPECT_EQ(r.ticks, 2000);
  const auto rows = readCsv(log);
  ASSERT_EQ(rows.size(), 2000u);
  for (size_t k = 0; k < rows.size(); k += 250) {
    const double t = rows[k][1];
    // Row k holds the state at tick k. The rotors are at w from tick 0 on
    // (ideal), so z(t) = a t^2 / 2 exactly (RK4 is exact for constant a),
    // except tick 0 which is still on the ground.
    EXPECT_NEAR(rows[k][4], k == 0 ? 0.0 : 0.5 * a * t * t, 1e-9) << "z at t = " << t;
    EXPECT_NEAR(rows[k][2], 0.0, 1e-12);
    if (k > 0) {
      EXPECT_NEAR(rows[k][15], w, 1e-9) << "rotor speed follows the command exactly";
    }
  }
  std::remove(csv.c_str());
  std::remove(log.c_str());
}

TEST(Replay, MalformedFileIsRefusedWithTheLine) {
  const kestrel::VehicleParams v = kestrel_config::loadVehicle(kConfig + "/vehicles/ardrone.yaml");
  const std::string csv = "/tmp/kestrel_test_replay_bad.csv";
  {
    std::ofstream f(csv);
    f << "t,w1,w2,w3,w4\n0,100,100,100,100\n0.1,100,100,100\n";
  }
  try {
    kestrel_runner::replay(v, kestrel::SimulatorOptions{}, csv, 1.0, {});
    FAIL() << "expected a refusal";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4 rotor speeds"), std::string::npos) << e.what();
  }
  std::remove(csv.c_str());
}

TEST(Batch, DemoScenarioCompletesAndIsDeterministic) {
  const kestrel_config::Scenario s = kestrel_config::loadScenario(kConfig + "/scenarios/demo.yaml");
  const std::string metrics = "/tmp/kestrel_test_metrics.json";
  const kestrel_runner::BatchResult a = kestrel_runner::runScenario(s, {"", metrics});
  const kestrel_runner::BatchResult b = kestrel_runner::runScenario(s, {});
  EXPECT_EQ(a.mission, "completed");
  EXPECT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(a.metrics.rmse, b.metrics.rmse) << "same scenario, same numbers";
  EXPECT_GT(a.metrics.duration, 5.0);
  EXPECT_LT(a.metrics.max_error, 1.5) << "the demo's largest step is about 1.1 m";
  std::ifstream f(metrics);
  std::stringstream ss;
  ss << f.rdbuf();
  for (const char* key : {"position_rmse_m", "position_rmse_axis_m", "position_max_error_m", "attitude_rmse_deg",
                          "settling_time_s", "control_effort_n", "saturation_ticks", "realtime_factor"})
    EXPECT_NE(ss.str().find(key), std::string::npos) << "metrics JSON lacks " << key;
  // Valid JSON, the same numbers as the result (round trip), null where
  // there is none (the demo flies no trajectory: no recovery time).
  const nlohmann::json j = nlohmann::json::parse(ss.str());
  EXPECT_EQ(j.at("mission").get<std::string>(), "completed");
  EXPECT_EQ(j.at("ticks").get<int64_t>(), a.ticks);
  EXPECT_EQ(j.at("position_rmse_m").get<double>(), a.metrics.rmse);
  EXPECT_EQ(j.at("position_max_error_axis_m").at(2).get<double>(), a.metrics.max_axis.z());
  EXPECT_TRUE(j.at("trajectory").at("recovery_time_s").is_null());
  std::remove(metrics.c_str());
}

}  // namespace

namespace {

TEST(Batch, MinimumSnapAndQuinticAreTrackedWithinTwoCentimetres) {
  // Lockstep-equivalent in-process chain (batch_vs_lockstep.sh shows the two
  // agree tick for tick): config/scenarios/waypoints.yaml flies a 10 s
  // minimum-snap curve through four waypoints and a 3 s quintic.
  const kestrel_config::Scenario s = kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/waypoints.yaml");
  const kestrel_runner::BatchResult r = kestrel_runner::runScenario(s, {});
  EXPECT_EQ(r.mission, "completed");
  EXPECT_NEAR(r.tracking.duration, 13.0, 0.01) << "both trajectories tracked [s]";
  EXPECT_LT(r.tracking.rmse, 0.02) << "RMSE against the trajectories [m]";
  EXPECT_LT(r.tracking.max_axis.maxCoeff(), 0.03) << "max error per axis [m]";
}

}  // namespace

namespace {

TEST(Batch, DisturbanceObserverHoldsTheHelixInTheSeedsWind) {
  // [mishra2017]'s 5, 5, 5 m/s wind step on the helix (helix_wind.yaml,
  // rotor and body drag and axial inflow on): holding station needs about 50
  // degrees of tilt. Without the disturbance observer the PD law drifts
  // metres downwind (the steady drag over kp); with it the error peaks in
  // the step's first half second and then stays within a few centimetres.
  kestrel_config::Scenario s =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/helix_wind.yaml");
  ASSERT_TRUE(s.chain.position.disturbance_compensation) << "the scenario switches the observer on";
  const kestrel_runner::BatchResult with = kestrel_runner::runScenario(s, {});
  s.chain.position.disturbance_compensation = false;
  const kestrel_runner::BatchResult without = kestrel_runner::runScenario(s, {});
  EXPECT_EQ(with.mission, "completed");
  EXPECT_LT(with.tracking.max_axis.maxCoeff(), 0.2) << "peak error per axis with the observer [m]";
  EXPECT_LT(with.tracking.rmse, 0.05) << "RMSE over the helix with the observer [m]";
  // [mishra2017]'s recovery criterion: back within 1 cm of the reference (every
  // axis) within 3 s of the step, and staying there to the helix's end.
  EXPECT_GE(with.tracking.recovery_time, 0.0) << "expected the vehicle back within 1 cm after the step";
  EXPECT_LT(with.tracking.recovery_time, 3.0) << "seconds from the wind step to the last excursion beyond 1 cm";
  // Issue 16: the best law (the scenario's faster attitude loop and
  // disturbance state) peaks at most 9 cm per axis after the step and is
  // back within 1 cm in under 2 s (was 12.3 / 9.7 / 11.8 cm, 2.0 s).
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_LE(with.tracking.max_axis_after_event[axis], 0.09)
        << "axis " << "xyz"[axis] << ": peak after the step " << with.tracking.max_axis_after_event[axis] << " m";
  EXPECT_LT(with.tracking.recovery_time, 2.0) << "seconds from the wind step back within 1 cm";
  EXPECT_GT(without.tracking.max_axis.head<2>().maxCoeff(), 0.5) << "without it the drag pushes the vehicle off [m]";
  EXPECT_GT(without.tracking.rmse, 10.0 * with.tracking.rmse);
}

}  // namespace

namespace {

kestrel_runner::BatchResult figureEightWithLatency(double total_s, bool compensate, double duration_s) {
  kestrel_config::Scenario s =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/figure_eight.yaml");
  s.chain.mocap.delay_s = 0.5 * total_s;
  s.chain.uplink_delay_s = 0.5 * total_s;
  s.chain.predictor.uplink_delay_s = 0.5 * total_s;
  s.chain.predictor.compensate = compensate;
  s.duration_s = duration_s;
  return kestrel_runner::runScenario(s, {});
}

TEST(Batch, PredictorKeepsFigureEightTrackingThroughLatency) {
  // Issue 7's acceptance on the benchmark flight (mass +5 %, k_F -5 %) was
  // the RMSE at 60 ms within 1.5x of 0 ms (4.9 vs 4.0 mm then). Since the
  // onboard estimator stopped taking the thrust axis for gravity (issue 16)
  // the latency-free flight is 3x better (1.31 mm) while 60 ms costs about
  // the same absolute error as before (0.66 mm, was 0.9 mm): a ratio says
  // nothing about the predictor any more, the added error does. So: 60 ms
  // of latency adds less than 1 mm of RMSE, and at 40 ms the predictor cuts
  // the RMSE at least 3x.
  const double zero = figureEightWithLatency(0.0, true, 0.0).tracking.rmse;
  const kestrel_runner::BatchResult run60 = figureEightWithLatency(0.06, true, 0.0);
  const double with60 = run60.tracking.rmse;
  const double with40 = figureEightWithLatency(0.04, true, 0.0).tracking.rmse;
  const double without40 = figureEightWithLatency(0.04, false, 0.0).tracking.rmse;
  EXPECT_LT(with60 - zero, 0.001) << "RMSE at 60 ms " << with60 << " m vs " << zero << " m at 0 ms";
  EXPECT_GT(without40, 3.0 * with40) << "at 40 ms: without " << without40 << " m, with " << with40 << " m";
  // The measured latency: within 2 ms of the configured 60 ms at every
  // 0.1 s sample from 5 s into the run to its end.
  EXPECT_EQ(run60.latency_estimate_missing, 0) << "samples without an estimate";
  EXPECT_LT(run60.latency_estimate_max_error_s, 0.002) << "largest |estimate - 60 ms| [s]";
}

}  // namespace

namespace {

TEST(Batch, JitteryLinkIsFlownDeterministicallyAndThePredictorKeepsTracking) {
  // figure_eight_jitter.yaml: 50 ms total latency on average, each link with
  // 10 ms of uniform jitter. Motion-capture samples arrive out of order and
  // are slotted in by time stamp; the run is the same every time (sim-time
  // jitter from seeded sources); with the predictor it tracks within 1.5x
  // of the latency-free flight, without it far worse.
  kestrel_config::Scenario s =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/figure_eight_jitter.yaml");
  ASSERT_GT(s.chain.mocap.delay_jitter_s, 0.0);
  ASSERT_GT(s.chain.uplink_jitter_s, 0.0);
  EXPECT_NEAR(s.chain.predictor.uplink_delay_s, 0.025, 1e-12) << "the predictor acts for the mean uplink delay";
  kestrel::InProcessChain chain(s.chain);
  int reordered = 0;
  for (int k = 0; k < 20000; ++k) {
    chain.step();
    reordered = chain.predictor().predictor().reorderedMeasurements();
  }
  EXPECT_GT(reordered, 50) << "motion-capture samples that arrived after a newer one (20 s at 200 Hz)";
  EXPECT_EQ(chain.predictor().predictor().droppedMeasurements(), 0);

  const kestrel_runner::BatchResult a = kestrel_runner::runScenario(s, {});
  const kestrel_runner::BatchResult b = kestrel_runner::runScenario(s, {});
  EXPECT_EQ(a.mission, "completed");
  EXPECT_EQ(a.tracking.rmse, b.tracking.rmse) << "the same jitter every run";
  EXPECT_EQ(a.tracking.max_axis, b.tracking.max_axis);
  const double zero = figureEightWithLatency(0.0, true, 0.0).tracking.rmse;
  EXPECT_LT(a.tracking.rmse, 1.5 * zero) << "with the predictor: " << a.tracking.rmse << " m vs " << zero << " m without latency";
  s.chain.predictor.compensate = false;
  const kestrel_runner::BatchResult off = kestrel_runner::runScenario(s, {});
  EXPECT_GT(off.tracking.rmse, 3.0 * a.tracking.rmse) << "without the predictor: " << off.tracking.rmse << " m";
}

}  // namespace

namespace {

TEST(Batch, ImuTelemetryCutsTheGustPeak) {
  // [mishra2017]'s wind step with the onboard IMU fed to the predictor 10 ms
  // late (helix_wind_imu.yaml) against the same flight without it:
  // the disturbance observer learns the gust from the measured acceleration
  // instead of from motion-capture innovations, so the peak and the RMSE
  // over the helix come out lower, and the recovery criterion still holds.
  const kestrel_config::Scenario with_imu =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/helix_wind_imu.yaml");
  ASSERT_TRUE(with_imu.chain.predictor.imu_telemetry);
  kestrel_config::Scenario without = with_imu;
  without.chain.predictor.imu_telemetry = false;
  const kestrel_runner::BatchResult a = kestrel_runner::runScenario(with_imu, {});
  const kestrel_runner::BatchResult b = kestrel_runner::runScenario(without, {});
  EXPECT_EQ(a.mission, "completed");
  EXPECT_LT(a.tracking.max_axis.maxCoeff(), 0.9 * b.tracking.max_axis.maxCoeff())
      << "peak per axis with the IMU " << a.tracking.max_axis.transpose() << " m, without " << b.tracking.max_axis.transpose();
  EXPECT_LT(a.tracking.rmse, 0.9 * b.tracking.rmse) << "RMSE with the IMU " << a.tracking.rmse << " m, without " << b.tracking.rmse;
  EXPECT_GE(a.tracking.recovery_time, 0.0);
  EXPECT_LT(a.tracking.recovery_time, 3.0) << "s from the step to the last excursion beyond 1 cm";
}

}  // namespace

namespace {

struct HoldFigures {
  double mean_error_m{0.0};
  double thrust_sd_n{0.0};
};

// Mean distance from the reference and the standard deviation of rotor 0's
// thrust setpoint over 15-30 s of steady_wind_hover.yaml.
HoldFigures holdInSteadyWind(bool compensate) {
  kestrel_config::Scenario s =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/steady_wind_hover.yaml");
  s.chain.position.disturbance_compensation = compensate;
  kestrel::InProcessChain chain(s.chain);
  chain.position().setMission(*s.mission);
  double sum = 0.0, sum_t = 0.0, sum_t2 = 0.0;
  int n = 0;
  for (int k = 0; k < 30000; ++k) {
    chain.step();
    const double t = chain.sim().time();
    if (t < 15.0) continue;
    sum += (chain.sim().state().position - chain.position().supervisor().reference().position).norm();
    const double thrust = chain.thrustSetpoint().thrust[0];
    sum_t += thrust;
    sum_t2 += thrust * thrust;
    ++n;
  }
  HoldFigures f;
  f.mean_error_m = sum / n;
  f.thrust_sd_n = std::sqrt(std::max(0.0, sum_t2 / n - (sum_t / n) * (sum_t / n)));
  return f;
}

TEST(Batch, ShippedControllersHoldStationInASteadyCrosswind) {
  // The shipped controllers file flies the disturbance observer: hovering
  // in a steady 3 m/s crosswind with turbulence and 0.5 mm motion-capture
  // noise, the vehicle stays near its reference; without the observer the
  // drag over kp pushes it tens of centimetres downwind. The price is a
  // little more rotor-thrust jitter.
  const kestrel_config::Scenario s =
      kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/steady_wind_hover.yaml");
  ASSERT_TRUE(s.chain.position.disturbance_compensation) << "the shipped controllers switch the observer on";
  const HoldFigures on = holdInSteadyWind(true), off = holdInSteadyWind(false);
  EXPECT_LT(on.mean_error_m, 0.03) << "mean error in the crosswind with the observer [m]";
  EXPECT_GT(off.mean_error_m, 10.0 * on.mean_error_m) << "without it: " << off.mean_error_m << " m";
  EXPECT_LT(on.thrust_sd_n, 1.3 * off.thrust_sd_n)
      << "rotor thrust sd with the observer " << on.thrust_sd_n << " N, without " << off.thrust_sd_n << " N";
  std::cout << "steady crosswind hover: mean error " << on.mean_error_m * 1e3 << " mm with the observer, "
            << off.mean_error_m * 1e3 << " mm without; thrust sd " << on.thrust_sd_n << " vs " << off.thrust_sd_n << " N"
            << std::endl;
}

}  // namespace

namespace {

TEST(Batch, MeasuredLatencyIsTheConfiguredTotalFrom5sInEveryScenario) {
  // Issue 16 item 5: the predictor's measured latency (the vehicle's echo of
  // the setpoint it flies, plus the motion-capture samples' delay) within
  // 2 ms of the configured total at every 0.1 s sample from 5 s into the
  // run, in every shipped scenario (the demo's go-to steps included) and
  // the latency rostest's. Where the uplink has jitter the vehicle flies
  // the newest setpoint that arrived and never an overtaken one, so the
  // latency of the commands that act is the mean transit of those flown,
  // less than the configured mean over every packet (docs/latency.md):
  // there the figure expected is that transit, read off a copy of the link
  // stage alone (ChainConfig::deliveredTotalLatency), plus the mean
  // motion-capture delay.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(kConfig + "/scenarios"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  files.push_back(kConfig + "/../tests/integration/scenarios/latency50.yaml");
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u);
  for (const std::string& f : files) {
    const kestrel_config::Scenario s = kestrel_config::loadScenario(f);
    const kestrel_runner::BatchResult r = kestrel_runner::runScenario(s, {});
    const double expected = s.chain.deliveredTotalLatency();
    EXPECT_EQ(r.latency_delivered_s, expected) << f;
    if (s.chain.uplink_jitter_s == 0.0) {
      EXPECT_EQ(expected, s.chain.meanTotalLatency()) << f << ": no jitter, nothing overtaken";
    }
    // The largest |estimate - expected| over the samples from 5 s on.
    const double error =
        std::max(std::abs(r.latency_estimate_min_s - expected), std::abs(r.latency_estimate_max_s - expected));
    EXPECT_EQ(r.latency_estimate_missing, 0) << f << ": samples without an estimate from 5 s on";
    EXPECT_LT(error, 0.002) << f << ": expected " << expected * 1e3 << " ms"
                            << (s.chain.uplink_jitter_s > 0.0 ? " (flown setpoints' uplink transit + mean mocap delay)" : "")
                            << ", got " << r.latency_estimate_min_s * 1e3 << " to " << r.latency_estimate_max_s * 1e3
                            << " ms from 5 s on";
    EXPECT_LT(r.latency_estimate_max_error_s, 0.002) << f << ": the runner's own figure, against the delivered total";
  }
}

}  // namespace
