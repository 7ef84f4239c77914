// Mixer: allocation matrix from rotor geometry, exact unsaturated cases,
// saturation priority (roll/pitch, then collective, then yaw) and the
// invariants of every allocation.
//
// AR.Drone numbers used below (config/vehicles/ardrone.yaml):
//   k_F = 5.7231e-6, k_M = 1.7169e-7, r = k_M / k_F = 0.0299995 m
//   lo = k_F (0.724 * 5 + 125.9)^2   = 0.0960075 N  (minimum rotor thrust)
//   hi = k_F (0.724 * 500 + 125.9)^2 = 1.3623634 N  (maximum rotor thrust)
//   "+" frame: rotor 1 (0.18, 0) cw, 2 (0, -0.18) ccw, 3 (-0.18, 0) cw, 4 (0, 0.18) ccw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "kestrel/attitude/mixer.hpp"
#include "kestrel_config/config.hpp"

namespace {

using kestrel::AllocationResult;
using kestrel::Mixer;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kConfigDir + "/vehicles/ardrone.yaml"); }

Mixer ardroneMixer(const kestrel::VehicleParams& v) { return Mixer(v, v.minRotorThrust(), v.maxRotorThrust()); }

double yawPerThrust(const kestrel::VehicleParams& v) { return v.torque_coefficient / v.thrust_coefficient; }

void expectInvariants(const Mixer& m, const Eigen::Vector4d& u, const AllocationResult& a, double lo, double hi) {
  ASSERT_EQ(a.rotor_thrusts.size(), m.allocationMatrix().cols());
  EXPECT_NEAR((a.achieved - m.allocationMatrix() * a.rotor_thrusts).norm(), 0.0, 1e-12) << "achieved = A T";
  EXPECT_NEAR((a.unallocated - (u - a.achieved)).norm(), 0.0, 1e-12) << "unallocated = demand - achieved";
  for (Eigen::Index i = 0; i < a.rotor_thrusts.size(); ++i) {
    EXPECT_GE(a.rotor_thrusts[i], lo) << "rotor " << i + 1 << " for demand " << u.transpose();
    EXPECT_LE(a.rotor_thrusts[i], hi) << "rotor " << i + 1 << " for demand " << u.transpose();
  }
}

TEST(Mixer, AllocationMatrixFromPlusGeometry) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double r = yawPerThrust(v);
  Eigen::Matrix4d expected;
  expected << 1.0, 1.0, 1.0, 1.0,       // T = sum T_i
      0.0, -0.18, 0.0, 0.18,            // tau_x = y_i T_i
      -0.18, 0.0, 0.18, 0.0,            // tau_y = -x_i T_i
      r, -r, r, -r;                     // tau_z = -spin_i r T_i  (1, 3 cw: spin -1)
  ASSERT_EQ(m.allocationMatrix().rows(), 4);
  ASSERT_EQ(m.allocationMatrix().cols(), 4);
  EXPECT_NEAR((m.allocationMatrix() - expected).norm(), 0.0, 1e-15) << "\n" << m.allocationMatrix();
  EXPECT_NEAR(r, 0.0299995, 1e-7);
  EXPECT_NEAR((m.allocationMatrix() * m.inverse() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-12);
}

