// The three ESC modes on a simulated thrust stand with the AR.Drone's
// electromechanical motor and the blade-element/momentum rotor: the static
// thrust test that identifies the ESC, thrust steps in every mode, the
// updraft that speed control cannot see and thrust control can, anti-windup
// after saturation, and the thrust-mode configuration checks.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/eval/esc_stand_test.hpp"
#include "kestrel/calibration/static_thrust_test.hpp"
#include "kestrel_config/config.hpp"
#include "vehicle_yaml_fixture.hpp"

namespace {

using kestrel::EscMode;
using vehicle_yaml::readFile;
using vehicle_yaml::TempYaml;

struct Rig {
  kestrel::VehicleParams truth;       // the stand: electromechanical motor, axial inflow on
  kestrel::ControllerConfig c;  // shipped ESC configuration
  kestrel::RotorFeedbackParams feedback;
};

Rig ardroneRig() {
  const std::string dir = KESTREL_CONFIG_DIR;
  Rig r;
  r.truth = kestrel_config::loadVehicle(dir + "/vehicles/ardrone.yaml");
  r.c = kestrel_config::loadControllers(dir + "/controllers/ardrone.yaml", r.truth, 1e-3);
  r.truth.motor.type = kestrel::MotorType::kElectromechanical;
  r.truth.aero.axial_inflow.enabled = true;
  r.truth.syncMotorLoad();
  r.feedback.enabled = true;  // 2 rad/s and 0.1 W of noise per reading
  return r;
}

// The ESC after the user's static thrust test on this stand.
Rig identifiedRig() {
  Rig r = ardroneRig();
  const kestrel::StaticThrustResult id =
      kestrel::runStaticThrustTest(r.truth, r.c.esc_thrust.estimator.motor, r.feedback, {});
  kestrel::applyStaticThrustResult(id, r.c.esc, r.c.esc_thrust);
  return r;
}

struct StepFigures {
  double rise_time{-1.0};
  double overshoot{0.0};
  double steady_error{0.0};  // |mean thrust over the last 0.5 s / setpoint - 1|
};

// 2 s at `from`, then 2 s at `to`, at axial velocity v_c.
StepFigures thrustStep(const Rig& r, EscMode mode, double from, double to, double v_c,
                       const kestrel::VehicleParams* truth = nullptr) {
  kestrel::EscStandTest s(truth ? *truth : r.truth, r.c.esc, r.c.esc_thrust, mode, r.feedback, 1e-3);
  s.setAxialVelocity(v_c);
  s.run(from, 2.0);
  const double t0 = s.time();
  const double start = s.stand().thrust();
  s.run(to, 2.0);
  const kestrel::EscStandTrace& tr = s.trace();
  const kestrel::ScalarStepResponse st = kestrel::analyseScalarStep(tr.t, tr.thrust, t0, start, to);
  StepFigures f;
  f.rise_time = st.rise_time;
  f.overshoot = st.overshoot;
  f.steady_error = std::abs(kestrel::meanOver(tr.t, tr.thrust, t0 + 1.5, t0 + 2.0) / to - 1.0);
  return f;
}

TEST(StaticThrustTest, IdentifiesTheRotorFromNoisyReadings) {
  const Rig r = ardroneRig();
  const kestrel::StaticThrustResult id =
      kestrel::runStaticThrustTest(r.truth, r.c.esc_thrust.estimator.motor, r.feedback, {});
  EXPECT_EQ(id.points, 8);
  EXPECT_NEAR(id.thrust_coefficient / r.truth.thrust_coefficient, 1.0, 0.002) << "k_F " << id.thrust_coefficient;
  EXPECT_NEAR(id.torque_coefficient / r.truth.torque_coefficient, 1.0, 0.002) << "k_M " << id.torque_coefficient;
  EXPECT_LT(id.thrust_fit_rms, 0.005);
  // The electromechanical static map is not a straight line; the fit over
  // 150..500 has a slope near the hover slope (0.86 rad/s per unit).
  EXPECT_NEAR(id.speed_per_command, 0.88, 0.03);
  // Mechanical time constant J_r / (k_e^2 / R + 2 k_M w + b) = 45 ms at hover.
  EXPECT_NEAR(id.motor_time_constant, 0.045, 0.005);
}

TEST(EscModes, EachModeTracksAThrustStep) {
  // Open loop on the motor its map was identified for ([ardrone_backstepping]'s map is the
  // first-order motor's static map): exact in steady state.
  {
    Rig r = ardroneRig();
    kestrel::VehicleParams first_order = r.truth;
    first_order.motor.type = kestrel::MotorType::kFirstOrder;
    first_order.aero.axial_inflow.enabled = false;
    const StepFigures f = thrustStep(r, EscMode::kOpenLoop, 0.6, 0.9, 0.0, &first_order);
    EXPECT_LT(f.steady_error, 0.005) << "open loop, first-order motor";
    EXPECT_GT(f.rise_time, 0.0);
  }
  // Speed and thrust control on the electromechanical motor, identified ESC:
  // under 50 ms ([multicopter_tutorial]: "a rise time of 50ms"), no real overshoot (what
  // there is comes from the 2 rad/s speed noise), no steady error.
  const Rig r = identifiedRig();
  for (const EscMode mode : {EscMode::kSpeed, EscMode::kThrust}) {
    const StepFigures f = thrustStep(r, mode, 0.6, 0.9, 0.0);
    EXPECT_GT(f.rise_time, 0.02) << kestrel::toString(mode);
    EXPECT_LT(f.rise_time, 0.050) << kestrel::toString(mode) << ": 10-90 % rise of the thrust";
    EXPECT_LT(f.overshoot, 0.10) << kestrel::toString(mode) << ": fraction of the 0.3 N step";
    EXPECT_LT(f.steady_error, 0.005) << kestrel::toString(mode);
  }
}

TEST(EscModes, ThrustControlHoldsTheThrustInAnUpdraftWhereSpeedControlCannot) {
  // [multicopter_tutorial]: RPM control shows the aerodynamic model error (~20 %), thrust
  // control keeps it under 2 %.
  const Rig r = identifiedRig();
  for (const double updraft : {2.0, 4.0}) {
    const StepFigures speed = thrustStep(r, EscMode::kSpeed, 0.6, 0.9, -updraft);
    const StepFigures thrust = thrustStep(r, EscMode::kThrust, 0.6, 0.9, -updraft);
    EXPECT_GT(speed.steady_error, 0.15) << updraft << " m/s: speed control holds the speed, not the thrust";
    EXPECT_LT(thrust.steady_error, 0.02) << updraft << " m/s updraft, thrust control";
    EXPECT_LT(thrust.rise_time, 0.050) << updraft << " m/s";
  }
}

TEST(EscModes, ThrustEstimatorFindsTheUpdraft) {
  const Rig r = identifiedRig();
  kestrel::EscStandTest s(r.truth, r.c.esc, r.c.esc_thrust, EscMode::kThrust, r.feedback, 1e-3);
  s.setAxialVelocity(-3.0);
  s.run(0.82, 3.0);
  const kestrel::EscStandTrace& tr = s.trace();
  EXPECT_NEAR(kestrel::meanOver(tr.t, tr.axial_velocity_estimate, 2.5, 3.0), -3.0, 0.15) << "m/s";
  EXPECT_NEAR(kestrel::meanOver(tr.t, tr.thrust_estimate, 2.5, 3.0), kestrel::meanOver(tr.t, tr.thrust, 2.5, 3.0), 0.01)
      << "estimate vs load cell [N]";
}

TEST(EscModes, ThrustModeAntiWindupRecoversWithoutOvershoot) {
  const Rig r = identifiedRig();
  kestrel::EscStandTest s(r.truth, r.c.esc, r.c.esc_thrust, EscMode::kThrust, r.feedback, 1e-3);
  s.run(0.9, 1.0);
  // 3 N needs 700+ rad/s: the motor tops out near 488 rad/s (1.36 N).
  s.run(3.0, 1.0);
  EXPECT_GT(s.stand().thrust(), 1.3) << "at full speed";
  const double t0 = s.time();
  const double start = s.stand().thrust();
  s.run(0.9, 1.0);
  const kestrel::EscStandTrace& tr = s.trace();
  double worst_dip = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k)
    if (tr.t[k] > t0) worst_dip = std::max(worst_dip, 0.9 - tr.thrust[k]);
  EXPECT_LT(worst_dip / 0.9, 0.05) << "undershoot below 0.9 N after 1 s at the limit, fraction of the setpoint";
  const kestrel::ScalarStepResponse st = kestrel::analyseScalarStep(tr.t, tr.thrust, t0, start, 0.9);
  // The motor's lag is 47 ms at hover (what the static test identified and
  // the feed-forward inverts) but 42 ms at full speed, so the step down from
  // full speed undershoots a little: bounded against the step as well.
  EXPECT_LT(st.overshoot, 0.10) << "fraction of the 0.46 N step down";
  EXPECT_NEAR(kestrel::meanOver(tr.t, tr.thrust, t0 + 0.5, t0 + 1.0), 0.9, 0.005) << "N, wound-up integral would hold it high";
}

