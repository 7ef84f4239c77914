// Every attitude law on the rigid-body model, without ROS: convergence from
// 64 pairs of initial and desired attitudes (half of them 170-degree errors),
// zero torque at zero error, refusal of non-finite inputs, the seeds' gains
// and the laws' particular properties.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "attitude_test_helpers.hpp"
#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/common/euler_angles.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel_config/config.hpp"
#include "shipped_config.hpp"
#include "kestrel_config/scenario.hpp"

namespace {

using attitude_test::angleBetween;
using attitude_test::Lcg;
using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using kestrel::AttitudeLawType;

constexpr double kDeg = M_PI / 180.0;
const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::ChainConfig ardrone() { return shipped::ardroneChain(); }

kestrel::ChainConfig ardroneRig() { return kestrel_config::loadScenario(kConfigDir + "/scenarios/ardrone_rig.yaml").chain; }

class EveryLaw : public ::testing::TestWithParam<AttitudeLawType> {};

TEST_P(EveryLaw, ConvergesFrom64AttitudePairs) {
  const kestrel::ChainConfig c = ardrone();
  auto law = kestrel::makeAttitudeLaw(GetParam(), c.attitude, c.nominal.inertia());
  const kestrel::RigidBody body(c.nominal.mass, c.nominal.inertia(), c.nominal.gravity);
  Lcg rng{2024};
  double worst = 0.0, worst_initial = 0.0;
  int large = 0;
  for (int n = 0; n < 64; ++n) {
    const Quaterniond q0 = rng.rotation();
    kestrel::AttitudeReference ref;
    if (n < 32) {
      ref.attitude = rng.rotation();  // any error up to 180 degrees
    } else {
      // 170-degree errors about a random body axis; the last eight about
      // body z (yaw, slowest axis) and body x (upside down).
      const Vector3d axis = n < 56 ? rng.direction() : (n % 2 ? Vector3d::UnitZ() : Vector3d::UnitX());
      ref.attitude = q0 * Quaterniond(AngleAxisd(170.0 * kDeg, axis));
    }
    const double initial = angleBetween(q0, ref.attitude);
    if (initial > 150.0 * kDeg) ++large;
    worst_initial = std::max(worst_initial, initial);
    law->reset();
    kestrel::RigidBodyState s;
    s.attitude = q0;
    kestrel::BodyWrench w;
    bool ok = true;
    for (int i = 0; i < 15000; ++i) {  // 15 s at 1 ms (the seed-002 PID gains are slow)
      const kestrel::AttitudeLawOutput u = law->update(s.attitude, s.angular_velocity, ref, 1e-3);
      ok &= u.ok;
      w.torque_body = u.torque;
      s = body.step(s, w, 1e-3);
    }
    EXPECT_TRUE(ok) << "pair " << n << ": valid inputs refused";
    const double final_error = angleBetween(s.attitude, ref.attitude);
    worst = std::max(worst, final_error);
    EXPECT_LT(final_error, 1.0 * kDeg) << kestrel::toString(GetParam()) << ", pair " << n << ": initial error "
                                        << initial / kDeg << " deg, final " << final_error / kDeg << " deg";
    EXPECT_LT(s.angular_velocity.norm(), 0.05) << "pair " << n << ": still turning [rad/s]";
  }
  EXPECT_GE(large, 32) << "at least half the pairs start beyond 150 degrees";
  EXPECT_GT(worst_initial, 170.0 * kDeg - 1e-9);
  std::printf("%s: worst final error %.3g deg (worst initial %.1f deg)\n", kestrel::toString(GetParam()), worst / kDeg,
              worst_initial / kDeg);
}

TEST_P(EveryLaw, ZeroErrorAtRestGivesZeroTorque) {
  const kestrel::ChainConfig c = ardrone();
  auto law = kestrel::makeAttitudeLaw(GetParam(), c.attitude, c.nominal.inertia());
  Lcg rng{7};
  for (int i = 0; i < 10; ++i) {
    kestrel::AttitudeReference ref;
    // Away from the Euler laws' gimbal lock, which is a property of the
    // representation, not of the error.
    do ref.attitude = rng.rotation();
    while (std::abs(kestrel::eulerFromQuaternion(ref.attitude).y()) > 80.0 * kDeg);
    const kestrel::AttitudeLawOutput u = law->update(ref.attitude, Vector3d::Zero(), ref, 1e-3);
    EXPECT_TRUE(u.ok);
    EXPECT_NEAR(u.torque.norm(), 0.0, 1e-12) << kestrel::toString(GetParam()) << ": " << u.torque.transpose();
  }
}

TEST_P(EveryLaw, SmallRollErrorAsksForPositiveRollTorque) {
  const kestrel::ChainConfig c = ardrone();
  auto law = kestrel::makeAttitudeLaw(GetParam(), c.attitude, c.nominal.inertia());
  kestrel::AttitudeReference ref;
  ref.attitude = Quaterniond(AngleAxisd(1.0 * kDeg, Vector3d::UnitX()));
  const kestrel::AttitudeLawOutput u = law->update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3);
  EXPECT_GT(u.torque.x(), 0.0) << kestrel::toString(GetParam());
  EXPECT_NEAR(u.torque.tail<2>().norm(), 0.0, 1e-9 + 1e-6 * std::abs(u.torque.x()));
}

