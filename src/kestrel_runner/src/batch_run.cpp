#include "kestrel_runner/batch_run.hpp"

#include "kestrel/common/so3.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel_log/tick_log.hpp"
#include "kestrel_runner/bench_io.hpp"
#include "kestrel_runner/scenario_run.hpp"

namespace kestrel_runner {

using kestrel_log::simulatorRecord;
using kestrel_log::TickLog;
using kestrel_log::TickRecord;
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The measured latency is judged from this far into the run [s].
constexpr double kLatencyJudgedFromS = 5.0;


}  // namespace

ScenarioRun::ScenarioRun(const kestrel_config::Scenario& s)
    : scenario_(s),
      chain_(s.chain),
      rotors_(s.chain.truth.rotorCount()),
      last_tick_(static_cast<int64_t>(std::llround(
          (s.duration_s > 0.0 ? std::min(s.duration_s, s.max_duration_s) : s.max_duration_s) / s.chain.sim.dt))),
      hover_share_(s.chain.nominal.mass * s.chain.nominal.gravity / static_cast<double>(rotors_)),
      delivered_latency_(s.chain.deliveredTotalLatency()),
      // The wind step is the disturbance whose recovery mishra2017's table judges.
      tracking_(s.chain.wind.step_time >= 0.0 && s.chain.wind.step.norm() > 0.0 ? s.chain.wind.step_time : -1.0),
      latency_(std::nan("")),
      latency_min_(std::nan("")),
      latency_max_(std::nan("")) {
  if (s.mission) chain_.position().setMission(*s.mission);
}

void ScenarioRun::step(TickRecord* rec) {
  const double dt = scenario_.chain.sim.dt;
  const kestrel::Simulator& sim = chain_.sim();
  const kestrel::RigidBodyState before = sim.state();
  const int64_t tick = sim.tick();
  const double t = sim.time();
  if (rec) *rec = simulatorRecord(sim, Eigen::VectorXd(), chain_.wind());
  chain_.step();
  const kestrel::PositionReference& ref = chain_.position().supervisor().reference();
  const kestrel::AttitudeSetpoint& sp = chain_.attitudeSetpoint();
  metrics_.add(t, dt, sp.armed, before.position, ref.position, before.attitude, sp.attitude,
               chain_.thrustSetpoint().thrust, hover_share_, chain_.thrustSetpoint().unallocated.norm() > 1e-6);
  // Tracking is judged against the trajectory at the vehicle's own time
  // (the loop's held reference may be for a later time: the predictor's).
  kestrel::FlatReference planned;
  if (chain_.position().supervisor().trajectoryAt(t, planned))
    tracking_.add(t, dt, before.position, planned.position, kestrel::yawOf(before.attitude), planned.yaw);
  // The measured latency, judged from 5 s into the run to its end, on the
  // ground and in flight alike. (Sampled every 0.1 s, as the predictor
  // node publishes it; the log holds the last sample.)
  if (tick % 100 == 0) {
    if (!chain_.predictor().latencyEstimate(latency_)) latency_ = std::nan("");
    if (t >= kLatencyJudgedFromS) {
      if (std::isfinite(latency_)) {
        latency_error_ = std::max(latency_error_, std::abs(latency_ - delivered_latency_));
        latency_min_ = std::isnan(latency_min_) ? latency_ : std::min(latency_min_, latency_);
        latency_max_ = std::isnan(latency_max_) ? latency_ : std::max(latency_max_, latency_);
      } else {
        ++latency_missing_;
      }
      latency_judged_ = true;
    }
  }
  if (rec) {
    rec->tick = tick;
    rec->motor_commands = chain_.motorCommands();
    rec->armed = sp.armed;
    rec->estimate_position = chain_.estimate().position;
    rec->estimate_velocity = chain_.estimate().velocity;
    rec->estimate_external_acceleration = chain_.estimate().external_acceleration;
    rec->latency_estimate = latency_;
    rec->reference_position = ref.position;
    rec->reference_yaw = ref.yaw;
    rec->thrust_setpoints = chain_.thrustSetpoint().thrust;
  }
  if (scenario_.duration_s <= 0.0 && chain_.position().mission()) {
    const kestrel::MissionStatus st = chain_.position().mission()->status();
    if (st == kestrel::MissionStatus::kCompleted || st == kestrel::MissionStatus::kFailed) ended_ = true;
  }
}

