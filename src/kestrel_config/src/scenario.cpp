#include "kestrel_config/scenario.hpp"

#include <cmath>

#include "kestrel/calibration/static_thrust_test.hpp"
#include "yaml_reader.hpp"

namespace kestrel_config {
namespace {

std::string dirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = f.find_last_of('.');
  return dot == std::string::npos ? f : f.substr(0, dot);
}

// Relative paths in a scenario are relative to config/ (the parent of scenarios/).
std::string resolve(const std::string& scenario_path, const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  return dirOf(dirOf(scenario_path)) + "/" + p;
}

void readTruth(const YamlReader& r, const YAML::Node& n, kestrel::TruthPerturbation& t) {
  t.mass = r.number(n, "mass", "scenario.truth.mass", t.mass);
  t.inertia = r.number(n, "inertia", "scenario.truth.inertia", t.inertia);
  t.thrust_coefficient = r.number(n, "thrust_coefficient", "scenario.truth.thrust_coefficient", t.thrust_coefficient);
  t.torque_coefficient = r.number(n, "torque_coefficient", "scenario.truth.torque_coefficient", t.torque_coefficient);
  t.rotor_inertia = r.number(n, "rotor_inertia", "scenario.truth.rotor_inertia", t.rotor_inertia);
  t.motor_speed_gain = r.number(n, "motor_speed_gain", "scenario.truth.motor_speed_gain", t.motor_speed_gain);
  t.motor_time_constant =
      r.number(n, "motor_time_constant", "scenario.truth.motor_time_constant", t.motor_time_constant);
  t.rotor_aerodynamics = r.number(n, "rotor_aerodynamics", "scenario.truth.rotor_aerodynamics", t.rotor_aerodynamics);
}

void readWind(const YamlReader& r, const YAML::Node& n, kestrel::WindParams& w) {
  w.constant = r.vec3(n, "constant", "scenario.wind.constant", w.constant);
  w.step = r.vec3(n, "step", "scenario.wind.step", w.step);
  w.step_time = r.number(n, "step_time_s", "scenario.wind.step_time_s", w.step_time);
  w.seed = r.seed(n, "seed", "scenario.wind.seed", w.seed);
  if (r.has(n, "turbulence")) {
    const YAML::Node t = n["turbulence"];
    w.turbulence.enabled = r.flag(t, "enabled", "scenario.wind.turbulence.enabled", true);
    w.turbulence.sigma = r.vec3(t, "sigma", "scenario.wind.turbulence.sigma", w.turbulence.sigma);
    w.turbulence.length_scale = r.vec3(t, "length_scale", "scenario.wind.turbulence.length_scale", w.turbulence.length_scale);
    w.turbulence.airspeed = r.number(t, "airspeed", "scenario.wind.turbulence.airspeed", w.turbulence.airspeed);
  }
}

void readSensors(const YamlReader& r, const YAML::Node& n, kestrel::ChainConfig& c) {
  if (r.has(n, "imu")) {
    const YAML::Node i = n["imu"];
    kestrel::ImuNoiseParams& p = c.imu;
    p.enabled = r.flag(i, "enabled", "scenario.sensors.imu.enabled", true);
    p.gyro_noise_density = r.number(i, "gyro_noise_density", "scenario.sensors.imu.gyro_noise_density", p.gyro_noise_density);
    p.gyro_bias_random_walk =
        r.number(i, "gyro_bias_random_walk", "scenario.sensors.imu.gyro_bias_random_walk", p.gyro_bias_random_walk);
    p.gyro_bias_initial = r.vec3(i, "gyro_bias_initial", "scenario.sensors.imu.gyro_bias_initial", p.gyro_bias_initial);
    p.accel_noise_density =
        r.number(i, "accel_noise_density", "scenario.sensors.imu.accel_noise_density", p.accel_noise_density);
    p.accel_bias_random_walk =
        r.number(i, "accel_bias_random_walk", "scenario.sensors.imu.accel_bias_random_walk", p.accel_bias_random_walk);
    p.accel_bias_initial = r.vec3(i, "accel_bias_initial", "scenario.sensors.imu.accel_bias_initial", p.accel_bias_initial);
    p.seed = r.seed(i, "seed", "scenario.sensors.imu.seed", p.seed);
  }
  if (r.has(n, "mocap")) {
    const YAML::Node m = n["mocap"];
    c.mocap.position_noise_sigma =
        r.number(m, "position_noise_sigma", "scenario.sensors.mocap.position_noise_sigma", c.mocap.position_noise_sigma);
    c.mocap.attitude_noise_sigma =
        r.number(m, "attitude_noise_sigma_deg", "scenario.sensors.mocap.attitude_noise_sigma_deg", 0.0) * M_PI / 180.0;
    c.mocap.seed = r.seed(m, "seed", "scenario.sensors.mocap.seed", c.mocap.seed);
  }
  if (r.has(n, "rotor_feedback")) {
    const YAML::Node f = n["rotor_feedback"];
    kestrel::RotorFeedbackParams& p = c.rotor_feedback;
    p.enabled = r.flag(f, "enabled", "scenario.sensors.rotor_feedback.enabled", true);
    p.speed_noise_sigma = r.number(f, "speed_noise_sigma", "scenario.sensors.rotor_feedback.speed_noise_sigma", p.speed_noise_sigma);
    p.power_noise_sigma = r.number(f, "power_noise_sigma", "scenario.sensors.rotor_feedback.power_noise_sigma", p.power_noise_sigma);
    p.seed = r.seed(f, "seed", "scenario.sensors.rotor_feedback.seed", p.seed);
  }
}

}  // namespace

