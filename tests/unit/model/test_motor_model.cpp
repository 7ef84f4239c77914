// MotorModel: the three motor types (ideal, first_order, electromechanical)
// against closed forms, the static maps and their inverses, and the motor
// keys of the vehicle YAML.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_yaml_fixture.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_config/config.hpp"

namespace {

using namespace vehicle_yaml;

using kestrel::MotorModel;
using kestrel::MotorOutput;
using kestrel::MotorParams;
using kestrel::MotorType;

constexpr double kDt = 1e-3;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kVehicleFile); }

MotorParams ardroneMotor(MotorType type) {
  kestrel::VehicleParams v = ardrone();
  v.motor.type = type;
  return v.motorWithLoad();
}

// Closed-form equilibrium of k_e (V - k_e w) / R = k_M w^2 + b w (positive root).
double analyticStaticSpeed(const MotorParams& m, double voltage) {
  const kestrel::ElectromechanicalParams& e = m.electromechanical;
  const double b = e.friction + e.back_emf_constant * e.back_emf_constant / e.resistance;
  const double c = e.back_emf_constant * voltage / e.resistance;
  return (-b + std::sqrt(b * b + 4.0 * m.load_torque_coefficient * c)) / (2.0 * m.load_torque_coefficient);
}

double run(const MotorModel& motor, double w, double command, int ticks, double dt = kDt) {
  for (int i = 0; i < ticks; ++i) w = motor.advance(w, command, dt).speed;
  return w;
}

TEST(MotorModel, TypeNamesRoundTrip) {
  for (MotorType t : {MotorType::kIdeal, MotorType::kFirstOrder, MotorType::kElectromechanical}) {
    MotorType parsed = t == MotorType::kIdeal ? MotorType::kFirstOrder : MotorType::kIdeal;
    EXPECT_TRUE(kestrel::parseMotorType(kestrel::motorTypeName(t), parsed)) << kestrel::motorTypeName(t);
    EXPECT_EQ(parsed, t) << kestrel::motorTypeName(t);
  }
  MotorType unchanged = MotorType::kIdeal;
  EXPECT_FALSE(kestrel::parseMotorType("first-order", unchanged));
  EXPECT_EQ(unchanged, MotorType::kIdeal);
}

TEST(MotorModel, IdealFollowsTheMapAtOnce) {
  const MotorParams m = ardroneMotor(MotorType::kIdeal);
  const MotorModel motor(m);
  double w = 0.0;
  for (double cmd : {0.0, 4.999, 5.0, 100.0, 349.5, 500.0, 650.0, 100.0, 2.0}) {
    const MotorOutput o = motor.advance(w, cmd, kDt);
    EXPECT_EQ(o.speed, m.steadySpeed(cmd)) << "command " << cmd << ": expected " << m.steadySpeed(cmd) << ", got " << o.speed;
    const double map = cmd >= 5.0 ? 0.724 * std::min(cmd, 500.0) + 125.9 : 0.0;  // [ardrone_backstepping] eq. 3
    EXPECT_EQ(o.speed, map) << "command " << cmd << ": expected " << map << ", got " << o.speed;
    EXPECT_DOUBLE_EQ(o.speed_derivative, (o.speed - w) / kDt) << "command " << cmd;
    EXPECT_EQ(o.voltage, 0.0);
    EXPECT_EQ(o.current, 0.0);
    w = o.speed;
  }
  EXPECT_EQ(motor.advance(0.0, 100.0, kDt).speed, 0.724 * 100.0 + 125.9) << "[ardrone_backstepping] eq. 3";
  EXPECT_EQ(motor.advance(300.0, 0.0, kDt).speed, 0.0) << "below command_min: stopped";
}

