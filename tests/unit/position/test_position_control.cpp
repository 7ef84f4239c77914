// PD position controller (thrust vector, tilt and thrust limits) and the
// per-rotor ESC speed loop on a first-order motor.
//
// AR.Drone numbers (config/): m = 0.335 kg, g = 9.81, max_tilt = 35 deg,
// max_horizontal_accel = 6, max_up_accel = 6, max_down_accel = 5, kp = wn^2
// = (4.84, 4.84, 9), collective limits 4 * 0.0960075 = 0.38403 N and
// 4 * 1.3623634 = 5.44945 N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#include "kestrel/esc/esc_speed_loop.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/common/euler_angles.hpp"
#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/common/so3.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/common/so3.hpp"
#include "kestrel_config/config.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::PdPositionController;
using kestrel::PositionEstimate;
using kestrel::PositionReference;
using kestrel::ThrustCommand;

constexpr double kDeg = M_PI / 180.0;
const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::ChainConfig ardrone() {
  return kestrel_config::loadChain(kConfigDir + "/vehicles/ardrone.yaml", kConfigDir + "/controllers/ardrone.yaml",
                                   kConfigDir + "/links.yaml");
}

double minThrust(const kestrel::VehicleParams& v) { return 4.0 * v.minRotorThrust(); }
double maxThrust(const kestrel::VehicleParams& v) { return 4.0 * v.maxRotorThrust(); }

PdPositionController controller(const kestrel::ChainConfig& c, const kestrel::PdPositionParams& p) {
  return PdPositionController(p, c.nominal.mass, c.nominal.gravity, minThrust(c.nominal), maxThrust(c.nominal));
}

Vector3d bodyZ(const ThrustCommand& cmd) { return cmd.attitude * Vector3d::UnitZ(); }
double tiltOf(const ThrustCommand& cmd) { return std::acos(std::clamp(bodyZ(cmd).z(), -1.0, 1.0)); }
double verticalThrust(const ThrustCommand& cmd) { return cmd.thrust * bodyZ(cmd).z(); }

TEST(PdPositionController, HoverWithZeroErrorCommandsWeightAndLevel) {
  const kestrel::ChainConfig c = ardrone();
  PdPositionController ctl = controller(c, c.position);
  PositionEstimate x;
  x.position = {1.0, -2.0, 1.5};
  PositionReference ref;
  ref.position = x.position;
  ref.yaw = 0.7;
  const ThrustCommand cmd = ctl.update(x, ref);
  EXPECT_NEAR(cmd.thrust, 0.335 * 9.81, 1e-12);  // 3.28635 N
  EXPECT_NEAR((bodyZ(cmd) - Vector3d::UnitZ()).norm(), 0.0, 1e-12) << "level";
  EXPECT_NEAR(kestrel::yawOf(cmd.attitude), 0.7, 1e-12);
  EXPECT_NEAR(cmd.acceleration_cmd.norm(), 0.0, 1e-12);
  // The feed-forward acceleration is passed through: 1 m/s^2 up -> m (g + 1).
  ref.acceleration = {0.0, 0.0, 1.0};
  EXPECT_NEAR(ctl.update(x, ref).thrust, 0.335 * 10.81, 1e-12);
}

