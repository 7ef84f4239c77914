#include "kestrel/supervisor/flight_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kestrel/common/euler_angles.hpp"
#include "kestrel/common/so3.hpp"

namespace kestrel {

const char* toString(FlightState s) {
  switch (s) {
    case FlightState::kLanded: return "landed";
    case FlightState::kTakingOff: return "taking_off";
    case FlightState::kFlying: return "flying";
    case FlightState::kLanding: return "landing";
    case FlightState::kEmergency: return "emergency";
    case FlightState::kArmed: return "armed";
  }
  return "?";
}

FieldTable<SupervisorParams> SupervisorParams::fields() {
  using P = SupervisorParams;
  return FieldTable<P>()
      .number("takeoff_height", &P::takeoff_height, between(0.1, 100.0))
      .number("climb_rate", &P::climb_rate, positive())
      .number("climb_accel", &P::climb_accel, positive())
      .number("descent_rate", &P::descent_rate, positive())
      .number("arrival_tolerance", &P::arrival_tolerance, positive())
      .number("yaw_arrival_tolerance", &P::yaw_arrival_tolerance, between(0.001, 3.2), Need::kOptional)
      .number("landed_height", &P::landed_height, positive())
      .number("landed_time", &P::landed_time, positive())
      .vector("fence_min", &P::fence_min, finiteOnly())
      .vector("fence_max", &P::fence_max, finiteOnly())
      .number("max_trajectory_start_offset", &P::max_trajectory_start_offset, positive(), Need::kOptional)
      .number("min_flight_height", &P::min_flight_height, between(0.0, 10.0), Need::kOptional)
      .number("max_speed", &P::max_speed, between(0.1, 50.0), Need::kOptional)
      .number("max_body_rate", &P::max_body_rate, between(0.1, 50.0), Need::kOptional)
      .number("fast_descent_rate", &P::fast_descent_rate, between(0.05, 5.0), Need::kOptional)
      .number("fast_descent_until", &P::fast_descent_until, between(0.0, 10.0), Need::kOptional)
      .number("monitor_max_tilt", &P::monitor_max_tilt, between(0.1, 3.0), Need::kOptional)
      .number("monitor_time", &P::monitor_time, between(0.0, 10.0), Need::kOptional)
      .choice("cmd_vel_frame", &P::cmd_vel_frame, kVelocityFrameNames, Need::kOptional)
      .number("cmd_vel_timeout", &P::cmd_vel_timeout, between(0.02, 10.0), Need::kOptional)
      .number("cmd_vel_accel", &P::cmd_vel_accel, between(0.1, 20.0), Need::kOptional)
      .number("fly_speed", &P::fly_speed, between(0.05, 10.0), Need::kOptional)
      .number("fly_accel", &P::fly_accel, between(0.05, 10.0), Need::kOptional)
      .number("fly_settle_timeout", &P::fly_settle_timeout, between(0.1, 600.0), Need::kOptional)
      .number("min_target_separation", &P::min_target_separation, between(0.0, 50.0), Need::kOptional)
      .number("ground_height", &P::ground_height, finiteOnly(), Need::kDerived);
}

void SupervisorParams::validate(ParamCheck& check) const {
  fields().check(*this, check);
  if (fence_min.allFinite() && fence_max.allFinite())
    for (int i = 0; i < 3; ++i)
      if (!(fence_max[i] > fence_min[i])) check.fail("fence_max", "must exceed fence_min on every axis");
}

FlightSupervisor::FlightSupervisor(const SupervisorParams& p, const FlightEnvelope& limits) : p_(p), envelope_(limits) {
  envelope_.max_speed = p.max_speed;
  envelope_.max_body_rate = p.max_body_rate;
  envelope_.min_height = p.ground_height + p.min_flight_height;
  envelope_.fence_min = p.fence_min;
  envelope_.fence_max = p.fence_max;
}

bool FlightSupervisor::atRestOnGround() const {
  return last_.position.z() - p_.ground_height < p_.landed_height && last_.velocity.norm() < 0.1;
}

bool FlightSupervisor::inFence(const Eigen::Vector3d& p) const {
  return (p.array() >= p_.fence_min.array()).all() && (p.array() <= p_.fence_max.array()).all();
}

CommandResult FlightSupervisor::takeoff(double height) {
  if (!std::isfinite(height)) return refuse("takeoff refused: height must be finite");
  return startTakeoff(height > 0.0 ? height : p_.takeoff_height, 0.0);
}

CommandResult FlightSupervisor::takeoffTo(double height, double duration) {
  if (!std::isfinite(height) || !(height > 0.0))
    return refuse(CommandMessage::format("takeoff refused: height must be a finite number > 0 m (got %g)", height).c_str());
  if (!std::isfinite(duration) || duration < 0.0 || duration > kMaxTakeoffDuration)
    return refuse(CommandMessage::format("takeoff refused: duration must be in [0, %g] s (0: at supervisor.climb_rate; got %g)",
                                         kMaxTakeoffDuration, duration)
                      .c_str());
  return startTakeoff(height, duration);
}

CommandResult FlightSupervisor::startTakeoff(double h, double duration) {
  if (state_ != FlightState::kLanded && state_ != FlightState::kEmergency && state_ != FlightState::kArmed)
    return refuse(std::string("takeoff refused: vehicle is ") + toString(state_) + ", not landed");
  if (state_ == FlightState::kEmergency && !atRestOnGround())
    return refuse("takeoff refused: after an emergency stop the vehicle must first be at rest on the ground");
  if (h < p_.min_flight_height)
    return refuse(CommandMessage::format("takeoff refused: height %g m is below supervisor.min_flight_height %g m",
                                         h, p_.min_flight_height)
                      .c_str());
  Eigen::Vector3d target = last_.position;
  target.z() = p_.ground_height + h;
  if (!inFence(target))
    return refuse(CommandMessage::format("takeoff refused: target height z %g m outside the geofence "
                                         "(supervisor.fence_min/max z [%g, %g] m, x/y [%g, %g] / [%g, %g] m)",
                                         target.z(), p_.fence_min.z(), p_.fence_max.z(), p_.fence_min.x(),
                                         p_.fence_max.x(), p_.fence_min.y(), p_.fence_max.y())
                      .c_str());
  double cruise = p_.climb_rate;
  if (duration > 0.0) {
    // Trapezoid at climb_accel over distance d lasting T: d / v + v / a = T,
    // v = (a T - sqrt(a^2 T^2 - 4 a d)) / 2; real for T >= 2 sqrt(d / a).
    const double a = p_.climb_accel;
    const double d = std::max(0.0, target.z() - std::max(last_.position.z(), p_.ground_height));
    const double fastest = 2.0 * std::sqrt(d / a);
    if (duration < fastest)
      return refuse(CommandMessage::format("takeoff refused: duration %g s is shorter than %.3g s, the fastest climb of "
                                           "%.3g m at supervisor.climb_accel %g m/s^2",
                                           duration, fastest, d, a)
                        .c_str());
    cruise = d > 0.0 ? 0.5 * (a * duration - std::sqrt(std::max(0.0, a * a * duration * duration - 4.0 * a * d))) : p_.climb_rate;
    if (cruise > p_.max_speed)
      return refuse(CommandMessage::format("takeoff refused: a %g s climb needs %.3g m/s, past supervisor.max_speed %g m/s",
                                           duration, cruise, p_.max_speed)
                        .c_str());
  }
  const CommandResult apart = checkSeparation(target, "takeoff");
  if (!apart.accepted) return apart;
  pending_takeoff_ = true;
  climb_limit_ = cruise;
  goal_ = target;
  goal_yaw_ = yawOf(last_.attitude);
  if (duration > 0.0) return {true, CommandMessage::format("taking off to %g m in %g s (%.3g m/s)", h, duration, cruise)};
  return {true, CommandMessage::format("taking off to %g m", h)};
}

CommandResult FlightSupervisor::land() {
  if (state_ != FlightState::kFlying && state_ != FlightState::kTakingOff)
    return refuse(std::string("land refused: vehicle is ") + toString(state_));
  pending_land_ = true;
  fast_descent_ = false;
  trajectory_.reset();
  pending_trajectory_ = false;
  endVelocity();
  return {true, "landing"};
}

CommandResult FlightSupervisor::landNow() {
  if (state_ != FlightState::kFlying && state_ != FlightState::kTakingOff && state_ != FlightState::kLanding)
    return refuse(std::string("land_now refused: vehicle is ") + toString(state_));
  if (state_ != FlightState::kLanding) pending_land_ = true;
  fast_descent_ = true;
  trajectory_.reset();
  pending_trajectory_ = false;
  endVelocity();
  return {true, CommandMessage::format("landing now: %g m/s down to %g m above the ground, then %g m/s",
                                       p_.fast_descent_rate, p_.fast_descent_until, p_.descent_rate)};
}

CommandResult FlightSupervisor::checkTarget(const Eigen::Vector3d& target, double yaw) const {
  if (!target.allFinite() || !std::isfinite(yaw))
    return refuse("goto refused: target and yaw must be finite numbers; goal unchanged");
  if (!inFence(target)) {
    std::ostringstream os;
    os << "goto refused: target (" << target.transpose() << ") outside the geofence [" << p_.fence_min.transpose()
       << "] .. [" << p_.fence_max.transpose() << "] (supervisor.fence_min/max); goal unchanged";
    return refuse(os.str());
  }
  if (target.z() < envelope_.min_height)
    return refuse(CommandMessage::format("goto refused: target z %g m is below the minimum flight height %g m "
                                         "(supervisor.min_flight_height %g m above the ground; to land, use land); "
                                         "goal unchanged",
                                         target.z(), envelope_.min_height, p_.min_flight_height)
                      .c_str());
  return {true, "target accepted"};
}

CommandResult FlightSupervisor::checkSeparation(const Eigen::Vector3d& target, const char* what) const {
  if (p_.min_target_separation > 0.0)
    for (const auto& o : others_) {
      const double d = (target - o.target).norm();
      if (d < p_.min_target_separation) {
        std::ostringstream os;
        os << what << " refused: target (" << target.transpose() << ") is " << d << " m from vehicle '" << o.name
           << "' target (" << o.target.transpose() << "), closer than supervisor.min_target_separation "
           << p_.min_target_separation << " m; goal unchanged";
        return refuse(os.str());
      }
    }
  return {true, ""};
}

CommandResult FlightSupervisor::goTo(const Eigen::Vector3d& target, double yaw) {
  CommandResult r = checkTarget(target, yaw);
  if (!r.accepted) return r;
  if (state_ != FlightState::kFlying)
    return refuse(std::string("goto refused: vehicle is ") + toString(state_) + ", goto needs flying");
  const CommandResult apart = checkSeparation(target, "goto");
  if (!apart.accepted) return apart;
  goal_ = target;
  goal_yaw_ = std::remainder(yaw, 2.0 * M_PI);  // (-pi, pi]: the status shows the heading, not the turns
  at_goal_ = false;
  trajectory_.reset();  // a go-to takes over from a trajectory
  pending_trajectory_ = false;
  endVelocity();
  return {true, "goal accepted"};
}

CommandResult FlightSupervisor::goToAtGoalHeight(double x, double y, double yaw) {
  if (state_ != FlightState::kFlying)
    return refuse(std::string("goto refused: vehicle is ") + toString(state_) + ", goto needs flying");
  return goTo(Eigen::Vector3d(x, y, goal_.z()), yaw);
}

CommandResult FlightSupervisor::velocity(const Eigen::Vector3d& linear, double yaw_rate) {
  if (!linear.allFinite())
    return refuse("cmd_vel refused: linear must be finite numbers; goal unchanged");
  if (!std::isfinite(yaw_rate)) return refuse("cmd_vel refused: angular.z must be a finite number; goal unchanged");
  if (state_ != FlightState::kFlying)
    return refuse(std::string("cmd_vel refused: vehicle is ") + toString(state_) + ", velocity mode needs flying");
  velocity_cmd_ = linear;
  yaw_rate_cmd_ = std::clamp(yaw_rate, -p_.max_body_rate, p_.max_body_rate);
  const double speed = linear.norm();
  if (speed > p_.max_speed) velocity_cmd_ *= p_.max_speed / speed;
  velocity_pending_ = true;
  trajectory_.reset();
  pending_trajectory_ = false;
  if (speed > p_.max_speed || std::abs(yaw_rate) > p_.max_body_rate)
    return {true, CommandMessage::format("velocity mode: limited to supervisor.max_speed %g m/s, supervisor.max_body_rate "
                                         "%g rad/s (asked %g m/s, %g rad/s)",
                                         p_.max_speed, p_.max_body_rate, speed, yaw_rate)};
  return {true, "velocity mode"};
}

CommandResult FlightSupervisor::followTrajectory(std::shared_ptr<const Trajectory> tr) {
  if (!tr) return refuse("trajectory refused: none given");
  if (state_ != FlightState::kFlying)
    return refuse(std::string("trajectory refused: only while flying (state ") + toString(state_) + ")");
  const EnvelopeCheck verdict = check(*tr);
  return followTrajectory(std::move(tr), verdict);
}

CommandResult FlightSupervisor::followTrajectory(std::shared_ptr<const Trajectory> tr, const EnvelopeCheck& verdict) {
  if (!tr) return refuse("trajectory refused: none given");
  if (state_ != FlightState::kFlying)
    return refuse(std::string("trajectory refused: only while flying (state ") + toString(state_) + ")");
  if (verdict.checked != tr.get()) return refuse("trajectory refused: its envelope check is of another trajectory");
  if (!verdict.ok) return refuse(std::string("trajectory refused: ") + verdict.why.c_str() + "; nothing changed");
  const double T = tr->duration();
  const bool moving = trajectory_ || velocityMode();
  const double offset = (tr->at(0.0).position - planStart().position).norm();
  if (offset > p_.max_trajectory_start_offset)
    return refuse("trajectory refused: starts " + std::to_string(offset) + " m from the " +
                  (moving ? "reference in progress" : "current goal") + " (limit " +
                  std::to_string(p_.max_trajectory_start_offset) + " m)");
  const CommandResult apart = checkSeparation(tr->at(T).position, "trajectory");
  if (!apart.accepted) return apart;
  trajectory_ = std::move(tr);
  pending_trajectory_ = true;
  endVelocity();
  return {true, CommandMessage::format("following %s for %f s", trajectory_->name(), T)};
}

TimedPoint FlightSupervisor::planStart() const {
  TimedPoint p;
  if (state_ == FlightState::kFlying && (trajectory_ || velocityMode())) {
    p.position = ref_.position;
    p.velocity = ref_.velocity;
    p.acceleration = ref_.acceleration;
    p.yaw = ref_.yaw;
    p.yaw_rate = ref_.yaw_rate;
    return p;
  }
  p.position = goal_;
  p.yaw = goal_yaw_;
  return p;
}

CommandResult FlightSupervisor::arm() {
  if (state_ != FlightState::kLanded) return refuse(std::string("arm refused: vehicle is ") + toString(state_));
  if (!atRestOnGround()) return refuse("arm refused: the vehicle must be at rest on the ground");
  state_ = FlightState::kArmed;
  return {true, "armed: rotors at idle"};
}

CommandResult FlightSupervisor::disarm() {
  if (state_ != FlightState::kArmed)
    return refuse(std::string("disarm refused: vehicle is ") + toString(state_) +
                  (state_ == FlightState::kFlying || state_ == FlightState::kTakingOff ? "; land first" : ""));
  state_ = FlightState::kLanded;
  return {true, "disarmed"};
}

CommandResult FlightSupervisor::resumeInFlight(const Eigen::Vector3d& position, double yaw) {
  if (state_ != FlightState::kLanded || pending_takeoff_)
    return refuse(std::string("resume in flight refused: vehicle is ") + toString(state_) + ", not a fresh start");
  if (!position.allFinite() || !std::isfinite(yaw)) return refuse("resume in flight refused: estimate not finite");
  if (position.z() < p_.ground_height + p_.min_flight_height)
    return refuse("resume in flight refused: below supervisor.min_flight_height, on the ground");
  if (!inFence(position)) return refuse("resume in flight refused: outside the geofence");
  state_ = FlightState::kFlying;
  holdAt(position, wrapAngle(yaw));
  ref_.position = position;
  ref_.yaw = goal_yaw_;
  return {true, CommandMessage::format("resumed in flight: holding at (%.2f, %.2f, %.2f)", position.x(), position.y(),
                                       position.z())};
}

CommandResult FlightSupervisor::hold() {
  if (state_ != FlightState::kFlying)
    return refuse(std::string("hold refused: only while flying (state ") + toString(state_) + ")");
  if (!inFence(last_.position)) return refuse("hold refused: the vehicle is outside the geofence; goal unchanged");
  holdAt(last_.position, yawOf(last_.attitude));
  return {true, "holding here"};
}

void FlightSupervisor::holdAt(const Eigen::Vector3d& p, double yaw) {
  goal_ = p;
  goal_yaw_ = yaw;
  at_goal_ = false;
  trajectory_.reset();
  pending_trajectory_ = false;
  endVelocity();
}

// The in-flight monitor (see the header): acts once per breach, then the
// breach must clear before it acts again on the same cause.
void FlightSupervisor::monitorEnvelope(const PositionEstimate& x, double dt) {
  if (state_ != FlightState::kFlying && state_ != FlightState::kTakingOff) {
    tilt_time_ = 0.0;
    return;
  }
  auto event = [this](const CommandMessage& m) {
    ++envelope_events_;
    last_event_ = m;
  };
  const Eigen::Vector3d body_z = x.attitude * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(body_z.z(), -1.0, 1.0));
  const bool was_past = tilt_time_ >= p_.monitor_time;
  tilt_time_ = tilt > p_.monitor_max_tilt ? tilt_time_ + dt : 0.0;
  if (!was_past && tilt_time_ >= p_.monitor_time && state_ == FlightState::kFlying) {
    Eigen::Vector3d here = x.position.cwiseMax(p_.fence_min).cwiseMin(p_.fence_max);
    here.z() = std::max(here.z(), envelope_.min_height);
    holdAt(here, yawOf(x.attitude));
    event(CommandMessage::format("envelope: tilt %.0f deg past supervisor.monitor_max_tilt %.0f deg for %.2f s: "
                                 "trajectory cancelled, holding here",
                                 tilt * 180.0 / M_PI, p_.monitor_max_tilt * 180.0 / M_PI, p_.monitor_time));
  }
  const bool outside = !inFence(x.position);
  if (outside && !outside_ && state_ == FlightState::kFlying) {  // once, on the way out
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.1).cwiseMin(0.25 * (p_.fence_max - p_.fence_min));
    Eigen::Vector3d inside = x.position.cwiseMax(p_.fence_min + margin).cwiseMin(p_.fence_max - margin);
    inside.z() = std::max(inside.z(), envelope_.min_height);
    holdAt(inside, goal_yaw_);
    event(CommandMessage::format("envelope: outside the geofence at (%.2f, %.2f, %.2f): trajectory cancelled, "
                                 "back to (%.2f, %.2f, %.2f)",
                                 x.position.x(), x.position.y(), x.position.z(), inside.x(), inside.y(), inside.z()));
  }
  outside_ = outside;
  if (state_ == FlightState::kFlying && x.position.z() - p_.ground_height < p_.landed_height) {
    pending_land_ = true;
    fast_descent_ = false;
    trajectory_.reset();
    pending_trajectory_ = false;
    endVelocity();
    event("envelope: on the ground while flying: landing");
  }
}