TEST(MotorModel, FirstOrderReaches63PercentAfterOneTimeConstantEachWay) {
  MotorParams m = ardroneMotor(MotorType::kFirstOrder);
  m.time_constant_up = 0.010;
  m.time_constant_down = 0.040;
  const MotorModel motor(m);
  const double lo = m.steadySpeed(100.0), hi = m.steadySpeed(300.0);
  const double one_minus_e = 1.0 - std::exp(-1.0);  // 0.632
  // Up: 10 ticks = one up time constant.
  const double up = (run(motor, lo, 300.0, 10) - lo) / (hi - lo);
  EXPECT_NEAR(up, 0.632, 0.01 * 0.632) << "fraction of the step after tau_up";
  EXPECT_NEAR(up, one_minus_e, 1e-12) << "exact discretisation: expected " << one_minus_e << ", got " << up;
  // Down: 40 ticks = one down time constant (10 ticks would be only 22 %).
  const double down = (hi - run(motor, hi, 100.0, 40)) / (hi - lo);
  EXPECT_NEAR(down, one_minus_e, 1e-12) << "fraction of the step after tau_down";
  const double down10 = (hi - run(motor, hi, 100.0, 10)) / (hi - lo);
  EXPECT_NEAR(down10, 1.0 - std::exp(-0.25), 1e-12) << "the down constant, not the up one";
  // Exact at any step size: one 40 ms step equals 40 steps of 1 ms.
  EXPECT_NEAR(motor.step(hi, 100.0, 0.040), run(motor, hi, 100.0, 40), 1e-9);
  // The historical name still works.
  const kestrel::MotorModel rotor(m);
  EXPECT_EQ(rotor.step(lo, 300.0, kDt), motor.advance(lo, 300.0, kDt).speed);
}

TEST(MotorModel, FirstOrderShaftPowerIsAerodynamicPlusKineticEnergyRate) {
  const MotorParams m = ardroneMotor(MotorType::kFirstOrder);
  const MotorModel motor(m);
  const double w0 = 200.0;
  const MotorOutput o = motor.advance(w0, 400.0, kDt);
  const double expected = m.load_torque_coefficient * std::pow(o.speed, 3) +
                          m.rotor_inertia * (o.speed * o.speed - w0 * w0) / (2.0 * kDt);
  EXPECT_NEAR(o.electrical_power, expected, 1e-12 * expected) << "expected " << expected << " W";
  const MotorOutput steady = motor.advance(m.steadySpeed(349.5), 349.5, kDt);
  EXPECT_NEAR(steady.electrical_power, m.load_torque_coefficient * std::pow(steady.speed, 3), 1e-9)
      << "in steady state the shaft power is k_M w^3";
}

TEST(MotorModel, ElectromechanicalSteadyStateIsTheAnalyticEquilibrium) {
  const MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  const MotorModel motor(m);
  for (double cmd : {20.0, 150.0, 300.0, 368.3, 450.0}) {
    const double v = cmd * 11.1 / 500.0;
    const double expected = analyticStaticSpeed(m, v);
    EXPECT_NEAR(m.voltage(cmd), v, 1e-12) << "command " << cmd;
    EXPECT_NEAR(m.steadySpeed(cmd), expected, 1e-9) << "static map, command " << cmd;
    // From rest, 3 s = about 65 mechanical time constants.
    const double w = run(motor, 0.0, cmd, 3000);
    EXPECT_NEAR(w, expected, 1e-6) << "command " << cmd << ": expected " << expected << " rad/s, got " << w;
    // Residual of the equilibrium equation.
    const double i = (v - m.electromechanical.back_emf_constant * w) / m.electromechanical.resistance;
    EXPECT_NEAR(m.electromechanical.back_emf_constant * i,
                m.load_torque_coefficient * w * w + m.electromechanical.friction * w, 1e-9)
        << "torque balance, command " << cmd;
  }
}

TEST(MotorModel, ElectromechanicalArDroneFullCommandGivesTheSeedSpeed) {
  const MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  EXPECT_NEAR(m.steadySpeed(500.0), 0.724 * 500.0 + 125.9, 0.1) << "[ardrone_backstepping]: 487.9 rad/s at n = 500";
  EXPECT_NEAR(m.steadySpeed(500.0), 487.9, 1e-6) << "R was solved for exactly this point";
  const double w = run(MotorModel(m), 0.0, 500.0, 4000);
  EXPECT_NEAR(w, 487.9, 0.1) << "simulated: expected 487.9 rad/s, got " << w;
  EXPECT_NEAR(m.maxSpeed(), 487.9, 1e-6);
}