TEST(PdPositionController, HorizontalErrorIsLimitedVerticalFirst) {
  const kestrel::ChainConfig c = ardrone();
  const double m = c.nominal.mass, g = c.nominal.gravity, tilt_max = c.position.max_tilt;
  ASSERT_NEAR(tilt_max, 35.0 * kDeg, 1e-12);
  PdPositionController ctl = controller(c, c.position);
  PositionEstimate x;
  x.position = {0.0, 0.0, 1.0};

  // A: 10 m along x, no vertical error: kp 10 = 48.4 m/s^2 cut to the
  // acceleration bound 6 (g tan 35 deg = 6.869 is looser): tilt atan(6 / 9.81) = 31.45 deg.
  {
    PositionReference ref;
    ref.position = {10.0, 0.0, 1.0};
    const ThrustCommand cmd = ctl.update(x, ref);
    EXPECT_NEAR(cmd.acceleration_cmd.x(), 6.0, 1e-12);
    EXPECT_NEAR(tiltOf(cmd), std::atan(6.0 / g), 1e-9);
    EXPECT_LE(tiltOf(cmd), tilt_max + 1e-9);
    EXPECT_NEAR(verticalThrust(cmd), m * g, 1e-9);
    EXPECT_NEAR(cmd.thrust, m * std::sqrt(36.0 + g * g), 1e-9);  // 3.85229 N
    EXPECT_GT(bodyZ(cmd).x(), 0.0) << "tilts towards the goal";
    EXPECT_NEAR(bodyZ(cmd).y(), 0.0, 1e-12);
  }
  // B: (10, -10) m and 2 m too high: a_z = 9 * (-2) = -18 cut to -5; at the
  // vertical demand g - 5 = 4.81 the tilt bound 4.81 tan 35 deg = 3.368 m/s^2
  // is tighter than 6: tilt exactly 35 deg, vertical thrust m (g - 5) = 1.61135 N.
  {
    PositionReference ref;
    ref.position = {10.0, -10.0, -1.0};
    const ThrustCommand cmd = ctl.update(x, ref);
    EXPECT_NEAR(cmd.acceleration_cmd.z(), -5.0, 1e-12);
    EXPECT_NEAR(cmd.acceleration_cmd.head<2>().norm(), (g - 5.0) * std::tan(tilt_max), 1e-12);
    EXPECT_LE(tiltOf(cmd), tilt_max + 1e-9);
    EXPECT_NEAR(tiltOf(cmd), tilt_max, 1e-9);
    EXPECT_NEAR(verticalThrust(cmd), m * (g - 5.0), 1e-9);
    EXPECT_NEAR(cmd.thrust, m * (g - 5.0) / std::cos(tilt_max), 1e-9);
    EXPECT_NEAR(bodyZ(cmd).x(), -bodyZ(cmd).y(), 1e-12) << "along the (1, -1) error";
  }
  // C: a looser acceleration bound leaves the tilt bound active at a_z = 0.
  {
    kestrel::PdPositionParams p = c.position;
    p.max_horizontal_accel = 50.0;
    PdPositionController loose = controller(c, p);
    PositionReference ref;
    ref.position = {0.0, 8.0, 1.0};
    const ThrustCommand cmd = loose.update(x, ref);
    EXPECT_NEAR(tiltOf(cmd), tilt_max, 1e-9);
    EXPECT_NEAR(verticalThrust(cmd), m * g, 1e-9);
    EXPECT_NEAR(cmd.acceleration_cmd.y(), g * std::tan(tilt_max), 1e-12);  // 6.869 m/s^2
  }
  // D: pure climb demand cut to max_up_accel: m (g + 6) = 5.29635 N < 5.44945 N.
  {
    PositionReference ref;
    ref.position = {0.0, 0.0, 3.0};
    const ThrustCommand cmd = ctl.update(x, ref);
    EXPECT_NEAR(cmd.thrust, m * (g + 6.0), 1e-12);
    EXPECT_NEAR(tiltOf(cmd), 0.0, 1e-9);
  }
}

TEST(PdPositionController, ThrustStaysWithinLimits) {
  const kestrel::ChainConfig c = ardrone();
  PdPositionController ctl = controller(c, c.position);
  const double lo = minThrust(c.nominal), hi = maxThrust(c.nominal);
  uint64_t s = 12345;
  auto uniform = [&s](double a, double b) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return a + (b - a) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  int at_max = 0;
  for (int n = 0; n < 2000; ++n) {
    PositionEstimate x;
    x.position = {uniform(-5, 5), uniform(-5, 5), uniform(0, 3)};
    x.velocity = {uniform(-4, 4), uniform(-4, 4), uniform(-4, 4)};
    PositionReference ref;
    ref.position = {uniform(-5, 5), uniform(-5, 5), uniform(0, 3)};
    ref.acceleration = {uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)};
    ref.yaw = uniform(-M_PI, M_PI);
    const ThrustCommand cmd = ctl.update(x, ref);
    ASSERT_GE(cmd.thrust, lo) << "case " << n;
    ASSERT_LE(cmd.thrust, hi) << "case " << n;
    ASSERT_LE(tiltOf(cmd), c.position.max_tilt + 1e-9) << "case " << n;
    if (cmd.thrust == hi) ++at_max;
  }
  EXPECT_GT(at_max, 0) << "the sample reaches the upper thrust limit";
}

