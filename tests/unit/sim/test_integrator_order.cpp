// Order of accuracy of Simulator::step with the motors and the aerodynamics
// in the loop: the rotor speeds are integrated in the RK4 stages with the
// body and drag, inflow and ground effect follow the stages, so halving the
// step divides the error by about 2^4 = 16, as for the rigid body alone.
//
// The manoeuvre: 2 s of open-loop commands around the hover command (a
// collective swell, roll, pitch and yaw doublets through the mixer's signs),
// piecewise constant on the 1 ms grid so that every step size integrates
// exactly the same input; in a (2, 1, 0.5) m/s wind, high above the ground.
// The reference is the same flight at a 1/32 ms step.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kestrel/sim/simulator.hpp"
#include "kestrel_config/config.hpp"

namespace {

using kestrel::Simulator;
using kestrel::SimulatorOptions;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

constexpr double kInputGrid = 1e-3;  // the commands change every 1 ms [s]
constexpr int kInputs = 2000;        // 2 s

kestrel::VehicleParams withMotorsAndDrag(const std::string& name, kestrel::MotorType motor) {
  kestrel::VehicleParams v = kestrel_config::loadVehicle(kConfigDir + "/vehicles/" + name + ".yaml");
  v.motor.type = motor;
  v.aero.rotor_drag.enabled = true;
  if (v.aero.rotor_drag.coefficient == 0.0) v.aero.rotor_drag.coefficient = 1.025e-6;  // crazyflie figure (issue 16)
  v.aero.body_drag.enabled = true;
  if (v.aero.body_drag.coefficient.isZero()) v.aero.body_drag.coefficient = Eigen::Vector3d(1e-3, 1e-3, 2e-3);
  return v;
}

// Per-rotor commands of input slot j: hover plus collective, roll, pitch and
// yaw variations mixed by each rotor's position and spin.
Eigen::VectorXd commandsAt(const kestrel::VehicleParams& v, int j) {
  const kestrel::MotorParams m = v.motorWithLoad();
  const double hover = m.commandForSpeed(v.hoverRotorSpeed());
  const double span = 0.04 * (m.command_max - m.command_min);
  const double t = j * kInputGrid;
  const double collective = 0.5 * std::sin(2.0 * M_PI * 1.3 * t);
  const double roll = 0.3 * std::sin(2.0 * M_PI * 2.1 * t), pitch = 0.3 * std::sin(2.0 * M_PI * 1.7 * t + 0.4);
  const double yaw = 0.6 * std::sin(2.0 * M_PI * 0.9 * t);
  Eigen::VectorXd c(static_cast<Eigen::Index>(v.rotors.size()));
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const Eigen::Vector3d r = v.rotors[i].position.normalized();
    c[static_cast<Eigen::Index>(i)] =
        hover + span * (collective + roll * r.y() - pitch * r.x() + yaw * v.rotors[i].spin);
  }
  return c;
}

// Position and rotor speeds at the end of every input slot for a step of
// kInputGrid / substeps.
struct Flight {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> attitude;
  Eigen::VectorXd final_speeds;
};

Flight fly(const kestrel::VehicleParams& v, int substeps) {
  SimulatorOptions o;
  o.dt = kInputGrid / substeps;
  o.initial_position = Eigen::Vector3d(0.0, 0.0, 50.0);
  Simulator sim(v, o);
  const Eigen::Vector3d wind(2.0, 1.0, 0.5);
  Flight f;
  for (int j = 0; j < kInputs; ++j) {
    const Eigen::VectorXd c = commandsAt(v, j);
    for (int k = 0; k < substeps; ++k) sim.step(c, wind);
    f.position.push_back(sim.state().position);
    f.attitude.push_back(sim.state().attitude);
  }
  f.final_speeds = sim.rotorSpeeds();
  return f;
}

double maxPositionError(const Flight& a, const Flight& ref) {
  double e = 0.0;
  for (size_t j = 0; j < a.position.size(); ++j) e = std::max(e, (a.position[j] - ref.position[j]).norm());
  return e;
}

void expectFourthOrder(const std::string& vehicle, kestrel::MotorType motor) {
  const kestrel::VehicleParams v = withMotorsAndDrag(vehicle, motor);
  const Flight ref = fly(v, 32);
  // The manoeuvre is a real one: the vehicle moves and turns.
  const Eigen::Vector3d travel = ref.position.back() - ref.position.front();
  EXPECT_GT(travel.norm(), 0.05) << vehicle << ": the open-loop manoeuvre should move the vehicle [m]";
  EXPECT_GT(ref.attitude.back().angularDistance(ref.attitude.front()), 0.05) << vehicle << ": and turn it [rad]";
  std::vector<double> errors;
  for (int substeps : {1, 2, 4}) errors.push_back(maxPositionError(fly(v, substeps), ref));
  for (size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    EXPECT_GT(ratio, 12.0) << vehicle << " (" << kestrel::motorTypeName(motor) << "): error "
                           << errors[i] << " m at dt = " << 1e3 * kInputGrid / (1 << i) << " ms, " << errors[i + 1]
                           << " m at half that step; expected the ratio of a fourth-order method, about 16";
    EXPECT_LT(ratio, 22.0) << vehicle << ": ratio " << ratio << ", expected about 16";
  }
  // The acceptance figure: 1 ms against a 16x finer step (1/16 ms).
  const double against_16x = maxPositionError(fly(v, 1), fly(v, 16));
  EXPECT_LT(against_16x, 1e-6) << vehicle << " (" << kestrel::motorTypeName(motor)
                               << "): 1 ms step against 1/16 ms over 2 s [m]";
  std::printf("%s %s: max position error %.3g / %.3g / %.3g m at 1 / 0.5 / 0.25 ms; 1 ms vs 1/16 ms %.3g m\n",
              vehicle.c_str(), kestrel::motorTypeName(motor), errors[0], errors[1], errors[2], against_16x);
}

TEST(IntegratorOrder, FirstOrderMotorsAndDragAreFourthOrderOnTheArDrone) {
  expectFourthOrder("ardrone", kestrel::MotorType::kFirstOrder);
}

TEST(IntegratorOrder, FirstOrderMotorsAndDragAreFourthOrderOnTheCrazyflie) {
  expectFourthOrder("crazyflie2", kestrel::MotorType::kFirstOrder);
}

TEST(IntegratorOrder, ElectromechanicalMotorsAndDragAreFourthOrder) {
  expectFourthOrder("ardrone", kestrel::MotorType::kElectromechanical);
}

TEST(IntegratorOrder, AxialInflowLoadingTheMotorsIsFourthOrder) {
  kestrel::VehicleParams v = withMotorsAndDrag("ardrone", kestrel::MotorType::kElectromechanical);
  v.aero.axial_inflow.enabled = true;
  const Flight ref = fly(v, 32);
  const double e1 = maxPositionError(fly(v, 1), ref), e2 = maxPositionError(fly(v, 2), ref);
  EXPECT_GT(e1 / e2, 12.0) << "error " << e1 << " m at 1 ms, " << e2 << " m at 0.5 ms: expected a ratio of about 16";
  EXPECT_LT(e1, 1e-6) << "1 ms against 1/32 ms [m]";
}

}  // namespace
