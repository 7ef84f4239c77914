// kestrel_flight_quality_bench: issue 16's figures (scripts/bench key
// `flight_quality`).
//  - integrator: Simulator::step with first-order motors and drag on, the
//    1 ms step against 1/16 ms over a 2 s manoeuvre and the error ratio per
//    halving (integrator_convergence.hpp), for the crazyflie2 and ardrone;
//  - circle: the Crazyflie's 1 m circle at 0.2 Hz with rotor drag
//    (circle_drag.yaml) and in a (5, 5, 5) m/s wind (circle_drag_wind.yaml),
//    as shipped and, side by side, with the rotor-drag feed-forward off and
//    with both it and the disturbance observer off (what shipped before);
//  - latency: the predictor's latency figure against the delivered total
//    (the configured one without uplink jitter) from 5 s into every listed
//    scenario;
//  - indi: the indi attitude law against the shipped one on the seed's wind
//    step (helix_wind, helix_wind_imu) and in 3 m/s turbulence.
//   kestrel_flight_quality_bench --json OUT
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "kestrel/eval/integrator_convergence.hpp"
#include "kestrel_config/config.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/batch_run.hpp"
#include "kestrel_runner/bench_io.hpp"

namespace {

using kestrel_runner::finiteOrNull;
using kestrel_runner::Json;

Json integratorRow(const kestrel::VehicleParams& v) {
  const kestrel::IntegratorConvergence c = kestrel::integratorConvergence(v);
  Json o;
  o["errors_m"] = c.errors_m;  // at 1, 1/2, 1/4 ms against 1/32 ms
  o["ratios"] = c.ratios();
  o["against_16x_m"] = c.against_16x_m;
  o["travel_m"] = c.travel_m;
  return o;
}

Json flightRow(const kestrel_runner::BatchResult& r) {
  Json o;
  o["mission"] = r.mission;
  o["rmse_m"] = r.tracking.duration > 0.0 ? finiteOrNull(r.tracking.rmse) : Json(nullptr);
  o["max_error_axis_m"] = {r.tracking.max_axis.x(), r.tracking.max_axis.y(), r.tracking.max_axis.z()};
  o["latency_error_s"] = finiteOrNull(r.latency_estimate_max_error_s);
  o["realtime_factor"] = r.wall_time > 0.0 ? finiteOrNull(r.sim_time / r.wall_time) : Json(nullptr);
  return o;
}

// The program's progress line (a terminal only, progress_line.hpp): every flight below draws on it.
kestrel_runner::ProgressLine& progress() {
  static kestrel_runner::ProgressLine line;
  return line;
}

kestrel_runner::BatchResult fly(const std::string& path, const std::function<void(kestrel::ChainConfig&)>& change) {
  kestrel_config::Scenario s = kestrel_config::loadScenario(path);
  if (change) {
    change(s.chain);
    s.chain.derive();  // the predictor follows the position law's drag switch
  }
  static int flights = 0;
  progress().label(s.name + (change ? " (changed)" : "") + ", flight " + std::to_string(++flights));
  kestrel_runner::BatchOptions options;
  options.progress = &progress();
  return kestrel_runner::runScenario(s, options);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string config = KESTREL_CONFIG_DIR;
  const std::string json = kestrel_runner::jsonOutputArgument(argc, argv);
  if (json.empty()) {
    std::cerr << "usage: kestrel_flight_quality_bench --json OUT\n";
    return 2;
  }
  try {
    Json out;
    // Integrator: first-order motors, rotor drag (and the ardrone's body drag) on.
    Json integ;
    double worst = 0.0;
    for (const std::string name : {"crazyflie2", "ardrone"}) {
      kestrel::VehicleParams v = kestrel_config::loadVehicle(config + "/vehicles/" + name + ".yaml");
      v.motor.type = kestrel::MotorType::kFirstOrder;
      v.aero.rotor_drag.enabled = true;
      v.aero.body_drag.enabled = name == "ardrone";
      integ[name] = integratorRow(v);
      worst = std::max(worst, integ[name]["against_16x_m"].get<double>());
    }
    out["integrator"] = integ;
    out["integrator_error_m"] = worst;

    const auto drag_ff_off = [](kestrel::ChainConfig& c) { c.position.drag_feed_forward = false; };
    const auto both_off = [](kestrel::ChainConfig& c) {
      c.position.drag_feed_forward = false;
      c.position.disturbance_compensation = false;
    };
    Json circle;
    for (const std::string name : {"circle_drag", "circle_drag_wind"}) {
      const std::string path = config + "/scenarios/" + name + ".yaml";
      circle[name]["shipped"] = flightRow(fly(path, nullptr));
      circle[name]["drag_feed_forward_off"] = flightRow(fly(path, drag_ff_off));
      circle[name]["drag_feed_forward_and_observer_off"] = flightRow(fly(path, both_off));
    }
    out["circle"] = circle;
    out["circle_drag_rmse_m"] = circle["circle_drag"]["shipped"]["rmse_m"];
    out["circle_drag_wind_rmse_m"] = circle["circle_drag_wind"]["shipped"]["rmse_m"];
    out["circle_drag_wind_takeoff_completed"] = circle["circle_drag_wind"]["shipped"]["mission"] == "completed";

    // The predictor's latency figure against the delivered total (configured and delivered side by side).
    Json latency;
    double max_error = 0.0;
    bool all = true;
    for (const std::string name : {"demo", "circle_drag", "circle_drag_wind", "helix", "helix_wind", "figure_eight",
                                   "figure_eight_jitter", "waypoints"}) {
      const kestrel_runner::BatchResult r = fly(config + "/scenarios/" + name + ".yaml", nullptr);
      latency[name]["configured_s"] = r.latency_configured_s;
      latency[name]["delivered_s"] = r.latency_delivered_s;
      latency[name]["max_error_after_5s_s"] = finiteOrNull(r.latency_estimate_max_error_s);
      latency[name]["missing_after_5s"] = r.latency_estimate_missing;
      if (std::isfinite(r.latency_estimate_max_error_s)) max_error = std::max(max_error, r.latency_estimate_max_error_s);
      else all = false;
    }
    out["latency"] = latency;
    out["demo_latency_estimate_error_ms"] = latency["demo"]["max_error_after_5s_s"].is_null()
                                                ? Json(nullptr)
                                                : Json(1e3 * latency["demo"]["max_error_after_5s_s"].get<double>());
    out["max_latency_estimate_error_ms"] = all ? Json(1e3 * max_error) : Json(nullptr);
    // INDI against the shipped attitude law (quaternion_pd) on the seed's
    // wind step (peak per axis after it, time back within 1 cm) and in 3 m/s
    // turbulence (largest error per axis over the armed flight).
    Json indi;
    const auto with_indi = [](kestrel::ChainConfig& c) { c.attitude.law = kestrel::AttitudeLawType::kIndi; };
    for (const std::string name : {"helix_wind", "helix_wind_imu", "hover_turbulence_3ms"}) {
      const std::string path = config + "/scenarios/" + name + ".yaml";
      for (const auto& [law, change] :
           std::vector<std::pair<std::string, std::function<void(kestrel::ChainConfig&)>>>{{"shipped", nullptr},
                                                                                           {"indi", with_indi}}) {
        const kestrel_runner::BatchResult r = fly(path, change);
        Json row;
        row["mission"] = r.mission;
        const bool step = r.tracking.duration > 0.0 && name != "hover_turbulence_3ms";
        const Eigen::Vector3d peak = step ? r.tracking.max_axis_after_event : r.metrics.max_axis;
        row["peak_error_axis_m"] = {peak.x(), peak.y(), peak.z()};
        row["recovery_1cm_s"] = step && r.tracking.recovery_time >= 0.0 ? Json(r.tracking.recovery_time) : Json(nullptr);
        row["rmse_m"] = step ? r.tracking.rmse : r.metrics.rmse;
        indi[name][law] = row;
      }
    }
    out["indi"] = indi;
    kestrel_runner::writeJsonFile(json, out);
  } catch (const std::exception& e) {
    std::cerr << "kestrel_flight_quality_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
