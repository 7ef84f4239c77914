// kestrel_batch: run a scenario in one process, or replay rotor-speed
// commands open loop. See `kestrel_batch --help` and the README.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "kestrel_config/config.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_runner/batch_run.hpp"

namespace {

void usage() {
  std::cout <<
R"(Usage:
  kestrel_batch --scenario FILE [--log CSV] [--metrics JSON] [--duration S]
  kestrel_batch --replay CSV --vehicle FILE [--ideal-motors] [--duration S] [--log CSV] [--metrics JSON]

--scenario  run config/scenarios/*.yaml through the whole control hierarchy
            in this process (same core code and tick order as the nodes)
--replay    drive the simulator open loop with a CSV "t,w1..wN" of rotor
            speed commands [rad/s] (zero-order hold); --ideal-motors makes the
            rotors follow them exactly (the rigid body alone)
--log       per-tick CSV (time, true state, estimate, reference, rotor
            speeds, setpoints, commands, wind); omit for the fastest run
--metrics   metrics JSON (position RMSE and max error per axis and overall,
            attitude error, settling time, control effort, saturation count)
--duration  override the run length [s]

On a terminal, a progress line on stderr (sim time done / total, wall time,
speed), redrawn at most 5 times a second and erased at the end; piped or
redirected, nothing of it.
)";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, replay_csv, vehicle, log, metrics;
  double duration = -1.0;
  bool ideal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "kestrel_batch: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") scenario = value("--scenario");
    else if (a == "--replay") replay_csv = value("--replay");
    else if (a == "--vehicle") vehicle = value("--vehicle");
    else if (a == "--log") log = value("--log");
    else if (a == "--metrics") metrics = value("--metrics");
    else if (a == "--duration") {
      const std::string v = value("--duration");
      char* end = nullptr;
      duration = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(duration > 0.0)) {
        std::cerr << "kestrel_batch: --duration must be a number > 0 (got '" << v << "')\n";
        return 2;
      }
    } else if (a == "--ideal-motors") ideal = true;
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::cerr << "kestrel_batch: unknown argument '" << a << "'\n";
      usage();
      return 2;
    }
  }
  try {
    // On a terminal, a progress line on stderr (erased before the results); piped, nothing.
    kestrel_runner::ProgressLine progress;
    kestrel_runner::BatchOptions o{log, metrics, &progress};
    if (!scenario.empty()) {
      kestrel_config::Scenario s = kestrel_config::loadScenario(scenario);
      if (duration > 0.0) s.duration_s = duration;
      progress.label(s.name);
      const kestrel_runner::BatchResult r = kestrel_runner::runScenario(s, o);
      progress.clear();
      std::printf("scenario %s: %.3f s simulated in %.3f s (%.0fx real time), mission %s\n", s.name.c_str(), r.sim_time,
                  r.wall_time, r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0, r.mission.c_str());
      std::printf("position RMSE %.4f m, max error %.4f m, attitude RMSE %.3f deg, saturated ticks %ld\n",
                  r.metrics.rmse, r.metrics.max_error, r.metrics.attitude_rmse_deg, r.metrics.saturation_ticks);
      return r.mission.rfind("failed", 0) == 0 ? 1 : 0;
    }
    if (!replay_csv.empty()) {
      if (vehicle.empty()) {
        std::cerr << "kestrel_batch: --replay needs --vehicle FILE\n";
        return 2;
      }
      kestrel::VehicleParams v = kestrel_config::loadVehicle(vehicle);
      if (ideal) v.motor.type = kestrel::MotorType::kIdeal;
      kestrel::SimulatorOptions sim;
      progress.label("replay");
      const kestrel_runner::BatchResult r = kestrel_runner::replay(v, sim, replay_csv, duration, o);
      progress.clear();
      if (!metrics.empty()) kestrel_runner::writeMetricsJson(metrics, "replay", r);
      std::printf("replay: %.3f s simulated in %.4f s (%.0fx real time)\n", r.sim_time, r.wall_time,
                  r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0);
      return 0;
    }
    usage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kestrel_batch: " << e.what() << "\n";
    return 2;
  }
}