TEST(EscModes, ThrustModeIsStoppedDisarmedAndIdlesAtZeroThrust) {
  const Rig r = identifiedRig();
  kestrel::EscThrustLoop loop(r.c.esc, r.c.esc_thrust);
  EXPECT_EQ(loop.update(0.9, 300.0, 10.0, false, 1e-3).command, 0.0) << "disarmed";
  const kestrel::EscOutput nan = loop.update(std::nan(""), std::nan(""), std::nan(""), true, 1e-3);
  EXPECT_TRUE(std::isfinite(nan.command)) << "non-finite inputs never reach the motor";
  EXPECT_GE(nan.command, r.c.esc.idle_command);
  // Armed at zero thrust the speed loop holds the ESC's idle speed, the map's
  // speed at idle_command.
  kestrel::EscStandTest s(r.truth, r.c.esc, r.c.esc_thrust, EscMode::kThrust, r.feedback, 1e-3);
  s.run(0.0, 1.0);
  const double idle_speed = r.c.esc.command_map.linearSteadySpeed(r.c.esc.idle_command);
  const kestrel::EscStandTrace& tr = s.trace();
  EXPECT_NEAR(kestrel::meanOver(tr.t, tr.speed, 0.5, 1.0), idle_speed, 0.05 * idle_speed) << "rad/s";
  EXPECT_LT(kestrel::meanOver(tr.t, tr.thrust, 0.5, 1.0), 0.05) << "N";
}

