// kestrel_rig_bench: ardrone_backstepping's constrained-rig experiment for every attitude
// law (scripts/bench key `ardrone_rig`): released from a 23-degree pitch,
// 2 % settling time of the pitch, with the seed's reported times beside.
//   kestrel_rig_bench [--scenario FILE] --json OUT [--traces CSV]
// Default scenario: config/scenarios/ardrone_rig.yaml.
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "kestrel/eval/rig_experiment.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/bench_io.hpp"
#include "kestrel_runner/progress_line.hpp"

namespace {
// The key of a law in bench.json: ardrone_backstepping calls the Euler PID "PID".
std::string key(kestrel::AttitudeLawType t) {
  return t == kestrel::AttitudeLawType::kEulerPid ? "pid" : kestrel::toString(t);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string config = KESTREL_CONFIG_DIR;
  std::string scenario = config + "/scenarios/ardrone_rig.yaml";
  std::string json, traces;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "kestrel_rig_bench: " << a << " needs a value\n";
      return 2;
    }
    if (a == "--scenario") scenario = argv[++i];
    else if (a == "--json") json = argv[++i];
    else if (a == "--traces") traces = argv[++i];
    else {
      std::cerr << "kestrel_rig_bench: unknown argument '" << a << "'\n";
      return 2;
    }
  }
  if (json.empty()) {
    std::cerr << "usage: kestrel_rig_bench [--scenario FILE] --json OUT [--traces CSV]\n";
    return 2;
  }
  try {
    const kestrel_config::Scenario sc = kestrel_config::loadScenario(scenario);
    const kestrel::ChainConfig& c = sc.chain;
    const kestrel::RigExperimentParams p;
    std::vector<std::pair<kestrel::AttitudeLawType, kestrel::RigExperimentResult>> results;
    // The experiments run inside the evaluation library: the line moves once per law.
    kestrel_runner::ProgressLine progress;  // a terminal only (progress_line.hpp)
    progress.label("rig experiments, one per law");
    progress.beginRun(p.duration * static_cast<double>(kestrel::allAttitudeLaws().size()));
    for (const kestrel::AttitudeLawType law : kestrel::allAttitudeLaws()) {
      progress.show(p.duration * static_cast<double>(results.size()));
      results.emplace_back(law, kestrel::runRigExperiment(c, law, p));
    }
    progress.clear();
    kestrel_runner::Json o;
    o["initial_pitch_deg"] = kestrel_runner::finiteOrNull(c.sim.initial_pitch * 180.0 / M_PI);
    o["band_pct"] = kestrel_runner::finiteOrNull(100.0 * p.band_fraction);
    o["seed_pid_settle_s"] = 2.7;
    o["seed_backstepping_settle_s"] = 2.0;
    kestrel_runner::Json laws = kestrel_runner::Json::array();
    for (const auto& [law, r] : results) {
      o[key(law) + "_settle_s"] = r.settling_time < 0.0 ? kestrel_runner::Json(nullptr) : kestrel_runner::finiteOrNull(r.settling_time);
      o[key(law) + "_overshoot_deg"] = kestrel_runner::finiteOrNull(r.overshoot_deg);
      o[key(law) + "_peak_command"] = kestrel_runner::finiteOrNull(r.peak_command);
      laws.push_back(key(law));
    }
    o["laws"] = laws;
    kestrel_runner::writeJsonFile(json, o);
    if (!traces.empty()) {
      std::ofstream t(traces);
      t << "t";
      for (const auto& lr : results) t << "," << key(lr.first) << "_pitch_deg";
      t << "\n";
      for (size_t k = 0; k < results.front().second.t.size(); ++k) {
        t << results.front().second.t[k];
        for (const auto& lr : results) t << "," << lr.second.pitch_deg[k];
        t << "\n";
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "kestrel_rig_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
