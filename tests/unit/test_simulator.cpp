// Simulator (rigid body + rotors + ground contact + ideal IMU) and the
// motion-capture sensor, on the shipped AR.Drone.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kestrel/motion_capture.hpp"
#include "kestrel/rotor_model.hpp"
#include "kestrel/simulator.hpp"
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
  int liftoff_tick = -1;
  for (int i = 0; i < 400 && liftoff_tick < 0; ++i) {
    sim.step(all(cmd));
    const double lift = totalThrust(v, sim.rotorSpeeds());
    if (sim.onGround()) {
      ASSERT_LE(lift, weight) << "still on the ground although thrust exceeds weight, tick " << sim.tick();
      ASSERT_EQ(sim.state().position.z(), 0.0);
    } else {
      ASSERT_GT(lift, weight) << "left the ground with thrust below weight, tick " << sim.tick();
      liftoff_tick = static_cast<int>(sim.tick());
    }
  }
  ASSERT_GT(liftoff_tick, 0) << "never lifted off";
  EXPECT_NEAR(liftoff_tick * 1e-3, t_star, 1.5e-3) << "closed-form crossing of the hover speed";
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
    EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 1e-12) << "exact discretisation";
  }
  for (int i = 0; i < 980; ++i) sim.step(all(100.0));  // 1 s = 50 tau
  for (Eigen::Index r = 0; r < 4; ++r) EXPECT_NEAR(sim.rotorSpeeds()[r], target, 1e-9) << "rotor " << r + 1;
}

TEST(RotorModel, SeparateUpAndDownTimeConstants) {
  kestrel::MotorParams m = ardrone().motor;
  m.time_constant_down = 0.04;
  const kestrel::RotorModel rotor(m);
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
