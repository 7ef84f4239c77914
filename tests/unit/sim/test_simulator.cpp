// Simulator (rigid body + rotors + ground contact + ideal IMU) and the
// motion-capture sensor, on the shipped AR.Drone.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/sim/motion_capture.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/rotor_inflow.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel_config/config.hpp"

namespace {

using kestrel::Simulator;
using kestrel::SimulatorOptions;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kConfigDir + "/vehicles/ardrone.yaml"); }

Eigen::VectorXd all(double command) { return Eigen::VectorXd::Constant(4, command); }

// Total rotor thrust the simulator applies for the given speeds, summed in the
// same order as rotorWrench.
double totalThrust(const kestrel::VehicleParams& v, const Eigen::VectorXd& w) {
  double t = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) t += v.thrust_coefficient * w[i] * w[i];
  return t;
}

TEST(Simulator, StaysOnTheGroundWithMotorsStopped) {
  const kestrel::VehicleParams v = ardrone();
  SimulatorOptions o;
  o.initial_yaw = 0.4;
  Simulator sim(v, o);
  for (int i = 0; i < 2000; ++i) {
    sim.step(all(0.0));
    ASSERT_EQ(sim.state().position.z(), 0.0) << "tick " << sim.tick();
    ASSERT_EQ(sim.state().velocity.norm(), 0.0) << "tick " << sim.tick();
    ASSERT_EQ(sim.state().angular_velocity.norm(), 0.0) << "tick " << sim.tick();
    ASSERT_TRUE(sim.onGround()) << "tick " << sim.tick();
  }
  EXPECT_EQ(sim.tick(), 2000);
  EXPECT_DOUBLE_EQ(sim.time(), 2.0);
  const Eigen::Vector3d x = sim.state().attitude * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 0.4, 1e-12) << "keeps its yaw";
}

TEST(Simulator, JustBelowHoverCommandDoesNotLiftOff) {
  const kestrel::VehicleParams v = ardrone();
  Simulator sim(v, SimulatorOptions{});
  const double hover_cmd = v.motor.commandForSpeed(v.hoverRotorSpeed());  // ~349.5
  // 0.5 command units below hover: w = w_h - 0.362 rad/s, thrust 0.19 % under the weight.
  for (int i = 0; i < 3000; ++i) sim.step(all(hover_cmd - 0.5));
  EXPECT_LT(totalThrust(v, sim.rotorSpeeds()), v.mass * v.gravity);
  EXPECT_TRUE(sim.onGround());
  EXPECT_EQ(sim.state().position.z(), 0.0);
}

TEST(Simulator, AtTheHoverCommandGroundHoldsWhileThrustIsAtMostWeight) {
  const kestrel::VehicleParams v = ardrone();
  Simulator sim(v, SimulatorOptions{});
  const double cmd = v.motor.commandForSpeed(v.hoverRotorSpeed());
  const double weight = v.mass * v.gravity;
  // The rotors approach the hover speed from below; whether the last few
  // ulps end above the weight is round-off, but the contact rule must hold
  // at every tick: on the ground exactly while thrust <= weight.
  bool was_on_ground = true;
  for (int i = 0; i < 3000; ++i) {
    sim.step(all(cmd));
    const double lift = totalThrust(v, sim.rotorSpeeds());
    if (was_on_ground) {
      ASSERT_EQ(sim.onGround(), lift <= weight) << "tick " << sim.tick() << ", lift - weight = " << lift - weight;
    }
    was_on_ground = sim.onGround();
  }
  EXPECT_NEAR(totalThrust(v, sim.rotorSpeeds()), weight, 1e-12);
  EXPECT_NEAR(sim.state().position.z(), 0.0, 1e-9) << "never climbs measurably";
}