TEST(PdPositionController, VerticalThrustKeptWhenCollectiveSaturates) {
  const kestrel::ChainConfig c = ardrone();
  const double m = c.nominal.mass, g = c.nominal.gravity, hi = maxThrust(c.nominal);
  PdPositionController ctl = controller(c, c.position);
  PositionEstimate x;
  x.position = {0.0, 0.0, 1.0};
  PositionReference ref;
  ref.position = {10.0, 0.0, 3.0};  // climb (a_z = 6) and a 10 m horizontal error (a_x = 6)
  const ThrustCommand cmd = ctl.update(x, ref);
  // m |(6, 0, 15.81)| = 5.6650 N > 5.44945 N. Vertical first (position_control.hpp)
  // keeps m (g + 6) = 5.29635 N vertical and cuts the horizontal part to
  // sqrt(5.44945^2 - 5.29635^2) = 1.2826 N.
  EXPECT_NEAR(cmd.thrust, hi, 1e-12);
  EXPECT_NEAR(verticalThrust(cmd), m * (g + 6.0), 1e-9);
  EXPECT_NEAR(cmd.thrust * bodyZ(cmd).head<2>().norm(), std::sqrt(hi * hi - std::pow(m * (g + 6.0), 2)), 1e-9);
}

TEST(EscSpeedLoop, DisarmedStopsArmedIdles) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::EscSpeedLoop esc(c.esc);
  const kestrel::EscOutput off = esc.update(1.0, 300.0, false, 1e-3);
  EXPECT_EQ(off.command, 0.0);
  EXPECT_EQ(off.speed_setpoint, 0.0);
  const kestrel::EscOutput idle = esc.update(0.0, 0.0, true, 1e-3);
  EXPECT_EQ(idle.command, c.esc.idle_command);  // 5: feed-forward -125.9 / 0.724 = -173.9 clamped
  EXPECT_TRUE(idle.saturated);
  EXPECT_EQ(idle.speed_setpoint, 0.0);
  // Negative thrust is treated as zero.
  EXPECT_EQ(esc.update(-2.0, 0.0, true, 1e-3).command, c.esc.idle_command);
  // Armed at a feasible thrust: speed setpoint sqrt(T / k_F).
  EXPECT_NEAR(esc.update(0.9, 0.0, true, 1e-3).speed_setpoint, std::sqrt(0.9 / 5.7231e-6), 1e-9);
}

struct SpeedRun {
  double overshoot{0.0};          // beyond the setpoint, fraction of the step size
  double overshoot_of_sp{0.0};    // beyond the setpoint, fraction of the setpoint
  double worst_after_200ms{0.0};  // |w - w_sp| / w_sp from 0.2 s on
  double final_speed{0.0};
};

// Runs `seconds` of the ESC loop on the first-order rotor with a constant
// thrust setpoint, starting from speed w (updated in place).
SpeedRun runStep(kestrel::EscSpeedLoop& esc, const kestrel::MotorModel& rotor, double& w, double thrust,
                 double seconds, double k_F) {
  const double sp = std::sqrt(thrust / k_F);
  const double from = w;
  SpeedRun r;
  const int n = static_cast<int>(std::lround(seconds / 1e-3));
  for (int i = 1; i <= n; ++i) {
    const kestrel::EscOutput out = esc.update(thrust, w, true, 1e-3);
    w = rotor.step(w, out.command, 1e-3);
    const double beyond = (w - sp) * (sp > from ? 1.0 : -1.0);
    r.overshoot = std::max(r.overshoot, beyond / std::abs(sp - from));
    r.overshoot_of_sp = std::max(r.overshoot_of_sp, beyond / sp);
    if (i >= 200) r.worst_after_200ms = std::max(r.worst_after_200ms, std::abs(w - sp) / sp);
  }
  r.final_speed = w;
  return r;
}