TEST(Mixer, UnsaturatedHandComputedCases) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  const double r = yawPerThrust(v);

  // Pure collective 4 N: 1 N on each rotor.
  {
    const Eigen::Vector4d u(4.0, 0.0, 0.0, 0.0);
    const AllocationResult a = m.allocate(u);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.rotor_thrusts[i], 1.0, 1e-12) << "rotor " << i + 1;
    EXPECT_FALSE(a.saturated);
    EXPECT_NEAR(a.unallocated.norm(), 0.0, 1e-12);
    expectInvariants(m, u, a, lo, hi);
  }
  // Collective 3.2 N + roll 0.018 N m. Collective: 0.8 N each. Roll uses
  // rotors 2 and 4 only: tau_x = 0.18 (T4 - T2) = 0.018 => T4 - T2 = 0.1,
  // symmetric about 0.8: T2 = 0.8 - 0.05 = 0.75, T4 = 0.8 + 0.05 = 0.85.
  {
    const Eigen::Vector4d u(3.2, 0.018, 0.0, 0.0);
    const AllocationResult a = m.allocate(u);
    EXPECT_NEAR(a.rotor_thrusts[0], 0.80, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[1], 0.75, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[2], 0.80, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[3], 0.85, 1e-12);
    EXPECT_FALSE(a.saturated);
    EXPECT_NEAR((a.achieved - u).norm(), 0.0, 1e-12);
    expectInvariants(m, u, a, lo, hi);
  }
  // Collective 3.2 N + pitch 0.018 N m: tau_y = 0.18 (T3 - T1) = 0.018 =>
  // T1 = 0.75, T3 = 0.85 (back up, front down: positive pitch about body +y is nose down).
  {
    const Eigen::Vector4d u(3.2, 0.0, 0.018, 0.0);
    const AllocationResult a = m.allocate(u);
    EXPECT_NEAR(a.rotor_thrusts[0], 0.75, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[1], 0.80, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[2], 0.85, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[3], 0.80, 1e-12);
    expectInvariants(m, u, a, lo, hi);
  }
  // Collective 3.2 N + yaw 0.006 N m: tau_z = r (T1 + T3 - T2 - T4) with
  // +d on the cw pair 1, 3 and -d on the ccw pair 2, 4: 4 r d = 0.006,
  // d = 0.006 / (4 * 0.0299995) = 0.0500009 N: T1 = T3 = 0.8500009, T2 = T4 = 0.7499991.
  {
    const Eigen::Vector4d u(3.2, 0.0, 0.0, 0.006);
    const AllocationResult a = m.allocate(u);
    const double d = 0.006 / (4.0 * r);
    EXPECT_NEAR(d, 0.0500009, 1e-7);
    EXPECT_NEAR(a.rotor_thrusts[0], 0.8 + d, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[1], 0.8 - d, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[2], 0.8 + d, 1e-12);
    EXPECT_NEAR(a.rotor_thrusts[3], 0.8 - d, 1e-12);
    EXPECT_FALSE(a.saturated);
    EXPECT_NEAR((a.achieved - u).norm(), 0.0, 1e-12);
    expectInvariants(m, u, a, lo, hi);
  }
}

TEST(Mixer, RollBeyondTheRotorsIsScaledToTheLimit) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  // tau_x = 0.5 N m needs T4 - T2 = 2.78 N > hi - lo = 1.2664 N.
  const Eigen::Vector4d u(3.2, 0.5, 0.0, 0.0);
  const AllocationResult a = m.allocate(u);
  EXPECT_TRUE(a.saturated);
  // Largest roll the rotors can give: 0.18 (hi - lo) = 0.227944 N m, with
  // rotor 2 at its minimum and rotor 4 at its maximum.
  EXPECT_NEAR(a.achieved[1], 0.18 * (hi - lo), 1e-12);
  EXPECT_NEAR(a.achieved[1], 0.227944, 1e-6);
  EXPECT_NEAR(a.rotor_thrusts[1], lo, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[3], hi, 1e-12);
  EXPECT_NEAR(a.achieved[2], 0.0, 1e-12) << "no pitch appears";
  EXPECT_NEAR(a.unallocated[1], 0.5 - 0.18 * (hi - lo), 1e-12);
  expectInvariants(m, u, a, lo, hi);
}

TEST(Mixer, SaturatedRollKeepsTheCollective) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  const Eigen::Vector4d u(3.2, 0.5, 0.0, 0.0);
  const AllocationResult a = m.allocate(u);
  // Priority (mixer.hpp): roll/pitch, then collective, then yaw. With T2 = lo
  // and T4 = hi for the maximum roll, rotors 1 and 3 are still free: the
  // collective 3.2 N is reachable with T1 = T3 = (3.2 - lo - hi) / 2 = 0.8708 N,
  // at the price of a yaw torque r (T1 + T3 - T2 - T4) = 0.0085 N m (lowest priority).
  EXPECT_NEAR(a.achieved[0], 3.2, 1e-9);
  EXPECT_NEAR(a.achieved[1], 0.18 * (hi - lo), 1e-9);
  EXPECT_NEAR(a.achieved[2], 0.0, 1e-9);
  expectInvariants(m, u, a, lo, hi);
}

