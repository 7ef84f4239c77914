// A scenario: everything one run needs, in one YAML file under
// config/scenarios/ (paths inside are relative to config/):
//   scenario: {vehicle, controllers, links, dt, duration_s, max_duration_s,
//              initial_position, initial_yaw_deg, constrained_rig,
//              truth: {perturbation factors}, wind: {...}, sensors: {...}}
//   mission:  {start_delay_s, steps: [...]}     (optional)
// The nodes (through kestrel/scenario_file) and the batch runner load it
// with this one function, so both run exactly the same configuration.
#pragma once
#include <optional>
#include <string>

#include "kestrel/chain/chain_config.hpp"
#include "kestrel/sim/truth_perturbation.hpp"
#include "kestrel/supervisor/mission.hpp"
#include "kestrel_config/config.hpp"

namespace kestrel_config {

struct Scenario {
  std::string path;
  std::string name;                       // file name without extension
  kestrel::ChainConfig chain;             // truth already perturbed, derived values set
  kestrel::TruthPerturbation truth;
  LinksConfig links;                      // the LCM transport
  std::optional<kestrel::MissionParams> mission;
  double duration_s{0.0};                 // 0: until the mission ends
  double max_duration_s{300.0};           // hard stop
};

Scenario loadScenario(const std::string& path);
// The same from YAML text; `path` is where its relative file names resolve
// from (as for a file at that path: relative to its folder's parent, config/)
// and what its errors name. The file need not exist.
Scenario loadScenarioText(const std::string& yaml, const std::string& path);

// The scenario of a flight without a scenario file: the three files as
// given, defaults for everything else.
Scenario defaultScenario(const std::string& vehicle_file, const std::string& controllers_file,
                         const std::string& links_file, double dt);

}  // namespace kestrel_config