// The speed loop is two-degree-of-freedom: feed-forward through the
// identified map plus a PI on (reference-model speed - measured speed). With
// the ESC's identification equal to the motor (first-order, same map, same
// lag) the motor follows the reference model exactly, the PI stays idle and a
// step has no overshoot at all; with a wrong identification the PI removes
// the offset (ModelMismatch below).

TEST(EscSpeedLoop, ThrustStepOnFirstOrderMotor) {
  const kestrel::ChainConfig c = ardrone();
  ASSERT_DOUBLE_EQ(c.esc.kp, 1.4);
  ASSERT_DOUBLE_EQ(c.esc.ki, 70.0);
  kestrel::EscSpeedLoop esc(c.esc);
  const kestrel::MotorModel rotor(c.truth.motor);
  const double k_F = c.esc.thrust_coefficient;
  double w = 0.0;
  runStep(esc, rotor, w, 0.6, 1.0, k_F);  // settle at sqrt(0.6 / k_F) = 323.79 rad/s
  ASSERT_NEAR(w, std::sqrt(0.6 / k_F), 1e-3 * std::sqrt(0.6 / k_F));
  const SpeedRun r = runStep(esc, rotor, w, 0.9, 0.5, k_F);  // to 396.56 rad/s
  EXPECT_LT(r.worst_after_200ms, 0.01) << "within 1 % of sqrt(0.9 / k_F) from 0.2 s on";
  EXPECT_LT(r.overshoot_of_sp, 0.05) << "peak above the setpoint, fraction of the setpoint";
  EXPECT_LT(r.overshoot, 1e-9) << "fraction of the 72.8 rad/s step: none with an exact model";
  EXPECT_NEAR(r.final_speed, std::sqrt(0.9 / k_F), 1e-6 * std::sqrt(0.9 / k_F)) << "integral removes the offset";
}

TEST(EscSpeedLoop, AntiWindupAfterSaturation) {
  const kestrel::ChainConfig c = ardrone();
  const kestrel::MotorModel rotor(c.truth.motor);
  const double k_F = c.esc.thrust_coefficient;
  kestrel::EscSpeedLoop esc(c.esc);
  double w = 0.0;
  runStep(esc, rotor, w, 0.9, 1.0, k_F);
  // 3 N per rotor needs 724 rad/s; the motor tops out at 487.9 rad/s.
  for (int i = 0; i < 1000; ++i) {
    const kestrel::EscOutput out = esc.update(3.0, w, true, 1e-3);
    w = rotor.step(w, out.command, 1e-3);
    if (i > 10) {
      ASSERT_EQ(out.command, c.esc.command_map.command_max) << "tick " << i;
      ASSERT_TRUE(out.saturated);
    }
  }
  EXPECT_NEAR(w, c.truth.motor.maxSpeed(), 1e-6);
  // Back in range: from 487.9 down to 396.56 rad/s. A wound-up integral
  // (1 s x 236 rad/s x ki 70 = 16500 command units) would hold the motor at
  // full speed for seconds; with conditional integration the response is the
  // one of an unsaturated step of the same size.
  const SpeedRun r = runStep(esc, rotor, w, 0.9, 0.5, k_F);
  EXPECT_LT(r.overshoot_of_sp, 0.05) << "dip below the setpoint, fraction of the setpoint";
  EXPECT_LT(r.worst_after_200ms, 0.01);
  EXPECT_LT(r.overshoot, 0.05) << "fraction of the 91.3 rad/s step";

  // Reference: the same 487.9 -> 396.56 step from a loop that was never saturated
  // (settled at the maximum speed through a feasible setpoint just below it).
  kestrel::EscSpeedLoop fresh(c.esc);
  double w2 = c.truth.motor.maxSpeed();
  const double t_max = k_F * w2 * w2;
  runStep(fresh, rotor, w2, t_max, 1.0, k_F);
  const SpeedRun ref = runStep(fresh, rotor, w2, 0.9, 0.5, k_F);
  EXPECT_NEAR(r.overshoot, ref.overshoot, 1e-3) << "saturation left no trace in the integral";
}