TEST(Mixer, CollectivePlusYawOverLimitReducesYawOnly) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  const double r = yawPerThrust(v);
  // Collective 5.2 N (1.3 N each) + roll 0.018 (T2 -0.05, T4 +0.05) + yaw
  // 0.012 N m (full share d = 0.012 / (4 r) = 0.1 N: +d on 1, 3, -d on 2, 4).
  // Full yaw would put T1 = T3 = 1.4 N > hi = 1.36236 N, so only the share
  // s = (hi - 1.3) / d = 0.6236 of the yaw fits; roll, pitch and collective stay exact.
  const Eigen::Vector4d u(5.2, 0.018, 0.0, 0.012);
  const AllocationResult a = m.allocate(u);
  const double d = 0.012 / (4.0 * r);
  const double s = (hi - 1.3) / d;
  EXPECT_NEAR(s, 0.6236, 1e-3);
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.achieved[0], 5.2, 1e-12) << "collective kept";
  EXPECT_NEAR(a.achieved[1], 0.018, 1e-12) << "roll kept";
  EXPECT_NEAR(a.achieved[2], 0.0, 1e-12) << "pitch kept";
  EXPECT_NEAR(a.achieved[3], s * 0.012, 1e-12) << "yaw reduced";
  EXPECT_NEAR(a.unallocated[3], (1.0 - s) * 0.012, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[0], hi, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[1], 1.25 - s * d, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[2], hi, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[3], 1.35 - s * d, 1e-12);
  expectInvariants(m, u, a, lo, hi);
}

uint64_t g_lcg = 0x9e3779b97f4a7c15ull;
double uniform(double a, double b) {
  g_lcg = g_lcg * 6364136223846793005ull + 1442695040888963407ull;
  return a + (b - a) * static_cast<double>(g_lcg >> 11) / 9007199254740992.0;
}

TEST(Mixer, InvariantsOverManyDemands) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  int saturated = 0;
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector4d u(uniform(0.0, 6.0), uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.05, 0.05));
    const AllocationResult a = m.allocate(u);
    expectInvariants(m, u, a, lo, hi);
    if (a.saturated) {
      ++saturated;
    } else {
      EXPECT_NEAR((a.achieved - u).norm(), 0.0, 1e-12) << "not saturated, yet demand " << u.transpose() << " not met";
    }
    // A demand the rotors cannot produce must be flagged.
    const Eigen::VectorXd direct = m.inverse() * u;
    if (direct.minCoeff() < lo - 1e-12 || direct.maxCoeff() > hi + 1e-12) {
      EXPECT_TRUE(a.saturated) << "infeasible demand " << u.transpose();
    }
    if (HasFailure()) break;
  }
  EXPECT_GT(saturated, 100) << "the sample covers saturated demands";
  EXPECT_LT(saturated, 2000) << "the sample covers unsaturated demands";
}

TEST(Mixer, FeasibleDemandIsAllocatedExactly) {
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double lo = v.minRotorThrust(), hi = v.maxRotorThrust();
  const double r = yawPerThrust(v);
  // Collective 2.0 N (0.5 each), roll -0.18 N m (T2 +0.5, T4 -0.5), yaw
  // -0.03 N m (d = 0.03 / (4 r) = 0.2500044: -d on 1, 3, +d on 2, 4):
  // T = (0.25, 1.25, 0.25, 0.25), all inside [0.096, 1.362]: the rotors can
  // produce this demand exactly.
  const Eigen::Vector4d u(2.0, -0.18, 0.0, -0.03);
  const double d = 0.03 / (4.0 * r);
  const Eigen::Vector4d exact(0.5 - d, 0.5 + 0.5 + d, 0.5 - d, 0.5 - 0.5 + d);
  ASSERT_GE(exact.minCoeff(), lo);
  ASSERT_LE(exact.maxCoeff(), hi);
  ASSERT_NEAR((m.allocationMatrix() * exact - u).norm(), 0.0, 1e-12);
  const AllocationResult a = m.allocate(u);
  expectInvariants(m, u, a, lo, hi);
  EXPECT_FALSE(a.saturated);
  EXPECT_NEAR((a.rotor_thrusts - Eigen::VectorXd(exact)).norm(), 0.0, 1e-9);
}