TEST(Simulator, LiftsOffExactlyWhenThrustExceedsWeight) {
  const kestrel::VehicleParams v = ardrone();
  Simulator sim(v, SimulatorOptions{});
  const double w_h = v.hoverRotorSpeed();
  const double cmd = v.motor.commandForSpeed(w_h) + 2.0;  // steady speed w_h + 1.448 rad/s
  const double w_t = v.motor.steadySpeed(cmd);
  const double weight = v.mass * v.gravity;
  // From rest: w(t) = w_t (1 - exp(-t / tau)) passes w_h at
  // t* = -tau ln(1 - w_h / w_t) = -0.02 ln(1 - 378.889 / 380.337) = 0.1121 s.
  const double t_star = -v.motor.time_constant_up * std::log(1.0 - w_h / w_t);
  // The rotor speeds are integrated with the body, so the thrust crosses the
  // weight during a tick: the vehicle stays on the ground through the tick
  // in which it does (the ground holds it while thrust < weight), and is
  // off the ground once thrust has exceeded weight for a whole tick.
  int liftoff_tick = -1;
  double lift_before = 0.0;
  for (int i = 0; i < 400 && liftoff_tick < 0; ++i) {
    sim.step(all(cmd));
    const double lift = totalThrust(v, sim.rotorSpeeds());
    if (sim.onGround()) {
      ASSERT_LE(lift_before, weight) << "still on the ground although thrust exceeded weight through tick "
                                     << sim.tick();
      ASSERT_EQ(sim.state().position.z(), 0.0);
      lift_before = lift;
    } else {
      ASSERT_GT(lift, weight) << "left the ground with thrust below weight, tick " << sim.tick();
      liftoff_tick = static_cast<int>(sim.tick());
    }
  }
  ASSERT_GT(liftoff_tick, 0) << "never lifted off";
  // The first tick that starts after the closed-form crossing of the hover speed.
  EXPECT_EQ(liftoff_tick, static_cast<int>(std::ceil(t_star / 1e-3)) + 1)
      << "t* = " << t_star << " s: the first whole tick above the weight";
  EXPECT_GT(sim.state().position.z(), 0.0);
  EXPECT_GT(sim.state().velocity.z(), 0.0);
  for (int i = 0; i < 500; ++i) sim.step(all(cmd));
  EXPECT_FALSE(sim.onGround());
  EXPECT_GT(sim.state().position.z(), 0.0);
}

TEST(Simulator, ImuAtRestReadsGravityInBodyFrame) {
  const kestrel::VehicleParams v = ardrone();
  SimulatorOptions o;
  o.initial_yaw = 1.2;
  Simulator sim(v, o);
  EXPECT_NEAR((sim.imu().specific_force - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.0, 1e-12)
      << sim.imu().specific_force.transpose() << " before the first tick";
  for (int i = 0; i < 100; ++i) sim.step(all(100.0));  // rotors turning, thrust < weight
  EXPECT_TRUE(sim.onGround());
  EXPECT_NEAR((sim.imu().specific_force - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.0, 1e-12)
      << sim.imu().specific_force.transpose();
  EXPECT_EQ(sim.imu().gyro.norm(), 0.0);
}

TEST(Simulator, ImuInFlightReadsThrustOverMassAlongBodyZ) {
  const kestrel::VehicleParams v = ardrone();
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 20.0};
  Simulator sim(v, o);
  // Motors stopped: free fall, the accelerometer reads zero.
  for (int i = 0; i < 50; ++i) sim.step(all(0.0));
  EXPECT_FALSE(sim.onGround());
  EXPECT_EQ(sim.imu().specific_force.norm(), 0.0) << sim.imu().specific_force.transpose();
  // Unequal commands: the vehicle tumbles, the reading stays along body z.
  Eigen::VectorXd cmd(4);
  cmd << 330.0, 360.0, 340.0, 320.0;
  for (int i = 0; i < 500; ++i) {
    sim.step(cmd);
    ASSERT_FALSE(sim.onGround());
    const Eigen::Vector3d expected(0.0, 0.0, totalThrust(v, sim.rotorSpeeds()) / v.mass);
    ASSERT_NEAR((sim.imu().specific_force - expected).norm(), 0.0, 1e-12)
        << "tick " << sim.tick() << ": " << sim.imu().specific_force.transpose() << " vs " << expected.transpose();
    ASSERT_EQ((sim.imu().gyro - sim.state().angular_velocity).norm(), 0.0);
  }
  EXPECT_GT(sim.state().angular_velocity.norm(), 0.1) << "the case is not trivially level";
}

TEST(Simulator, RotorFollowsFirstOrderStep) {
  const kestrel::VehicleParams v = ardrone();
  Simulator sim(v, SimulatorOptions{});
  const double target = v.motor.steadySpeed(100.0);  // 198.3 rad/s, thrust 0.9 N < weight
  const int tau_ticks = static_cast<int>(std::lround(v.motor.time_constant_up / 1e-3));  // 20
  for (int i = 0; i < tau_ticks; ++i) sim.step(all(100.0));
  for (Eigen::Index r = 0; r < 4; ++r) {
    const double fraction = sim.rotorSpeeds()[r] / target;
    EXPECT_NEAR(fraction, 0.632, 0.01 * 0.632) << "rotor " << r + 1 << " after one time constant";
    // RK4 of the lag with the body: relative error (dt / tau)^5 / 120 per tick.
    EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 1e-7) << "the closed-form response";
  }
  for (int i = 0; i < 980; ++i) sim.step(all(100.0));  // 1 s = 50 tau
  for (Eigen::Index r = 0; r < 4; ++r) EXPECT_NEAR(sim.rotorSpeeds()[r], target, 1e-9) << "rotor " << r + 1;
}

