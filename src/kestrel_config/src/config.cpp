#include "kestrel_config/config.hpp"

#include <cmath>

#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"
#include "section.hpp"

namespace kestrel_config {
namespace {

using kestrel::between;
using kestrel::kDegrees;
using Chain = kestrel::ChainConfig;
using Controllers = kestrel::ControllerConfig;

void readMotor(const Section& m, kestrel::MotorParams& p) {
  m.read(kestrel::MotorParams::mapFields(), p, false, {"type", "electromechanical"});
  p.type = m.choice("type", kestrel::kMotorTypeNames, p.type);
  if (const auto e = m.optionalChild("electromechanical")) {
    kestrel::ElectromechanicalParams& em = p.electromechanical;
    em.speed_max = -1.0;  // default below: the no-load speed at full voltage
    e->read(kestrel::ElectromechanicalParams::fields(), em);
    if (em.speed_max < 0.0) em.speed_max = em.voltage_max / em.back_emf_constant;
    // Checked even while another type is selected, so that switching the type is one key.
    kestrel::ParamCheck c;
    em.validate(c, e->path());
    e->check(c);
  } else if (p.type == kestrel::MotorType::kElectromechanical) {
    throw ConfigError(m.file() + ": missing field 'motor.electromechanical' (needed by motor.type electromechanical)");
  }
}

// Each effect's block: `enabled` first; the rest is required when the effect is on.
template <class Block>
void readEffect(const Section& aero, const char* key, Block& b) {
  if (const auto s = aero.optionalChild(key)) {
    b.enabled = s->flag("enabled");
    s->read(Block::fields(), b, !b.enabled);
  }
}

void readAerodynamics(const Section& root, kestrel::AeroParams& a) {
  const auto aero = root.optionalChild("aerodynamics");
  if (!aero) return;  // every effect off
  aero->onlyKeys({"rotor_drag", "body_drag", "ground_effect", "axial_inflow"});
  readEffect(*aero, "rotor_drag", a.rotor_drag);
  readEffect(*aero, "body_drag", a.body_drag);
  readEffect(*aero, "ground_effect", a.ground_effect);
  readEffect(*aero, "axial_inflow", a.axial_inflow);
}

// A mission step's trajectory: helix | circle | figure_eight | minimum_snap | quintic.
const std::vector<std::string> kStepKeys = {"action", "type", "hold_s", "timeout_s", "wait"};

// A periodic trajectory from its parameter table (a circle: a helix that does not climb).
template <class Params, class Kind>
std::shared_ptr<const kestrel::Trajectory> periodic(const Section& s, const kestrel::FieldTable<Params>& table,
                                                    Params p = {}) {
  s.read(table, p, false, kStepKeys);
  kestrel::ParamCheck chk(s.path());
  p.validate(chk, "");
  s.check(chk);
  return std::make_shared<Kind>(p);
}

std::shared_ptr<const kestrel::Trajectory> readTrajectory(const Section& s) {
  using kestrel::HelixParams;
  const std::string type = s.text("type");
  if (type == "helix") return periodic<HelixParams, kestrel::HelixTrajectory>(s, HelixParams::fields());
  if (type == "circle") {
    HelixParams flat;
    flat.climb_rate = 0.0;
    const std::vector<std::string> keys = {"center", "radius", "angular_rate", "duration_s", "ramp_s", "start_angle_deg", "yaw_deg"};
    return periodic<HelixParams, kestrel::HelixTrajectory>(s, HelixParams::fields().subset(keys), flat);
  }
  if (type == "figure_eight")
    return periodic<kestrel::FigureEightParams, kestrel::FigureEightTrajectory>(s, kestrel::FigureEightParams::fields());
  kestrel::ParamCheck chk(s.path());
  const double yaw = kDegrees.toStored(s.number("yaw_deg", 0.0));
  if (type == "minimum_snap") {
    s.onlyKeys({"action", "type", "hold_s", "timeout_s", "wait", "yaw_deg", "waypoints", "segment_times"});
    std::vector<kestrel::Waypoint> points;
    std::vector<double> times;
    for (const Section& w : s.list("waypoints")) points.push_back({w.selfVec3(), yaw});
    for (const Section& t : s.list("segment_times")) times.push_back(t.selfNumber());
    kestrel::MinimumSnapTrajectory::validate(points, times, chk);
    s.check(chk);
    return std::make_shared<kestrel::MinimumSnapTrajectory>(points, times);
  }
  if (type == "quintic") {
    s.onlyKeys({"action", "type", "hold_s", "timeout_s", "wait", "yaw_deg", "from", "to", "duration_s"});
    kestrel::TrajectoryEnd a, b;
    a.position = s.vec3("from");
    b.position = s.vec3("to");
    a.yaw = b.yaw = yaw;
    const double T = s.number("duration_s");
    chk.inRange("duration_s", T, 0.05, 1e4);
    s.check(chk);
    return std::make_shared<kestrel::QuinticTrajectory>(a, b, T);
  }
  s.fail("type", "must be helix, circle, figure_eight, minimum_snap or quintic (got '" + type + "')");
}

}  // namespace

void readAttitudeGains(const Section& att, bool all, kestrel::AttitudeLawParams& a) {
  std::vector<std::string> known = {"quaternion_pd", "euler_pid", "backstepping", "sliding_mode", "geometric",
                                    "reduced_attitude", "indi", "setpoint_loss"};
  if (all) known.insert(known.begin(), "law");  // the controllers file's attitude block also says which flies
  att.onlyKeys(known);
  auto block = [&](const char* key, const auto& table, auto& params) {
    if (!all && !att.has(key)) return;
    att.child(key).read(table, params, !all);
  };
  block("quaternion_pd", kestrel::QuaternionPdParams::fields(), a.quaternion_pd);
  block("euler_pid", kestrel::EulerPidParams::fields(), a.euler_pid);
  block("backstepping", kestrel::BacksteppingParams::fields(), a.backstepping);
  block("sliding_mode", kestrel::SlidingModeParams::fields(), a.sliding_mode);
  block("geometric", kestrel::GeometricParams::fields(), a.geometric);
  block("reduced_attitude", kestrel::ReducedAttitudeParams::fields(), a.reduced_attitude);
  block("indi", kestrel::IndiParams::fields(), a.indi);
  if (att.has("setpoint_loss")) att.child("setpoint_loss").read(kestrel::SetpointLossParams::fields(), a.setpoint_loss, true);
}

const Link& LinksConfig::at(const std::string& name) const {
  auto it = links.find(name);
  if (it == links.end()) throw ConfigError("links: no link named '" + name + "'");
  return it->second;
}

std::string channelName(const std::string& vehicle, const Link& link) { return vehicle + "/" + link.channel; }

kestrel::VehicleParams loadVehicle(const std::string& path) {
  const Section y = Section::load(path);
  kestrel::VehicleParams v;
  y.read(kestrel::VehicleParams::fields(), v, false, {"name", "arm_length", "inertia", "rotors", "motor", "aerodynamics"});
  v.name = y.text("name");
  const Section in = y.child("inertia");
  in.onlyKeys({"xx", "yy", "zz"});
  v.inertia_diag = {in.number("xx"), in.number("yy"), in.number("zz")};
  for (const Section& r : y.list("rotors")) {
    kestrel::RotorGeometry g;
    g.position = r.vec3("position");
    const double spin = r.number("spin");
    if (spin != 1.0 && spin != -1.0) r.fail("spin", "must be +1 or -1");
    g.spin = spin > 0 ? 1 : -1;
    // arm_length, when the file states it, is what the rotor list must agree with.
    if (y.has("arm_length") && std::abs(g.position.head<2>().norm() - y.number("arm_length")) > 1e-3)
      r.fail("position", "is " + std::to_string(g.position.head<2>().norm()) + " m from the body z axis, not arm_length " +
                             std::to_string(y.number("arm_length")) + " m");
    v.rotors.push_back(g);
  }
  readMotor(y.child("motor"), v.motor);
  readAerodynamics(y, v.aero);
  v.syncMotorLoad();
  y.check(v.validate());
  return v;
}

LinksConfig loadLinks(const std::string& path) {
  const Section y = Section::load(path);
  LinksConfig c;
  const Section links = y.child("links");
  for (const std::string& name : links.keys()) {
    const Section l = links.child(name);
    l.onlyKeys({"channel", "url"});
    Link link{l.text("channel"), l.text("url"), {}};
    const std::string wrong = parseUdpmUrl(link.url, link.udpm);
    if (!wrong.empty()) l.fail("url", "is not an LCM udpm URL: " + wrong);
    c.links[name] = link;
  }
  return c;
}

void readLatency(const Section& lat, kestrel::ChainConfig& c, bool override_only) {
  lat.read(Chain::latencyFields(), c, override_only);
  c.uplink_jitter_seed = c.mocap.jitter_seed + 1;  // its own stream
  lat.checkWith([&](kestrel::ParamCheck& k) { c.validateLatency(k); });
}

void loadLatency(const std::string& path, kestrel::ChainConfig& c) {
  readLatency(Section::load(path).child("latency"), c, false);
}

kestrel::ControllerConfig loadControllers(const std::string& path, const kestrel::VehicleParams& vehicle, double dt) {
  const Section y = Section::load(path);
  kestrel::ControllerConfig c;
  c.derive(vehicle, dt);
  y.child("estimator").read(kestrel::ComplementaryFilterParams::fields(), c.estimator);
  const Section att = y.child("attitude");
  c.attitude.law = att.choice<kestrel::AttitudeLawType>("law", kestrel::kAttitudeLawNames);
  readAttitudeGains(att, true, c.attitude);
  y.child("position").read(Controllers::positionFields(), c);
  const Section esc = y.child("esc");
  esc.read(Controllers::escFields(), c, false, {"thrust_model"});
  if (const auto tm = esc.optionalChild("thrust_model")) {
    c.esc_thrust.estimator.rotor.thrust_coefficient = c.esc.thrust_coefficient;  // one identified k_F for every mode
    tm->read(kestrel::EscThrustParams::fields(), c.esc_thrust);
    c.esc_thrust_model = true;
  } else if (c.esc_bank.mode == kestrel::EscMode::kThrust) {
    throw ConfigError(path + ": missing field 'esc.thrust_model' (needed by esc.mode thrust)");
  }
  const Section predictor = y.child("predictor");
  predictor.read(kestrel::PredictorParams::fields(), c.predictor);
  // The gains are either written or derived from the noise model, never both.
  for (const char* gain : {"alpha", "beta", "gamma"}) {
    const bool written = predictor.has(gain);
    if (c.predictor.gains == kestrel::PredictorGains::kKalman && written)
      predictor.fail(gain, "is derived with gains: kalman (from measurement_sigma_m and disturbance_jerk_psd); "
                           "remove it, or set gains: manual");
    if (c.predictor.gains == kestrel::PredictorGains::kManual && !written && std::string(gain) != "gamma")
      predictor.fail(gain, "is required with gains: manual (or set gains: kalman)");
  }
  y.child("supervisor").read(kestrel::SupervisorParams::fields(), c.supervisor);
  y.checkWith([&](kestrel::ParamCheck& k) { c.validate(k, dt); });
  return c;
}

kestrel::MissionParams loadMission(const std::string& path) { return readMission(Section::load(path).child("mission")); }

kestrel::MissionParams readMission(const Section& mission) {
  kestrel::MissionParams m;
  mission.onlyKeys({"start_delay_s", "steps"});
  m.start_delay_s = mission.number("start_delay_s", m.start_delay_s);
  using Action = kestrel::MissionStep::Action;
  for (const Section& step : mission.list("steps")) {
    kestrel::MissionStep s;
    s.action = step.choice<Action>("action", kestrel::kMissionActionNames);
    if (s.action == Action::kTakeoff) s.height = step.number("height", 0.0);
    if (s.action == Action::kGoTo) {
      s.position = step.vec3("position");
      s.yaw = kDegrees.toStored(step.number("yaw_deg", 0.0));
    }
    if (s.action == Action::kTrajectory) s.trajectory = readTrajectory(step);
    s.hold_s = step.number("hold_s", s.action == Action::kLand ? 0.0 : 1.0);
    s.timeout_s = step.number("timeout_s", s.trajectory ? s.trajectory->duration() + 30.0 : 30.0);
    s.wait_for_arrival = step.flag("wait", s.wait_for_arrival);
    m.steps.push_back(s);
  }
  kestrel::ParamCheck chk;
  m.validate(chk);
  mission.check(chk);
  return m;
}

kestrel::ChainConfig loadChain(const std::string& vehicle_file, const std::string& controllers_file,
                               const std::string& links_file, double dt) {
  kestrel::ChainConfig c;
  c.truth = loadVehicle(vehicle_file);
  c.nominal = c.truth;
  c.sim.dt = dt;
  loadLatency(links_file, c);
  static_cast<kestrel::ControllerConfig&>(c) = loadControllers(controllers_file, c.nominal, dt);
  c.derive();
  return c;
}

}  // namespace kestrel_config
