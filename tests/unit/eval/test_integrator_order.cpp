// Order of accuracy of Simulator::step with the motors and the aerodynamics
// in the loop (integrator_convergence.hpp): the rotor speeds are integrated
// in the RK4 stages with the body and drag, inflow and ground effect follow
// the stages, so halving the step divides the error by about 2^4 = 16, as
// for the rigid body alone. (Holding the end-of-tick rotor speed and the
// start-of-tick drag through the step, as the simulator once did, gave a
// ratio of about 2: first order.)
#include <gtest/gtest.h>

#include <cstdio>

#include "kestrel/eval/integrator_convergence.hpp"
#include "kestrel_config/config.hpp"

namespace {

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::VehicleParams withMotorsAndDrag(const std::string& name, kestrel::MotorType motor) {
  kestrel::VehicleParams v = kestrel_config::loadVehicle(kConfigDir + "/vehicles/" + name + ".yaml");
  v.motor.type = motor;
  v.aero.rotor_drag.enabled = true;
  v.aero.body_drag.enabled = true;
  if (v.aero.body_drag.coefficient.isZero()) v.aero.body_drag.coefficient = Eigen::Vector3d(1e-3, 1e-3, 2e-3);
  return v;
}

void expectFourthOrder(const kestrel::VehicleParams& v, const std::string& what) {
  const kestrel::IntegratorConvergence c = kestrel::integratorConvergence(v);
  EXPECT_GT(c.travel_m, 0.05) << what << ": the open-loop manoeuvre should move the vehicle [m]";
  EXPECT_GT(c.turn_rad, 0.05) << what << ": and turn it [rad]";
  const std::vector<double> r = c.ratios();
  for (size_t i = 0; i < r.size(); ++i) {
    EXPECT_GT(r[i], 12.0) << what << ": error " << c.errors_m[i] << " m, then " << c.errors_m[i + 1]
                          << " m at half the step: expected the ratio of a fourth-order method, about 16";
    EXPECT_LT(r[i], 22.0) << what << ": ratio " << r[i] << ", expected about 16";
  }
  EXPECT_LT(c.against_16x_m, 1e-6) << what << ": 1 ms step against 1/16 ms over 2 s [m]";
  std::printf("%s: max position error %.3g / %.3g / %.3g m at 1 / 0.5 / 0.25 ms; 1 ms vs 1/16 ms %.3g m\n",
              what.c_str(), c.errors_m[0], c.errors_m[1], c.errors_m[2], c.against_16x_m);
}

TEST(IntegratorOrder, FirstOrderMotorsAndDragAreFourthOrderOnTheArDrone) {
  expectFourthOrder(withMotorsAndDrag("ardrone", kestrel::MotorType::kFirstOrder), "ardrone first_order");
}

TEST(IntegratorOrder, FirstOrderMotorsAndDragAreFourthOrderOnTheCrazyflie) {
  expectFourthOrder(withMotorsAndDrag("crazyflie2", kestrel::MotorType::kFirstOrder), "crazyflie2 first_order");
}

TEST(IntegratorOrder, ElectromechanicalMotorsAndDragAreFourthOrder) {
  expectFourthOrder(withMotorsAndDrag("ardrone", kestrel::MotorType::kElectromechanical), "ardrone electromechanical");
}

TEST(IntegratorOrder, AxialInflowLoadingTheMotorsIsFourthOrder) {
  kestrel::VehicleParams v = withMotorsAndDrag("ardrone", kestrel::MotorType::kElectromechanical);
  v.aero.axial_inflow.enabled = true;
  expectFourthOrder(v, "ardrone electromechanical, axial inflow");
}

}  // namespace