TEST(RotorModel, SeparateUpAndDownTimeConstants) {
  kestrel::MotorParams m = ardrone().motor;
  m.time_constant_down = 0.04;
  const kestrel::MotorModel rotor(m);
  const double w0 = m.steadySpeed(300.0), w1 = m.steadySpeed(100.0);
  double w = w0;
  for (int i = 0; i < 40; ++i) w = rotor.step(w, 100.0, 1e-3);  // one down time constant
  EXPECT_NEAR((w0 - w) / (w0 - w1), 0.632, 0.01 * 0.632);
  for (int i = 0; i < 1960; ++i) w = rotor.step(w, 100.0, 1e-3);
  EXPECT_NEAR(w, w1, 1e-9);
  // Below command_min the motor coasts to a stop.
  for (int i = 0; i < 2000; ++i) w = rotor.step(w, 0.0, 1e-3);
  EXPECT_NEAR(w, 0.0, 1e-9);
}

// ---- ideal motors, aerodynamics, wind, the constrained rig, motor feedback ----

kestrel::VehicleParams idealArdrone() {
  kestrel::VehicleParams v = ardrone();
  v.motor.type = kestrel::MotorType::kIdeal;
  return v;
}

// Commands that make ideal motors turn at the given speeds.
Eigen::VectorXd commandsFor(const kestrel::VehicleParams& v, const Eigen::VectorXd& speeds) {
  Eigen::VectorXd c(speeds.size());
  for (Eigen::Index i = 0; i < speeds.size(); ++i) c[i] = v.motor.commandForSpeed(speeds[i]);
  return c;
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

TEST(Simulator, IdealMotorsAtTheHoverSpeedHoldTheHoverFor10s) {
  const kestrel::VehicleParams v = idealArdrone();
  SimulatorOptions o;
  o.initial_position = {0.5, -0.25, 1.0};
  Simulator sim(v, o);
  const double w_h = std::sqrt(v.mass * v.gravity / (4.0 * v.thrust_coefficient));  // 378.888 rad/s
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(4, v.motor.commandForSpeed(w_h));
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    sim.step(cmd);
    worst = std::max(worst, (sim.state().position - o.initial_position).norm());
  }
  EXPECT_NEAR(sim.rotorSpeeds()[0], w_h, 1e-9) << "ideal motor at the hover speed";
  EXPECT_LT(worst, 1e-9) << "largest position error over 10 s [m]";
  EXPECT_LT(sim.state().velocity.norm(), 1e-9);
  EXPECT_LT(sim.state().attitude.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_FALSE(sim.onGround());
}

TEST(Simulator, YawTorqueStepMatchesIzzTimesYawAcceleration) {
  // Spin +1 rotors (2, 4) slower, spin -1 rotors (1, 3) faster, total thrust =
  // weight: a pure yaw torque tau_z = -k_M sum(spin_i w_i^2) > 0 from the first tick.
  const kestrel::VehicleParams v = idealArdrone();
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 10.0};
  Simulator sim(v, o);
  const double w_h = v.hoverRotorSpeed(), eps = 0.05;
  const double w_a = w_h * std::sqrt(1.0 - eps), w_b = w_h * std::sqrt(1.0 + eps);
  Eigen::VectorXd target(4);
  target << w_b, w_a, w_b, w_a;
  const Eigen::VectorXd cmd = commandsFor(v, target);
  sim.step(cmd);
  const Eigen::VectorXd w = sim.rotorSpeeds();  // what the motors actually turn at
  double tau_z = 0.0, spin_w = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    tau_z -= v.rotors[i].spin * v.torque_coefficient * w[static_cast<Eigen::Index>(i)] * w[static_cast<Eigen::Index>(i)];
    spin_w += v.rotors[i].spin * w[static_cast<Eigen::Index>(i)];
  }
  EXPECT_NEAR(tau_z, 4.0 * eps * v.torque_coefficient * w_h * w_h, 1e-9) << "tau_z = 4 eps k_M w_h^2 = 4.93e-3 N m";
  // Spinning the rotors up from rest in the first tick: reaction impulse
  // -J_r sum(spin_i w_i) on the body (angular momentum of body + rotors is
  // conserved apart from the drag torque).
  const double impulse = -v.rotor_inertia * spin_w;
  const double izz = v.inertia_diag.z(), dt = o.dt;
  double prev_rate = sim.state().angular_velocity.z();
  for (int n = 1; n <= 1000; ++n) {
    if (n > 1) sim.step(cmd);
    const double t = n * dt;
    const double rate = sim.state().angular_velocity.z();
    ASSERT_NEAR(rate, (tau_z * t + impulse) / izz, 1e-9) << "t = " << t;
    if (n > 1) {
      ASSERT_NEAR((rate - prev_rate) / dt * izz, tau_z, 1e-9) << "J_zz psi_ddot = tau_z at t = " << t;
    }
    ASSERT_LT(sim.state().angular_velocity.head<2>().norm(), 1e-12) << "no roll or pitch, t = " << t;
    prev_rate = rate;
  }
  const double t = 1000 * dt;
  const double psi = (0.5 * tau_z * t * t + impulse * (t - 0.5 * dt)) / izz;
  EXPECT_NEAR(yawOf(sim.state().attitude), psi, 1e-9) << "yaw after 1 s: expected " << psi;
  EXPECT_NEAR(sim.rotorSpeedDerivatives().norm(), 0.0, 1e-9) << "no spin-up after the first tick";
}