TEST(MotorModel, ElectromechanicalPowerIsMechanicalOutputPlusCopperLoss) {
  const MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  const MotorModel motor(m);
  const double ke = m.electromechanical.back_emf_constant, r = m.electromechanical.resistance;
  double w = 0.0;
  int checked = 0;
  // Spin-up, a step down (negative current while the back-EMF exceeds V) and a stop.
  for (double cmd : {500.0, 200.0, 0.0}) {
    for (int k = 0; k < 300; ++k) {
      const MotorOutput o = motor.advance(w, cmd, kDt);
      w = o.speed;
      EXPECT_DOUBLE_EQ(o.voltage, m.voltage(cmd));
      EXPECT_NEAR(o.current, (o.voltage - ke * o.speed) / r, 1e-12) << "i = (V - k_e w) / R";
      const double mech = ke * o.current * o.speed, copper = o.current * o.current * r;
      ASSERT_NEAR(o.electrical_power, mech + copper, 1e-12 * (1.0 + std::abs(o.electrical_power)))
          << "command " << cmd << ", tick " << k << ": V i = " << o.electrical_power << ", k_e i w + i^2 R = " << mech + copper;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 900);
  // Hover point of the AR.Drone: V = 8.176 V, i = 1.41 A, 11.5 W (ardrone.yaml).
  const double wh = ardrone().hoverRotorSpeed();
  const double n_h = m.commandForSpeed(wh);
  const MotorOutput h = motor.advance(wh, n_h, kDt);
  EXPECT_NEAR(h.voltage, 8.176, 1e-3);
  EXPECT_NEAR(h.current, 1.4106, 1e-3);
  EXPECT_NEAR(h.electrical_power, 11.533, 1e-2);
  EXPECT_NEAR(h.speed, wh, 1e-9) << "commandForSpeed(w_h) holds w_h";
}

TEST(MotorModel, ElectromechanicalLimitsAndStop) {
  MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  // Voltage limit: the supply caps V even when the command range allows more.
  m.command_max = 1000.0;
  EXPECT_DOUBLE_EQ(m.voltage(800.0), 11.1) << "voltage_max";
  EXPECT_DOUBLE_EQ(m.voltage(1e9), 11.1);
  EXPECT_DOUBLE_EQ(m.voltage(500.0), 11.1);
  EXPECT_DOUBLE_EQ(m.voltage(250.0), 5.55);
  // Command limit: above command_max the command saturates first.
  m.command_max = 400.0;
  EXPECT_DOUBLE_EQ(m.voltage(450.0), 400.0 * 0.0222) << "command_max";
  m.command_max = 500.0;
  // Below command_min: 0 V, stopped (also NaN and negative commands).
  EXPECT_EQ(m.voltage(4.999), 0.0);
  EXPECT_EQ(m.voltage(-3.0), 0.0);
  EXPECT_EQ(m.voltage(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(m.steadySpeed(4.999), 0.0);
  // Speed limit: a low speed_max caps the speed, which then sits exactly at it.
  m.electromechanical.speed_max = 300.0;
  const MotorModel capped(m);
  double w = 0.0, worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    w = capped.advance(w, 500.0, kDt).speed;
    worst = std::max(worst, w);
  }
  EXPECT_LE(worst, 300.0) << "never above speed_max";
  EXPECT_EQ(w, 300.0) << "held at speed_max (static speed 487.9 without it)";
  EXPECT_EQ(m.steadySpeed(500.0), 300.0);
  // Stop: from 400 rad/s at 0 V the shorted windings brake the rotor; it never turns backwards.
  m.electromechanical.speed_max = 500.0;
  const MotorModel motor(m);
  const MotorOutput first = motor.advance(400.0, 0.0, kDt);
  EXPECT_EQ(first.voltage, 0.0);
  EXPECT_LT(first.current, 0.0) << "braking current";
  EXPECT_EQ(first.electrical_power, 0.0) << "V i with V = 0";
  w = 400.0;
  double lowest = w;
  for (int k = 0; k < 5000; ++k) {
    w = motor.advance(w, 0.0, kDt).speed;
    lowest = std::min(lowest, w);
  }
  EXPECT_GE(lowest, 0.0);
  EXPECT_LT(w, 1e-6) << "stopped after 5 s";
}

TEST(MotorModel, ElectromechanicalRk4IsStableAndAccurateAtOneMillisecond) {
  const MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  const MotorModel motor(m);
  EXPECT_GE(motor.substeps(kDt), 2);
  // Against a 100x finer integration of the same ODE.
  double coarse = 0.0, fine = 0.0;
  for (int k = 0; k < 200; ++k) {
    coarse = motor.advance(coarse, 450.0, kDt).speed;
    for (int j = 0; j < 100; ++j) fine = motor.advance(fine, 450.0, kDt / 100.0).speed;
    ASSERT_NEAR(coarse, fine, 1e-7) << "tick " << k;
  }
  // A much lighter rotor (J_r / 1000: time constant 45 us) stays stable at 1 ms:
  // more substeps, same equilibrium.
  MotorParams light = m;
  light.rotor_inertia = m.rotor_inertia / 1000.0;
  const MotorModel fast(light);
  EXPECT_GT(fast.substeps(kDt), 40);
  double w = 0.0;
  for (int k = 0; k < 50; ++k) {
    w = fast.advance(w, 450.0, kDt).speed;
    ASSERT_TRUE(std::isfinite(w));
    ASSERT_LE(w, light.electromechanical.speed_max);
  }
  EXPECT_NEAR(w, analyticStaticSpeed(light, 450.0 * 0.0222), 1e-6);
}

TEST(MotorModel, ElectromechanicalTimeConstantNearHover) {
  // Linearised about the hover speed: tau = J_r / (k_e^2 / R + 2 k_M w_h + b), 45 ms for the AR.Drone.
  const MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  const kestrel::ElectromechanicalParams& e = m.electromechanical;
  const MotorModel motor(m);
  const double wh = ardrone().hoverRotorSpeed();
  const double w1 = wh + 1.0;  // small step: 1 rad/s
  const double n1 = m.commandForSpeed(w1);
  const double tau = m.rotor_inertia / (e.back_emf_constant * e.back_emf_constant / e.resistance +
                                        2.0 * m.load_torque_coefficient * wh + e.friction);
  EXPECT_NEAR(tau, 0.045, 0.001);
  const int ticks = static_cast<int>(std::lround(tau / kDt));
  const double fraction = (run(motor, wh, n1, ticks) - wh) / (w1 - wh);
  EXPECT_NEAR(fraction, 1.0 - std::exp(-ticks * kDt / tau), 0.01) << "after one time constant";
}

TEST(MotorModel, CommandForSpeedInvertsSteadySpeedForEveryType) {
  for (MotorType t : {MotorType::kIdeal, MotorType::kFirstOrder, MotorType::kElectromechanical}) {
    const MotorParams m = ardroneMotor(t);
    const char* name = kestrel::motorTypeName(t);
    for (double n = m.command_min; n <= m.command_max; n += 12.5) {
      const double w = m.steadySpeed(n);
      EXPECT_NEAR(m.commandForSpeed(w), n, 1e-9 * m.command_max) << name << ": command " << n << " -> " << w << " rad/s";
      EXPECT_NEAR(m.steadySpeed(m.commandForSpeed(w)), w, 1e-9) << name << ": speed " << w;
    }
    // Out of range: clamped to the command range.
    EXPECT_DOUBLE_EQ(m.commandForSpeed(0.0), m.command_min) << name;
    EXPECT_DOUBLE_EQ(m.commandForSpeed(1e4), m.command_max) << name;
  }
}

TEST(MotorModel, ValidationNamesFieldAndLimit) {
  MotorParams m = ardroneMotor(MotorType::kElectromechanical);
  kestrel::ParamCheck ok;
  m.validate(ok);
  EXPECT_TRUE(ok.ok()) << ok.summary();
  auto refused = [](const MotorParams& p, const std::string& field) {
    kestrel::ParamCheck c;
    p.validate(c);
    for (const std::string& e : c.errors())
      if (e.rfind(field + ":", 0) == 0) return ::testing::AssertionSuccess() << e;
    return ::testing::AssertionFailure() << "no error names " << field << "; errors: " << c.summary();
  };
  MotorParams bad = m;
  bad.electromechanical.resistance = 0.0;
  EXPECT_TRUE(refused(bad, "motor.electromechanical.resistance"));
  bad = m;
  bad.electromechanical.back_emf_constant = -0.01;
  EXPECT_TRUE(refused(bad, "motor.electromechanical.back_emf_constant"));
  bad = m;
  bad.electromechanical.friction = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refused(bad, "motor.electromechanical.friction"));
  bad = m;
  bad.electromechanical.voltage_max = 0.0;
  EXPECT_TRUE(refused(bad, "motor.electromechanical.voltage_max"));
  bad = m;
  bad.electromechanical.speed_max = -1.0;
  EXPECT_TRUE(refused(bad, "motor.electromechanical.speed_max"));
  bad = m;
  bad.rotor_inertia = 0.0;
  EXPECT_TRUE(refused(bad, "motor.rotor_inertia"));
  bad = m;
  bad.load_torque_coefficient = 0.0;
  EXPECT_TRUE(refused(bad, "motor.load_torque_coefficient"));
  // The electromechanical block is not needed by the other types.
  bad = m;
  bad.type = MotorType::kFirstOrder;
  bad.electromechanical.resistance = 0.0;
  bad.rotor_inertia = 0.0;
  kestrel::ParamCheck fo;
  bad.validate(fo);
  EXPECT_TRUE(fo.ok()) << fo.summary();
  // Through the vehicle: an electromechanical motor on a massless rotor.
  kestrel::VehicleParams v = ardrone();
  v.motor.type = MotorType::kElectromechanical;
  EXPECT_TRUE(v.validate().ok()) << v.validate().summary();
  v.rotor_inertia = 0.0;
  const kestrel::ParamCheck c = v.validate();
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.summary().find("motor.rotor_inertia"), std::string::npos) << c.summary();
}

