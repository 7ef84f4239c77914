// kestrel_predictor_bench: figure-eight tracking RMSE against the total link
// latency (motion capture -> predictor plus position controller -> vehicle,
// split evenly, 1 ms resolution), with and without the latency-compensating
// predictor (scripts/bench key `predictor`). The simulator's mass is 5 %
// above and its thrust coefficient 5 % below the nominal model the
// controllers and the predictor use (config/scenarios/figure_eight.yaml).
// A run whose tracking error exceeds 1 m, or whose mission fails, diverged.
//   kestrel_predictor_bench --json OUT
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/batch_run.hpp"
#include "kestrel_runner/bench_io.hpp"

int main(int argc, char** argv) {
  const std::string config = KESTREL_CONFIG_DIR;
  const std::string json = kestrel_runner::jsonOutputArgument(argc, argv);
  if (json.empty()) {
    std::cerr << "usage: kestrel_predictor_bench --json OUT\n";
    return 2;
  }
  try {
    const std::vector<int> latencies_ms = {0, 10, 20, 40, 60, 80, 100};
    using kestrel_runner::finiteOrNull;
    kestrel_runner::Json o;
    o["latencies_ms"] = latencies_ms;
    kestrel_runner::ProgressLine progress;  // a terminal only (progress_line.hpp)
    size_t run = 0;
    for (const int total : latencies_ms) {
      kestrel_runner::Json row = kestrel_runner::Json::object();
      for (const bool compensate : {true, false}) {
        kestrel_config::Scenario s = kestrel_config::loadScenario(config + "/scenarios/figure_eight.yaml");
        const double mocap = 1e-3 * (total / 2), uplink = 1e-3 * (total - total / 2);
        s.chain.mocap.delay_s = mocap;
        s.chain.uplink_delay_s = uplink;
        s.chain.derive();  // the predictor acts for the new mean uplink delay
        s.chain.predictor.compensate = compensate;
        progress.label(std::to_string(total) + " ms, " + (compensate ? "compensated" : "uncompensated") + " (" +
                       std::to_string(++run) + " of " + std::to_string(2 * latencies_ms.size()) + ")");
        kestrel_runner::BatchOptions options;
        options.progress = &progress;
        const kestrel_runner::BatchResult r = kestrel_runner::runScenario(s, options);
        const bool diverged = r.mission != "completed" || !(r.tracking.duration > 0.0) || r.tracking.max_axis.maxCoeff() > 1.0;
        const std::string with = compensate ? "with" : "without";
        row["rmse_" + with + "_m"] = finiteOrNull(diverged ? std::nan("") : r.tracking.rmse);
        row["max_" + with + "_m"] = finiteOrNull(diverged ? std::nan("") : r.tracking.max_axis.maxCoeff());
        if (compensate) {
          // The criterion: the largest error from 5 s into the
          // run to its end (sampled every 0.1 s; null if there was no
          // estimate at some sample).
          row["latency_estimate_error_ms"] =
              finiteOrNull(r.latency_estimate_missing > 0 ? std::nan("") : 1e3 * r.latency_estimate_max_error_s);
          // And the measured latency at the end of the run.
          row["latency_estimate_end_ms"] = finiteOrNull(1e3 * r.latency_estimate_s);
        }
      }
      o[std::to_string(total)] = row;
    }
    kestrel_runner::writeJsonFile(json, o);
  } catch (const std::exception& e) {
    std::cerr << "kestrel_predictor_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
