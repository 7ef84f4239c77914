// Running a scenario in one process: the same core classes and tick order as
// the lockstep node chain, no ROS master, no LCM, as fast as the CPU allows.
#pragma once
#include <string>

#include "kestrel/eval/flight_metrics.hpp"
#include "kestrel/eval/tracking_metrics.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/progress_line.hpp"

namespace kestrel_runner {

struct BatchOptions {
  std::string log_path;      // per-tick CSV; empty: no log
  std::string metrics_path;  // metrics JSON; empty: none
  ProgressLine* progress{nullptr};  // the caller's progress line (a terminal only); none: quiet
};

struct BatchResult {
  kestrel::FlightMetricsSummary metrics;
  kestrel::TrackingSummary tracking;  // over the ticks a trajectory was flown
  int64_t ticks{0};
  double sim_time{0.0};
  double wall_time{0.0};          // [s] of the run loop (logging included when on)
  std::string mission{"none"};    // none | completed | failed: ...
  // The predictor's measured latency at the end of the run [s] (NaN: none),
  // the configured total (mean motion-capture delay + mean uplink delay,
  // ChainConfig::meanTotalLatency) and the total the commands flown are
  // delivered with (ChainConfig::deliveredTotalLatency: the same without
  // uplink jitter; with it, less, since an overtaken setpoint is never
  // flown). The measurement is judged against the delivered figure.
  double latency_estimate_s{0.0};
  double latency_configured_s{0.0};
  double latency_delivered_s{0.0};
  // Largest |estimate - delivered| from 5 s into the run to its end
  // (sampled every 0.1 s; NaN where there was no estimate) [s]; NaN when
  // the run was shorter than 5 s.
  double latency_estimate_max_error_s{0.0};
  int latency_estimate_missing{0};  // samples in that span without an estimate
  // The smallest and largest estimate sampled in that span [s] (NaN: none).
  double latency_estimate_min_s{0.0};
  double latency_estimate_max_s{0.0};
};

BatchResult runScenario(const kestrel_config::Scenario& s, const BatchOptions& o);

// Open-loop replay: a CSV with a header and rows "t, w_1 .. w_N" (rotor speed
// commands, rad/s, zero-order hold) drives the simulator alone; every tick's
// state is logged. Speed commands are turned into motor commands through the
// vehicle's own command map, so with ideal motors this is the rigid body alone.
BatchResult replay(const kestrel::VehicleParams& vehicle, const kestrel::SimulatorOptions& sim,
                   const std::string& speed_csv, double duration, const BatchOptions& o);

void writeMetricsJson(const std::string& path, const std::string& scenario, const BatchResult& r);
// The same metrics as JSON text (the Python module's metrics dict).
std::string metricsJsonText(const std::string& scenario, const BatchResult& r);

}  // namespace kestrel_runner