CommandResult FlightSupervisor::emergencyStop() {
  trajectory_.reset();
  endVelocity();
  state_ = FlightState::kEmergency;
  pending_takeoff_ = pending_land_ = false;
  fast_descent_ = false;
  return {true, "emergency stop: motors cut"};
}

// Velocity mode, one update: the commanded velocity (turned into the world
// by the reference's yaw in the body frame), scaled to max_speed, limited on
// each axis so that braking at cmd_vel_accel stops it at the fence's inner
// margin, reached at cmd_vel_accel; the position integrates it and stays in.
void FlightSupervisor::updateVelocity(double t, const PositionEstimate& x, double dt) {
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.1).cwiseMin(0.25 * (p_.fence_max - p_.fence_min));
  Eigen::Vector3d lo = p_.fence_min + margin, hi = p_.fence_max - margin;
  lo.z() = std::min(std::max(lo.z(), envelope_.min_height), hi.z());
  if (velocity_pending_) {
    velocity_pending_ = false;
    velocity_last_t_ = t;
    if (!velocity_mode_) {  // starts where the vehicle is, at its speed
      velocity_mode_ = true;
      velocity_p_ = x.position.cwiseMax(lo).cwiseMin(hi);
      velocity_v_ = x.velocity;
      if (velocity_v_.norm() > p_.max_speed) velocity_v_ *= p_.max_speed / velocity_v_.norm();
      velocity_yaw_ = yawOf(x.attitude);
    }
  }
  if (t - velocity_last_t_ > p_.cmd_vel_timeout) {  // commands stopped: hold here
    holdAt(x.position.cwiseMax(lo).cwiseMin(hi), yawOf(x.attitude));
    return;
  }
  const double a = p_.cmd_vel_accel;
  Eigen::Vector3d cmd = velocity_cmd_;
  if (p_.cmd_vel_frame == VelocityFrame::kBody) cmd = Eigen::AngleAxisd(velocity_yaw_, Eigen::Vector3d::UnitZ()) * cmd;
  for (int i = 0; i < 3; ++i) {
    const double up = std::sqrt(2.0 * a * std::max(0.0, hi[i] - velocity_p_[i]));
    const double down = std::sqrt(2.0 * a * std::max(0.0, velocity_p_[i] - lo[i]));
    cmd[i] = std::clamp(cmd[i], -down, up);
  }
  Eigen::Vector3d dv = cmd - velocity_v_;
  if (dv.norm() > a * dt) dv *= a * dt / dv.norm();
  const Eigen::Vector3d v0 = velocity_v_;
  velocity_v_ += dv;
  velocity_p_ += 0.5 * (v0 + velocity_v_) * dt;
  for (int i = 0; i < 3; ++i)
    if (velocity_p_[i] < lo[i] || velocity_p_[i] > hi[i]) {
      velocity_p_[i] = std::clamp(velocity_p_[i], lo[i], hi[i]);
      velocity_v_[i] = 0.0;
    }
  velocity_yaw_ = wrapAngle(velocity_yaw_ + yaw_rate_cmd_ * dt);
  ref_.position = velocity_p_;
  ref_.velocity = velocity_v_;
  ref_.acceleration = (velocity_v_ - v0) / dt;
  ref_.yaw = velocity_yaw_;
  ref_.yaw_rate = yaw_rate_cmd_;
  goal_ = velocity_p_;
  goal_yaw_ = velocity_yaw_;
}