TEST_P(EveryLaw, NonFiniteInputsAreRefusedNeverNaNTorque) {
  const kestrel::ChainConfig c = ardrone();
  auto law = kestrel::makeAttitudeLaw(GetParam(), c.attitude, c.nominal.inertia());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  kestrel::AttitudeReference good;
  const Quaterniond q = Quaterniond::Identity();
  auto check = [&](const Quaterniond& qq, const Vector3d& w, const kestrel::AttitudeReference& ref, const char* what) {
    const kestrel::AttitudeLawOutput u = law->update(qq, w, ref, 1e-3);
    EXPECT_FALSE(u.ok) << kestrel::toString(GetParam()) << ": " << what << " accepted";
    EXPECT_TRUE(u.torque.allFinite()) << what;
    EXPECT_EQ(u.torque.norm(), 0.0) << what;
  };
  check(Quaterniond(nan, 0, 0, 0), Vector3d::Zero(), good, "NaN attitude");
  check(q, Vector3d(0, inf, 0), good, "infinite rate");
  kestrel::AttitudeReference bad = good;
  bad.attitude = Quaterniond(1, nan, 0, 0);
  check(q, Vector3d::Zero(), bad, "NaN reference attitude");
  bad = good;
  bad.angular_velocity.z() = nan;
  check(q, Vector3d::Zero(), bad, "NaN feed-forward rate");
  check(Quaterniond(2, 0, 0, 0), Vector3d::Zero(), good, "non-unit quaternion");
  // After the refusals the law still works, and an integrator has not been poisoned.
  const kestrel::AttitudeLawOutput u = law->update(q, Vector3d::Zero(), good, 1e-3);
  EXPECT_TRUE(u.ok);
  EXPECT_TRUE(u.torque.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Laws, EveryLaw, ::testing::ValuesIn(kestrel::allAttitudeLaws()),
                         [](const auto& info) { return std::string(kestrel::toString(info.param)); });

TEST(AttitudeLaws, NamesParseAndShippedConfigFliesQuaternionPd) {
  for (const AttitudeLawType t : kestrel::allAttitudeLaws()) {
    AttitudeLawType back;
    ASSERT_TRUE(kestrel::parseAttitudeLaw(kestrel::toString(t), back));
    EXPECT_EQ(back, t);
  }
  AttitudeLawType t;
  EXPECT_FALSE(kestrel::parseAttitudeLaw("lqr", t));
  const kestrel::ChainConfig c = ardrone();
  EXPECT_EQ(c.attitude.law, AttitudeLawType::kQuaternionPd);
  // The rig scenario carries [ardrone_backstepping] table 2 (PID, experimental) and table 3
  // (backstepping, experimental); the other laws keep the controllers' gains.
  const kestrel::ChainConfig rig = ardroneRig();
  EXPECT_DOUBLE_EQ(rig.attitude.euler_pid.kp.x(), 0.1);
  EXPECT_DOUBLE_EQ(rig.attitude.euler_pid.kd.y(), 0.05);
  EXPECT_DOUBLE_EQ(rig.attitude.euler_pid.ki.z(), 0.05);
  EXPECT_DOUBLE_EQ(rig.attitude.backstepping.c_angle.x(), 10.0);
  EXPECT_DOUBLE_EQ(rig.attitude.backstepping.c_rate.z(), 2.0);
  EXPECT_EQ(rig.attitude.geometric.natural_frequency, c.attitude.geometric.natural_frequency);
  EXPECT_EQ(rig.allocation, kestrel::AllocationMode::kMinimumThrust);
}

TEST(QuaternionPdLaw, OneDegreeRollTorqueIsIxxWnSquaredTimesError) {
  // tau_x = Ixx kd (kp / kd) e = Ixx wn^2 e = 1.8e-3 * 324 * 0.01745 = 0.010179 N m.
  const kestrel::ChainConfig c = ardrone();
  kestrel::QuaternionPdLaw law(c.attitude.quaternion_pd, c.nominal.inertia());
  kestrel::AttitudeReference ref;
  ref.attitude = Quaterniond(AngleAxisd(1.0 * kDeg, Vector3d::UnitX()));
  EXPECT_NEAR(law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3).torque.x(), 1.8e-3 * 324.0 * kDeg, 1e-12);
}

