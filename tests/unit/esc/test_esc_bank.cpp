// The ESC bank: open-loop mode through the identified static map, speed mode,
// and the watchdog that cuts to the failsafe at its timeout.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/esc/esc_bank.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel_config/config.hpp"

namespace {

using kestrel::EscBank;
using kestrel::EscBankParams;

kestrel::ControllerConfig ardroneControllers(kestrel::VehicleParams& v) {
  const std::string dir = KESTREL_CONFIG_DIR;
  v = kestrel_config::loadVehicle(dir + "/vehicles/ardrone.yaml");
  return kestrel_config::loadControllers(dir + "/controllers/ardrone.yaml", v, 1e-3);
}

kestrel::RotorThrustSetpoint setpoint(double thrust, bool armed = true) {
  kestrel::RotorThrustSetpoint sp;
  sp.armed = armed;
  sp.thrust = Eigen::VectorXd::Constant(4, thrust);
  return sp;
}

TEST(EscBank, ShippedConfigIsSpeedModeWith50msStopWatchdog) {
  kestrel::VehicleParams v;
  const kestrel::ControllerConfig c = ardroneControllers(v);
  EXPECT_EQ(c.esc_bank.mode, kestrel::EscMode::kSpeed);
  EXPECT_DOUBLE_EQ(c.esc_bank.watchdog_timeout_s, 0.05);
  EXPECT_EQ(c.esc_bank.failsafe, kestrel::EscFailsafe::kStop);
}

TEST(EscBank, OpenLoopUsesTheArDroneBacksteppingMapAndSettlesOnTheThrust) {
  // [ardrone_backstepping] eq. 24: n = 1.3812 sqrt(T / 5.7231e-6) - 173.895 (the inverse of
  // w = 0.724 n + 125.9 with T = b w^2). On a first-order motor with the same
  // map the rotor settles exactly on sqrt(T / k_F).
  kestrel::VehicleParams v;
  const kestrel::ControllerConfig c = ardroneControllers(v);
  EscBankParams p = c.esc_bank;
  p.mode = kestrel::EscMode::kOpenLoop;
  EscBank esc(c.esc, c.esc_thrust, p, 4, 1e-3);
  const double thrust = 0.82;
  const Eigen::VectorXd cmd = esc.update(setpoint(thrust), Eigen::VectorXd::Zero(4));
  EXPECT_NEAR(cmd[0], 1.3812 * std::sqrt(thrust / 5.7231e-6) - 173.895, 0.05) << "[ardrone_backstepping] eq. 24";
  const kestrel::MotorModel motor(v.motorWithLoad());
  double w = 0.0;
  for (int k = 0; k < 500; ++k) w = motor.advance(w, esc.update(setpoint(thrust), Eigen::VectorXd::Constant(4, w))[0], 1e-3).speed;
  EXPECT_NEAR(v.thrust_coefficient * w * w, thrust, 1e-6) << "steady thrust after 0.5 s (25 motor time constants)";
  EXPECT_EQ(esc.update(setpoint(thrust, false), Eigen::VectorXd::Zero(4))[0], 0.0) << "disarmed: stopped";
  EXPECT_EQ(esc.update(setpoint(0.0), Eigen::VectorXd::Zero(4))[0], c.esc.idle_command) << "armed, zero thrust: idle";
}

TEST(EscBank, WatchdogTripsAtTheTimeoutAndReleasesOnAFreshSetpoint) {
  kestrel::VehicleParams v;
  const kestrel::ControllerConfig c = ardroneControllers(v);
  for (const auto failsafe : {kestrel::EscFailsafe::kStop, kestrel::EscFailsafe::kIdle}) {
    EscBankParams p = c.esc_bank;
    p.failsafe = failsafe;
    EscBank esc(c.esc, c.esc_thrust, p, 4, 1e-3);
    const Eigen::VectorXd speeds = Eigen::VectorXd::Constant(4, 380.0);
    const double fresh = esc.update(setpoint(0.82), speeds, 0.0)[0];
    EXPECT_GT(fresh, 300.0);
    const double at_timeout = esc.update(setpoint(0.82), speeds, 0.050)[0];
    EXPECT_FALSE(esc.watchdogTripped()) << "a setpoint exactly 50 ms old is still accepted";
    EXPECT_GT(at_timeout, 300.0);
    const double late = esc.update(setpoint(0.82), speeds, 0.051)[0];
    EXPECT_TRUE(esc.watchdogTripped()) << "51 ms > 50 ms timeout";
    EXPECT_EQ(late, failsafe == kestrel::EscFailsafe::kStop ? 0.0 : c.esc.idle_command) << kestrel::toString(failsafe);
    const double back = esc.update(setpoint(0.82), speeds, 0.001)[0];
    EXPECT_FALSE(esc.watchdogTripped());
    EXPECT_NEAR(back, fresh, 1.0) << "released: the loop restarts from a clean integral";
  }
}

TEST(EscBank, BadModeOrTimeoutIsRefusedNamingTheField) {
  EscBankParams p;
  p.watchdog_timeout_s = 0.0;
  kestrel::ParamCheck check("esc");  // the section the caller reads it from
  p.validate(check);
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.summary().find("esc.watchdog_timeout_s"), std::string::npos) << check.summary();
  kestrel::EscMode m;
  EXPECT_FALSE(kestrel::parseEscMode("thrust_magic", m));
  EXPECT_TRUE(kestrel::parseEscMode("open_loop", m));
  EXPECT_EQ(m, kestrel::EscMode::kOpenLoop);
}

}  // namespace