TEST(Simulator, ConstrainedRigHoldsPositionExactlyWhileAttitudeResponds) {
  // [ardrone_backstepping]'s stand: translation fixed, rotation free. Rotor 4 (left) faster
  // than rotor 2 (right) by the same amount 1 and 3 keep: a roll torque with
  // sum(spin_i w_i) = 0 (no gyroscopic coupling).
  const kestrel::VehicleParams v = idealArdrone();
  SimulatorOptions o;
  o.constrained_rig = true;
  o.initial_position = {1.0, 2.0, 0.0};  // at ground level: no ground contact in the rig
  Simulator sim(v, o);
  EXPECT_FALSE(sim.onGround());
  Eigen::VectorXd target(4);
  target << 300.0, 290.0, 300.0, 310.0;
  const Eigen::VectorXd cmd = commandsFor(v, target);
  sim.step(cmd);
  const Eigen::VectorXd w = sim.rotorSpeeds();
  const double tau_x = 0.18 * v.thrust_coefficient * (w[3] * w[3] - w[1] * w[1]);
  const double ixx = v.inertia_diag.x();
  for (int n = 1; n <= 200; ++n) {
    if (n > 1) sim.step(cmd);
    ASSERT_EQ(sim.state().position, o.initial_position) << "tick " << n;
    ASSERT_EQ(sim.state().velocity, Eigen::Vector3d::Zero()) << "tick " << n;
    ASSERT_FALSE(sim.onGround());
    // The accelerometer reads the rig's support: R^T (0, 0, g).
    const Eigen::Vector3d f = sim.state().attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, v.gravity);
    ASSERT_NEAR((sim.imu().specific_force - f).norm(), 0.0, 1e-12) << "tick " << n;
  }
  const double t = 0.2;
  EXPECT_NEAR(sim.state().angular_velocity.x(), tau_x * t / ixx, 1e-5 * tau_x * t / ixx)
      << "roll rate: tau_x t / Ixx = " << tau_x * t / ixx << " rad/s";
  const double roll = 2.0 * std::asin(sim.state().attitude.x());
  EXPECT_NEAR(roll, 0.5 * tau_x * t * t / ixx, 1e-4) << "roll angle: tau_x t^2 / (2 Ixx)";
  EXPECT_GT(roll, 0.1) << "the attitude really moved";
  // The same commands without the rig: the vehicle falls (thrust < weight) and moves.
  SimulatorOptions free = o;
  free.constrained_rig = false;
  free.initial_position.z() = 5.0;
  Simulator loose(v, free);
  for (int n = 0; n < 200; ++n) loose.step(cmd);
  EXPECT_GT((loose.state().position - free.initial_position).norm(), 0.01);
}

