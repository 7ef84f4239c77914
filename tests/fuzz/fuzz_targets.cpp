#include "fuzz_targets.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>

#include "kestrel_config/config.hpp"
#include "kestrel_config/realtime.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel/predictor/latency_estimator.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/udpm_socket.hpp"

namespace kestrel_fuzz {
namespace {

using namespace kestrel_nodes;

size_t rotorsOf(uint8_t selector) { return 4 + 2 * (selector % 3); }

// What a node's door does with one message of type Lcm (its content: C).
template <typename Lcm, typename C>
bool link(const uint8_t* data, size_t size) {
  if (size < 1 || size > (1u << 20)) return false;
  const LcmCodec codec(rotorsOf(data[0]));
  Lcm msg;
  if (!admitAndDecode(codec.shape<Lcm>(), data + 1, static_cast<int>(size - 1), msg).ok()) return false;
  C content;
  if (!codec.decode(msg, content).ok()) return false;
  // The tick checks, after a first message of tick 0 and on its own, in
  // both modes; the tick is then computed if it is due.
  for (const bool lockstep : {true, false}) {
    for (const bool after_first : {true, false}) {
      TickScheduler ticks(lockstep);
      Trigger<C> in(ticks);
      Join<C> late(ticks, 5);
      if (after_first) {
        in.put(0, 0.0, content, 0);
        late.put(0, 0.0, content, 0);
      }
      in.put(msg.tick, msg.t, content, msg.origin_ns);
      late.put(msg.tick, msg.t, content, msg.origin_ns);
      ticks.run([&](int64_t k, double) {
        const TickMessage<C>* m = late.forTick(k);
        (void)m;
      });
    }
  }
  return true;
}

// A message of type Lcm as a node encodes it, with its selector byte.
template <typename Lcm, typename C>
std::vector<uint8_t> encoded(const C& content, size_t rotors_selector) {
  const LcmCodec codec(rotorsOf(static_cast<uint8_t>(rotors_selector)));
  Lcm msg;
  codec.encode(TickStamp{12, 0.012, 0, 0}, content, msg);
  std::vector<uint8_t> out(1 + static_cast<size_t>(msg.getEncodedSize()));
  out[0] = static_cast<uint8_t>(rotors_selector);
  msg.encode(out.data() + 1, 0, msg.getEncodedSize());
  return out;
}

// YAML: the loaders read files, so the input is written to one, in a
// folder laid out like config/ (links to its vehicles, controllers and
// links.yaml) so that a scenario's relative paths resolve.
std::string& configDir() {
  static std::string dir = KESTREL_CONFIG_DIR;
  return dir;
}
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("kestrel_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "scenarios");
    for (const char* entry : {"vehicles", "controllers", "links.yaml"}) {
      std::error_code ignored;
      fs::create_symlink(fs::path(configDir()) / entry, d / entry, ignored);
    }
    return d;
  }();
  return dir;
}

}  // namespace

bool imu(const uint8_t* d, size_t n) { return link<kestrel_lcm::imu_t, ImuMessage>(d, n); }
bool mocap(const uint8_t* d, size_t n) { return link<kestrel_lcm::mocap_t, MocapMessage>(d, n); }
bool rotorFeedback(const uint8_t* d, size_t n) { return link<kestrel_lcm::rotor_feedback_t, RotorFeedback>(d, n); }
bool stateEstimate(const uint8_t* d, size_t n) { return link<kestrel_lcm::state_estimate_t, kestrel::StateEstimate>(d, n); }
bool attitudeSetpoint(const uint8_t* d, size_t n) {
  return link<kestrel_lcm::attitude_setpoint_t, kestrel::AttitudeSetpoint>(d, n);
}
bool rotorThrustSetpoint(const uint8_t* d, size_t n) {
  if (!link<kestrel_lcm::rotor_thrust_setpoint_t, kestrel::RotorThrustSetpoint>(d, n)) return false;
  // The predictor takes its echo (the vehicle's telemetry) into the latency
  // estimator: whatever the door let through reads back finite or as none.
  const LcmCodec codec(rotorsOf(d[0]));
  kestrel_lcm::rotor_thrust_setpoint_t msg;
  kestrel::RotorThrustSetpoint content;
  if (!admitAndDecode(codec.shape<kestrel_lcm::rotor_thrust_setpoint_t>(), d + 1, static_cast<int>(n - 1), msg).ok() ||
      !codec.decode(msg, content).ok())
    return false;
  kestrel::LatencyEstimator latency(kestrel::LatencyEstimatorParams{});
  latency.addMeasurement(content.echo.t, content.echo.t);
  latency.addEcho(content.echo);
  double l = 0.0;
  if (latency.estimate(l) && !(std::isfinite(l) && l >= 0.0)) __builtin_trap();  // a finding
  return true;
}
bool motorCommand(const uint8_t* d, size_t n) { return link<kestrel_lcm::motor_command_t, MotorCommand>(d, n); }

bool udpmDatagram(const uint8_t* d, size_t n) {
  if (n > static_cast<size_t>(UdpmSocket::kSlotBytes)) return false;  // longer ones are truncated: MSG_TRUNC, refused
  const char* channel = nullptr;
  int offset = 0;
  if (!UdpmSocket::parse(d, static_cast<int>(n), channel, offset)) return false;
  // What the bus then reads: the channel (compared as a C string) and the rest.
  volatile size_t length = std::char_traits<char>::length(channel);
  (void)length;
  return offset <= static_cast<int>(n);
}