// ---- the motor keys of the vehicle YAML ----





TEST(MotorConfig, ShippedFileIsFirstOrderAndCarriesTheElectromechanicalBlock) {
  const kestrel::VehicleParams v = ardrone();
  EXPECT_EQ(v.motor.type, MotorType::kFirstOrder);
  const kestrel::ElectromechanicalParams& e = v.motor.electromechanical;
  EXPECT_DOUBLE_EQ(e.voltage_max, 11.1);
  EXPECT_DOUBLE_EQ(e.volts_per_command, 11.1 / 500.0);
  EXPECT_DOUBLE_EQ(e.back_emf_constant, 0.0175);
  EXPECT_NEAR(e.resistance, 0.0175 * (11.1 - 0.0175 * 487.9) / (1.7169e-7 * 487.9 * 487.9 + 1e-7 * 487.9), 1e-9)
      << "R solved for 487.9 rad/s at 11.1 V";
  EXPECT_DOUBLE_EQ(e.friction, 1e-7);
  EXPECT_DOUBLE_EQ(v.motor.load_torque_coefficient, v.torque_coefficient) << "load synced from the vehicle";
  EXPECT_DOUBLE_EQ(v.motor.rotor_inertia, v.rotor_inertia);
}

TEST(MotorConfig, OneKeySwitchesTheType) {
  for (const std::string type : {"ideal", "electromechanical"}) {
    TempYaml f(type, shippedWith("type: first_order", "type: " + type));
    const kestrel::VehicleParams v = kestrel_config::loadVehicle(f.path);
    EXPECT_STREQ(kestrel::motorTypeName(v.motor.type), type.c_str());
    if (type == "electromechanical") {
      EXPECT_NEAR(v.motor.steadySpeed(500.0), 487.9, 0.1) << "standalone MotorParams has its load";
      EXPECT_NEAR(v.maxRotorThrust(), 5.7231e-6 * 487.9 * 487.9, 1e-6);
    }
  }
  // No type key: first_order.
  TempYaml f("notype", shippedWith("type: first_order", ""));
  EXPECT_EQ(kestrel_config::loadVehicle(f.path).motor.type, MotorType::kFirstOrder);
}