TEST(EulerPidLaw, ArDroneBacksteppingTorqueAndIntegralClampAndAntiWindup) {
  const kestrel::ChainConfig c = ardroneRig();
  kestrel::EulerPidLaw law(c.attitude.euler_pid, c.nominal.inertia());
  kestrel::AttitudeReference ref;
  ref.attitude = kestrel::quaternionFromEuler(Vector3d(0.0, 10.0 * kDeg, 0.0));
  // First tick: U3 = kp e (integral still zero, no rate).
  Vector3d u = law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3).torque;
  EXPECT_NEAR(u.y(), 0.1 * 10.0 * kDeg, 1e-12) << "[ardrone_backstepping] eq. 26, kp = 0.1 N m/rad";
  // Derivative on the measurement: a pitch rate of 1 rad/s costs kd = 0.05 N m.
  law.reset();
  u = law.update(Quaterniond::Identity(), Vector3d(0.0, 1.0, 0.0), ref, 1e-3).torque;
  EXPECT_NEAR(u.y(), 0.1 * 10.0 * kDeg - 0.05, 1e-12);
  // Integral clamp: 100 s of 10 degrees would be 17.5 rad s; clamped at 0.5.
  law.reset();
  for (int i = 0; i < 100000; ++i) law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3);
  EXPECT_NEAR(law.integral().y(), 0.5, 1e-12);
  // Anti-windup: with the pitch torque reported as not allocated (positive,
  // the direction the error pushes) the integral does not grow.
  law.reset();
  for (int i = 0; i < 1000; ++i) law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3, Vector3d(0, 0.01, 0));
  EXPECT_EQ(law.integral().y(), 0.0);
}

