// kestrel_sim: the core library and the batch runner for Python (pybind11).
// Glue only: the flight is the batch runner's ScenarioRun (kestrel_batch
// flies the same object), the plant the core Simulator, the log rows
// kestrel_log's (the CSV's columns). Reference: docs/python.md.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "kestrel/sim/simulator.hpp"
#include "kestrel_config/config.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_log/tick_log.hpp"
#include "kestrel_runner/batch_run.hpp"
#include "kestrel_runner/scenario_run.hpp"
#include "log_buffer.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace kestrel_pybind {
namespace {

using Clock = std::chrono::steady_clock;

// The rows so far as a (rows x columns) float64 array that views the
// buffer's storage (no copy) and holds it alive.
py::array_t<double> view(const LogBuffer& b) {
  auto storage = new std::shared_ptr<std::vector<double>>(b.storage());
  py::capsule owner(storage, [](void* p) { delete static_cast<std::shared_ptr<std::vector<double>>*>(p); });
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(b.rows()), static_cast<py::ssize_t>(b.columns())};
  const std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(b.columns() * sizeof(double)),
                                         static_cast<py::ssize_t>(sizeof(double))};
  py::array_t<double> a(shape, strides, (*storage)->data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;  // read-only: it is the record
  return a;
}

py::dict stateDict(const kestrel::Simulator& sim) {
  const kestrel::RigidBodyState& s = sim.state();
  const Eigen::Vector4d q(s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z());
  return py::dict("tick"_a = sim.tick(), "t"_a = sim.time(), "position"_a = Eigen::Vector3d(s.position),
                  "velocity"_a = Eigen::Vector3d(s.velocity), "attitude"_a = q,
                  "angular_velocity"_a = Eigen::Vector3d(s.angular_velocity),
                  "rotor_speeds"_a = Eigen::VectorXd(sim.rotorSpeeds()));
}

// A number argument: finite, and within [lo, hi]; else ValueError naming it.
double finiteIn(const char* field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw py::value_error(std::string(field) + ": must be a finite number in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "] (got " + std::to_string(v) + ")");
  return v;
}