TEST(Simulator, WindWithoutAerodynamicsChangesNothing) {
  const kestrel::VehicleParams v = idealArdrone();
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 5.0};
  Simulator still(v, o), windy(v, o);
  Eigen::VectorXd cmd(4);
  cmd << 330.0, 360.0, 340.0, 320.0;
  for (int i = 0; i < 300; ++i) {
    still.step(cmd);
    windy.step(cmd, Eigen::Vector3d(5.0, -3.0, 2.0));
  }
  EXPECT_EQ(still.state().position, windy.state().position);
  EXPECT_EQ(still.state().attitude.coeffs(), windy.state().attitude.coeffs());
  EXPECT_EQ(still.imu().specific_force, windy.imu().specific_force);
  EXPECT_EQ(windy.wind(), Eigen::Vector3d(5.0, -3.0, 2.0));
}

TEST(Simulator, ImuReadsTheBodyDragInWind) {
  kestrel::VehicleParams v = idealArdrone();
  v.aero.body_drag.enabled = true;
  v.aero.body_drag.coefficient = {0.031, 0.031, 0.022};
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 10.0};
  Simulator sim(v, o);
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(4, v.motor.commandForSpeed(v.hoverRotorSpeed()));
  const Eigen::Vector3d wind(3.0, 0.0, 0.0);
  for (int i = 0; i < 1000; ++i) {
    sim.step(cmd, wind);
    // Specific force = (rotor thrust + drag at the state reached) / m.
    const kestrel::AeroOutput a =
        kestrel::computeAerodynamics(v.aero, v, sim.state(), sim.rotorSpeeds(), wind, o.ground_height);
    const Eigen::Vector3d expected = (Eigen::Vector3d(0.0, 0.0, a.rotor_thrust.sum()) + a.force_body) / v.mass;
    ASSERT_NEAR((sim.imu().specific_force - expected).norm(), 0.0, 1e-12)
        << "tick " << i << ": " << sim.imu().specific_force.transpose() << " vs " << expected.transpose();
    if (i == 0) {
      // Still vehicle, 3 m/s wind along +x: c_x 3^2 / m = 0.833 m/s^2 along +x.
      EXPECT_NEAR(sim.imu().specific_force.x(), 0.031 * 9.0 / v.mass, 1e-3 * 0.031 * 9.0 / v.mass);
      EXPECT_GT(sim.aerodynamics().force_body.x(), 0.0) << "the drag applied pushes downwind";
    }
  }
  EXPECT_GT(sim.state().velocity.x(), 0.5) << "blown downwind";
  EXPECT_LT(sim.state().velocity.x(), 3.0) << "never faster than the wind";
  EXPECT_LT(sim.imu().specific_force.x(), 0.031 * 9.0 / v.mass) << "less drag as it picks up speed";
}

TEST(Simulator, ElectromechanicalMotorsReportPowerCurrentAndVoltage) {
  kestrel::VehicleParams v = ardrone();
  v.motor.type = kestrel::MotorType::kElectromechanical;
  v.motor.load_torque_coefficient = 0.0;  // stale copy: the simulator uses the vehicle's k_M, J_r
  v.motor.rotor_inertia = 0.0;
  Simulator sim(v, SimulatorOptions{});
  const kestrel::MotorParams m = v.motorWithLoad();
  const double w_h = v.hoverRotorSpeed();
  const double cmd = m.commandForSpeed(w_h);  // 368.3 (the linear map would say 349.4)
  const kestrel::MotorModel reference(m);
  double w = 0.0;
  for (int i = 0; i < 2000; ++i) {
    sim.step(all(cmd));
    const kestrel::MotorOutput out = reference.advance(w, cmd, 1e-3);
    w = out.speed;
    // The simulator integrates the motor in its RK4 stages with the body
    // (one stage set per tick), the motor model alone with its own substeps:
    // the same ODE, agreeing to the integrators' error.
    for (Eigen::Index r = 0; r < 4; ++r) {
      ASSERT_NEAR(sim.rotorSpeeds()[r], out.speed, 1e-9 * w_h) << "tick " << i;
      ASSERT_NEAR(sim.rotorElectricalPower()[r], out.electrical_power, 1e-6) << "tick " << i;
      ASSERT_NEAR(sim.rotorCurrent()[r], out.current, 1e-6);
      ASSERT_EQ(sim.rotorVoltage()[r], out.voltage);
      ASSERT_NEAR(sim.rotorSpeedDerivatives()[r], out.speed_derivative, 1e-5) << "tick " << i;
    }
    // Approaching the hover speed from below: the ground holds the vehicle.
    ASSERT_TRUE(sim.onGround()) << "tick " << i;
  }
  EXPECT_NEAR(sim.rotorSpeeds()[0], w_h, 1e-6) << "commandForSpeed(w_h) settles at w_h";
  EXPECT_NEAR(sim.rotorVoltage()[0], 8.176, 1e-3);
  EXPECT_NEAR(sim.rotorElectricalPower()[0], sim.rotorVoltage()[0] * sim.rotorCurrent()[0], 1e-12);
  EXPECT_NEAR(sim.rotorPower()[0], 11.533, 1e-2) << "W per rotor at hover";
}

