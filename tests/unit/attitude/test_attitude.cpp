// Attitude helpers (so3.hpp) and the complementary filter on SO(3); the
// control laws are in test_attitude_laws.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "attitude_test_helpers.hpp"
#include "kestrel/attitude/attitude_estimator.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel/common/so3.hpp"
#include "kestrel_config/config.hpp"
#include "shipped_config.hpp"

namespace {

using attitude_test::angleBetween;
using attitude_test::Lcg;

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;
const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::ChainConfig ardrone() { return shipped::ardroneChain(); }

TEST(AttitudeError, TakesTheShortWay) {
  const Quaterniond level = Quaterniond::Identity();
  // 350 degrees of yaw is -10 degrees the short way.
  const Vector3d e = kestrel::attitudeError(level, Quaterniond(AngleAxisd(350.0 * kDeg, Vector3d::UnitZ())));
  EXPECT_NEAR(e.x(), 0.0, 1e-12);
  EXPECT_NEAR(e.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.z(), -10.0 * kDeg, 1e-12);
  // Same from a current yaw of 10 degrees to a desired yaw of 0.
  const Vector3d e2 = kestrel::attitudeError(Quaterniond(AngleAxisd(10.0 * kDeg, Vector3d::UnitZ())), level);
  EXPECT_NEAR((e2 - Vector3d(0, 0, -10.0 * kDeg)).norm(), 0.0, 1e-12) << e2.transpose();
  // The error is expressed in the body frame: current yawed 90 deg (body y
  // points to world -x), desired = 20 deg about world x on top of it, which is
  // -20 deg about body y.
  const Quaterniond cur(AngleAxisd(90.0 * kDeg, Vector3d::UnitZ()));
  const Quaterniond des = Quaterniond(AngleAxisd(20.0 * kDeg, Vector3d::UnitX())) * cur;
  const Vector3d e3 = kestrel::attitudeError(cur, des);
  EXPECT_NEAR((e3 - Vector3d(0, -20.0 * kDeg, 0)).norm(), 0.0, 1e-12) << e3.transpose();
  // Applying the error as a body rotation gives the desired attitude.
  Lcg rng{42};
  for (int i = 0; i < 100; ++i) {
    const Quaterniond a = rng.rotation(), b = rng.rotation();
    const Vector3d err = kestrel::attitudeError(a, b);
    EXPECT_LE(err.norm(), M_PI + 1e-12);
    EXPECT_NEAR(angleBetween(a * kestrel::quaternionExp(err), b), 0.0, 1e-9) << "pair " << i;
  }
}

TEST(AttitudeFromThrustAndYaw, BodyZAlongThrustAndExactHeading) {
  Lcg rng{99};
  for (int n = 0; n < 200; ++n) {
    Vector3d dir = rng.direction();
    if (dir.z() < 0.2) dir.z() = 0.2 + std::abs(dir.z());  // tilts up to ~80 degrees
    const Vector3d thrust = 3.7 * dir;                       // need not be unit
    const double yaw = (2.0 * rng.uniform() - 1.0) * M_PI;
    const Quaterniond q = kestrel::attitudeFromThrustAndYaw(thrust, yaw);
    const Vector3d z = q * Vector3d::UnitZ(), x = q * Vector3d::UnitX();
    EXPECT_NEAR((z - thrust.normalized()).norm(), 0.0, 1e-12) << "case " << n;
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    // Body x is normal to z and its horizontal projection points exactly
    // along the heading (y_c x z construction), so yawOf() gives yaw back.
    EXPECT_NEAR(x.dot(z), 0.0, 1e-12) << "case " << n;
    EXPECT_NEAR(std::remainder(kestrel::yawOf(q) - yaw, 2.0 * M_PI), 0.0, 1e-12) << "case " << n;
    const Vector3d yc(-std::sin(yaw), std::cos(yaw), 0.0);
    EXPECT_NEAR(x.dot(yc), 0.0, 1e-12) << "body x must be orthogonal to the heading's left vector, case " << n;
  }
  // Level thrust: exactly the requested yaw.
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0, 3.1}) {
    const Quaterniond q = kestrel::attitudeFromThrustAndYaw(Vector3d(0, 0, 9.81), yaw);
    EXPECT_NEAR(kestrel::yawOf(q), yaw, 1e-12);
    EXPECT_NEAR(angleBetween(q, Quaterniond(AngleAxisd(yaw, Vector3d::UnitZ()))), 0.0, 1e-9);
  }
  // Tilted along the heading or across it: the projected heading is the requested yaw.
  for (double yaw : {-2.5, 0.3, 1.7}) {
    const Vector3d xh(std::cos(yaw), std::sin(yaw), 0.0), yh(-std::sin(yaw), std::cos(yaw), 0.0);
    for (double tilt : {-0.6, 0.2, 0.6}) {
      for (const Vector3d& side : {xh, yh}) {
        const Vector3d dir = std::cos(tilt) * Vector3d::UnitZ() + std::sin(tilt) * side;
        const Quaterniond q = kestrel::attitudeFromThrustAndYaw(dir, yaw);
        EXPECT_NEAR(kestrel::yawOf(q), yaw, 1e-12) << "yaw " << yaw << " tilt " << tilt;
        EXPECT_NEAR(((q * Vector3d::UnitZ()) - dir).norm(), 0.0, 1e-12);
      }
    }
  }
}