bool configYaml(const uint8_t* d, size_t n) {
  if (n < 1) return false;
  const std::filesystem::path file = scratch() / "scenarios" / "input.yaml";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(d + 1), static_cast<std::streamsize>(n - 1));
  }
  try {
    switch (d[0] % 6) {
      case 0: kestrel_config::loadVehicle(file.string()); break;
      case 1: {
        static const kestrel::VehicleParams vehicle = kestrel_config::loadVehicle(configDir() + "/vehicles/ardrone.yaml");
        kestrel_config::loadControllers(file.string(), vehicle, 0.001);
        break;
      }
      case 2: {
        kestrel_config::loadLinks(file.string());
        kestrel::ChainConfig chain;
        kestrel_config::loadLatency(file.string(), chain);
        break;
      }
      case 3: kestrel_config::loadMission(file.string()); break;
      case 4: kestrel_config::loadScenario(file.string()); break;
      default: kestrel_config::loadRealtime(file.string()); break;
    }
  } catch (const std::exception&) {
    return false;  // refused, with its reason: what a loader must do
  }
  return true;
}

Target target(const std::string& name) {
  static const std::map<std::string, Target> targets = {
      {"imu", imu},
      {"mocap", mocap},
      {"rotor_feedback", rotorFeedback},
      {"state_estimate", stateEstimate},
      {"attitude_setpoint", attitudeSetpoint},
      {"rotor_thrust_setpoint", rotorThrustSetpoint},
      {"motor_command", motorCommand},
      {"udpm_datagram", udpmDatagram},
      {"config_yaml", configYaml},
  };
  const auto it = targets.find(name);
  return it == targets.end() ? nullptr : it->second;
}

const std::vector<std::string>& targetNames() {
  static const std::vector<std::string> names = {"imu",           "mocap",          "rotor_feedback",
                                                 "state_estimate", "attitude_setpoint", "rotor_thrust_setpoint",
                                                 "motor_command",  "udpm_datagram",  "config_yaml"};
  return names;
}

std::vector<std::vector<uint8_t>> seeds(const std::string& name, const std::string& config_dir) {
  configDir() = config_dir;
  std::vector<std::vector<uint8_t>> out;
  for (size_t sel = 0; sel < 3; ++sel) {
    const Eigen::Index rotors = static_cast<Eigen::Index>(rotorsOf(static_cast<uint8_t>(sel)));
    if (name == "imu") {
      ImuMessage m;
      m.reading.specific_force = Eigen::Vector3d(0.1, -0.2, 9.81);
      out.push_back(encoded<kestrel_lcm::imu_t>(m, sel));
    } else if (name == "mocap") {
      out.push_back(encoded<kestrel_lcm::mocap_t>(MocapMessage{}, sel));
      kestrel::PoseMeasurement p;
      p.position = Eigen::Vector3d(0.0, 0.0, 1.0);
      out.push_back(encoded<kestrel_lcm::mocap_t>(MocapMessage{p}, sel));
    } else if (name == "rotor_feedback") {
      out.push_back(encoded<kestrel_lcm::rotor_feedback_t>(RotorFeedback{Eigen::VectorXd::Constant(rotors, 300.0),
                                                                         Eigen::VectorXd::Constant(rotors, 20.0)},
                                                           sel));
    } else if (name == "state_estimate") {
      kestrel::StateEstimate e;
      e.valid = true;
      e.position = Eigen::Vector3d(0.0, 0.0, 1.0);
      out.push_back(encoded<kestrel_lcm::state_estimate_t>(e, sel));
    } else if (name == "attitude_setpoint") {
      kestrel::AttitudeSetpoint s;
      s.armed = true;
      s.thrust = 4.0;
      out.push_back(encoded<kestrel_lcm::attitude_setpoint_t>(s, sel));
    } else if (name == "rotor_thrust_setpoint") {
      kestrel::RotorThrustSetpoint s;
      s.armed = true;
      s.thrust = Eigen::VectorXd::Constant(rotors, 1.0);
      out.push_back(encoded<kestrel_lcm::rotor_thrust_setpoint_t>(s, sel));  // no setpoint arrived yet
      s.echo = kestrel::UplinkEcho{0.012, true, 0.007};                      // flying the one of 7 ms
      out.push_back(encoded<kestrel_lcm::rotor_thrust_setpoint_t>(s, sel));
    } else if (name == "motor_command") {
      out.push_back(encoded<kestrel_lcm::motor_command_t>(
          MotorCommand{Eigen::VectorXd::Constant(rotors, 0.5), Eigen::VectorXd::Constant(rotors, 300.0)}, sel));
    }
  }
  if (name == "udpm_datagram") {
    // "LC02" is the magic 0x4c433032 big-endian; sequence 1; channel; message.
    const std::string ok = std::string("LC02") + std::string("\0\0\0\1", 4) + "ardrone/imu" + std::string(1, '\0') + "xyz";
    out.emplace_back(ok.begin(), ok.end());
  }
  if (name == "config_yaml") {
    const std::vector<std::pair<int, std::string>> files = {
        {0, "vehicles/ardrone.yaml"},    {0, "vehicles/crazyflie2.yaml"}, {1, "controllers/ardrone.yaml"},
        {2, "links.yaml"},               {3, "scenarios/demo.yaml"},      {4, "scenarios/hover_calm.yaml"},
        {4, "scenarios/full_stack.yaml"}, {5, "realtime_fifo.yaml"}};
    for (const auto& [selector, path] : files) {
      std::ifstream in(config_dir + "/" + path, std::ios::binary);
      std::vector<uint8_t> d(1, static_cast<uint8_t>(selector));
      d.insert(d.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace kestrel_fuzz