TEST(Mixer, XFrameComesFromGeometry) {
  kestrel::VehicleParams v = ardrone();
  const double a = 0.18 / std::sqrt(2.0);  // 0.127279 m, arms at 45 degrees
  v.rotors = {{{a, a, 0.0}, -1}, {{a, -a, 0.0}, 1}, {{-a, -a, 0.0}, -1}, {{-a, a, 0.0}, 1}};
  ASSERT_TRUE(v.validate().ok()) << v.validate().summary();
  const Mixer m = ardroneMixer(v);
  const double r = yawPerThrust(v);
  Eigen::Matrix4d expected;
  expected << 1, 1, 1, 1,  //
      a, -a, -a, a,        // tau_x = y_i T_i
      -a, -a, a, a,        // tau_y = -x_i T_i
      r, -r, r, -r;
  EXPECT_NEAR((m.allocationMatrix() - expected).norm(), 0.0, 1e-15) << "\n" << m.allocationMatrix();
  // Roll 0.018 N m on 3.2 N: every rotor takes part, tau_x = a (T1 - T2 - T3 + T4)
  // = 4 a d => d = 0.018 / (4 * 0.127279) = 0.0353553 N: left rotors 1, 4 up, right 2, 3 down.
  const Eigen::Vector4d u(3.2, 0.018, 0.0, 0.0);
  const AllocationResult res = m.allocate(u);
  const double d = 0.018 / (4.0 * a);
  EXPECT_NEAR(d, 0.0353553, 1e-7);
  EXPECT_NEAR(res.rotor_thrusts[0], 0.8 + d, 1e-12);
  EXPECT_NEAR(res.rotor_thrusts[1], 0.8 - d, 1e-12);
  EXPECT_NEAR(res.rotor_thrusts[2], 0.8 - d, 1e-12);
  EXPECT_NEAR(res.rotor_thrusts[3], 0.8 + d, 1e-12);
  EXPECT_FALSE(res.saturated);
  expectInvariants(m, u, res, v.minRotorThrust(), v.maxRotorThrust());
}

}  // namespace

