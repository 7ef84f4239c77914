#include "kestrel_config/scenario.hpp"

#include "kestrel/calibration/static_thrust_test.hpp"
#include "section.hpp"

namespace kestrel_config {
namespace {

Scenario readScenario(const Section& root);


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

// A scenario section's own values: run length, the initial state, and the
// choices it may switch (laws, allocation, ESC mode, motor model); its
// blocks (position, latency, wind, ...) are read through their structs' tables.
kestrel::FieldTable<Scenario> scenarioFields() {
  using S = Scenario;
  using kestrel::Need;
  return kestrel::FieldTable<S>()
      .number("duration_s", &S::duration_s, kestrel::nonNegative(), Need::kOptional)
      .number("max_duration_s", &S::max_duration_s, kestrel::positive(), Need::kOptional)
      .nest("", std::function<kestrel::SimulatorOptions&(S&)>([](S& s) -> kestrel::SimulatorOptions& { return s.chain.sim; }),
            kestrel::SimulatorOptions::fields())
      .choice<kestrel::MotorType>("motor_type", [](S& s) -> kestrel::MotorType& { return s.chain.nominal.motor.type; },
                                  kestrel::kMotorTypeNames, Need::kOptional)
      .choice<kestrel::AttitudeLawType>("attitude_law", [](S& s) -> kestrel::AttitudeLawType& { return s.chain.attitude.law; },
                                        kestrel::kAttitudeLawNames, Need::kOptional)
      .choice<kestrel::AllocationMode>("allocation", [](S& s) -> kestrel::AllocationMode& { return s.chain.allocation; },
                                       kestrel::kAllocationModeNames, Need::kOptional)
      .choice<kestrel::PositionLawType>("position_law", [](S& s) -> kestrel::PositionLawType& { return s.chain.position.law; },
                                        kestrel::kPositionLawNames, Need::kOptional)
      .choice<kestrel::AttitudeSetpointMode>("setpoint_mode",
                                             [](S& s) -> kestrel::AttitudeSetpointMode& { return s.chain.setpoint_mode; },
                                             kestrel::kAttitudeSetpointModeNames, Need::kOptional)
      .choice<kestrel::EscMode>("esc_mode", [](S& s) -> kestrel::EscMode& { return s.chain.esc_bank.mode; },
                                kestrel::kEscModeNames, Need::kOptional);
}

}  // namespace

Scenario defaultScenario(const std::string& vehicle_file, const std::string& controllers_file,
                         const std::string& links_file, double dt) {
  Scenario s;
  s.name = "default";
  s.chain = loadChain(vehicle_file, controllers_file, links_file, dt);
  s.links = loadLinks(links_file);
  return s;
}

Scenario loadScenario(const std::string& path) { return readScenario(Section::load(path)); }

Scenario loadScenarioText(const std::string& yaml, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": must be a map with 'scenario' and 'mission'");
  return readScenario(Section(path, root, ""));
}

