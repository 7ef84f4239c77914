#include "kestrel_config/config.hpp"

#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "yaml_reader.hpp"

namespace kestrel_config {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

using Reader = YamlReader;

void readMotorMap(const Reader& r, const YAML::Node& n, const std::string& prefix, kestrel::MotorParams& m) {
  m.speed_per_command = r.number(n, "speed_per_command", prefix + ".speed_per_command");
  m.speed_at_zero_command = r.number(n, "speed_at_zero_command", prefix + ".speed_at_zero_command");
  m.command_min = r.number(n, "command_min", prefix + ".command_min");
  m.command_max = r.number(n, "command_max", prefix + ".command_max");
  m.time_constant_up = r.number(n, "time_constant_up", prefix + ".time_constant_up", m.time_constant_up);
  m.time_constant_down = r.number(n, "time_constant_down", prefix + ".time_constant_down", m.time_constant_down);
}

// ---- loadVehicle helpers: motor type and electromechanical block, aerodynamics ----

bool hasKey(const YAML::Node& parent, const std::string& key) { return parent.IsMap() && parent[key]; }

bool readFlag(const Reader& r, const YAML::Node& parent, const std::string& key, const std::string& field) {
  const YAML::Node n = r.node(parent, key, field);
  try {
    return n.as<bool>();
  } catch (const std::exception&) {
    throw ConfigError(r.path() + ": field '" + field + "' must be true or false");
  }
}

// A map whose keys must all be known (catches misspelt optional keys, which
// would otherwise silently mean "default").
YAML::Node knownMap(const Reader& r, const YAML::Node& parent, const std::string& key, const std::string& field,
                    const std::vector<std::string>& known) {
  const YAML::Node n = r.node(parent, key, field);
  if (!n.IsMap()) throw ConfigError(r.path() + ": field '" + field + "' must be a map");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    bool ok = false;
    std::string list;
    for (const std::string& name : known) {
      ok |= k == name;
      list += (list.empty() ? "" : ", ") + name;
    }
    if (!ok) throw ConfigError(r.path() + ": field '" + field + "." + k + "' is not known (expected one of " + list + ")");
  }
  return n;
}

void readVehicleMotor(const Reader& r, const YAML::Node& n, kestrel::MotorParams& m) {
  readMotorMap(r, n, "motor", m);
  if (hasKey(n, "type")) {
    const std::string type = r.text(n, "type", "motor.type");
    if (!kestrel::parseMotorType(type, m.type))
      throw ConfigError(r.path() + ": field 'motor.type' must be one of ideal, first_order, electromechanical (got '" +
                        type + "')");
  }
  const std::string f = "motor.electromechanical";
  if (hasKey(n, "electromechanical")) {
    const YAML::Node e = knownMap(r, n, "electromechanical", f,
                                  {"volts_per_command", "voltage_max", "back_emf_constant", "resistance", "friction",
                                   "speed_max"});
    kestrel::ElectromechanicalParams& em = m.electromechanical;
    em.volts_per_command = r.number(e, "volts_per_command", f + ".volts_per_command");
    em.voltage_max = r.number(e, "voltage_max", f + ".voltage_max");
    em.back_emf_constant = r.number(e, "back_emf_constant", f + ".back_emf_constant");
    em.resistance = r.number(e, "resistance", f + ".resistance");
    em.friction = r.number(e, "friction", f + ".friction", 0.0);
    // Default limit: the no-load speed at full voltage.
    em.speed_max = r.number(e, "speed_max", f + ".speed_max", em.voltage_max / em.back_emf_constant);
    // Checked even while another type is selected, so that switching the type is one key.
    kestrel::ParamCheck chk;
    em.validate(chk, f);
    r.check(chk);
  } else if (m.type == kestrel::MotorType::kElectromechanical) {
    throw ConfigError(r.path() + ": missing field '" + f + "' (needed by motor.type electromechanical)");
  }
}

// The blade-element/momentum constants of a rotor (vehicle aerodynamics and
// the thrust-control ESC share the block's layout); required when `needed`.
template <typename Block>
void readInflowConstants(const Reader& r, const YAML::Node& b, const std::string& f, bool needed, Block& out) {
  auto read = [&](const char* key, double& v) {
    if (needed || hasKey(b, key)) v = r.number(b, key, f + "." + key);
  };
  read("rotor_radius", out.rotor_radius);
  read("air_density", out.air_density);
  read("blade_lift_constant", out.blade_lift_constant);
  read("induced_power_factor", out.induced_power_factor);
}

