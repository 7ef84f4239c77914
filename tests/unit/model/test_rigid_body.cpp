// RigidBody: Newton-Euler in world ENU / body FLU with a unit quaternion,
// classical RK4. Closed-form motions, conserved quantities and the order of
// the integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "kestrel/model/rigid_body.hpp"
#include "kestrel_config/config.hpp"

namespace {

using kestrel::BodyWrench;
using kestrel::RigidBody;
using kestrel::RigidBodyState;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kConfigDir + "/vehicles/ardrone.yaml"); }

// An asymmetric body (all three moments distinct, triangle inequality holds).
const Eigen::Matrix3d kAsymmetric = Eigen::Vector3d(0.010, 0.020, 0.025).asDiagonal();

double kineticEnergy(const Eigen::Matrix3d& J, const RigidBodyState& s) {
  return 0.5 * s.angular_velocity.dot(J * s.angular_velocity);
}

Eigen::Vector3d worldMomentum(const Eigen::Matrix3d& J, const RigidBodyState& s) {
  return s.attitude * (J * s.angular_velocity);
}

RigidBodyState spin(const RigidBody& b, RigidBodyState s, double dt, int steps) {
  const BodyWrench none;
  for (int i = 0; i < steps; ++i) s = b.step(s, none, dt);
  return s;
}

// Difference of two states: angular velocity and attitude (same hemisphere).
double stateDistance(const RigidBodyState& a, const RigidBodyState& b) {
  const double q = std::min((a.attitude.coeffs() - b.attitude.coeffs()).norm(), (a.attitude.coeffs() + b.attitude.coeffs()).norm());
  return std::sqrt((a.angular_velocity - b.angular_velocity).squaredNorm() + q * q);
}