TEST(EscSpeedLoop, ModelMismatchIsCorrectedWithoutOvershoot) {
  // The motor is 10 % weaker and 30 % slower than the ESC's identification.
  const kestrel::ChainConfig c = ardrone();
  kestrel::MotorParams truth = c.truth.motor;
  truth.speed_per_command *= 0.9;
  truth.speed_at_zero_command *= 0.9;
  truth.time_constant_up *= 1.3;
  truth.time_constant_down *= 1.3;
  const kestrel::MotorModel rotor(truth);
  const double k_F = c.esc.thrust_coefficient;
  kestrel::EscSpeedLoop esc(c.esc);
  double w = 0.0;
  runStep(esc, rotor, w, 0.6, 1.0, k_F);
  const SpeedRun r = runStep(esc, rotor, w, 0.9, 1.0, k_F);
  EXPECT_LT(r.overshoot, 0.05) << "fraction of the step";
  EXPECT_NEAR(r.final_speed, std::sqrt(0.9 / k_F), 1e-4 * std::sqrt(0.9 / k_F)) << "the PI removes the model error";
}

}  // namespace

namespace {

TEST(LinearHoverPositionLaw, Mishra2017SmallAngleAttitudeAndCollective) {
  // [mishra2017] eq. 3.4-3.5 at yaw 0: phi_c = -y_ddot_c / g, theta_c = x_ddot_c / g,
  // u1 = m (g + z_ddot_c). A 0.1 m error in x and -0.05 m in y, z at the
  // reference: commanded accelerations kp e = 4.84 * (0.1, -0.05).
  const kestrel::ChainConfig c = ardrone();
  kestrel::PdPositionParams p = c.position;
  p.law = kestrel::PositionLawType::kLinearHover;
  p.integral_gain.setZero();
  auto law = kestrel::makePositionLaw(p, c.nominal.mass, c.nominal.gravity, 0.0, 100.0);
  kestrel::PositionEstimate x;
  x.position = {-0.1, 0.05, 1.0};
  kestrel::PositionReference ref;
  ref.position = {0.0, 0.0, 1.0};
  const kestrel::ThrustCommand u = law->update(x, ref, 0.01);
  const double g = c.nominal.gravity, kp = 2.2 * 2.2;
  const Eigen::Vector3d rpy = kestrel::eulerFromQuaternion(u.attitude);
  EXPECT_NEAR(rpy.x(), -(kp * -0.05) / g, 1e-12) << "roll";
  EXPECT_NEAR(rpy.y(), kp * 0.1 / g, 1e-12) << "pitch";
  EXPECT_NEAR(u.thrust, c.nominal.mass * g, 1e-12);
}

TEST(PdPositionController, IntegralRemovesAWeightErrorAndStopsAtTheLimits) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::PdPositionParams p = c.position;
  p.integral_gain = {1.0, 1.0, 3.0};
  p.integral_limit = {0.5, 0.5, 1.0};
  kestrel::PdPositionController law(p, c.nominal.mass, c.nominal.gravity, 0.0, 100.0);
  kestrel::PositionEstimate x;
  x.position = {0.0, 0.0, 0.9};  // 10 cm low
  kestrel::PositionReference ref;
  ref.position = {0.0, 0.0, 1.0};
  for (int i = 0; i < 100; ++i) law.update(x, ref, 0.01);
  EXPECT_NEAR(law.integral().z(), 0.1, 1e-9) << "1 s of a 0.1 m error";
  for (int i = 0; i < 10000; ++i) law.update(x, ref, 0.01);
  EXPECT_NEAR(law.integral().z(), 1.0, 1e-12) << "clamped at integral_limit";
  // Held at the up-acceleration limit: no further winding.
  kestrel::PdPositionController held(p, c.nominal.mass, c.nominal.gravity, 0.0, 100.0);
  x.position.z() = -20.0;  // 21 m low: the vertical command sits at max_up_accel
  for (int i = 0; i < 100; ++i) held.update(x, ref, 0.01);
  EXPECT_EQ(held.integral().z(), 0.0) << "anti-windup";
}