Scenario defaultScenario(const std::string& vehicle_file, const std::string& controllers_file,
                         const std::string& links_file, double dt) {
  Scenario s;
  s.path = "";
  s.name = "default";
  s.chain = loadChain(vehicle_file, controllers_file, links_file, dt);
  s.links = loadLinks(links_file, dt);
  return s;
}

Scenario loadScenario(const std::string& path) {
  YamlReader r(path);
  const YAML::Node& root = r.root();
  const YAML::Node sc = r.has(root, "scenario") ? root["scenario"] : YAML::Node(YAML::NodeType::Map);
  const double dt = r.number(sc, "dt", "scenario.dt", 0.001);
  kestrel::ParamCheck chk;
  chk.inRange("scenario.dt", dt, 1e-5, 0.02);
  r.check(chk);
  const std::string vehicle = resolve(path, r.has(sc, "vehicle") ? r.text(sc, "vehicle", "scenario.vehicle") : "vehicles/ardrone.yaml");
  const std::string controllers =
      resolve(path, r.has(sc, "controllers") ? r.text(sc, "controllers", "scenario.controllers") : "controllers/ardrone.yaml");
  const std::string links = resolve(path, r.has(sc, "links") ? r.text(sc, "links", "scenario.links") : "links.yaml");

  Scenario s = defaultScenario(vehicle, controllers, links, dt);
  s.path = path;
  s.name = stem(path);
  s.duration_s = r.number(sc, "duration_s", "scenario.duration_s", 0.0);
  s.max_duration_s = r.number(sc, "max_duration_s", "scenario.max_duration_s", 300.0);
  kestrel::SimulatorOptions& sim = s.chain.sim;
  sim.initial_position = r.vec3(sc, "initial_position", "scenario.initial_position", sim.initial_position);
  sim.initial_yaw = r.number(sc, "initial_yaw_deg", "scenario.initial_yaw_deg", 0.0) * M_PI / 180.0;
  sim.initial_roll = r.number(sc, "initial_roll_deg", "scenario.initial_roll_deg", 0.0) * M_PI / 180.0;
  sim.initial_pitch = r.number(sc, "initial_pitch_deg", "scenario.initial_pitch_deg", 0.0) * M_PI / 180.0;
  sim.constrained_rig = r.flag(sc, "constrained_rig", "scenario.constrained_rig", false);
  if (r.has(sc, "motor_type")) {
    // The vehicle file's own parameters for that motor model are used.
    const std::string type = r.text(sc, "motor_type", "scenario.motor_type");
    if (!kestrel::parseMotorType(type, s.chain.nominal.motor.type))
      throw ConfigError(path + ": field 'scenario.motor_type' must be ideal, first_order or electromechanical (got '" +
                        type + "')");
  }
  if (r.has(sc, "attitude_law")) {
    const std::string law = r.text(sc, "attitude_law", "scenario.attitude_law");
    if (!kestrel::parseAttitudeLaw(law, s.chain.attitude.law))
      throw ConfigError(path + ": field 'scenario.attitude_law' must be one of " + kestrel::attitudeLawNames() +
                        " (got '" + law + "')");
  }
  if (r.has(sc, "attitude_gains")) readAttitudeGains(r, sc["attitude_gains"], "scenario.attitude_gains", false, s.chain.attitude);
  if (r.has(sc, "allocation")) {
    const std::string a = r.text(sc, "allocation", "scenario.allocation");
    if (!kestrel::parseAllocationMode(a, s.chain.allocation))
      throw ConfigError(path + ": field 'scenario.allocation' must be priority or minimum_thrust (got '" + a + "')");
  }
  if (r.has(sc, "position_law")) {
    const std::string l = r.text(sc, "position_law", "scenario.position_law");
    if (!kestrel::parsePositionLaw(l, s.chain.position.law))
      throw ConfigError(path + ": field 'scenario.position_law' must be nonlinear or linear_hover (got '" + l + "')");
  }
  if (r.has(sc, "position")) {
    // The position envelope, disturbance compensation and integral a benchmark flies
    // with (the rest of the law comes from the controllers file).
    const YAML::Node p = sc["position"];
    kestrel::PdPositionParams& pos = s.chain.position;
    pos.max_tilt = r.number(p, "max_tilt_deg", "scenario.position.max_tilt_deg", pos.max_tilt * 180.0 / M_PI) * M_PI / 180.0;
    pos.max_horizontal_accel =
        r.number(p, "max_horizontal_accel", "scenario.position.max_horizontal_accel", pos.max_horizontal_accel);
    pos.disturbance_compensation =
        r.flag(p, "disturbance_compensation", "scenario.position.disturbance_compensation", pos.disturbance_compensation);
    kestrel::DisturbanceFilterParams& d = pos.disturbance;
    d.time_constant = r.number(p, "disturbance_time_constant", "scenario.position.disturbance_time_constant", d.time_constant);
    d.rate_time_constant = r.number(p, "disturbance_rate_time_constant", "scenario.position.disturbance_rate_time_constant",
                                    d.rate_time_constant);
    d.lead_s = r.number(p, "disturbance_lead_s", "scenario.position.disturbance_lead_s", d.lead_s);
    pos.integral_gain = r.vec3(p, "integral_gain", "scenario.position.integral_gain", pos.integral_gain);
    pos.validate(chk);
  }
  if (r.has(sc, "latency")) {
    // The link latencies a benchmark flies with (links file otherwise); the
    // predictor acts for the mean uplink delay, as with the links file.
    const YAML::Node l = sc["latency"];
    kestrel::ChainConfig& c = s.chain;
    c.mocap.delay_s = r.number(l, "mocap_delay_s", "scenario.latency.mocap_delay_s", c.mocap.delay_s);
    c.mocap.delay_jitter_s = r.number(l, "mocap_delay_jitter_s", "scenario.latency.mocap_delay_jitter_s", c.mocap.delay_jitter_s);
    c.uplink_delay_s = r.number(l, "uplink_delay_s", "scenario.latency.uplink_delay_s", c.uplink_delay_s);
    c.uplink_jitter_s = r.number(l, "uplink_delay_jitter_s", "scenario.latency.uplink_delay_jitter_s", c.uplink_jitter_s);
    c.telemetry_delay_s = r.number(l, "telemetry_delay_s", "scenario.latency.telemetry_delay_s", c.telemetry_delay_s);
    if (r.has(l, "jitter_seed")) {
      c.mocap.jitter_seed = r.seed(l, "jitter_seed", "scenario.latency.jitter_seed", c.mocap.jitter_seed);
      c.uplink_jitter_seed = c.mocap.jitter_seed + 1;
    }
    c.mocap.validate(chk, dt);
    chk.inRange("latency.uplink_delay_s", c.uplink_delay_s, 0.0, 1.0);
    chk.inRange("latency.uplink_delay_jitter_s", c.uplink_jitter_s, 0.0, 1.0);
    chk.inRange("latency.telemetry_delay_s", c.telemetry_delay_s, dt, 1.0);
    c.predictor.uplink_delay_s = c.meanUplinkDelay();
  }
  if (r.has(sc, "predictor")) {
    // Latency compensation on or off, and the onboard IMU as telemetry.
    const YAML::Node p = sc["predictor"];
    kestrel::PredictorParams& pr = s.chain.predictor;
    pr.compensate = r.flag(p, "compensate", "scenario.predictor.compensate", pr.compensate);
    pr.imu_telemetry = r.flag(p, "imu_telemetry", "scenario.predictor.imu_telemetry", pr.imu_telemetry);
    pr.validate(chk);
  }
  if (r.has(sc, "esc_mode")) {
    const std::string mode = r.text(sc, "esc_mode", "scenario.esc_mode");
    if (!kestrel::parseEscMode(mode, s.chain.esc_bank.mode))
      throw ConfigError(path + ": field 'scenario.esc_mode' must be open_loop, speed or thrust (got '" + mode + "')");
    if (s.chain.esc_bank.mode == kestrel::EscMode::kThrust && !s.chain.esc_thrust_model)
      throw ConfigError(path + ": field 'scenario.esc_mode' thrust needs 'esc.thrust_model' in " + controllers);
  }
  if (r.has(sc, "aerodynamics")) {
    // Switches effects on or off; coefficients come from the vehicle file.
    const YAML::Node a = sc["aerodynamics"];
    kestrel::AeroParams& aero = s.chain.nominal.aero;
    aero.rotor_drag.enabled = r.flag(a, "rotor_drag", "scenario.aerodynamics.rotor_drag", aero.rotor_drag.enabled);
    aero.body_drag.enabled = r.flag(a, "body_drag", "scenario.aerodynamics.body_drag", aero.body_drag.enabled);
    aero.ground_effect.enabled =
        r.flag(a, "ground_effect", "scenario.aerodynamics.ground_effect", aero.ground_effect.enabled);
    aero.axial_inflow.enabled = r.flag(a, "axial_inflow", "scenario.aerodynamics.axial_inflow", aero.axial_inflow.enabled);
  }
  if (r.has(sc, "truth")) readTruth(r, sc["truth"], s.truth);
  if (r.has(sc, "wind")) readWind(r, sc["wind"], s.chain.wind);
  if (r.has(sc, "sensors")) readSensors(r, sc["sensors"], s.chain);

  chk.nonNegative("scenario.duration_s", s.duration_s);
  chk.positive("scenario.max_duration_s", s.max_duration_s);
  sim.validate(chk);
  s.truth.validate(chk);
  s.chain.attitude.validate(chk);
  s.chain.wind.validate(chk);
  s.chain.imu.validate(chk, dt);
  s.chain.mocap.validate(chk, dt);
  s.chain.rotor_feedback.validate(chk);
  r.check(chk);
  s.chain.nominal.syncMotorLoad();
  const kestrel::ParamCheck nominal_check = s.chain.nominal.validate();
  if (!nominal_check.ok()) throw ConfigError(path + ": " + nominal_check.summary());
  s.chain.truth = kestrel::perturbTruth(s.chain.nominal, s.truth);
  const kestrel::ParamCheck truth_check = s.chain.truth.validate();
  if (!truth_check.ok()) throw ConfigError(path + ": perturbed truth vehicle is impossible: " + truth_check.summary());

  // The ESC as the user's static thrust test identifies it on this vehicle
  // (the truth, as built): k_F, k_M, command map, motor lag.
  if (r.has(sc, "esc_calibration")) {
    const std::string how = r.text(sc, "esc_calibration", "scenario.esc_calibration");
    if (how == "static_thrust_test") {
      if (s.chain.truth.motor.type != kestrel::MotorType::kElectromechanical)
        throw ConfigError(path + ": field 'scenario.esc_calibration' static_thrust_test needs motor_type "
                                 "electromechanical (the test reads the electrical power)");
      if (!s.chain.esc_thrust_model)
        throw ConfigError(path + ": field 'scenario.esc_calibration' needs 'esc.thrust_model' in " + controllers +
                          " (its motor constants convert the electrical power)");
      kestrel::RotorFeedbackParams readings = s.chain.rotor_feedback;
      const kestrel::StaticThrustResult id =
          kestrel::runStaticThrustTest(s.chain.truth, s.chain.esc_thrust.estimator.motor, readings, {});
      kestrel::applyStaticThrustResult(id, s.chain.esc, s.chain.esc_thrust);
      kestrel::ParamCheck esc_check;
      s.chain.esc.validate(esc_check);
      s.chain.esc_thrust.validate(esc_check);
      if (!esc_check.ok())
        throw ConfigError(path + ": the static thrust test gave an impossible ESC: " + esc_check.summary());
    } else if (how != "config") {
      throw ConfigError(path + ": field 'scenario.esc_calibration' must be config or static_thrust_test (got '" + how +
                        "')");
    }
  }
  if (s.chain.esc_bank.mode == kestrel::EscMode::kThrust &&
      s.chain.truth.motor.type != kestrel::MotorType::kElectromechanical)
    throw ConfigError(path + ": esc mode thrust needs motor_type electromechanical (its thrust estimate reads the "
                             "electrical power, which only that motor model has)");

  if (r.has(root, "mission")) s.mission = loadMission(path);
  if (s.duration_s <= 0.0 && !s.mission)
    throw ConfigError(path + ": field 'scenario.duration_s' must be > 0 when there is no mission");
  return s;
}

}  // namespace kestrel_config