BatchResult ScenarioRun::result() const {
  BatchResult r;
  r.ticks = chain_.sim().tick();
  r.sim_time = chain_.sim().time();
  r.metrics = metrics_.summary();
  r.tracking = tracking_.summary();
  if (!chain_.predictor().latencyEstimate(r.latency_estimate_s)) r.latency_estimate_s = std::nan("");
  r.latency_configured_s = scenario_.chain.meanTotalLatency();
  r.latency_delivered_s = delivered_latency_;
  r.latency_estimate_max_error_s = latency_judged_ ? latency_error_ : std::nan("");
  r.latency_estimate_missing = latency_missing_;
  r.latency_estimate_min_s = latency_min_;
  r.latency_estimate_max_s = latency_max_;
  if (const kestrel::MissionSequencer* m = chain_.position().mission()) {
    r.mission = m->status() == kestrel::MissionStatus::kCompleted ? "completed"
                : m->status() == kestrel::MissionStatus::kFailed  ? "failed: " + m->message()
                                                                   : "still " + std::string(kestrel::toString(m->status())) + " when the duration ended";
  }
  return r;
}

BatchResult runScenario(const kestrel_config::Scenario& s, const BatchOptions& o) {
  ScenarioRun run(s);
  std::unique_ptr<TickLog> log;
  if (!o.log_path.empty()) {
    log = std::make_unique<TickLog>(o.log_path, run.rotors(), true);
    if (!log->good()) throw std::runtime_error("cannot write log " + o.log_path);
  }
  TickRecord rec;
  if (o.progress) o.progress->beginRun(static_cast<double>(run.lastTick()) * s.chain.sim.dt);
  const auto t0 = Clock::now();
  while (!run.done()) {
    if (o.progress) o.progress->update(run.chain().sim().time());
    run.step(log ? &rec : nullptr);
    if (log) log->write(rec);
  }
  if (log) log->flush();
  const double wall = seconds(t0, Clock::now());
  BatchResult result = run.result();
  result.wall_time = wall;
  if (!o.metrics_path.empty()) writeMetricsJson(o.metrics_path, s.name, result);
  return result;
}

BatchResult replay(const kestrel::VehicleParams& vehicle, const kestrel::SimulatorOptions& sim_options,
                   const std::string& speed_csv, double duration, const BatchOptions& o) {
  std::ifstream in(speed_csv);
  if (!in) throw std::runtime_error("cannot read replay file " + speed_csv);
  const size_t n = vehicle.rotorCount();
  std::vector<double> times;
  std::vector<Eigen::VectorXd> speeds;
  std::string line;
  std::getline(in, line);  // header
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) {
      try {
        v.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw std::runtime_error(speed_csv + ":" + std::to_string(line_no) + ": '" + cell + "' is not a number");
      }
    }
    if (v.size() != n + 1)
      throw std::runtime_error(speed_csv + ":" + std::to_string(line_no) + ": expected t and " + std::to_string(n) +
                               " rotor speeds, got " + std::to_string(v.size()) + " values");
    if (!times.empty() && v[0] < times.back())
      throw std::runtime_error(speed_csv + ":" + std::to_string(line_no) + ": time must not decrease");
    times.push_back(v[0]);
    speeds.push_back(Eigen::Map<Eigen::VectorXd>(v.data() + 1, static_cast<Eigen::Index>(n)));
    if (!speeds.back().allFinite() || speeds.back().minCoeff() < 0.0)
      throw std::runtime_error(speed_csv + ":" + std::to_string(line_no) + ": rotor speeds must be finite and >= 0");
  }
  if (times.empty()) throw std::runtime_error(speed_csv + ": no rows");
  kestrel::Simulator sim(vehicle, sim_options);
  std::unique_ptr<TickLog> log;
  if (!o.log_path.empty()) {
    log = std::make_unique<TickLog>(o.log_path, n, false);
    if (!log->good()) throw std::runtime_error("cannot write log " + o.log_path);
  }
  const double end = duration > 0.0 ? duration : times.back();
  const int64_t last_tick = static_cast<int64_t>(std::llround(end / sim_options.dt));
  Eigen::VectorXd commands(static_cast<Eigen::Index>(n));
  size_t row = 0;
  BatchResult result;
  if (o.progress) o.progress->beginRun(static_cast<double>(last_tick) * sim_options.dt);
  const auto t0 = Clock::now();
  while (sim.tick() < last_tick) {
    if (o.progress) o.progress->update(sim.time());
    while (row + 1 < times.size() && times[row + 1] <= sim.time() + 1e-12) ++row;
    for (size_t i = 0; i < n; ++i)
      commands[static_cast<Eigen::Index>(i)] = vehicle.motor.commandForSpeed(speeds[row][static_cast<Eigen::Index>(i)]);
    if (log) log->write(simulatorRecord(sim, commands, Eigen::Vector3d::Zero()));
    sim.step(commands);
  }
  if (log) log->flush();
  result.wall_time = seconds(t0, Clock::now());
  result.ticks = sim.tick();
  result.sim_time = sim.time();
  return result;
}