TEST(SlidingModeLaw, BoundaryLayerRemovesTheChattering) {
  // Hold a small attitude error at the surface and count torque sign flips on
  // roll: with sign(s) the torque switches every few ticks (the seed's
  // chattering), with the boundary layer it settles.
  const kestrel::ChainConfig c = ardrone();
  const kestrel::RigidBody body(c.nominal.mass, c.nominal.inertia(), c.nominal.gravity);
  int flips[2] = {0, 0};
  for (int variant = 0; variant < 2; ++variant) {
    kestrel::SlidingModeParams p = c.attitude.sliding_mode;
    if (variant == 0) p.boundary_layer.setZero();
    kestrel::SlidingModeLaw law(p, c.nominal.inertia());
    kestrel::RigidBodyState s;
    s.attitude = Quaterniond(AngleAxisd(20.0 * kDeg, Vector3d::UnitX()));
    kestrel::AttitudeReference ref;
    kestrel::BodyWrench w;
    double last = 0.0;
    for (int i = 0; i < 3000; ++i) {
      w.torque_body = law.update(s.attitude, s.angular_velocity, ref, 1e-3).torque;
      if (i > 1500 && w.torque_body.x() * last < 0.0) ++flips[variant];
      last = w.torque_body.x();
      s = body.step(s, w, 1e-3);
    }
    EXPECT_LT(angleBetween(s.attitude, ref.attitude), 0.5 * kDeg) << (variant ? "boundary layer" : "sign");
  }
  EXPECT_GT(flips[0], 100) << "sign(s) chatters ([mishra2017] figure 3.12)";
  EXPECT_LT(flips[1], 5) << "the boundary layer does not";
}

TEST(GeometricLaw, FeedForwardTracksARotatingReferenceExactly) {
  // Reference spinning about body z at 1 rad/s with zero error at the start:
  // with the rate feed-forward the error stays at zero.
  const kestrel::ChainConfig c = ardrone();
  kestrel::GeometricLaw law(c.attitude.geometric, c.nominal.inertia());
  const kestrel::RigidBody body(c.nominal.mass, c.nominal.inertia(), c.nominal.gravity);
  kestrel::RigidBodyState s;
  s.angular_velocity = Vector3d(0.0, 0.0, 1.0);
  kestrel::BodyWrench w;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    kestrel::AttitudeReference ref;
    ref.attitude = Quaterniond(AngleAxisd(1e-3 * i, Vector3d::UnitZ()));
    ref.angular_velocity = Vector3d(0.0, 0.0, 1.0);
    worst = std::max(worst, angleBetween(s.attitude, ref.attitude));
    w.torque_body = law.update(s.attitude, s.angular_velocity, ref, 1e-3).torque;
    s = body.step(s, w, 1e-3);
  }
  EXPECT_LT(worst, 1e-6) << "rad";
}

TEST(ReducedAttitudeLaw, NearHoverItIsSchoellig2021sKinematicInversion) {
  // Small tilt: the outer loop's roll/pitch rates are [schoellig2021]'s
  // (1/R33) [R21, -R11; R22, -R12] [R13_dot; R23_dot] with first-order R13, R23.
  const kestrel::ChainConfig c = ardrone();
  kestrel::ReducedAttitudeLaw law(c.attitude.reduced_attitude, c.nominal.inertia());
  const Quaterniond q = kestrel::quaternionFromEuler(Vector3d(3.0 * kDeg, -2.0 * kDeg, 0.3));
  kestrel::AttitudeReference ref;
  ref.attitude = kestrel::quaternionFromEuler(Vector3d(-1.0 * kDeg, 4.0 * kDeg, 0.3));
  law.update(q, Vector3d::Zero(), ref, 1e-3);
  const Eigen::Matrix3d r = q.toRotationMatrix(), rd = ref.attitude.toRotationMatrix();
  const double tau = c.attitude.reduced_attitude.tilt_time_constant;
  const double r13 = (rd(0, 2) - r(0, 2)) / tau, r23 = (rd(1, 2) - r(1, 2)) / tau;
  EXPECT_NEAR(law.rateSetpoint().x(), (r(1, 0) * r13 - r(0, 0) * r23) / r(2, 2), 1e-12);
  EXPECT_NEAR(law.rateSetpoint().y(), (r(1, 1) * r13 - r(0, 1) * r23) / r(2, 2), 1e-12);
}