void readEscThrustModel(const Reader& r, const YAML::Node& esc, double thrust_coefficient,
                        kestrel::EscThrustParams& t) {
  const std::string f = "esc.thrust_model";
  const YAML::Node b = knownMap(r, esc, "thrust_model", f,
                                {"torque_coefficient", "rotor_radius", "air_density", "blade_lift_constant",
                                 "induced_power_factor", "volts_per_command", "voltage_max", "resistance", "friction",
                                 "rotor_inertia", "filter_time_constant", "observer_time_constant", "acceleration_gate",
                                 "axial_velocity_limit", "min_speed",
                                 "min_voltage", "kp", "ki"});
  kestrel::RotorThrustEstimatorParams& e = t.estimator;
  e.rotor.thrust_coefficient = thrust_coefficient;  // one identified k_F for every mode
  e.rotor.torque_coefficient = r.number(b, "torque_coefficient", f + ".torque_coefficient");
  readInflowConstants(r, b, f, true, e.rotor);
  kestrel::EscPowerModelParams& m = e.motor;
  m.volts_per_command = r.number(b, "volts_per_command", f + ".volts_per_command");
  m.voltage_max = r.number(b, "voltage_max", f + ".voltage_max");
  m.resistance = r.number(b, "resistance", f + ".resistance");
  m.friction = r.number(b, "friction", f + ".friction");
  m.rotor_inertia = r.number(b, "rotor_inertia", f + ".rotor_inertia");
  e.filter_time_constant = r.number(b, "filter_time_constant", f + ".filter_time_constant");
  e.observer_time_constant = r.number(b, "observer_time_constant", f + ".observer_time_constant");
  e.acceleration_gate = r.number(b, "acceleration_gate", f + ".acceleration_gate");
  e.axial_velocity_limit = r.number(b, "axial_velocity_limit", f + ".axial_velocity_limit", e.axial_velocity_limit);
  e.min_speed = r.number(b, "min_speed", f + ".min_speed", e.min_speed);
  e.min_voltage = r.number(b, "min_voltage", f + ".min_voltage", e.min_voltage);
  t.kp = r.number(b, "kp", f + ".kp");
  t.ki = r.number(b, "ki", f + ".ki");
}

}  // namespace

void readAttitudeGains(const Reader& r, const YAML::Node& att, const std::string& f, bool all,
                       kestrel::AttitudeLawParams& a) {
  auto block = [&](const char* key, const std::vector<std::string>& known, YAML::Node& n) {
    if (!all && !hasKey(att, key)) return false;
    n = knownMap(r, att, key, f + "." + key, known);
    return true;
  };
  YAML::Node n;
  const std::string q = f + ".quaternion_pd.", pid = f + ".euler_pid.", bs = f + ".backstepping.",
                    sm = f + ".sliding_mode.", g = f + ".geometric.", ra = f + ".reduced_attitude.";
  if (block("quaternion_pd", {"natural_frequency", "damping", "max_rate"}, n)) {
    a.quaternion_pd.natural_frequency = r.vec3(n, "natural_frequency", q + "natural_frequency");
    a.quaternion_pd.damping = r.vec3(n, "damping", q + "damping");
    a.quaternion_pd.max_rate = r.vec3(n, "max_rate", q + "max_rate");
  }
  if (block("euler_pid", {"kp", "ki", "kd", "integral_limit"}, n)) {
    a.euler_pid.kp = r.vec3(n, "kp", pid + "kp");
    a.euler_pid.ki = r.vec3(n, "ki", pid + "ki");
    a.euler_pid.kd = r.vec3(n, "kd", pid + "kd");
    a.euler_pid.integral_limit = r.vec3(n, "integral_limit", pid + "integral_limit");
  }
  if (block("backstepping", {"c_angle", "c_rate"}, n)) {
    a.backstepping.c_angle = r.vec3(n, "c_angle", bs + "c_angle");
    a.backstepping.c_rate = r.vec3(n, "c_rate", bs + "c_rate");
  }
  if (block("sliding_mode", {"lambda", "gain", "boundary_layer"}, n)) {
    a.sliding_mode.lambda = r.vec3(n, "lambda", sm + "lambda");
    a.sliding_mode.gain = r.vec3(n, "gain", sm + "gain");
    a.sliding_mode.boundary_layer = r.vec3(n, "boundary_layer", sm + "boundary_layer");
  }
  if (block("geometric", {"natural_frequency", "damping"}, n)) {
    a.geometric.natural_frequency = r.vec3(n, "natural_frequency", g + "natural_frequency");
    a.geometric.damping = r.vec3(n, "damping", g + "damping");
  }
  if (block("reduced_attitude", {"tilt_time_constant", "yaw_time_constant", "rate_time_constant", "max_rate"}, n)) {
    a.reduced_attitude.tilt_time_constant = r.number(n, "tilt_time_constant", ra + "tilt_time_constant");
    a.reduced_attitude.yaw_time_constant = r.number(n, "yaw_time_constant", ra + "yaw_time_constant");
    a.reduced_attitude.rate_time_constant = r.vec3(n, "rate_time_constant", ra + "rate_time_constant");
    a.reduced_attitude.max_rate = r.vec3(n, "max_rate", ra + "max_rate");
  }
}