TEST(MotorConfig, BadMotorValuesAreRefusedWithTheField) {
  std::string e = loadError(shippedWith("type: first_order", "type: brushless"));
  EXPECT_NE(e.find("motor.type"), std::string::npos) << e;
  EXPECT_NE(e.find("brushless"), std::string::npos) << e;
  e = loadError(shippedWith("resistance: 1.0955949304", "resistance: -1.0"));
  EXPECT_NE(e.find("motor.electromechanical.resistance"), std::string::npos) << e;
  e = loadError(shippedWith("resistance: 1.0955949304", "resistence: 1.0"));
  EXPECT_NE(e.find("motor.electromechanical.resistence"), std::string::npos) << "misspelt key: " << e;
  e = loadError(shippedWith("volts_per_command: 0.0222", "volts_per_command: fast"));
  EXPECT_NE(e.find("motor.electromechanical.volts_per_command"), std::string::npos) << e;
  // Electromechanical selected without its block.
  std::string text = shippedWith("type: first_order", "type: electromechanical");
  const size_t a = text.find("  electromechanical:\n");
  const size_t b = text.find("\n\n", a);
  ASSERT_NE(a, std::string::npos);
  text.erase(a, b - a + 1);
  e = loadError(text);
  EXPECT_NE(e.find("motor.electromechanical"), std::string::npos) << e;
}

}  // namespace