TEST(IndiLaw, TheIncrementCancelsAnUnknownConstantTorqueExactly) {
  // An unknown torque d holds the vehicle against actuators that produce
  // u0 = -d (at rest, constant rate): with the filters settled, the next
  // command is J nu - d, so that J w_dot = tau + d = J nu exactly, nu being
  // the PD's demand (quaternion_pd's torque at zero rate: J nu).
  const kestrel::ChainConfig c = ardrone();
  kestrel::IndiLaw law(c.attitude.indi, c.nominal.inertia());
  const Vector3d d(0.013, -0.021, 0.004);  // [N m]
  kestrel::AttitudeReference level;
  for (int i = 0; i < 3000; ++i) {
    law.setAchievedTorque(-d);  // a perfect actuator model: what the rotors produce
    ASSERT_TRUE(law.update(Quaterniond::Identity(), Vector3d::Zero(), level, 1e-3).ok);
  }
  EXPECT_NEAR(law.angularAcceleration().norm(), 0.0, 1e-12);
  kestrel::AttitudeReference ref;
  ref.attitude = kestrel::quaternionFromEuler(Vector3d(2.0 * kDeg, -1.0 * kDeg, 3.0 * kDeg));
  ref.angular_acceleration = Vector3d(0.5, -0.2, 0.1);
  law.setAchievedTorque(-d);
  const Vector3d tau = law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3).torque;
  kestrel::QuaternionPdParams pd;
  pd.natural_frequency = c.attitude.indi.natural_frequency;
  pd.damping = c.attitude.indi.damping;
  pd.max_rate = c.attitude.indi.max_rate;
  kestrel::QuaternionPdLaw reference(pd, c.nominal.inertia());
  const Vector3d j_nu = reference.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3).torque;
  EXPECT_LT((tau + d - j_nu).norm(), 1e-12 * j_nu.norm()) << "tau + d = " << (tau + d).transpose()
                                                           << ", J nu = " << j_nu.transpose();
  // The body then accelerates as nu asks, the unknown torque included.
  const kestrel::RigidBody body(c.nominal.mass, c.nominal.inertia(), c.nominal.gravity);
  kestrel::RigidBodyState s;
  kestrel::BodyWrench w;
  w.torque_body = tau + d;
  const kestrel::RigidBodyState next = body.step(s, w, 1e-6);
  EXPECT_LT((c.nominal.inertia() * next.angular_velocity / 1e-6 - j_nu).norm(), 1e-6 * j_nu.norm());
}

TEST(IndiLaw, RejectsATorqueStepFasterThanQuaternionPd) {
  // The rigid body hovering level; at 0.2 s an unknown 0.02 N m roll and
  // -0.01 N m pitch torque (a c.g. shift, a damaged propeller) steps in. The
  // rotors follow the command through a 20 ms lag (the ESC speed loop), and
  // INDI reads the produced torque (as from the rotor speeds). quaternion_pd
  // holds a steady error d / (J wn^2) (about 2 degrees); INDI returns to the
  // reference, with a smaller peak.
  const kestrel::ChainConfig c = ardrone();
  const kestrel::RigidBody body(c.nominal.mass, c.nominal.inertia(), c.nominal.gravity);
  const Vector3d d(0.02, -0.01, 0.0);
  auto fly = [&](AttitudeLawType type, double& peak, double& at_end) {
    auto law = kestrel::makeAttitudeLaw(type, c.attitude, c.nominal.inertia());
    kestrel::RigidBodyState s;
    Vector3d produced = Vector3d::Zero();
    const double alpha = 1.0 - std::exp(-1e-3 / 0.02);
    kestrel::AttitudeReference level;
    peak = 0.0;
    for (int i = 0; i < 1500; ++i) {
      law->setAchievedTorque(produced);
      const kestrel::AttitudeLawOutput u = law->update(s.attitude, s.angular_velocity, level, 1e-3);
      EXPECT_TRUE(u.ok);
      produced += alpha * (u.torque - produced);
      kestrel::BodyWrench w;
      w.torque_body = produced + (i >= 200 ? d : Vector3d::Zero());
      s = body.step(s, w, 1e-3);
      peak = std::max(peak, angleBetween(s.attitude, level.attitude));
    }
    at_end = angleBetween(s.attitude, level.attitude);
  };
  double pd_peak = 0.0, pd_end = 0.0, indi_peak = 0.0, indi_end = 0.0;
  fly(AttitudeLawType::kQuaternionPd, pd_peak, pd_end);
  fly(AttitudeLawType::kIndi, indi_peak, indi_end);
  std::printf("torque step: quaternion_pd peak %.3f deg, after 1.3 s %.3f deg; indi peak %.3f deg, after 1.3 s %.4f deg\n",
              pd_peak / kDeg, pd_end / kDeg, indi_peak / kDeg, indi_end / kDeg);
  EXPECT_GT(pd_end, 1.0 * kDeg) << "quaternion_pd has no integral: a steady error";
  EXPECT_LT(indi_end, 0.02 * pd_end) << "INDI cancels the torque";
  EXPECT_LT(indi_peak, 0.5 * pd_peak);
}