TEST(PdPositionController, FlatnessFeedForwardIsTheRateOfThePlannedAttitude) {
  // Along [mishra2017]'s helix, the feed-forward body rate equals the rotation
  // between the planned attitudes at t and t + dt, over dt.
  const kestrel::ChainConfig c = ardrone();
  kestrel::HelixParams h;
  const kestrel::HelixTrajectory helix(h);
  for (const double t : {1.0, 10.0, 20.0}) {
    auto refAt = [&](double tt) {
      const kestrel::FlatReference f = helix.at(tt);
      kestrel::PositionReference r;
      r.acceleration = f.acceleration;
      r.jerk = f.jerk;
      r.snap = f.snap;
      r.yaw = f.yaw;
      return r;
    };
    Eigen::Vector3d w, alpha;
    kestrel::flatnessFeedForward(refAt(t), c.nominal.gravity, w, alpha);
    const double dt = 1e-4;
    auto planned = [&](double tt) {
      const kestrel::PositionReference r = refAt(tt);
      return kestrel::attitudeFromThrustAndYaw(r.acceleration + Eigen::Vector3d(0, 0, c.nominal.gravity), r.yaw);
    };
    const Eigen::Vector3d fd = kestrel::attitudeError(planned(t - dt), planned(t + dt)) / (2 * dt);
    EXPECT_LT((w - fd).norm(), 1e-6 + 1e-4 * fd.norm()) << "t = " << t << ": " << w.transpose() << " vs " << fd.transpose();
    Eigen::Vector3d w2, a2;
    kestrel::flatnessFeedForward(refAt(t + dt), c.nominal.gravity, w2, a2);
    Eigen::Vector3d w1, a1;
    kestrel::flatnessFeedForward(refAt(t - dt), c.nominal.gravity, w1, a1);
    EXPECT_LT((alpha - (w2 - w1) / (2 * dt)).norm(), 1e-4 + 1e-3 * alpha.norm()) << "angular acceleration at t = " << t;
  }
}

}  // namespace

namespace {

TEST(PdPositionController, DisturbanceCompensationCancelsTheExternalAcceleration) {
  // An estimated external acceleration d (wind, mass error) is cancelled:
  // with zero tracking error the command is -d, i.e. the thrust vector is
  // m (g e3 - d). Switched off, the estimate is ignored.
  const kestrel::ChainConfig c = ardrone();
  kestrel::PdPositionParams p = c.position;
  p.disturbance_compensation = true;
  PositionEstimate x;
  x.position = {0.0, 0.0, 1.0};
  x.external_acceleration = {1.5, -0.5, 2.0};
  PositionReference ref;
  ref.position = x.position;
  for (kestrel::PositionLawType law : {kestrel::PositionLawType::kNonlinear, kestrel::PositionLawType::kLinearHover}) {
    p.law = law;
    std::unique_ptr<kestrel::PositionLaw> ctl =
        kestrel::makePositionLaw(p, c.nominal.mass, c.nominal.gravity, minThrust(c.nominal), maxThrust(c.nominal));
    const ThrustCommand cmd = ctl->update(x, ref, 0.01);
    EXPECT_NEAR((cmd.acceleration_cmd + x.external_acceleration).norm(), 0.0, 1e-12)
        << kestrel::toString(law) << ": expected the command " << (-x.external_acceleration).transpose() << ", got "
        << cmd.acceleration_cmd.transpose();
  }
  p.law = kestrel::PositionLawType::kNonlinear;
  const ThrustCommand nl = controller(c, p).update(x, ref, 0.01);
  EXPECT_NEAR(nl.thrust, c.nominal.mass * Vector3d(-1.5, 0.5, 9.81 - 2.0).norm(), 1e-12);
  p.disturbance_compensation = false;
  EXPECT_NEAR(controller(c, p).update(x, ref, 0.01).acceleration_cmd.norm(), 0.0, 1e-12) << "off: ignored";
}

}  // namespace

