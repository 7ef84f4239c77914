// kestrel_helix_bench: mishra2017's table 4.1 (scripts/bench key
// `helix_table`): the helix of config/scenarios/helix.yaml flown
// with the seed's three laws and this project's best, without wind, with the
// seed's 5, 5, 5 m/s wind step (helix_wind.yaml), and with the
// simulator's mass 20 % above the controllers' nominal value.
//   pd:   mishra2017 section 3.1, hover-linearised PD position + PD attitude (euler_pid, ki = 0)
//   smc:  mishra2017 section 3.2, the same position PD + sliding-mode attitude with sign(s)
//   bsc:  mishra2017 section 3.3, the same position PD + backstepping attitude
//   best: the nonlinear thrust-vector law with flatness feed-forward and
//         the disturbance observer + quaternion attitude (the shipped law
//         with the scenario's position envelope)
//   kestrel_helix_bench --json OUT
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "kestrel/sim/truth_perturbation.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/batch_run.hpp"
#include "kestrel_runner/bench_io.hpp"

namespace {

struct SeedRow {
  double ex, ey, ez, epsi;  // mishra2017 table 4.1; < 0: "infinity" (unstable)
};

// mishra2017 table 4.1 (without / with disturbance).
SeedRow seedRow(const std::string& law, bool wind) {
  if (law == "pd") return wind ? SeedRow{-1, -1, 0, -1} : SeedRow{0.0747, 0.0747, 0, 0.016};
  if (law == "smc") return wind ? SeedRow{0.03, 0.08, 0.06, 0.15} : SeedRow{0.01, 0.03, 0, 0.123};
  if (law == "bsc") return wind ? SeedRow{0.5, 0.5, 5, 0} : SeedRow{0.0151, 0.0151, 0, 0};
  return {std::nan(""), std::nan(""), std::nan(""), std::nan("")};
}

void configure(kestrel::ChainConfig& c, const std::string& law) {
  if (law == "best") return;  // as shipped
  c.position.law = kestrel::PositionLawType::kLinearHover;
  c.position.flatness_feed_forward = false;
  c.position.integral_gain.setZero();
  c.position.disturbance_compensation = false;  // the seed's laws are pure PD
  if (law == "pd") {
    c.attitude.law = kestrel::AttitudeLawType::kEulerPid;
    c.attitude.euler_pid.ki.setZero();
  } else if (law == "smc") {
    c.attitude.law = kestrel::AttitudeLawType::kSlidingMode;
    c.attitude.sliding_mode.boundary_layer.setZero();  // the seed's sign(s)
  } else if (law == "bsc") {
    c.attitude.law = kestrel::AttitudeLawType::kBackstepping;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string config = KESTREL_CONFIG_DIR;
  const std::string json = kestrel_runner::jsonOutputArgument(argc, argv);
  if (json.empty()) {
    std::cerr << "usage: kestrel_helix_bench --json OUT\n";
    return 2;
  }
  try {
    using kestrel_runner::finiteOrNull;
    using kestrel_runner::Json;
    const std::vector<std::string> laws = {"pd", "smc", "bsc", "best"};
    const std::vector<std::string> cases = {"no_wind", "wind", "mass_plus_20pct"};
    Json o;
    o["laws"] = laws;
    o["cases"] = cases;
    kestrel_runner::ProgressLine progress;  // a terminal only (progress_line.hpp)
    size_t run = 0;
    for (const std::string& cs : cases) {
      Json by_law = Json::object();
      for (const std::string& law : laws) {
        kestrel_config::Scenario s =
            kestrel_config::loadScenario(config + (cs == "wind" ? "/scenarios/helix_wind.yaml" : "/scenarios/helix.yaml"));
        configure(s.chain, law);
        if (cs == "mass_plus_20pct") {
          s.truth.mass = 1.2;
          s.chain.truth = kestrel::perturbTruth(s.chain.nominal, s.truth);
        }
        progress.label(cs + ", " + law + " (" + std::to_string(++run) + " of " + std::to_string(cases.size() * laws.size()) + ")");
        kestrel_runner::BatchOptions options;
        options.progress = &progress;
        const kestrel_runner::BatchResult r = kestrel_runner::runScenario(s, options);
        const kestrel::TrackingSummary& t = r.tracking;
        const bool tracked = t.duration > 0.0;
        const SeedRow seed = seedRow(law, cs == "wind");
        Json x;
        x["max_ex_m"] = finiteOrNull(tracked ? t.max_axis.x() : std::nan(""));
        x["max_ey_m"] = finiteOrNull(tracked ? t.max_axis.y() : std::nan(""));
        x["max_ez_m"] = finiteOrNull(tracked ? t.max_axis.z() : std::nan(""));
        x["max_epsi_deg"] = finiteOrNull(tracked ? t.max_yaw_deg : std::nan(""));
        x["rmse_m"] = finiteOrNull(tracked ? t.rmse : std::nan(""));
        x["recovery_1cm_s"] = finiteOrNull(t.recovery_time >= 0.0 ? t.recovery_time : std::nan(""));
        x["mission"] = r.mission;
        if (cs != "mass_plus_20pct" && law != "best") {
          Json sd;
          sd["max_ex_m"] = finiteOrNull(seed.ex >= 0 ? seed.ex : std::nan(""));
          sd["max_ey_m"] = finiteOrNull(seed.ey >= 0 ? seed.ey : std::nan(""));
          sd["max_ez_m"] = finiteOrNull(seed.ez);
          sd["max_epsi_deg"] = finiteOrNull(seed.epsi >= 0 ? seed.epsi : std::nan(""));
          if (seed.ex < 0) sd["unstable"] = true;
          x["seed"] = sd;
        }
        by_law[law] = x;
      }
      o[cs] = by_law;
    }
    kestrel_runner::writeJsonFile(json, o);
  } catch (const std::exception& e) {
    std::cerr << "kestrel_helix_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