// [multicopter_tutorial]'s thrust/torque matrix Gamma, written in its body frame (z down,
// FRD) and in rotor speeds squared:
//   T0  = cT sum w_i^2
//   tau_x = -cT sum d_i sin(Phi_i) w_i^2,  tau_y = cT sum d_i cos(Phi_i) w_i^2,
//   tau_z = cQ sum sigma_i w_i^2
// with Phi_i the arm angle from body x towards body y (FRD) and sigma_i the
// rotor's torque sign. Kestrel works in FLU (y and z flipped), so
// Gamma = diag(1, 1, -1, -1) * A_FLU * cT, with rotor i at
// (d cos Phi_i, -d sin Phi_i) in FLU and spin_i = sigma_i.
TEST(Mixer, AllocationMatrixEqualsMulticopterTutorialGammaForPlusAndXFrames) {
  kestrel::VehicleParams v = ardrone();
  const double cT = v.thrust_coefficient, cQ = v.torque_coefficient, d = 0.18;
  for (const double offset : {0.0, M_PI / 4.0}) {  // "+" (Phi = 0, 90, 180, 270 deg) and "x" (45, 135, ...)
    Eigen::Matrix4d gamma;
    v.rotors.clear();
    for (int i = 0; i < 4; ++i) {
      const double phi = offset + i * M_PI / 2.0;
      const int sigma = (i % 2 == 0) ? 1 : -1;
      gamma.col(i) << cT, -cT * d * std::sin(phi), cT * d * std::cos(phi), cQ * sigma;
      v.rotors.push_back({Eigen::Vector3d(d * std::cos(phi), -d * std::sin(phi), 0.0), sigma});
    }
    ASSERT_TRUE(v.validate().ok()) << v.validate().summary();
    const Mixer m(v, v.minRotorThrust(), v.maxRotorThrust());
    const Eigen::Matrix4d frd = Eigen::Vector4d(1.0, 1.0, -1.0, -1.0).asDiagonal();
    const Eigen::Matrix4d ours = frd * m.allocationMatrix() * cT;
    EXPECT_LT((ours - gamma).cwiseAbs().maxCoeff(), 1e-18 + 1e-12 * gamma.cwiseAbs().maxCoeff())
        << (offset == 0.0 ? "+ frame" : "x frame") << "\nexpected ([multicopter_tutorial] Gamma)\n" << gamma << "\ngot\n" << ours;
    // For "+", with rotors 1 front, 2 at Phi = 90 deg, ... this is [multicopter_tutorial]'s
    // printed matrix [cT cT cT cT; 0 -d cT 0 d cT; d cT 0 -d cT 0; cQ -cQ cQ -cQ].
    if (offset == 0.0) {
      Eigen::Matrix4d printed;
      printed << cT, cT, cT, cT, 0, -d * cT, 0, d * cT, d * cT, 0, -d * cT, 0, cQ, -cQ, cQ, -cQ;
      EXPECT_LT((gamma - printed).cwiseAbs().maxCoeff(), 1e-18) << "the general formula reproduces the printed matrix";
    }
  }
}

TEST(Mixer, MinimumTotalThrustOnTheRigIsArDroneBacksteppingWithTheSmallestRotorAtItsMinimum) {
  // [ardrone_backstepping] eq. 21-23 for a pitch torque of 0.018 N m on the "+" AR.Drone:
  // tau_y = 0.18 (T3 - T1) (rotor 1 front, 3 back), so Ubar_1 = -0.05,
  // Ubar_3 = +0.05, Ubar_2 = Ubar_4 = 0. The least total thrust puts the
  // smallest rotor (front) at the motor's minimum T_min = 0.0957 N: T1 =
  // T_min, T2 = T4 = T_min + 0.05, T3 = T_min + 0.1, U1 = 4 T_min + 0.2.
  const kestrel::VehicleParams v = ardrone();
  const Mixer m = ardroneMixer(v);
  const double tmin = v.minRotorThrust();
  const AllocationResult a = m.allocateMinimumThrust(Eigen::Vector4d(99.0, 0.0, 0.018, 0.0));
  EXPECT_NEAR(a.rotor_thrusts[0], tmin, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[1], tmin + 0.05, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[2], tmin + 0.10, 1e-12);
  EXPECT_NEAR(a.rotor_thrusts[3], tmin + 0.05, 1e-12);
  EXPECT_NEAR(a.achieved[0], 4.0 * tmin + 0.2, 1e-12) << "total thrust";
  EXPECT_NEAR(a.achieved[2], 0.018, 1e-12) << "the torque is produced";
  EXPECT_FALSE(a.saturated);
  // No torque: every rotor at the minimum.
  const AllocationResult idle = m.allocateMinimumThrust(Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(idle.rotor_thrusts[i], tmin, 1e-12);
  // More torque than the rotors have: cut as in allocate(), and reported.
  const AllocationResult big = m.allocateMinimumThrust(Eigen::Vector4d(0.0, 0.0, 5.0, 0.0));
  EXPECT_TRUE(big.saturated);
  EXPECT_GT(big.unallocated[2], 0.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(big.rotor_thrusts[i], tmin - 1e-12);
    EXPECT_LE(big.rotor_thrusts[i], v.maxRotorThrust() + 1e-12);
  }
}