namespace {

Json metricsJson(const std::string& scenario, const BatchResult& r) {
  const kestrel::FlightMetricsSummary& m = r.metrics;
  const kestrel::TrackingSummary& k = r.tracking;
  auto v3 = [](const Eigen::Vector3d& v) { return Json::array({finiteOrNull(v.x()), finiteOrNull(v.y()), finiteOrNull(v.z())}); };
  Json j;
  j["scenario"] = scenario;
  j["mission"] = r.mission;
  j["ticks"] = r.ticks;
  j["sim_time_s"] = finiteOrNull(r.sim_time);
  j["wall_time_s"] = finiteOrNull(r.wall_time);
  j["realtime_factor"] = finiteOrNull(r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0);
  j["armed_time_s"] = finiteOrNull(m.duration);
  j["position_rmse_m"] = finiteOrNull(m.rmse);
  j["position_rmse_axis_m"] = v3(m.rmse_axis);
  j["position_max_error_m"] = finiteOrNull(m.max_error);
  j["position_max_error_axis_m"] = v3(m.max_axis);
  j["attitude_rmse_deg"] = finiteOrNull(m.attitude_rmse_deg);
  j["attitude_max_error_deg"] = finiteOrNull(m.attitude_max_deg);
  j["settling_time_s"] = finiteOrNull(m.settling_time);
  j["control_effort_n"] = finiteOrNull(m.control_effort);
  j["saturation_ticks"] = m.saturation_ticks;
  j["trajectory"] = {{"start_s", finiteOrNull(k.start)},
                     {"tracked_s", finiteOrNull(k.duration)},
                     {"max_error_axis_m", v3(k.max_axis)},
                     {"max_yaw_error_deg", finiteOrNull(k.max_yaw_deg)},
                     {"rmse_m", finiteOrNull(k.rmse)},
                     {"recovery_time_s", k.recovery_time < 0.0 ? Json(nullptr) : finiteOrNull(k.recovery_time)},
                     {"max_error_axis_after_event_m", v3(k.max_axis_after_event)}};
  // The predictor's measured latency (null: none) against the delivered total.
  j["latency"] = {{"configured_s", finiteOrNull(r.latency_configured_s)},
                  {"delivered_s", finiteOrNull(r.latency_delivered_s)},
                  {"estimate_s", finiteOrNull(r.latency_estimate_s)},
                  {"max_error_after_5s_s",
                   finiteOrNull(r.latency_estimate_missing > 0 ? std::nan("") : r.latency_estimate_max_error_s)},
                  {"missing_after_5s", r.latency_estimate_missing},
                  {"min_after_5s_s", finiteOrNull(r.latency_estimate_min_s)},
                  {"max_after_5s_s", finiteOrNull(r.latency_estimate_max_s)}};
  return j;
}

}  // namespace

std::string metricsJsonText(const std::string& scenario, const BatchResult& r) { return metricsJson(scenario, r).dump(); }

void writeMetricsJson(const std::string& path, const std::string& scenario, const BatchResult& r) {
  const Json j = metricsJson(scenario, r);
  try {
    writeJsonFile(path, j);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("cannot write metrics " + path);
  }
}

}  // namespace kestrel_runner