namespace {

Scenario readScenario(const Section& root) {
  const std::string& path = root.file();
  root.onlyKeys({"scenario", "mission"});
  const Section sc = root.has("scenario") ? root.child("scenario") : Section(path, YAML::Node(YAML::NodeType::Map), "scenario");
  const double dt = sc.number("dt", 0.001);
  kestrel::ParamCheck chk(sc.path());
  chk.inRange("dt", dt, 1e-5, 0.02);
  sc.check(chk);
  const std::string controllers = resolve(path, sc.text("controllers", "controllers/ardrone.yaml"));
  Scenario s = defaultScenario(resolve(path, sc.text("vehicle", "vehicles/ardrone.yaml")), controllers,
                               resolve(path, sc.text("links", "links.yaml")), dt);
  s.path = path;
  s.name = stem(path);
  kestrel::ChainConfig& c = s.chain;
  // A motor_type switch uses the vehicle file's own parameters for that model.
  sc.read(scenarioFields(), s, true,
          {"vehicle", "controllers", "links", "dt", "attitude_gains", "position", "supervisor", "latency", "predictor",
           "esc_calibration", "aerodynamics", "truth", "wind", "sensors"});
  if (const auto g = sc.optionalChild("attitude_gains")) readAttitudeGains(*g, false, c.attitude);
  // Overrides of what the controllers and links files gave: any field of the
  // struct's table, none required.
  if (const auto p = sc.optionalChild("position")) p->read(kestrel::PdPositionParams::fields(), c.position, true);
  if (const auto p = sc.optionalChild("supervisor")) p->read(kestrel::SupervisorParams::fields(), c.supervisor, true);
  if (const auto l = sc.optionalChild("latency")) readLatency(*l, c, true);
  if (const auto p = sc.optionalChild("predictor")) p->read(kestrel::PredictorParams::fields(), c.predictor, true);
  if (c.esc_bank.mode == kestrel::EscMode::kThrust && !c.esc_thrust_model)
    sc.fail("esc_mode", "thrust needs 'esc.thrust_model' in " + controllers);
  if (const auto a = sc.optionalChild("aerodynamics")) {
    // Switches effects on or off; coefficients come from the vehicle file.
    a->onlyKeys({"rotor_drag", "body_drag", "ground_effect", "axial_inflow"});
    kestrel::AeroParams& aero = c.nominal.aero;
    aero.rotor_drag.enabled = a->flag("rotor_drag", aero.rotor_drag.enabled);
    aero.body_drag.enabled = a->flag("body_drag", aero.body_drag.enabled);
    aero.ground_effect.enabled = a->flag("ground_effect", aero.ground_effect.enabled);
    aero.axial_inflow.enabled = a->flag("axial_inflow", aero.axial_inflow.enabled);
  }
  if (const auto t = sc.optionalChild("truth")) t->read(kestrel::TruthPerturbation::fields(), s.truth);
  if (const auto w = sc.optionalChild("wind")) {
    w->read(kestrel::WindParams::fields(), c.wind, false, {"turbulence"});
    if (const auto t = w->optionalChild("turbulence")) {
      c.wind.turbulence.enabled = true;
      t->read(kestrel::WindParams::turbulenceFields(), c.wind.turbulence);
    }
  }
  if (const auto n = sc.optionalChild("sensors")) {
    n->onlyKeys({"imu", "mocap", "rotor_feedback"});
    if (const auto i = n->optionalChild("imu")) {
      c.imu.enabled = true;
      i->read(kestrel::ImuNoiseParams::fields(), c.imu);
    }
    if (const auto m = n->optionalChild("mocap"))
      m->read(kestrel::MotionCaptureParams::fields().subset({"position_noise_sigma", "attitude_noise_sigma_deg", "seed"}),
              c.mocap);
    if (const auto f = n->optionalChild("rotor_feedback")) {
      c.rotor_feedback.enabled = true;
      f->read(kestrel::RotorFeedbackParams::fields(), c.rotor_feedback);
    }
  }

  scenarioFields().subset({"duration_s", "max_duration_s"}).check(s, chk);  // the rest: sim.validate
  c.sim.validate(chk);
  auto part = [&chk](const char* name, const auto& validate) {
    kestrel::ParamCheck p(name);
    validate(p);
    chk.merge(p);
  };
  part("truth", [&](kestrel::ParamCheck& p) { s.truth.validate(p); });
  part("position", [&](kestrel::ParamCheck& p) { c.position.validate(p); });
  part("supervisor", [&](kestrel::ParamCheck& p) { c.supervisor.validate(p); });
  part("predictor", [&](kestrel::ParamCheck& p) { c.predictor.validate(p); });
  part("attitude", [&](kestrel::ParamCheck& p) { c.attitude.validate(p); });
  part("wind", [&](kestrel::ParamCheck& p) { c.wind.validate(p); });
  part("sensors.imu", [&](kestrel::ParamCheck& p) { c.imu.validate(p, dt); });
  part("sensors.mocap", [&](kestrel::ParamCheck& p) { c.mocap.validate(p, dt); });
  part("sensors.rotor_feedback", [&](kestrel::ParamCheck& p) { c.rotor_feedback.validate(p); });
  sc.check(chk);
  c.nominal.syncMotorLoad();
  const kestrel::ParamCheck nominal_check = c.nominal.validate();
  if (!nominal_check.ok()) throw ConfigError(path + ": " + nominal_check.summary());
  c.truth = kestrel::perturbTruth(c.nominal, s.truth);
  const kestrel::ParamCheck truth_check = c.truth.validate();
  if (!truth_check.ok()) throw ConfigError(path + ": perturbed truth vehicle is impossible: " + truth_check.summary());

  const std::string calibration = sc.text("esc_calibration", "config");
  if (calibration == "static_thrust_test") {
    kestrel::ParamCheck cal(sc.path());
    kestrel::calibrateEscOnStand(c.truth, c.rotor_feedback, c.esc_thrust_model, c.esc, c.esc_thrust, cal);
    sc.check(cal);
  } else if (calibration != "config") {
    sc.fail("esc_calibration", "must be config or static_thrust_test (got '" + calibration + "')");
  }
  if (c.esc_bank.mode == kestrel::EscMode::kThrust && c.truth.motor.type != kestrel::MotorType::kElectromechanical)
    throw ConfigError(path + ": esc mode thrust needs motor_type electromechanical (its thrust estimate reads the "
                             "electrical power, which only that motor model has)");
  c.derive();

  if (root.has("mission")) s.mission = readMission(root.child("mission"));
  if (s.duration_s <= 0.0 && !s.mission) sc.fail("duration_s", "must be > 0 when there is no mission");
  return s;
}

}  // namespace

}  // namespace kestrel_config