namespace {

// The attitude block: `law` (which one flies) and one block of gains per law.
void readAttitudeLaws(const Reader& r, const YAML::Node& att, kestrel::AttitudeLawParams& a) {
  const std::string law = r.text(att, "law", "attitude.law");
  if (!kestrel::parseAttitudeLaw(law, a.law))
    throw ConfigError(r.path() + ": field 'attitude.law' must be one of " + kestrel::attitudeLawNames() + " (got '" +
                      law + "')");
  readAttitudeGains(r, att, "attitude", true, a);
}

void readAerodynamics(const Reader& r, const YAML::Node& y, kestrel::AeroParams& a) {
  if (!hasKey(y, "aerodynamics")) return;  // every effect off
  const YAML::Node n =
      knownMap(r, y, "aerodynamics", "aerodynamics", {"rotor_drag", "body_drag", "ground_effect", "axial_inflow"});
  // In each block `enabled` is required; the coefficients are required when enabled.
  if (hasKey(n, "rotor_drag")) {
    const std::string f = "aerodynamics.rotor_drag";
    const YAML::Node b = knownMap(r, n, "rotor_drag", f, {"enabled", "coefficient"});
    a.rotor_drag.enabled = readFlag(r, b, "enabled", f + ".enabled");
    if (a.rotor_drag.enabled || hasKey(b, "coefficient"))
      a.rotor_drag.coefficient = r.number(b, "coefficient", f + ".coefficient");
  }
  if (hasKey(n, "body_drag")) {
    const std::string f = "aerodynamics.body_drag";
    const YAML::Node b = knownMap(r, n, "body_drag", f, {"enabled", "coefficient"});
    a.body_drag.enabled = readFlag(r, b, "enabled", f + ".enabled");
    if (a.body_drag.enabled || hasKey(b, "coefficient")) a.body_drag.coefficient = r.vec3(b, "coefficient", f + ".coefficient");
  }
  if (hasKey(n, "ground_effect")) {
    const std::string f = "aerodynamics.ground_effect";
    const YAML::Node b = knownMap(r, n, "ground_effect", f, {"enabled", "rotor_radius", "max_gain"});
    a.ground_effect.enabled = readFlag(r, b, "enabled", f + ".enabled");
    if (a.ground_effect.enabled || hasKey(b, "rotor_radius"))
      a.ground_effect.rotor_radius = r.number(b, "rotor_radius", f + ".rotor_radius");
    a.ground_effect.max_gain = r.number(b, "max_gain", f + ".max_gain", a.ground_effect.max_gain);
  }
  if (hasKey(n, "axial_inflow")) {
    const std::string f = "aerodynamics.axial_inflow";
    const YAML::Node b = knownMap(r, n, "axial_inflow", f,
                                  {"enabled", "rotor_radius", "air_density", "blade_lift_constant", "induced_power_factor"});
    a.axial_inflow.enabled = readFlag(r, b, "enabled", f + ".enabled");
    readInflowConstants(r, b, f, a.axial_inflow.enabled, a.axial_inflow);
  }
}

}  // namespace

