#include "kestrel/position/position_control.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/common/so3.hpp"

namespace kestrel {

std::unique_ptr<PositionLaw> makePositionLaw(const PdPositionParams& p, double mass, double gravity, double min_thrust,
                                             double max_thrust, const RotorDragModel& drag) {
  if (p.law == PositionLawType::kLinearHover)
    return std::make_unique<LinearHoverPositionController>(p, mass, gravity, min_thrust, max_thrust, drag);
  return std::make_unique<PdPositionController>(p, mass, gravity, min_thrust, max_thrust, drag);
}

namespace {
// Second-order error dynamics per axis: kp = wn^2, kd = 2 zeta wn.
Eigen::Vector3d proportionalGain(const PdPositionParams& p) { return p.natural_frequency.cwiseProduct(p.natural_frequency); }
Eigen::Vector3d derivativeGain(const PdPositionParams& p) { return 2.0 * p.damping.cwiseProduct(p.natural_frequency); }
}  // namespace

PdPositionCore::PdPositionCore(const PdPositionParams& p, double mass, double gravity, double min_thrust,
                               double max_thrust, const RotorDragModel& drag)
    : p_(p),
      mass_(mass),
      gravity_(gravity),
      min_thrust_(min_thrust),
      max_thrust_(max_thrust),
      kp_(proportionalGain(p)),
      kd_(derivativeGain(p)),
      drag_(drag) {}

void PdPositionCore::retune(const PdPositionParams& p) {
  for (int i = 0; i < 3; ++i) {
    const double from = p_.integral_gain[i], to = p.integral_gain[i];
    if (from > 0.0 && to > 0.0) integral_[i] *= from / to;
    integral_[i] = std::clamp(integral_[i], -p.integral_limit[i], p.integral_limit[i]);
  }
  p_.natural_frequency = p.natural_frequency;
  p_.damping = p.damping;
  p_.integral_gain = p.integral_gain;
  p_.integral_limit = p.integral_limit;
  p_.flatness_feed_forward = p.flatness_feed_forward;
  p_.drag_feed_forward = p.drag_feed_forward;
  p_.disturbance_compensation = p.disturbance_compensation;
  p_.disturbance = p.disturbance;
  kp_ = proportionalGain(p_);
  kd_ = derivativeGain(p_);
}

double PdPositionCore::linearDrag(const Eigen::Vector3d& a) const {
  if (!p_.drag_feed_forward) return 0.0;
  return drag_.linearCoefficient(mass_ * (a + Eigen::Vector3d(0.0, 0.0, gravity_)).norm());
}

Eigen::Vector3d PdPositionCore::demand(const PositionEstimate& x, const PositionReference& ref) const {
  Eigen::Vector3d a = kp_.cwiseProduct(ref.position - x.position) + kd_.cwiseProduct(ref.velocity - x.velocity) +
                      ref.acceleration + p_.integral_gain.cwiseProduct(integral_);
  if (p_.disturbance_compensation) a -= x.external_acceleration;
  return a;
}

void PdPositionCore::integrate(const Eigen::Vector3d& e, double dt, const bool held[3]) {
  for (int i = 0; i < 3; ++i)
    if (!held[i] && p_.integral_gain[i] > 0.0)
      integral_[i] = std::clamp(integral_[i] + e[i] * dt, -p_.integral_limit[i], p_.integral_limit[i]);
}

ThrustCommand LinearHoverPositionController::update(const PositionEstimate& x, const PositionReference& ref, double dt) {
  const Eigen::Vector3d e = ref.position - x.position;
  Eigen::Vector3d a = demand(x, ref);
  a += linearDrag(a) * ref.velocity;  // the rotor drag the plan's velocity meets
  a.z() = std::clamp(a.z(), -std::min(p_.max_down_accel, gravity_ * 0.95), p_.max_up_accel);
  // [mishra2017] eq. 3.4: small-angle roll and pitch for the horizontal command.
  const double s = std::sin(ref.yaw), c = std::cos(ref.yaw);
  const double roll = std::clamp((a.x() * s - a.y() * c) / gravity_, -p_.max_tilt, p_.max_tilt);
  const double pitch = std::clamp((a.x() * c + a.y() * s) / gravity_, -p_.max_tilt, p_.max_tilt);
  ThrustCommand out;
  out.thrust = std::clamp(mass_ * (gravity_ + a.z()), min_thrust_, max_thrust_);  // eq. 3.5
  out.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(ref.yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  out.acceleration_cmd = a;
  const bool held[3] = {false, false, false};
  integrate(e, dt, held);
  return out;
}

FieldTable<PdPositionParams> PdPositionParams::fields() {
  using P = PdPositionParams;
  return FieldTable<P>()
      .choice("law", &P::law, kPositionLawNames, Need::kOptional)
      .vector("natural_frequency", &P::natural_frequency, between(0.05, 50.0))
      .vector("damping", &P::damping, between(0.1, 5.0))
      .number("max_horizontal_accel", &P::max_horizontal_accel, positive())
      .number("max_up_accel", &P::max_up_accel, positive())
      .number("max_down_accel", &P::max_down_accel, positive())
      .number("max_tilt_deg", &P::max_tilt, between(3.0, 80.0), Need::kRequired, kDegrees)
      .vector("integral_gain", &P::integral_gain, between(0.0, 100.0), Need::kOptional)
      .vector("integral_limit", &P::integral_limit, between(0.0, 100.0), Need::kOptional)
      .flag("flatness_feed_forward", &P::flatness_feed_forward)
      .flag("drag_feed_forward", &P::drag_feed_forward, Need::kOptional)
      .flag("disturbance_compensation", &P::disturbance_compensation)
      .nest("disturbance_", &P::disturbance, DisturbanceFilterParams::fields());
}

FieldTable<PdPositionParams> PdPositionParams::tunableFields() {
  return fields().subset({"natural_frequency", "damping", "integral_gain", "integral_limit", "flatness_feed_forward",
                          "drag_feed_forward", "disturbance_compensation", "disturbance_time_constant",
                          "disturbance_rate_time_constant", "disturbance_lead_s"});
}

void PdPositionParams::validate(ParamCheck& check) const { fields().check(*this, check); }

void flatnessFeedForward(const PositionReference& ref, double gravity, Eigen::Vector3d& w, Eigen::Vector3d& alpha,
                         double linear_drag) {
  const double h = 0.01;
  auto attitudeAt = [&](double dt) {
    const Eigen::Vector3d v = ref.velocity + ref.acceleration * dt + 0.5 * ref.jerk * dt * dt;
    const Eigen::Vector3d a = ref.acceleration + ref.jerk * dt + 0.5 * ref.snap * dt * dt + linear_drag * v;
    const double yaw = ref.yaw + ref.yaw_rate * dt + 0.5 * ref.yaw_acceleration * dt * dt;
    return attitudeFromThrustAndYaw(a + Eigen::Vector3d(0.0, 0.0, gravity), yaw);
  };
  const Eigen::Quaterniond r0 = attitudeAt(0.0);
  const Eigen::Vector3d ep = attitudeError(r0, attitudeAt(h)), em = attitudeError(r0, attitudeAt(-h));
  w = (ep - em) / (2.0 * h);
  alpha = (ep + em) / (h * h);
}

ThrustCommand PdPositionController::update(const PositionEstimate& x, const PositionReference& ref, double dt) {
  const Eigen::Vector3d e = ref.position - x.position;
  Eigen::Vector3d a = demand(x, ref);
  // Rotor drag: the thrust vector also carries the drag the plan's velocity
  // meets (its component along the thrust axis is taken off below).
  const double drag = linearDrag(a);
  a += drag * ref.velocity;
  const Eigen::Vector3d unlimited = a;
  a.z() = std::clamp(a.z(), -std::min(p_.max_down_accel, gravity_ * 0.95), p_.max_up_accel);
  // Horizontal limit from the acceleration bound and from the tilt bound
  // at the vertical demand (vertical first).
  const double vertical = a.z() + gravity_;
  const double h_max = std::min(p_.max_horizontal_accel, vertical * std::tan(p_.max_tilt));
  const double h = a.head<2>().norm();
  if (h > h_max) a.head<2>() *= h_max / h;

  // Thrust saturation: keep the vertical component (up to the maximum) and
  // give the horizontal one what is left.
  Eigen::Vector3d f = mass_ * (a + Eigen::Vector3d(0.0, 0.0, gravity_));
  if (f.norm() > max_thrust_) {
    f.z() = std::min(f.z(), max_thrust_);
    const double h_room = std::sqrt(std::max(0.0, max_thrust_ * max_thrust_ - f.z() * f.z()));
    const double h_now = f.head<2>().norm();
    if (h_now > h_room) f.head<2>() *= h_room / h_now;
  }
  ThrustCommand out;
  out.acceleration_cmd = f / mass_ - Eigen::Vector3d(0.0, 0.0, gravity_);
  // Anti-windup: an axis held at a limit does not integrate further in the
  // direction that pushes it there.
  bool held[3];
  for (int i = 0; i < 3; ++i) {
    const double cut = unlimited[i] - out.acceleration_cmd[i];
    held[i] = std::abs(cut) > 1e-9 && (cut > 0.0) == (e[i] > 0.0);
  }
  integrate(e, dt, held);
  if (p_.flatness_feed_forward) {
    // The attitude the plan calls for carries the compensated disturbance
    // too (at 50 degrees of tilt in a crosswind it is most of the attitude).
    PositionReference plan = ref;
    if (p_.disturbance_compensation) {
      plan.acceleration -= x.external_acceleration;
      plan.jerk -= x.external_jerk;
    }
    flatnessFeedForward(plan, gravity_, out.angular_velocity, out.angular_acceleration, drag);
  }
  // T = m (|a + g e3 + d v| - d z_B . v): the drag has no component along z_B.
  const double along_axis = f.norm() > 0.0 ? mass_ * drag * f.normalized().dot(ref.velocity) : 0.0;
  out.thrust = std::clamp(f.norm() - along_axis, min_thrust_, max_thrust_);
  out.attitude = attitudeFromThrustAndYaw(f, ref.yaw);
  return out;
}

}  // namespace kestrel