TEST(IndiLaw, RefusesANonFiniteAchievedTorqueAndRecovers) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::IndiLaw law(c.attitude.indi, c.nominal.inertia());
  kestrel::AttitudeReference ref;
  ref.attitude = Quaterniond(AngleAxisd(1.0 * kDeg, Vector3d::UnitX()));
  law.setAchievedTorque(Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  const kestrel::AttitudeLawOutput bad = law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.torque.norm(), 0.0);
  law.setAchievedTorque(Vector3d::Zero());
  const kestrel::AttitudeLawOutput good = law.update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3);
  EXPECT_TRUE(good.ok);
  EXPECT_GT(good.torque.x(), 0.0);
  EXPECT_TRUE(good.torque.allFinite());
  // The others ignore it.
  auto pd = kestrel::makeAttitudeLaw(AttitudeLawType::kQuaternionPd, c.attitude, c.nominal.inertia());
  pd->setAchievedTorque(Vector3d::Constant(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(pd->update(Quaterniond::Identity(), Vector3d::Zero(), ref, 1e-3).ok);
}

TEST(IndiLaw, FilterIsTheExactSecondOrderStepResponse) {
  // wf = 50 rad/s, zeta = 0.7: the unit step response of the continuous
  // filter, sampled at 1 ms (zero-order hold is exact for a held step).
  kestrel::SecondOrderLowPass3 f(50.0, 0.7);
  f.reset(Vector3d::Zero());
  const double wn = 50.0, z = 0.7, wd = wn * std::sqrt(1.0 - z * z);
  for (int k = 1; k <= 200; ++k) {
    f.update(Vector3d::Ones(), 1e-3);
    const double t = 1e-3 * k;
    const double x = 1.0 - std::exp(-z * wn * t) * (std::cos(wd * t) + z * wn / wd * std::sin(wd * t));
    const double v = std::exp(-z * wn * t) * (wn * wn / wd) * std::sin(wd * t);
    ASSERT_NEAR(f.value().x(), x, 1e-12) << "t = " << t;
    ASSERT_NEAR(f.rate().y(), v, 1e-9) << "t = " << t;
  }
}

TEST(EulerAngles, KinematicsRoundTrip) {
  Lcg rng{5};
  for (int i = 0; i < 50; ++i) {
    const Quaterniond q = rng.rotation();
    const Vector3d e = kestrel::eulerFromQuaternion(q);
    EXPECT_LT(angleBetween(kestrel::quaternionFromEuler(e), q), 1e-9);
    const Vector3d w = rng.direction();
    if (std::abs(std::cos(e.y())) > 0.1) {
      EXPECT_NEAR((kestrel::eulerRateMatrix(e) * kestrel::eulerRates(e, w) - w).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(kestrel::wrapAngle(3.0 * M_PI), M_PI);
  EXPECT_NEAR(kestrel::wrapAngle(-3.5 * M_PI), 0.5 * M_PI, 1e-12);
}

}  // namespace
