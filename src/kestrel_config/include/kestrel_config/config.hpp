// Loading of the YAML files under config/ into the core library's parameter
// structs, in one place for every node and tool. Each loader validates what
// it read and throws ConfigError naming the file, the field and the limit.
#pragma once
#include <map>
#include <stdexcept>
#include <string>

#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/attitude/attitude_estimator.hpp"
#include "kestrel/esc/esc_bank.hpp"
#include "kestrel/esc/esc_speed_loop.hpp"
#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel/supervisor/mission.hpp"
#include "kestrel/sim/motion_capture.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/predictor/predictor.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel_config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ControllerConfig {
  kestrel::ComplementaryFilterParams estimator;
  kestrel::AttitudeLawParams attitude;  // every law's gains and the one that flies
  kestrel::PdPositionParams position;
  double position_rate_hz{100.0};
  kestrel::AttitudeSetpointMode setpoint_mode{kestrel::AttitudeSetpointMode::kAttitudeThrust};
  kestrel::EscSpeedParams esc;
  kestrel::EscBankParams esc_bank;
  kestrel::EscThrustParams esc_thrust;  // thrust mode (esc.thrust_model)
  bool esc_thrust_model{false};         // esc.thrust_model given
  kestrel::PredictorParams predictor;  // mass, gravity, delays filled from vehicle and links
  kestrel::SupervisorParams supervisor;
};

struct Link {
  std::string channel;  // without the vehicle prefix
  std::string url;      // LCM provider URL
};

struct LinksConfig {
  std::map<std::string, Link> links;
  kestrel::MotionCaptureParams mocap;
  double uplink_delay_s{0.005};
  double uplink_jitter_s{0.0};    // extra uplink delay, uniform in [0, jitter] [s]
  uint64_t uplink_jitter_seed{31};
  double telemetry_delay_s{0.010};  // onboard IMU -> predictor [s]
  const Link& at(const std::string& name) const;
};

kestrel::VehicleParams loadVehicle(const std::string& path);
// The vehicle supplies mass and gravity to the laws that need them.
ControllerConfig loadControllers(const std::string& path, const kestrel::VehicleParams& vehicle,
                                 const LinksConfig& links, double dt);
LinksConfig loadLinks(const std::string& path, double dt);
kestrel::MissionParams loadMission(const std::string& path);

// Everything the in-process chain needs, from the three files (the truth
// and the nominal vehicle are the same file here).
kestrel::ChainConfig loadChain(const std::string& vehicle_file, const std::string& controllers_file,
                               const std::string& links_file, double dt = 0.001);

// Full LCM channel name: "<vehicle>/<channel>".
std::string channelName(const std::string& vehicle, const Link& link);

}  // namespace kestrel_config