Eigen::VectorXd finiteVector(const char* field, const Eigen::VectorXd& v, Eigen::Index size) {
  if (v.size() != size)
    throw py::value_error(std::string(field) + ": expected " + std::to_string(size) + " values, got " +
                          std::to_string(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw py::value_error(std::string(field) + "[" + std::to_string(i) + "]: must be finite (got " +
                            std::to_string(v[i]) + ")");
  return v;
}

void acceptOrRaise(const kestrel::CommandResult& r) {
  if (!r.accepted) throw py::value_error("refused: " + r.message.str());
}

// The whole hierarchy, a tick at a time (kestrel_batch's ScenarioRun).
class Chain {
 public:
  Chain(const kestrel_config::Scenario& s, bool log)
      : run_(s), columns_(kestrel_log::tickColumns(run_.rotors(), true)) {
    if (log) log_.emplace(columns_.size());
  }

  // n ticks (also past the end of the scenario: the caller decides).
  void step(long n) {
    if (n < 0) throw py::value_error("n: must be >= 0 (got " + std::to_string(n) + ")");
    py::gil_scoped_release unlocked;
    const auto t0 = Clock::now();
    for (long i = 0; i < n; ++i) tick();
    wall_ += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  // Until the scenario ends (duration or mission), or `seconds` more of sim
  // time; returns the ticks flown.
  long run(std::optional<double> seconds) {
    const double dt = run_.scenario().chain.sim.dt;
    const int64_t start = run_.chain().sim().tick();
    int64_t until = run_.lastTick();
    if (seconds) until = start + std::llround(finiteIn("seconds", *seconds, 0.0, 1e7) / dt);
    py::gil_scoped_release unlocked;
    const auto t0 = Clock::now();
    while (run_.chain().sim().tick() < until && !(run_.done() && !seconds)) tick();
    wall_ += std::chrono::duration<double>(Clock::now() - t0).count();
    return static_cast<long>(run_.chain().sim().tick() - start);
  }

  bool done() const { return run_.done(); }
  py::dict state() const { return stateDict(run_.chain().sim()); }
  py::dict estimate() const {
    const kestrel::StateEstimate& e = run_.chain().estimate();
    return py::dict("valid"_a = e.valid, "stamp"_a = e.stamp, "position"_a = Eigen::Vector3d(e.position),
                    "velocity"_a = Eigen::Vector3d(e.velocity),
                    "external_acceleration"_a = Eigen::Vector3d(e.external_acceleration));
  }
  std::string flightState() const { return kestrel::toString(run_.chain().position().supervisor().state()); }
  py::object log() const {
    if (!log_) throw py::value_error("log: this chain was made with log=False");
    return view(*log_);
  }
  const std::vector<std::string>& columns() const { return columns_; }
  py::object metrics() const {
    kestrel_runner::BatchResult r = run_.result();
    r.wall_time = wall_;
    return py::module_::import("json").attr("loads")(kestrel_runner::metricsJsonText(run_.scenario().name, r));
  }

  // Position-level commands, through the flight supervisor (refusals raise).
  void takeoff(double height) { acceptOrRaise(supervisor().takeoff(finiteIn("height", height, 0.0, 1e3))); }
  void goTo(double x, double y, double z, double yaw) {
    acceptOrRaise(supervisor().goTo(Eigen::Vector3d(finiteIn("x", x, -1e6, 1e6), finiteIn("y", y, -1e6, 1e6),
                                                    finiteIn("z", z, -1e6, 1e6)),
                                    finiteIn("yaw", yaw, -1e3, 1e3)));
  }
  void hold() { acceptOrRaise(supervisor().hold()); }
  void land() { acceptOrRaise(supervisor().land()); }
  // Attitude-level injection (InProcessChain::overrideAttitudeSetpoint).
  void setAttitudeSetpoint(double thrust, const Eigen::VectorXd& attitude, const Eigen::VectorXd& body_rates,
                           bool armed) {
    const double max_thrust = 4.0 * run_.scenario().chain.nominal.mass * run_.scenario().chain.nominal.gravity;
    kestrel::AttitudeSetpoint sp;
    sp.armed = armed;
    sp.thrust = finiteIn("thrust", thrust, 0.0, max_thrust);
    const Eigen::VectorXd q = finiteVector("attitude", attitude, 4);
    if (std::abs(q.norm() - 1.0) > 1e-6)
      throw py::value_error("attitude: must be a unit quaternion (w, x, y, z) (norm " + std::to_string(q.norm()) + ")");
    sp.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    sp.angular_velocity = finiteVector("body_rates", body_rates, 3);
    run_.chain().overrideAttitudeSetpoint(sp);
  }
  void clearAttitudeSetpoint() { run_.chain().clearAttitudeOverride(); }
  double time() const { return run_.chain().sim().time(); }
  int64_t tickCount() const { return run_.chain().sim().tick(); }

 private:
  void tick() {
    if (log_) {
      run_.step(&record_);
      kestrel_log::flattenTick(record_, run_.rotors(), true, log_->append());
    } else {
      run_.step(nullptr);
    }
  }
  kestrel::FlightSupervisor& supervisor() { return run_.chain().position().supervisor(); }

  kestrel_runner::ScenarioRun run_;
  std::vector<std::string> columns_;
  std::optional<LogBuffer> log_;
  kestrel_log::TickRecord record_;
  double wall_{0.0};
};

// The simulator alone (RotorPy's cmd_motor_speeds level): motor commands in,
// the rigid body, motors, aerodynamics and sensors' truth out.
class Plant {
 public:
  Plant(const std::string& vehicle_file, double dt, bool ideal_motors, bool log, const Eigen::VectorXd& initial_position,
        double initial_yaw, double initial_rotor_speed)
      : vehicle_(loadVehicle(vehicle_file, ideal_motors)),
        sim_(vehicle_, options(dt, initial_position, initial_yaw, initial_rotor_speed)),
        columns_(kestrel_log::tickColumns(vehicle_.rotorCount(), false)) {
    if (log) log_.emplace(columns_.size());
  }

  // `ticks` ticks with these commands held.
  void step(const Eigen::VectorXd& motor_commands, long ticks) {
    const Eigen::VectorXd c =
        finiteVector("motor_commands", motor_commands, static_cast<Eigen::Index>(vehicle_.rotorCount()));
    if (ticks < 0) throw py::value_error("ticks: must be >= 0 (got " + std::to_string(ticks) + ")");
    py::gil_scoped_release unlocked;
    for (long i = 0; i < ticks; ++i) {
      if (log_)
        kestrel_log::flattenTick(kestrel_log::simulatorRecord(sim_, c, Eigen::Vector3d::Zero()), vehicle_.rotorCount(),
                                 false, log_->append());
      sim_.step(c);
    }
  }
  // The vehicle's own command map, inverted (what kestrel_batch --replay
  // turns its speeds into).
  Eigen::VectorXd commandForSpeed(const Eigen::VectorXd& speeds) const {
    const Eigen::VectorXd w = finiteVector("speeds", speeds, static_cast<Eigen::Index>(vehicle_.rotorCount()));
    Eigen::VectorXd c(w.size());
    for (Eigen::Index i = 0; i < w.size(); ++i) c[i] = vehicle_.motor.commandForSpeed(w[i]);
    return c;
  }
  py::dict state() const { return stateDict(sim_); }
  py::object log() const {
    if (!log_) throw py::value_error("log: this plant was made with log=False");
    return view(*log_);
  }
  const std::vector<std::string>& columns() const { return columns_; }
  double time() const { return sim_.time(); }
  int64_t tickCount() const { return sim_.tick(); }
  size_t rotors() const { return vehicle_.rotorCount(); }
  std::pair<double, double> commandRange() const { return {vehicle_.motor.command_min, vehicle_.motor.command_max}; }
  double mass() const { return vehicle_.mass; }
  double hoverSpeed() const { return vehicle_.hoverRotorSpeed(); }
  double maxSpeed() const { return vehicle_.motor.maxSpeed(); }

 private:
  static kestrel::VehicleParams loadVehicle(const std::string& file, bool ideal) {
    kestrel::VehicleParams v = kestrel_config::loadVehicle(file);
    if (ideal) v.motor.type = kestrel::MotorType::kIdeal;
    return v;
  }
  static kestrel::SimulatorOptions options(double dt, const Eigen::VectorXd& initial_position, double initial_yaw,
                                           double initial_rotor_speed) {
    kestrel::SimulatorOptions o;
    o.initial_rotor_speed = finiteIn("initial_rotor_speed", initial_rotor_speed, 0.0, 1e4);
    o.dt = finiteIn("dt", dt, 1e-5, 0.02);
    o.initial_position = finiteVector("initial_position", initial_position, 3);
    o.initial_yaw = finiteIn("initial_yaw", initial_yaw, -1e3, 1e3);
    return o;
  }

  kestrel::VehicleParams vehicle_;
  kestrel::Simulator sim_;
  std::vector<std::string> columns_;
  std::optional<LogBuffer> log_;
};

kestrel_config::Scenario scenarioFromDict(const py::dict& d, const std::string& path) {
  const std::string text = py::str(py::module_::import("yaml").attr("safe_dump")(d));
  return kestrel_config::loadScenarioText(text, path);
}

}  // namespace
}  // namespace kestrel_pybind

PYBIND11_MODULE(kestrel_sim, m) {
  using namespace kestrel_pybind;
  using kestrel_config::Scenario;
  m.doc() = "Kestrel's simulator and control hierarchy in process (docs/python.md)";
  m.attr("CONFIG_DIR") = KESTREL_CONFIG_DIR;
  // A bad scenario or vehicle file is the caller's input: ValueError, with the
  // loader's message (the file and the field and its limit).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const kestrel_config::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scenario>(m, "Scenario", "A scenario: vehicle, controllers, links, models, mission (config/scenarios/*.yaml)")
      .def_static("load", &kestrel_config::loadScenario, "path"_a, "Load a scenario file")
      .def_static("from_yaml", &kestrel_config::loadScenarioText, "text"_a,
                  "path"_a = std::string(KESTREL_CONFIG_DIR) + "/scenarios/text.yaml",
                  "A scenario from YAML text; relative file names resolve as for a file at `path`")
      .def_static("from_dict", &scenarioFromDict, "scenario"_a,
                  "path"_a = std::string(KESTREL_CONFIG_DIR) + "/scenarios/dict.yaml",
                  "A scenario from a dict of the file's shape ({'scenario': {...}, 'mission': {...}})")
      .def_readonly("name", &Scenario::name)
      .def_readonly("path", &Scenario::path)
      .def_readonly("duration_s", &Scenario::duration_s)
      .def_property_readonly("dt", [](const Scenario& s) { return s.chain.sim.dt; })
      .def_property_readonly("rotors", [](const Scenario& s) { return s.chain.truth.rotorCount(); })
      .def_property_readonly("mass", [](const Scenario& s) { return s.chain.nominal.mass; }, "the nominal mass [kg]")
      .def_property_readonly("gravity", [](const Scenario& s) { return s.chain.nominal.gravity; }, "[m/s^2]")
      .def_property_readonly("hover_speed", [](const Scenario& s) { return s.chain.truth.hoverRotorSpeed(); },
                             "rotor speed that carries the (true) weight [rad/s]");

  py::class_<Chain>(m, "Chain", "The whole hierarchy on one scenario, a tick at a time (as kestrel_batch flies it)")
      .def(py::init<const Scenario&, bool>(), "scenario"_a, "log"_a = false)
      .def("step", &Chain::step, "n"_a = 1, "Fly n ticks")
      .def("run", &Chain::run, "seconds"_a = py::none(),
           "Fly to the scenario's end, or `seconds` more of sim time; returns the ticks flown")
      .def_property_readonly("done", &Chain::done)
      .def_property_readonly("t", &Chain::time)
      .def_property_readonly("tick", &Chain::tickCount)
      .def_property_readonly("flight_state", &Chain::flightState)
      .def("state", &Chain::state, "The true state (numpy arrays)")
      .def("estimate", &Chain::estimate, "The predictor's state estimate")
      .def("log", &Chain::log, "Every tick's log row so far, (ticks x columns), a read-only view (no copy)")
      .def_property_readonly("columns", &Chain::columns)
      .def("metrics", &Chain::metrics, "The batch runner's metrics so far (kestrel_batch --metrics)")
      .def("takeoff", &Chain::takeoff, "height"_a)
      .def("goto", &Chain::goTo, "x"_a, "y"_a, "z"_a, "yaw"_a = 0.0)
      .def("hold", &Chain::hold)
      .def("land", &Chain::land)
      .def("set_attitude_setpoint", &Chain::setAttitudeSetpoint, "thrust"_a, "attitude"_a,
           "body_rates"_a = Eigen::VectorXd::Zero(3), "armed"_a = true,
           "Fly this collective thrust [N], attitude (w, x, y, z) and body rates instead of the position loop's")
      .def("clear_attitude_setpoint", &Chain::clearAttitudeSetpoint);

  py::class_<Plant>(m, "Plant", "The simulator alone: motor commands in, the state out")
      .def(py::init<const std::string&, double, bool, bool, const Eigen::VectorXd&, double, double>(), "vehicle"_a,
           "dt"_a = 0.001, "ideal_motors"_a = false, "log"_a = false, "initial_position"_a = Eigen::VectorXd::Zero(3),
           "initial_yaw"_a = 0.0, "initial_rotor_speed"_a = 0.0)
      .def("step", &Plant::step, "motor_commands"_a, "ticks"_a = 1, "Fly `ticks` ticks with these motor commands")
      .def("command_for_speed", &Plant::commandForSpeed, "speeds"_a)
      .def("state", &Plant::state)
      .def("log", &Plant::log)
      .def_property_readonly("columns", &Plant::columns)
      .def_property_readonly("t", &Plant::time)
      .def_property_readonly("tick", &Plant::tickCount)
      .def_property_readonly("rotors", &Plant::rotors)
      .def_property_readonly("command_range", &Plant::commandRange, "(command_min, command_max) of the motor map")
      .def_property_readonly("mass", &Plant::mass, "[kg]")
      .def_property_readonly("hover_speed", &Plant::hoverSpeed, "rotor speed that carries the weight [rad/s]")
      .def_property_readonly("max_speed", &Plant::maxSpeed, "the motor map's speed at command_max [rad/s]");
}