TEST(RigidBody, FreeFallFromRest) {
  const kestrel::VehicleParams v = ardrone();
  const RigidBody body(v.mass, v.inertia(), v.gravity);
  RigidBodyState s;
  s.position = {1.0, -2.0, 10.0};
  const BodyWrench none;
  for (int i = 0; i < 1000; ++i) s = body.step(s, none, 1e-3);
  // z = z0 - g t^2 / 2 = 10 - 9.81 / 2 = 5.095 at t = 1 s; RK4 is exact on a quadratic.
  EXPECT_NEAR(s.position.z(), 10.0 - 0.5 * 9.81, 1e-9);
  EXPECT_NEAR(s.velocity.z(), -9.81, 1e-9);
  EXPECT_NEAR(s.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.position.y(), -2.0, 1e-12);
  EXPECT_NEAR(s.angular_velocity.norm(), 0.0, 1e-15);
  EXPECT_NEAR(s.attitude.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(RigidBody, HoverThrustHoldsPosition) {
  const kestrel::VehicleParams v = ardrone();
  const RigidBody body(v.mass, v.inertia(), v.gravity);
  RigidBodyState s;
  s.position = {0.5, 0.25, 1.0};
  BodyWrench w;
  w.force_body = {0.0, 0.0, v.mass * v.gravity};
  for (int i = 0; i < 10000; ++i) s = body.step(s, w, 1e-3);  // 10 s
  EXPECT_NEAR((s.position - Eigen::Vector3d(0.5, 0.25, 1.0)).norm(), 0.0, 1e-9) << s.position.transpose();
  EXPECT_NEAR(s.velocity.norm(), 0.0, 1e-9) << s.velocity.transpose();
  EXPECT_NEAR(s.attitude.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(RigidBody, TorqueFreeSpinConservesEnergyAndWorldMomentum) {
  const RigidBody body(1.0, kAsymmetric, 9.81);
  // Body rates up to 5 rad/s per axis, in several directions.
  for (const Eigen::Vector3d& w0 : {Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Vector3d(5.0, -4.0, 2.0),
                                    Eigen::Vector3d(-3.0, 5.0, 5.0), Eigen::Vector3d(0.5, 5.0, -0.5)}) {
    RigidBodyState s;
    s.angular_velocity = w0;
    const double e0 = kineticEnergy(kAsymmetric, s);
    const Eigen::Vector3d h0 = worldMomentum(kAsymmetric, s);
    const BodyWrench none;
    double worst_e = 0.0, worst_h = 0.0, worst_norm = 0.0;
    for (int i = 0; i < 10000; ++i) {  // 10 s at 1 ms
      s = body.step(s, none, 1e-3);
      worst_e = std::max(worst_e, std::abs(kineticEnergy(kAsymmetric, s) - e0) / e0);
      worst_h = std::max(worst_h, (worldMomentum(kAsymmetric, s) - h0).norm() / h0.norm());
      worst_norm = std::max(worst_norm, std::abs(s.attitude.norm() - 1.0));
    }
    EXPECT_LT(worst_e, 1e-7) << "relative kinetic energy drift, w0 = " << w0.transpose();
    EXPECT_LT(worst_h, 1e-7) << "relative world angular momentum drift, w0 = " << w0.transpose();
    EXPECT_LT(worst_norm, 1e-12) << "quaternion norm, w0 = " << w0.transpose();
    // The spin is not trivial: the body rates have changed.
    EXPECT_GT((s.angular_velocity - w0).norm(), 0.1) << s.angular_velocity.transpose();
  }
}

// Torque-free spin about each principal axis of kAsymmetric (I1 < I2 < I3)
// with a 1e-6 rad/s perturbation on the other two axes. Linearised Euler
// equations: about the intermediate axis the perturbation grows as
// exp(lambda t), lambda = w sqrt((I2 - I1)(I3 - I2) / (I1 I3)); about the
// smallest and largest axes it only oscillates.
struct SpinRun {
  double max_deviation{0.0};  // max |w(t) - w(0)| [rad/s]
  double max_transverse{0.0};  // max |w(t) components off the spin axis| [rad/s]
  bool reversed{false};        // spin component changed sign (the body flipped)
  std::vector<double> transverse;  // |off-axis rate| at t = 0, 1, 2, ... s
};

SpinRun spinAbout(int axis, double rate, double seconds) {
  const RigidBody body(1.0, kAsymmetric, 9.81);
  RigidBodyState s;
  s.angular_velocity = Eigen::Vector3d::Constant(1e-6);
  s.angular_velocity[axis] = rate;
  const Eigen::Vector3d w0 = s.angular_velocity;
  const BodyWrench none;
  SpinRun r;
  auto transverse = [&](const Eigen::Vector3d& w) {
    Eigen::Vector3d t = w;
    t[axis] = 0.0;
    return t.norm();
  };
  r.transverse.push_back(transverse(w0));
  const int steps = static_cast<int>(seconds * 1000.0 + 0.5);
  for (int i = 1; i <= steps; ++i) {
    s = body.step(s, none, 1e-3);
    r.max_deviation = std::max(r.max_deviation, (s.angular_velocity - w0).norm());
    r.max_transverse = std::max(r.max_transverse, transverse(s.angular_velocity));
    r.reversed |= s.angular_velocity[axis] * rate < 0.0;
    if (i % 1000 == 0) r.transverse.push_back(transverse(s.angular_velocity));
  }
  return r;
}

TEST(RigidBody, IntermediateAxisSpinIsUnstable) {
  const double w = 10.0;  // [rad/s]
  const double i1 = kAsymmetric(0, 0), i2 = kAsymmetric(1, 1), i3 = kAsymmetric(2, 2);
  const double lambda = w * std::sqrt((i2 - i1) * (i3 - i2) / (i1 * i3));  // 4.47 1/s
  const SpinRun mid = spinAbout(1, w, 6.0);
  EXPECT_GT(mid.max_transverse, 0.5 * w) << "1e-6 rad/s grows to order 1 within 6 s (e-folding time "
                                         << 1.0 / lambda << " s)";
  EXPECT_TRUE(mid.reversed) << "the body flips over";
  // Linear phase: one second multiplies the perturbation by exp(lambda) = 87.5.
  ASSERT_GE(mid.transverse.size(), 3u);
  const double growth = mid.transverse[2] / mid.transverse[1];
  EXPECT_NEAR(growth, std::exp(lambda), 0.01 * std::exp(lambda))
      << "growth from t = 1 s to 2 s: expected " << std::exp(lambda) << ", got " << growth;
  // The largest and smallest axes are stable over the same time and longer.
  const SpinRun smallest = spinAbout(0, w, 10.0), largest = spinAbout(2, w, 10.0);
  EXPECT_LT(smallest.max_deviation, 1e-4) << "spin about the smallest axis";
  EXPECT_LT(largest.max_deviation, 1e-4) << "spin about the largest axis";
  EXPECT_FALSE(smallest.reversed);
  EXPECT_FALSE(largest.reversed);
  std::printf("intermediate axis: lambda = %.3f 1/s, growth per s %.2f (exp(lambda) = %.2f); stable axes max "
              "deviation %.2g / %.2g rad/s\n",
              lambda, growth, std::exp(lambda), smallest.max_deviation, largest.max_deviation);
}

TEST(RigidBody, Rk4ErrorShrinksSixteenfoldPerHalvedStep) {
  const RigidBody body(1.0, kAsymmetric, 9.81);
  RigidBodyState s0;
  s0.angular_velocity = {1.0, 2.0, 3.0};
  const double dt = 0.02;
  const RigidBodyState coarse = spin(body, s0, dt, 50);          // 1 s
  const RigidBodyState half = spin(body, s0, dt / 2, 100);
  const RigidBodyState ref = spin(body, s0, dt / 16, 800);
  const double e1 = stateDistance(coarse, ref);
  const double e2 = stateDistance(half, ref);
  ASSERT_GT(e2, 1e-12) << "errors must stay above round-off for the ratio to mean anything";
  const double ratio = e1 / e2;
  EXPECT_GT(ratio, 12.0) << "e(dt) = " << e1 << ", e(dt/2) = " << e2;
  EXPECT_LT(ratio, 20.0) << "e(dt) = " << e1 << ", e(dt/2) = " << e2;
  std::printf("RK4 error ratio e(dt)/e(dt/2) = %.3f (e(dt) = %.3g)\n", ratio, e1);
}

TEST(RigidBody, YawTorqueStepFromRest) {
  const kestrel::VehicleParams v = ardrone();
  const RigidBody body(v.mass, v.inertia(), v.gravity);
  RigidBodyState s;
  BodyWrench w;
  w.force_body = {0.0, 0.0, v.mass * v.gravity};
  const double tau_z = 0.01;  // [N m]
  w.torque_body = {0.0, 0.0, tau_z};
  const double izz = v.inertia_diag.z();  // 3.2e-3
  for (int i = 1; i <= 1000; ++i) {
    s = body.step(s, w, 1e-3);
    const double t = i * 1e-3;
    // w_z = tau_z t / Izz = 3.125 t rad/s; yaw = tau_z t^2 / (2 Izz).
    ASSERT_NEAR(s.angular_velocity.z(), tau_z * t / izz, 1e-9) << "t = " << t;
    ASSERT_NEAR(s.angular_velocity.head<2>().norm(), 0.0, 1e-15) << "t = " << t;
  }
  EXPECT_NEAR(s.angular_velocity.z(), 3.125, 1e-9);
  const Eigen::Vector3d x = s.attitude * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x.y(), x.x()), tau_z / (2.0 * izz), 1e-9) << "yaw after 1 s";
  EXPECT_NEAR((s.attitude * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12) << "stays level";
}

TEST(RigidBody, QuaternionStaysUnitUnderLargeRates) {
  const RigidBody body(1.0, kAsymmetric, 9.81);
  RigidBodyState s;
  s.angular_velocity = {20.0, -15.0, 30.0};
  BodyWrench w;
  w.torque_body = {0.01, -0.02, 0.005};
  for (int i = 0; i < 5000; ++i) {
    s = body.step(s, w, 1e-3);
    ASSERT_NEAR(s.attitude.norm(), 1.0, 1e-12) << "step " << i;
  }
}

}  // namespace