TEST(EscModes, ShippedThrustModelLoadsAndBadValuesAreRefused) {
  const std::string dir = KESTREL_CONFIG_DIR;
  const Rig r = ardroneRig();
  EXPECT_TRUE(r.c.esc_thrust_model);
  EXPECT_DOUBLE_EQ(r.c.esc_thrust.estimator.rotor.thrust_coefficient, r.c.esc.thrust_coefficient);
  EXPECT_DOUBLE_EQ(r.c.esc_thrust.estimator.rotor.blade_lift_constant, 6.98e-4);
  const std::string text = readFile(dir + "/controllers/ardrone.yaml");
  const auto error = vehicle_yaml::controllersRefusal;
  std::string e = error("    resistance: 1.0955949304", "    resistance: -1");
  EXPECT_NE(e.find("esc.thrust_model.resistance"), std::string::npos) << e;
  e = error("    induced_power_factor: 1.15", "    induced_power_factor: 0.2");
  EXPECT_NE(e.find("esc.thrust_model.induced_power_factor"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 3]"), std::string::npos) << "names the limit: " << e;
  e = error("  mode: speed", "  mode: torque");
  EXPECT_NE(e.find("esc.mode"), std::string::npos) << e;
  EXPECT_NE(e.find("thrust"), std::string::npos) << "lists the modes: " << e;
  // Thrust mode without the block.
  std::string t = text;
  t.replace(t.find("  mode: speed"), 13, "  mode: thrust");
  t.erase(t.find("  thrust_model:"), t.find("predictor:") - t.find("  thrust_model:"));
  TempYaml y("esc_no_model", t);
  kestrel::VehicleParams v = kestrel_config::loadVehicle(dir + "/vehicles/ardrone.yaml");
  try {
    kestrel_config::loadControllers(y.path, v, 1e-3);
    ADD_FAILURE() << "thrust mode without esc.thrust_model was accepted";
  } catch (const kestrel_config::ConfigError& ex) {
    EXPECT_NE(std::string(ex.what()).find("esc.thrust_model"), std::string::npos) << ex.what();
  }
}

}  // namespace