const Link& LinksConfig::at(const std::string& name) const {
  auto it = links.find(name);
  if (it == links.end()) throw ConfigError("links: no link named '" + name + "'");
  return it->second;
}

std::string channelName(const std::string& vehicle, const Link& link) { return vehicle + "/" + link.channel; }

kestrel::VehicleParams loadVehicle(const std::string& path) {
  Reader r(path);
  const YAML::Node& y = r.root();
  kestrel::VehicleParams v;
  v.name = r.text(y, "name", "name");
  v.mass = r.number(y, "mass", "mass");
  v.gravity = r.number(y, "gravity", "gravity", 9.81);
  const YAML::Node in = r.node(y, "inertia", "inertia");
  v.inertia_diag = {r.number(in, "xx", "inertia.xx"), r.number(in, "yy", "inertia.yy"), r.number(in, "zz", "inertia.zz")};
  v.thrust_coefficient = r.number(y, "thrust_coefficient", "thrust_coefficient");
  v.torque_coefficient = r.number(y, "torque_coefficient", "torque_coefficient");
  v.rotor_inertia = r.number(y, "rotor_inertia", "rotor_inertia");
  const YAML::Node rotors = r.node(y, "rotors", "rotors");
  if (!rotors.IsSequence()) throw ConfigError(path + ": field 'rotors' must be a list");
  for (size_t i = 0; i < rotors.size(); ++i) {
    const std::string f = "rotors[" + std::to_string(i) + "]";
    kestrel::RotorGeometry g;
    g.position = r.vec3(rotors[i], "position", f + ".position");
    const double spin = r.number(rotors[i], "spin", f + ".spin");
    g.spin = spin > 0 ? 1 : -1;
    if (spin != 1.0 && spin != -1.0) throw ConfigError(path + ": field '" + f + ".spin' must be +1 or -1");
    v.rotors.push_back(g);
  }
  readVehicleMotor(r, r.node(y, "motor", "motor"), v.motor);
  readAerodynamics(r, y, v.aero);
  v.syncMotorLoad();
  r.check(v.validate());
  return v;
}

LinksConfig loadLinks(const std::string& path, double dt) {
  Reader r(path);
  LinksConfig c;
  const YAML::Node links = r.node(r.root(), "links", "links");
  for (auto it = links.begin(); it != links.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    Link l;
    l.channel = r.text(it->second, "channel", "links." + name + ".channel");
    l.url = r.text(it->second, "url", "links." + name + ".url");
    if (l.url.rfind("udpm://", 0) != 0 && l.url.rfind("memq://", 0) != 0)
      throw ConfigError(path + ": field 'links." + name + ".url' must be an LCM udpm:// or memq:// URL");
    c.links[name] = l;
  }
  const YAML::Node lat = r.node(r.root(), "latency", "latency");
  c.mocap.rate_hz = r.number(lat, "mocap_rate_hz", "latency.mocap_rate_hz");
  c.mocap.delay_s = r.number(lat, "mocap_delay_s", "latency.mocap_delay_s");
  c.uplink_delay_s = r.number(lat, "uplink_delay_s", "latency.uplink_delay_s");
  c.mocap.delay_jitter_s = r.number(lat, "mocap_delay_jitter_s", "latency.mocap_delay_jitter_s", c.mocap.delay_jitter_s);
  c.uplink_jitter_s = r.number(lat, "uplink_delay_jitter_s", "latency.uplink_delay_jitter_s", c.uplink_jitter_s);
  c.telemetry_delay_s = r.number(lat, "telemetry_delay_s", "latency.telemetry_delay_s", c.telemetry_delay_s);
  const uint64_t seed = r.seed(lat, "jitter_seed", "latency.jitter_seed", 29);
  c.mocap.jitter_seed = seed;
  c.uplink_jitter_seed = seed + 1;  // its own stream
  kestrel::ParamCheck chk;
  c.mocap.validate(chk, dt);
  chk.inRange("latency.uplink_delay_s", c.uplink_delay_s, 0.0, 1.0);
  chk.inRange("latency.uplink_delay_jitter_s", c.uplink_jitter_s, 0.0, 1.0);
  chk.inRange("latency.telemetry_delay_s", c.telemetry_delay_s, dt, 1.0);
  r.check(chk);
  return c;
}