TEST(AttitudeFromThrustAndYaw, ProjectedHeadingIsTheRequestedYawForDiagonalTilt) {
  // Thrust tilted 35 degrees (max_tilt of the AR.Drone) at 45 degrees to the
  // heading, requested yaw 0. The position loop passes ref.yaw here and the
  // supervisor measures yaw with yawOf(); they should agree.
  const double tilt = 35.0 * kDeg;
  const Vector3d dir(std::sin(tilt) / std::sqrt(2.0), std::sin(tilt) / std::sqrt(2.0), std::cos(tilt));
  const Quaterniond q = kestrel::attitudeFromThrustAndYaw(dir, 0.0);
  ASSERT_NEAR(((q * Vector3d::UnitZ()) - dir).norm(), 0.0, 1e-12);
  const double got = kestrel::yawOf(q);
  EXPECT_NEAR(got, 0.0, 1e-12);
}

// Truth for the filter tests: body rates and the ideal accelerometer of a
// vehicle that only rotates (no translation): specific force = R^T (0, 0, g).
Vector3d accelOf(const Quaterniond& q, double g) { return q.conjugate() * Vector3d(0.0, 0.0, g); }

TEST(ComplementaryFilter, TracksConstantRateRotationWithExactSensors) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::ComplementaryFilter f(c.estimator);  // shipped gains, bias estimation on
  const Quaterniond q0 = Quaterniond(AngleAxisd(0.3, Vector3d(1, 2, 0.5).normalized()));
  const Vector3d w(0.4, -0.7, 1.1);  // body rates [rad/s]
  const double dt = 1e-3;
  f.reset(q0);
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {  // 10 s, several turns about a moving world axis
    const Quaterniond truth = q0 * kestrel::quaternionExp(w * (k * dt));
    f.update(w, accelOf(truth, c.estimator.gravity), dt);
    const Quaterniond next = q0 * kestrel::quaternionExp(w * ((k + 1) * dt));
    worst = std::max(worst, angleBetween(f.attitude(), next));
  }
  EXPECT_LT(worst, 1e-6) << "rad";
  EXPECT_NEAR(f.gyroBias().norm(), 0.0, 1e-12) << "exact sensors: no bias learnt";
  EXPECT_NEAR((f.angularVelocity(w) - w).norm(), 0.0, 1e-12);
}