bool FlightSupervisor::trajectoryAt(double t, FlatReference& out) const {
  if (!trajectory_ || pending_trajectory_) return false;
  out = trajectory_->at(std::clamp(t - trajectory_start_, 0.0, trajectory_->duration()));
  return true;
}

const PositionReference& FlightSupervisor::update(double t, const PositionEstimate& x, double dt) {
  last_ = x;
  monitorEnvelope(x, dt);
  if (pending_trajectory_) {
    pending_trajectory_ = false;
    trajectory_start_ = t;
  }
  const bool still = atRestOnGround();
  if (pending_takeoff_) {
    pending_takeoff_ = false;
    state_ = FlightState::kTakingOff;
    ref_.position = x.position;
    ref_.position.z() = std::max(x.position.z(), p_.ground_height);
    ref_.yaw = goal_yaw_;
    climb_speed_ = 0.0;
  }
  if (pending_land_) {
    pending_land_ = false;
    state_ = FlightState::kLanding;
    ref_.position = x.position;
    still_time_ = 0.0;
  }
  ref_.velocity.setZero();
  ref_.acceleration.setZero();
  ref_.jerk.setZero();
  ref_.snap.setZero();
  ref_.yaw_rate = ref_.yaw_acceleration = 0.0;
  if (state_ != FlightState::kFlying) {
    trajectory_.reset();
    endVelocity();
  }
  switch (state_) {
    case FlightState::kLanded:
    case FlightState::kArmed:
    case FlightState::kEmergency:
      ref_.position = x.position;
      ref_.yaw = yawOf(x.attitude);
      break;
    case FlightState::kTakingOff: {
      // Trapezoidal climb: accelerate and brake at climb_accel, cruise at
      // climb_rate; position, velocity and acceleration go to the position
      // loop so the vehicle follows without lag or overshoot.
      const double remaining = goal_.z() - ref_.position.z();
      double speed;
      if (remaining > 0.0 && climb_speed_ * climb_speed_ >= 2.0 * p_.climb_accel * remaining) {
        // Brake with exactly the deceleration that stops at the height.
        speed = std::max(0.0, climb_speed_ - climb_speed_ * climb_speed_ / (2.0 * remaining) * dt);
      } else {
        speed = std::min(climb_limit_, climb_speed_ + p_.climb_accel * dt);
      }
      const double step = 0.5 * (speed + climb_speed_) * dt;
      if (remaining > step && remaining > 1e-4) {
        ref_.position.z() += step;
        ref_.velocity.z() = speed;
        ref_.acceleration.z() = (speed - climb_speed_) / dt;
        climb_speed_ = speed;
      } else {
        ref_.position.z() = goal_.z();
        climb_speed_ = 0.0;
      }
      if (remaining <= step && std::abs(x.position.z() - goal_.z()) < p_.arrival_tolerance &&
          std::abs(x.velocity.z()) < 0.1) {
        state_ = FlightState::kFlying;
        ref_.position = goal_;
      }
      break;
    }
    case FlightState::kFlying:
      if (velocity_mode_ || velocity_pending_) {
        updateVelocity(t, x, dt);
        if (velocity_mode_) break;  // else: timed out, holding (goal_ set)
      }
      if (trajectory_) {
        const double tau = t - trajectory_start_;
        const FlatReference r = trajectory_->at(tau);
        ref_.position = r.position;
        ref_.velocity = r.velocity;
        ref_.acceleration = r.acceleration;
        ref_.jerk = r.jerk;
        ref_.snap = r.snap;
        ref_.yaw = r.yaw;
        ref_.yaw_rate = r.yaw_rate;
        ref_.yaw_acceleration = r.yaw_acceleration;
        if (tau >= trajectory_->duration()) {  // done: hold its end point
          goal_ = r.position;
          goal_yaw_ = r.yaw;
          trajectory_.reset();
        }
        break;
      }
      ref_.position = goal_;
      ref_.yaw = goal_yaw_;
      break;
    case FlightState::kLanding: {
      // Descend at a fixed rate to slightly below the ground so the vehicle
      // settles with thrust under its weight, then disarm once still.
      // land_now: fast_descent_rate down to fast_descent_until, then the same.
      const double floor = p_.ground_height - 0.1;
      const double rate = fast_descent_ && ref_.position.z() > p_.ground_height + p_.fast_descent_until
                              ? p_.fast_descent_rate
                              : p_.descent_rate;
      if (ref_.position.z() > floor) {
        ref_.position.z() = std::max(floor, ref_.position.z() - rate * dt);
        ref_.velocity.z() = ref_.position.z() > floor ? -rate : 0.0;
      }
      still_time_ = still ? still_time_ + dt : 0.0;
      if (still_time_ >= p_.landed_time) state_ = FlightState::kLanded;
      break;
    }
  }
  at_goal_ = state_ == FlightState::kFlying && (x.position - goal_).norm() < p_.arrival_tolerance &&
             std::abs(wrapAngle(yawOf(x.attitude) - goal_yaw_)) < p_.yaw_arrival_tolerance;
  return ref_;
}

}  // namespace kestrel