ControllerConfig loadControllers(const std::string& path, const kestrel::VehicleParams& vehicle,
                                 const LinksConfig& links, double dt) {
  Reader r(path);
  const YAML::Node& y = r.root();
  ControllerConfig c;
  kestrel::ParamCheck chk;

  const YAML::Node est = knownMap(r, y, "estimator", "estimator", {"source", "k_p", "k_i", "k_mocap", "accel_gate"});
  const std::string source = r.text(est, "source", "estimator.source");
  if (!kestrel::parseAttitudeSource(source, c.estimator.source))
    throw ConfigError(path + ": field 'estimator.source' must be imu, imu_mocap or truth (got '" + source + "')");
  c.estimator.k_p = r.number(est, "k_p", "estimator.k_p");
  c.estimator.k_i = r.number(est, "k_i", "estimator.k_i");
  c.estimator.k_mocap = r.number(est, "k_mocap", "estimator.k_mocap");
  c.estimator.accel_gate = r.number(est, "accel_gate", "estimator.accel_gate");
  c.estimator.gravity = vehicle.gravity;
  c.estimator.validate(chk);

  const YAML::Node att = r.node(y, "attitude", "attitude");
  readAttitudeLaws(r, att, c.attitude);
  c.attitude.validate(chk);

  const YAML::Node pos = r.node(y, "position", "position");
  c.position_rate_hz = r.number(pos, "rate_hz", "position.rate_hz");
  if (hasKey(pos, "law")) {
    const std::string l = r.text(pos, "law", "position.law");
    if (!kestrel::parsePositionLaw(l, c.position.law))
      throw ConfigError(path + ": field 'position.law' must be nonlinear or linear_hover (got '" + l + "')");
  }
  if (hasKey(pos, "setpoint_mode")) {
    const std::string m = r.text(pos, "setpoint_mode", "position.setpoint_mode");
    if (!kestrel::parseAttitudeSetpointMode(m, c.setpoint_mode))
      throw ConfigError(path + ": field 'position.setpoint_mode' must be attitude_thrust or thrust_vector_yaw (got '" + m +
                        "')");
  }
  chk.inRange("position.rate_hz", c.position_rate_hz, 1.0, 1.0 / dt);
  c.position.natural_frequency = r.vec3(pos, "natural_frequency", "position.natural_frequency");
  c.position.damping = r.vec3(pos, "damping", "position.damping");
  c.position.max_horizontal_accel = r.number(pos, "max_horizontal_accel", "position.max_horizontal_accel");
  c.position.max_up_accel = r.number(pos, "max_up_accel", "position.max_up_accel");
  c.position.max_down_accel = r.number(pos, "max_down_accel", "position.max_down_accel");
  c.position.max_tilt = r.number(pos, "max_tilt_deg", "position.max_tilt_deg") * kDegToRad;
  c.position.integral_gain = r.vec3(pos, "integral_gain", "position.integral_gain", c.position.integral_gain);
  c.position.integral_limit = r.vec3(pos, "integral_limit", "position.integral_limit", c.position.integral_limit);
  c.position.flatness_feed_forward =
      r.flag(pos, "flatness_feed_forward", "position.flatness_feed_forward", c.position.flatness_feed_forward);
  c.position.disturbance_compensation = r.flag(pos, "disturbance_compensation", "position.disturbance_compensation",
                                               c.position.disturbance_compensation);
  kestrel::DisturbanceFilterParams& d = c.position.disturbance;
  d.time_constant = r.number(pos, "disturbance_time_constant", "position.disturbance_time_constant", d.time_constant);
  d.rate_time_constant =
      r.number(pos, "disturbance_rate_time_constant", "position.disturbance_rate_time_constant", d.rate_time_constant);
  d.lead_s = r.number(pos, "disturbance_lead_s", "position.disturbance_lead_s", d.lead_s);
  c.position.validate(chk);

  const YAML::Node esc = r.node(y, "esc", "esc");
  c.esc.thrust_coefficient = r.number(esc, "thrust_coefficient", "esc.thrust_coefficient");
  readMotorMap(r, esc, "esc", c.esc.command_map);
  c.esc.motor_time_constant = r.number(esc, "motor_time_constant", "esc.motor_time_constant");
  c.esc.kp = r.number(esc, "kp", "esc.kp");
  c.esc.ki = r.number(esc, "ki", "esc.ki");
  c.esc.idle_command = r.number(esc, "idle_command", "esc.idle_command");
  c.esc.validate(chk);
  if (esc.IsMap() && esc["mode"]) {
    const std::string mode = r.text(esc, "mode", "esc.mode");
    if (!kestrel::parseEscMode(mode, c.esc_bank.mode))
      throw ConfigError(path + ": field 'esc.mode' must be open_loop, speed or thrust (got '" + mode + "')");
  }
  if (esc.IsMap() && esc["thrust_model"]) {
    readEscThrustModel(r, esc, c.esc.thrust_coefficient, c.esc_thrust);
    c.esc_thrust.validate(chk);
    c.esc_thrust_model = true;
  } else if (c.esc_bank.mode == kestrel::EscMode::kThrust) {
    throw ConfigError(path + ": missing field 'esc.thrust_model' (needed by esc.mode thrust)");
  }
  if (esc.IsMap() && esc["failsafe"]) {
    const std::string fs = r.text(esc, "failsafe", "esc.failsafe");
    if (!kestrel::parseEscFailsafe(fs, c.esc_bank.failsafe))
      throw ConfigError(path + ": field 'esc.failsafe' must be stop or idle (got '" + fs + "')");
  }
  c.esc_bank.watchdog_timeout_s =
      r.number(esc, "watchdog_timeout_s", "esc.watchdog_timeout_s", c.esc_bank.watchdog_timeout_s);
  c.esc_bank.validate(chk);

  const YAML::Node pred = r.node(y, "predictor", "predictor");
  c.predictor.dt = dt;
  // The predictor acts for the mean uplink delay (uniform jitter).
  c.predictor.uplink_delay_s = links.uplink_delay_s + 0.5 * links.uplink_jitter_s;
  c.predictor.thrust_time_constant = r.number(pred, "thrust_time_constant", "predictor.thrust_time_constant");
  c.predictor.attitude_time_constant = r.number(pred, "attitude_time_constant", "predictor.attitude_time_constant");
  c.predictor.attitude_feedforward_lag =
      r.number(pred, "attitude_feedforward_lag", "predictor.attitude_feedforward_lag", c.predictor.attitude_feedforward_lag);
  c.predictor.imu_telemetry = r.flag(pred, "imu_telemetry", "predictor.imu_telemetry", c.predictor.imu_telemetry);
  c.predictor.imu_bias_time_constant =
      r.number(pred, "imu_bias_time_constant", "predictor.imu_bias_time_constant", c.predictor.imu_bias_time_constant);
  const double depth = r.number(pred, "reorder_depth", "predictor.reorder_depth", c.predictor.reorder_depth);
  if (depth != std::floor(depth))
    throw ConfigError(path + ": field 'predictor.reorder_depth' must be a whole number of fusions (got " +
                      std::to_string(depth) + ")");
  c.predictor.reorder_depth = static_cast<int>(std::clamp(depth, -1.0, 1e6));
  c.predictor.alpha = r.number(pred, "alpha", "predictor.alpha");
  c.predictor.beta = r.number(pred, "beta", "predictor.beta");
  c.predictor.max_horizon_s = r.number(pred, "max_horizon_s", "predictor.max_horizon_s");
  c.predictor.compensate = r.flag(pred, "compensate", "predictor.compensate", c.predictor.compensate);
  c.predictor.gamma = r.number(pred, "gamma", "predictor.gamma", c.predictor.gamma);
  c.predictor.mass = vehicle.mass;
  c.predictor.gravity = vehicle.gravity;
  c.predictor.validate(chk);

  const YAML::Node sup = r.node(y, "supervisor", "supervisor");
  c.supervisor.takeoff_height = r.number(sup, "takeoff_height", "supervisor.takeoff_height");
  c.supervisor.climb_rate = r.number(sup, "climb_rate", "supervisor.climb_rate");
  c.supervisor.climb_accel = r.number(sup, "climb_accel", "supervisor.climb_accel");
  c.supervisor.descent_rate = r.number(sup, "descent_rate", "supervisor.descent_rate");
  c.supervisor.arrival_tolerance = r.number(sup, "arrival_tolerance", "supervisor.arrival_tolerance");
  c.supervisor.landed_height = r.number(sup, "landed_height", "supervisor.landed_height");
  c.supervisor.landed_time = r.number(sup, "landed_time", "supervisor.landed_time");
  c.supervisor.fence_min = r.vec3(sup, "fence_min", "supervisor.fence_min");
  c.supervisor.fence_max = r.vec3(sup, "fence_max", "supervisor.fence_max");
  c.supervisor.validate(chk);

  r.check(chk);
  return c;
}

