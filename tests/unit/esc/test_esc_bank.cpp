// The ESC bank: open-loop mode through the identified static map, speed mode,
// and the watchdog that cuts to the failsafe at its timeout.
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(EscBank, ShippedConfigIsSpeedModeWith50msDescendWatchdog) {
  kestrel::VehicleParams v;
  const kestrel::ControllerConfig c = ardroneControllers(v);
  EXPECT_EQ(c.esc_bank.mode, kestrel::EscMode::kSpeed);
  EXPECT_DOUBLE_EQ(c.esc_bank.watchdog_timeout_s, 0.05);
  EXPECT_EQ(c.esc_bank.failsafe, kestrel::EscFailsafe::kDescend);
  EXPECT_DOUBLE_EQ(c.esc_bank.descent_thrust_ratio, 0.97);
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

// Failsafe descend: the last fresh setpoint flown on, its thrust ramped to
// descent_thrust_ratio over descent_ramp_s, the motors stopped descent_s
// after the trip; a fresh setpoint during the descent takes over with no
// jump (the loops kept their state).
TEST(EscBank, DescendFliesTheLastSetpointDownToItsRatioThenStopsAndReturnsWithoutAJump) {
  kestrel::VehicleParams v;
  const kestrel::ControllerConfig c = ardroneControllers(v);
  EscBankParams p = c.esc_bank;
  p.mode = kestrel::EscMode::kOpenLoop;  // thrust -> command through the static map: the share shows directly
  p.failsafe = kestrel::EscFailsafe::kDescend;
  p.watchdog_timeout_s = 0.05;
  p.descent_thrust_ratio = 0.9;
  p.descent_ramp_s = 0.2;
  p.descent_s = 1.0;
  EscBank esc(c.esc, c.esc_thrust, p, 4, 1e-3);
  const Eigen::VectorXd speeds = Eigen::VectorXd::Constant(4, 380.0);
  const double hover = 0.82;
  auto speedSetpoint = [&](double age, const kestrel::RotorThrustSetpoint& sp) {
    esc.update(sp, speeds, age);
    return esc.outputs()[0].speed_setpoint;
  };
  const double fresh = speedSetpoint(0.0, setpoint(hover));
  // The node hands the newest setpoint on; a stale one that says otherwise is not flown.
  const kestrel::RotorThrustSetpoint stale = setpoint(3.0);
  const double w = std::sqrt(hover / c.esc.thrust_coefficient);
  EXPECT_NEAR(fresh, w, 1e-9);
  EXPECT_NEAR(speedSetpoint(0.0501, stale), w * std::sqrt(1.0 - 0.1 * 0.0001 / 0.2), 1e-6)
      << "just tripped: the last fresh setpoint (0.1 ms into the ramp), not the stale one";
  EXPECT_TRUE(esc.watchdogTripped());
  EXPECT_TRUE(esc.descending());
  EXPECT_NEAR(speedSetpoint(0.05 + 0.1, stale), w * std::sqrt(0.95), 1e-6) << "half way down the ramp: 95 % thrust";
  EXPECT_NEAR(speedSetpoint(0.05 + 0.5, stale), w * std::sqrt(0.9), 1e-6) << "after the ramp: 90 % thrust";
  EXPECT_NEAR(speedSetpoint(0.05 + 0.99, stale), w * std::sqrt(0.9), 1e-6) << "still descending before descent_s";
  esc.update(stale, speeds, 0.05 + 1.0);
  EXPECT_FALSE(esc.descending());
  EXPECT_EQ(esc.outputs()[0].command, 0.0) << "descent_s after the trip the motors stop";

  // Speed mode: descending is the normal loop on the shared thrust, so the
  // return continues that loop exactly as a bank that never tripped and was
  // handed the same thrusts (its PI state is not reset).
  p.mode = kestrel::EscMode::kSpeed;
  EscBankParams never = p;
  never.watchdog_timeout_s = 1.0;
  EscBank loop(c.esc, c.esc_thrust, p, 4, 1e-3), reference(c.esc, c.esc_thrust, never, 4, 1e-3);
  for (int k = 0; k < 200; ++k) {
    loop.update(setpoint(hover), speeds, 0.0);
    reference.update(setpoint(hover), speeds, 0.0);
  }
  for (int k = 0; k < 300; ++k) {
    const double age = 0.051 + 1e-3 * k;
    loop.update(setpoint(3.0), speeds, age);
    reference.update(setpoint(hover * (1.0 - 0.1 * std::min(1.0, (age - 0.05) / 0.2))), speeds, 0.0);
  }
  ASSERT_TRUE(loop.descending());
  const double back = loop.update(setpoint(hover), speeds, 0.001)[0];
  EXPECT_FALSE(loop.watchdogTripped());
  EXPECT_NEAR(back, reference.update(setpoint(hover), speeds, 0.0)[0], 1e-9)
      << "the return continues the loop that flew the descent";
}

TEST(EscBank, BadModeOrTimeoutIsRefusedNamingTheField) {
  EscBankParams p;
  p.watchdog_timeout_s = 0.0;
  kestrel::ParamCheck check("esc");  // the section the caller reads it from
  p.validate(check);
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.summary().find("esc.watchdog_timeout_s"), std::string::npos) << check.summary();
  EscBankParams d;
  d.descent_thrust_ratio = 1.2;
  kestrel::ParamCheck dc("esc");
  d.validate(dc);
  EXPECT_NE(dc.summary().find("esc.descent_thrust_ratio"), std::string::npos) << dc.summary();
  kestrel::EscMode m;
  EXPECT_FALSE(kestrel::parseEscMode("thrust_magic", m));
  EXPECT_TRUE(kestrel::parseEscMode("open_loop", m));
  EXPECT_EQ(m, kestrel::EscMode::kOpenLoop);
}

}  // namespace