TEST(ComplementaryFilter, LevelsItselfOnTheFirstSample) {
  kestrel::ComplementaryFilterParams p;
  kestrel::ComplementaryFilter f(p);
  EXPECT_FALSE(f.initialised());
  const Quaterniond truth = Quaterniond(AngleAxisd(0.2, Vector3d::UnitX())) * Quaterniond(AngleAxisd(-0.1, Vector3d::UnitY()));
  f.update(Vector3d::Zero(), accelOf(truth, 9.81), 1e-3);
  EXPECT_TRUE(f.initialised());
  // Body z maps to the measured up direction.
  EXPECT_NEAR(((f.attitude().conjugate() * Vector3d::UnitZ()) - accelOf(truth, 9.81) / 9.81).norm(), 0.0, 1e-9);
  kestrel::ComplementaryFilter g(p);
  g.update(Vector3d::Zero(), Vector3d(0, 0, 9.81), 1e-3, 0.0, 0.5);
  EXPECT_NEAR(kestrel::yawOf(g.attitude()), 0.5, 1e-12) << "initial yaw applied";
  EXPECT_NEAR(((g.attitude() * Vector3d::UnitZ()) - Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(ComplementaryFilter, RollErrorDecaysAtKp) {
  kestrel::ChainConfig c = ardrone();
  c.estimator.k_p = 0.2;
  c.estimator.k_i = 0.0;  // the attitude correction alone
  kestrel::ComplementaryFilter f(c.estimator);
  const double phi0 = 10.0 * kDeg;
  f.reset(Quaterniond(AngleAxisd(phi0, Vector3d::UnitX())));
  // Vehicle level and still: w_mes = e3 x (0, sin phi, cos phi) = (-sin phi, 0, 0),
  // so phi' = -k_p sin phi, i.e. tan(phi / 2) = tan(phi0 / 2) exp(-k_p t).
  // Below 0.5 deg at t = ln(tan(5 deg) / tan(0.25 deg)) / 0.2 = 14.99 s.
  const double dt = 1e-3, kp = c.estimator.k_p;
  const double t_cross = std::log(std::tan(phi0 / 2) / std::tan(0.25 * kDeg)) / kp;
  double crossed = -1.0;
  for (int k = 1; k <= 30000; ++k) {
    f.update(Vector3d::Zero(), Vector3d(0, 0, 9.81), dt);
    const double t = k * dt;
    const double phi = angleBetween(f.attitude(), Quaterniond::Identity());
    if (crossed < 0.0 && phi < 0.5 * kDeg) crossed = t;
    if (k % 5000 == 0) {
      const double expected = 2.0 * std::atan(std::tan(phi0 / 2) * std::exp(-kp * t));
      EXPECT_NEAR(phi, expected, 0.01 * expected) << "t = " << t;
    }
  }
  EXPECT_NEAR(t_cross, 14.99, 0.01);
  ASSERT_GT(crossed, 0.0) << "never below 0.5 deg in 30 s";
  EXPECT_NEAR(crossed, t_cross, 0.05) << "first time below 0.5 deg";
  EXPECT_LT(angleBetween(f.attitude(), Quaterniond::Identity()), 0.5 * kDeg);
}

TEST(ComplementaryFilter, EstimatesRollPitchGyroBias) {
  kestrel::ComplementaryFilterParams p;
  p.k_p = 0.2;
  p.k_i = 0.02;  // per axis: s^2 + k_p s + k_i, poles -0.1 +- 0.1i, decay e^{-0.1 t}
  kestrel::ComplementaryFilter f(p);
  f.reset(Quaterniond::Identity());
  const Vector3d bias(0.01, -0.02, 0.0);
  for (int k = 0; k < 150000; ++k) f.update(bias, Vector3d(0, 0, 9.81), 1e-3);  // 150 s, still and level
  // Roll and pitch bias are observable from gravity: e^{-15} of 0.02 rad/s is 6e-9.
  EXPECT_NEAR(f.gyroBias().x(), 0.01, 1e-5);
  EXPECT_NEAR(f.gyroBias().y(), -0.02, 1e-5);
  // Yaw bias is not asserted: w_mes = v_meas x v_est is always normal to
  // gravity, so a rotation about the vertical (yaw) never produces a
  // correction and the yaw bias is unobservable from the accelerometer.
  const Vector3d z_est = f.attitude().conjugate() * Vector3d::UnitZ();
  EXPECT_NEAR((z_est - Vector3d::UnitZ()).norm(), 0.0, 1e-5) << "roll/pitch error gone";
  EXPECT_NEAR((f.angularVelocity(bias)).head<2>().norm(), 0.0, 1e-5) << "corrected rates";
}

TEST(ComplementaryFilter, IgnoresTheAccelerometerWhileMotionCaptureAttitudesArrive) {
  // A multirotor in a steady banked turn: 10 degrees of roll held, the
  // accelerometer reading its thrust axis (0, 0, |a|) with |a| = g / cos(10 deg)
  // (inside the gate). With motion-capture attitudes every 5 ms the filter
  // must hold the true attitude; taking that reading for gravity would pull
  // it towards level by k_p / (k_p + k_mocap) of the tilt (4.3 mrad with the
  // shipped crazyflie2 gains).
  kestrel::ComplementaryFilterParams p;
  p.k_p = 0.05;
  p.k_i = 0.026;
  p.k_mocap = 2.0;
  kestrel::ComplementaryFilter f(p);
  const Quaterniond truth(AngleAxisd(10.0 * kDeg, Vector3d::UnitX()));
  const Vector3d thrust_axis_reading(0.0, 0.0, 9.81 / std::cos(10.0 * kDeg));
  ASSERT_LT(std::abs(thrust_axis_reading.norm() / 9.81 - 1.0), p.accel_gate) << "the reading passes the gate";
  f.reset(truth);
  const double dt = 1e-3;
  for (int k = 0; k < 20000; ++k) {  // 20 s
    const double t = k * dt;
    if (k % 5 == 0) f.addAttitudeMeasurement(truth, t);
    f.update(Vector3d::Zero(), thrust_axis_reading, dt, t);
  }
  EXPECT_LT(angleBetween(f.attitude(), truth), 1e-6) << "rad: the estimate moved off the motion-capture attitude";
  // Without motion capture (source imu) the accelerometer is the only tilt
  // reference and the same reading levels the estimate, as documented.
  p.source = kestrel::AttitudeSource::kImu;
  kestrel::ComplementaryFilter g(p);
  g.reset(truth);
  for (int k = 0; k < 20000; ++k) g.update(Vector3d::Zero(), thrust_axis_reading, dt, k * dt);
  EXPECT_GT(angleBetween(g.attitude(), truth), 5.0 * kDeg) << "source imu takes the reading for gravity";
}

}  // namespace