namespace {

// A mission step's trajectory: type helix | circle | figure_eight |
// minimum_snap | quintic with its parameters.
std::shared_ptr<const kestrel::Trajectory> readTrajectory(const Reader& r, const YAML::Node& n, const std::string& f) {
  const std::string type = r.text(n, "type", f + ".type");
  kestrel::ParamCheck chk;
  std::shared_ptr<const kestrel::Trajectory> out;
  const double yaw = r.number(n, "yaw_deg", f + ".yaw_deg", 0.0) * kDegToRad;
  auto element = [&](const YAML::Node& seq, size_t k, const std::string& field) {
    double v = std::nan("");
    try {
      v = seq[k].as<double>();
    } catch (const std::exception&) {
    }
    if (!std::isfinite(v)) throw ConfigError(r.path() + ": field '" + field + "' must be a finite number");
    return v;
  };
  if (type == "helix" || type == "circle") {
    kestrel::HelixParams h;
    h.center = r.vec3(n, "center", f + ".center", h.center);
    h.radius = r.number(n, "radius", f + ".radius", h.radius);
    h.angular_rate = r.number(n, "angular_rate", f + ".angular_rate", h.angular_rate);
    h.climb_rate = type == "circle" ? 0.0 : r.number(n, "climb_rate", f + ".climb_rate", h.climb_rate);
    h.duration = r.number(n, "duration_s", f + ".duration_s", h.duration);
    h.ramp_time = r.number(n, "ramp_s", f + ".ramp_s", h.ramp_time);
    h.start_angle = r.number(n, "start_angle_deg", f + ".start_angle_deg", 0.0) * kDegToRad;
    h.yaw = yaw;
    h.validate(chk, f);
    r.check(chk);
    out = std::make_shared<kestrel::HelixTrajectory>(h);
  } else if (type == "figure_eight") {
    kestrel::FigureEightParams e;
    e.center = r.vec3(n, "center", f + ".center", e.center);
    e.amplitude = r.number(n, "amplitude", f + ".amplitude", e.amplitude);
    e.angular_rate = r.number(n, "angular_rate", f + ".angular_rate", e.angular_rate);
    e.duration = r.number(n, "duration_s", f + ".duration_s", e.duration);
    e.ramp_time = r.number(n, "ramp_s", f + ".ramp_s", e.ramp_time);
    e.yaw = yaw;
    e.validate(chk, f);
    r.check(chk);
    out = std::make_shared<kestrel::FigureEightTrajectory>(e);
  } else if (type == "minimum_snap") {
    const YAML::Node w = r.node(n, "waypoints", f + ".waypoints");
    const YAML::Node st = r.node(n, "segment_times", f + ".segment_times");
    if (!w.IsSequence() || !st.IsSequence())
      throw ConfigError(r.path() + ": fields '" + f + ".waypoints' and '" + f + ".segment_times' must be lists");
    std::vector<kestrel::Waypoint> points(w.size());
    std::vector<double> times(st.size());
    for (size_t k = 0; k < w.size(); ++k) {
      const std::string wf = f + ".waypoints[" + std::to_string(k) + "]";
      if (!w[k].IsSequence() || w[k].size() != 3) throw ConfigError(r.path() + ": field '" + wf + "' must be [x, y, z]");
      for (int a = 0; a < 3; ++a) points[k].position[a] = element(w[k], static_cast<size_t>(a), wf);
      points[k].yaw = yaw;
    }
    for (size_t k = 0; k < st.size(); ++k) times[k] = element(st, k, f + ".segment_times[" + std::to_string(k) + "]");
    kestrel::MinimumSnapTrajectory::validate(points, times, chk);
    if (!chk.ok()) throw ConfigError(r.path() + ": " + f + ": " + chk.summary());
    out = std::make_shared<kestrel::MinimumSnapTrajectory>(points, times);
  } else if (type == "quintic") {
    kestrel::TrajectoryEnd a, b;
    a.position = r.vec3(n, "from", f + ".from");
    b.position = r.vec3(n, "to", f + ".to");
    a.yaw = b.yaw = yaw;
    const double T = r.number(n, "duration_s", f + ".duration_s");
    chk.inRange(f + ".duration_s", T, 0.05, 1e4);
    r.check(chk);
    out = std::make_shared<kestrel::QuinticTrajectory>(a, b, T);
  } else {
    throw ConfigError(r.path() + ": field '" + f + ".type' must be helix, circle, figure_eight, minimum_snap or quintic (got '" +
                      type + "')");
  }
  return out;
}

}  // namespace

