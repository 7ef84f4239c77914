// kestrel_esc_bench: the ESC benchmark of scripts/bench (key `esc`).
//   kestrel_esc_bench [--vehicle FILE] [--controllers FILE] --json OUT [--traces CSV]
// Defaults: config/vehicles/ardrone.yaml, config/controllers/ardrone.yaml.
#include <iostream>
#include <string>

#include "kestrel_config/config.hpp"
#include "kestrel_runner/esc_benchmark.hpp"

int main(int argc, char** argv) {
  std::string config = KESTREL_CONFIG_DIR;
  std::string vehicle = config + "/vehicles/ardrone.yaml", controllers = config + "/controllers/ardrone.yaml";
  std::string json, traces;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "kestrel_esc_bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--vehicle") vehicle = value();
    else if (a == "--controllers") controllers = value();
    else if (a == "--json") json = value();
    else if (a == "--traces") traces = value();
    else {
      std::cerr << "kestrel_esc_bench: unknown argument '" << a << "'\n"
                << "usage: kestrel_esc_bench [--vehicle FILE] [--controllers FILE] --json OUT [--traces CSV]\n";
      return 2;
    }
  }
  if (json.empty()) {
    std::cerr << "kestrel_esc_bench: --json OUT is required\n";
    return 2;
  }
  try {
    const kestrel::VehicleParams v = kestrel_config::loadVehicle(vehicle);
    const kestrel::ControllerConfig c = kestrel_config::loadControllers(controllers, v, 1e-3);
    kestrel::RotorFeedbackParams feedback;  // the sensor model's default noise: 2 rad/s, 0.1 W
    feedback.enabled = true;
    kestrel_runner::ProgressLine progress;  // a terminal only (progress_line.hpp)
    const kestrel_runner::EscBenchmarkResult r = kestrel_runner::runEscBenchmark(v, c, feedback, &progress);
    kestrel_runner::writeEscBenchmarkJson(json, r);
    if (!traces.empty()) kestrel_runner::writeEscStepTracesCsv(traces, r);
  } catch (const std::exception& e) {
    std::cerr << "kestrel_esc_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
