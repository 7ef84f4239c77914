#include "kestrel/eval/integrator_convergence.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/sim/simulator.hpp"

namespace kestrel {

namespace {

constexpr double kInputGrid = 1e-3;  // the commands change every 1 ms [s]
constexpr int kInputs = 2000;        // 2 s

// Per-rotor commands of input slot j.
Eigen::VectorXd commandsAt(const VehicleParams& v, int j) {
  const MotorParams m = v.motorWithLoad();
  const double hover = m.commandForSpeed(v.hoverRotorSpeed());
  const double span = 0.04 * (m.command_max - m.command_min);
  const double t = j * kInputGrid;
  const double collective = 0.5 * std::sin(2.0 * M_PI * 1.3 * t);
  const double roll = 0.3 * std::sin(2.0 * M_PI * 2.1 * t), pitch = 0.3 * std::sin(2.0 * M_PI * 1.7 * t + 0.4);
  const double yaw = 0.6 * std::sin(2.0 * M_PI * 0.9 * t);
  Eigen::VectorXd c(static_cast<Eigen::Index>(v.rotors.size()));
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const Eigen::Vector3d r = v.rotors[i].position.normalized();
    c[static_cast<Eigen::Index>(i)] = hover + span * (collective + roll * r.y() - pitch * r.x() + yaw * v.rotors[i].spin);
  }
  return c;
}

struct Flight {
  std::vector<Eigen::Vector3d> position;  // at the end of every input slot
  std::vector<Eigen::Quaterniond> attitude;
};

Flight fly(const VehicleParams& v, int substeps) {
  SimulatorOptions o;
  o.dt = kInputGrid / substeps;
  o.initial_position = Eigen::Vector3d(0.0, 0.0, 50.0);
  Simulator sim(v, o);
  const Eigen::Vector3d wind(2.0, 1.0, 0.5);
  Flight f;
  f.position.reserve(kInputs);
  f.attitude.reserve(kInputs);
  for (int j = 0; j < kInputs; ++j) {
    const Eigen::VectorXd c = commandsAt(v, j);
    for (int k = 0; k < substeps; ++k) sim.step(c, wind);
    f.position.push_back(sim.state().position);
    f.attitude.push_back(sim.state().attitude);
  }
  return f;
}

double maxPositionError(const Flight& a, const Flight& ref) {
  double e = 0.0;
  for (size_t j = 0; j < a.position.size(); ++j) e = std::max(e, (a.position[j] - ref.position[j]).norm());
  return e;
}

}  // namespace

std::vector<double> IntegratorConvergence::ratios() const {
  std::vector<double> r;
  for (size_t i = 0; i + 1 < errors_m.size(); ++i) r.push_back(errors_m[i] / errors_m[i + 1]);
  return r;
}

IntegratorConvergence integratorConvergence(const VehicleParams& vehicle) {
  IntegratorConvergence c;
  const Flight ref = fly(vehicle, 32);
  c.travel_m = (ref.position.back() - ref.position.front()).norm();
  c.turn_rad = ref.attitude.back().angularDistance(ref.attitude.front());
  const Flight at_1ms = fly(vehicle, 1);
  c.errors_m.push_back(maxPositionError(at_1ms, ref));
  for (int substeps : {2, 4}) c.errors_m.push_back(maxPositionError(fly(vehicle, substeps), ref));
  c.against_16x_m = maxPositionError(at_1ms, fly(vehicle, 16));
  return c;
}

}  // namespace kestrel