kestrel::MissionParams loadMission(const std::string& path) {
  Reader r(path);
  kestrel::MissionParams m;
  const YAML::Node mission = r.node(r.root(), "mission", "mission");
  m.start_delay_s = r.number(mission, "start_delay_s", "mission.start_delay_s", m.start_delay_s);
  const YAML::Node steps = r.node(mission, "steps", "mission.steps");
  if (!steps.IsSequence()) throw ConfigError(path + ": field 'mission.steps' must be a list");
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string f = "mission.steps[" + std::to_string(i) + "]";
    kestrel::MissionStep s;
    const std::string action = r.text(steps[i], "action", f + ".action");
    if (action == "takeoff") {
      s.action = kestrel::MissionStep::Action::kTakeoff;
      s.height = r.number(steps[i], "height", f + ".height", 0.0);
    } else if (action == "goto") {
      s.action = kestrel::MissionStep::Action::kGoTo;
      s.position = r.vec3(steps[i], "position", f + ".position");
      s.yaw = r.number(steps[i], "yaw_deg", f + ".yaw_deg", 0.0) * kDegToRad;
    } else if (action == "hold") {
      s.action = kestrel::MissionStep::Action::kHold;
    } else if (action == "land") {
      s.action = kestrel::MissionStep::Action::kLand;
    } else if (action == "trajectory") {
      s.action = kestrel::MissionStep::Action::kTrajectory;
      s.trajectory = readTrajectory(r, steps[i], f);
    } else {
      throw ConfigError(path + ": field '" + f + ".action' must be one of takeoff, goto, hold, land, trajectory (got '" +
                        action + "')");
    }
    s.hold_s = r.number(steps[i], "hold_s", f + ".hold_s", s.action == kestrel::MissionStep::Action::kLand ? 0.0 : 1.0);
    s.timeout_s = r.number(steps[i], "timeout_s", f + ".timeout_s",
                           s.trajectory ? s.trajectory->duration() + 30.0 : 30.0);
    if (steps[i].IsMap() && steps[i]["wait"]) {
      try {
        s.wait_for_arrival = steps[i]["wait"].as<bool>();
      } catch (const std::exception&) {
        throw ConfigError(path + ": field '" + f + ".wait' must be true or false");
      }
    }
    m.steps.push_back(s);
  }
  kestrel::ParamCheck chk;
  m.validate(chk);
  r.check(chk);
  return m;
}