namespace {

TEST(DisturbanceFilter, LeadCancelsTheLagOnARamp) {
  // A disturbance ramping at r: the low-pass alone follows it behind; led
  // along its rate by that lag the estimate is on the ramp again.
  const double dt = 0.01, tau = 0.05, r = 2.0;
  kestrel::DisturbanceFilterParams p;
  p.time_constant = tau;
  p.rate_time_constant = 0.3;
  kestrel::DisturbanceFilter lagging(p);
  // Discrete low-pass with gain k = dt / tau: the steady lag is (1 - k) / k
  // steps, (tau - dt) r; a lead of that much puts the estimate on the ramp.
  p.lead_s = tau - dt;
  kestrel::DisturbanceFilter led(p);
  Vector3d d = Vector3d::Zero();
  const Vector3d rate(r, -r, 0.5 * r);
  for (int i = 0; i < 500; ++i) {
    d = rate * (i * dt);
    lagging.update(d, dt);
    led.update(d, dt);
  }
  EXPECT_NEAR((led.rate() - rate).norm(), 0.0, 1e-6) << "expected the rate " << rate.transpose() << ", got "
                                                     << led.rate().transpose();
  EXPECT_NEAR((d - lagging.acceleration()).x(), (tau - dt) * r, 1e-6) << "the low-pass alone lags the ramp";
  EXPECT_NEAR((d - led.acceleration()).norm(), 0.0, 1e-6)
      << "led " << led.acceleration().transpose() << " vs truth " << d.transpose();
  led.reset();
  EXPECT_EQ(led.acceleration().norm() + led.rate().norm(), 0.0) << "reset clears the estimate and its rate";
}

TEST(DisturbanceFilter, StepDoesNotKickThroughTheRate) {
  // A 5 m/s^2 step (the [mishra2017] wind): the rate's own low-pass spreads it,
  // so the lead adds at most lead * step / rate_time_constant on top.
  kestrel::DisturbanceFilterParams p;
  p.time_constant = 0.02;
  p.rate_time_constant = 0.3;
  p.lead_s = 0.065;
  kestrel::DisturbanceFilter f(p);
  double peak = 0.0;
  for (int i = 0; i < 300; ++i) {
    f.update(Vector3d(5.0, 0.0, 0.0), 0.01);
    peak = std::max(peak, f.acceleration().x());
  }
  EXPECT_LT(peak, 5.0 * (1.0 + p.lead_s / p.rate_time_constant) + 1e-9) << "peak of the led estimate";
  EXPECT_NEAR(f.acceleration().x(), 5.0, 0.05) << "settles on the step";
}

TEST(DisturbanceFilter, RefusesOutOfRangeParameters) {
  kestrel::DisturbanceFilterParams p;
  p.lead_s = -0.1;
  kestrel::ParamCheck check("disturbance");
  p.validate(check);
  EXPECT_NE(check.summary().find("disturbance.lead_s: must be in [0, 1]"), std::string::npos) << check.summary();
  p.lead_s = 0.0;
  p.rate_time_constant = -1.0;
  kestrel::ParamCheck check2("disturbance");
  p.validate(check2);
  EXPECT_NE(check2.summary().find("disturbance.rate_time_constant: must be in [0, 10]"), std::string::npos) << check2.summary();
}

}  // namespace