TEST(Simulator, ThrustsComeFromTheAerodynamics) {
  // Axial inflow on, hovering at the hover speed in a 2 m/s updraft: each rotor
  // gives the inflow model's thrust at v_c = -2 m/s, and the vehicle
  // accelerates upwards by their excess.
  kestrel::VehicleParams v = idealArdrone();
  v.aero.axial_inflow.enabled = true;
  const kestrel::RotorInflowModel rotor(
      kestrel::inflowParams(v.aero.axial_inflow, v.thrust_coefficient, v.torque_coefficient));
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 10.0};
  Simulator sim(v, o);
  const double w_h = v.hoverRotorSpeed();
  sim.step(Eigen::VectorXd::Constant(4, v.motor.commandForSpeed(w_h)), Eigen::Vector3d(0.0, 0.0, 2.0));
  // Reported at the state the tick reached (it has started to climb, so the
  // rotor's axial speed relative to the air is v_z - 2 m/s), at the rotor
  // speed the ideal motors jumped to.
  const double v_c = sim.state().velocity.z() - 2.0;
  const double thrust = rotor.at(sim.rotorSpeeds()[0], v_c).thrust;
  for (Eigen::Index r = 0; r < 4; ++r) EXPECT_NEAR(sim.rotorThrusts()[r], thrust, 1e-12) << "rotor " << r + 1;
  const double extra = thrust - v.thrust_coefficient * w_h * w_h;
  EXPECT_GT(extra, 0.15) << "N per rotor";
  EXPECT_NEAR(sim.wrench().force_body.z(), sim.rotorThrusts().sum(), 1e-15);
  EXPECT_NEAR(sim.imu().specific_force.z(), (v.mass * v.gravity + 4.0 * extra) / v.mass, 1e-2)
      << "the accelerometer sees the extra thrust (less as it starts to climb)";
  EXPECT_GT(sim.state().velocity.z(), 0.0);
}

TEST(MotionCapture, RateDelayAndStamps) {
  const kestrel::VehicleParams v = ardrone();
  SimulatorOptions o;
  o.initial_position = {0.0, 0.0, 30.0};
  Simulator sim(v, o);
  kestrel::MotionCaptureParams p;
  p.rate_hz = 200.0;
  p.delay_s = 0.010;
  kestrel::MotionCaptureSensor mocap(p, 1e-3);
  EXPECT_EQ(mocap.periodTicks(), 5);
  EXPECT_EQ(mocap.delayTicks(), 10);

  Eigen::VectorXd cmd(4);
  cmd << 360.0, 340.0, 350.0, 355.0;  // moving and rotating truth
  std::vector<kestrel::RigidBodyState> truth;
  std::vector<int64_t> released;
  for (int64_t k = 0; k < 500; ++k) {
    truth.push_back(sim.state());  // true state at tick k
    const auto m = mocap.update(k, sim.state());
    if (m) {
      released.push_back(k);
      const int64_t sample_tick = std::llround(m->stamp / 1e-3);
      EXPECT_DOUBLE_EQ(m->stamp, static_cast<double>(k - 10) * 1e-3) << "released at tick " << k;
      ASSERT_GE(sample_tick, 0);
      const kestrel::RigidBodyState& s = truth[static_cast<size_t>(sample_tick)];
      EXPECT_EQ((m->position - s.position).norm(), 0.0) << "tick " << k;
      EXPECT_EQ((m->attitude.coeffs() - s.attitude.coeffs()).norm(), 0.0) << "tick " << k;
    }
    sim.step(cmd);
  }
  ASSERT_FALSE(released.empty());
  EXPECT_EQ(released.front(), 10) << "first measurement (stamp 0) released after the 10 ms delay";
  for (size_t i = 1; i < released.size(); ++i) EXPECT_EQ(released[i] - released[i - 1], 5) << "measurement " << i;
  EXPECT_EQ(released.size(), 98u) << "ticks 10, 15, ..., 495";
  EXPECT_GT((truth.back().position - truth.front().position).norm(), 0.1) << "the truth moved";
}

}  // namespace