kestrel::ChainConfig loadChain(const std::string& vehicle_file, const std::string& controllers_file,
                               const std::string& links_file, double dt) {
  kestrel::ChainConfig c;
  c.truth = loadVehicle(vehicle_file);
  c.nominal = c.truth;
  c.sim.dt = dt;
  const LinksConfig links = loadLinks(links_file, dt);
  const ControllerConfig ctl = loadControllers(controllers_file, c.nominal, links, dt);
  c.mocap = links.mocap;
  c.uplink_delay_s = links.uplink_delay_s;
  c.uplink_jitter_s = links.uplink_jitter_s;
  c.uplink_jitter_seed = links.uplink_jitter_seed;
  c.telemetry_delay_s = links.telemetry_delay_s;
  c.estimator = ctl.estimator;
  c.attitude = ctl.attitude;
  c.position = ctl.position;
  c.position_rate_hz = ctl.position_rate_hz;
  c.setpoint_mode = ctl.setpoint_mode;
  c.esc = ctl.esc;
  c.esc_bank = ctl.esc_bank;
  c.esc_thrust = ctl.esc_thrust;
  c.esc_thrust_model = ctl.esc_thrust_model;
  c.predictor = ctl.predictor;
  c.supervisor = ctl.supervisor;
  return c;
}

}  // namespace kestrel_config
