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
  if (state_ != FlightState::kLanded && state_ != FlightState::kEmergency && state_ != FlightState::kArmed)
    return refuse(std::string("takeoff refused: vehicle is ") + toString(state_) + ", not landed");
  if (state_ == FlightState::kEmergency && !atRestOnGround())
    return refuse("takeoff refused: after an emergency stop the vehicle must first be at rest on the ground");
  const double h = height > 0.0 ? height : p_.takeoff_height;
  if (h < p_.min_flight_height)
    return refuse(CommandMessage::format("takeoff refused: height %g m is below supervisor.min_flight_height %g m",
                                         h, p_.min_flight_height)
                      .c_str());
  Eigen::Vector3d target = last_.position;
  target.z() = p_.ground_height + h;
  if (!inFence(target)) return refuse("takeoff refused: target height outside the geofence");
  pending_takeoff_ = true;
  goal_ = target;
  goal_yaw_ = yawOf(last_.attitude);
  return {true, CommandMessage::format("taking off to %g m", h)};
}

CommandResult FlightSupervisor::land() {
  if (state_ != FlightState::kFlying && state_ != FlightState::kTakingOff)
    return refuse(std::string("land refused: vehicle is ") + toString(state_));
  pending_land_ = true;
  fast_descent_ = false;
  trajectory_.reset();
  pending_trajectory_ = false;
  return {true, "landing"};
}

CommandResult FlightSupervisor::landNow() {
  if (state_ != FlightState::kFlying && state_ != FlightState::kTakingOff && state_ != FlightState::kLanding)
    return refuse(std::string("land_now refused: vehicle is ") + toString(state_));
  if (state_ != FlightState::kLanding) pending_land_ = true;
  fast_descent_ = true;
  trajectory_.reset();
  pending_trajectory_ = false;
  return {true, CommandMessage::format("landing now: %g m/s down to %g m above the ground, then %g m/s",
                                       p_.fast_descent_rate, p_.fast_descent_until, p_.descent_rate)};
}

CommandResult FlightSupervisor::goTo(const Eigen::Vector3d& target, double yaw) {
  if (!target.allFinite() || !std::isfinite(yaw))
    return refuse("goto refused: target and yaw must be finite numbers; goal unchanged");
  if (!inFence(target)) {
    std::ostringstream os;
    os << "goto refused: target (" << target.transpose() << ") outside the geofence [" << p_.fence_min.transpose()
       << "] .. [" << p_.fence_max.transpose() << "]; goal unchanged";
    return refuse(os.str());
  }
  if (target.z() < envelope_.min_height)
    return refuse(CommandMessage::format("goto refused: target z %g m is below the minimum flight height %g m "
                                         "(supervisor.min_flight_height %g m above the ground; to land, use land); "
                                         "goal unchanged",
                                         target.z(), envelope_.min_height, p_.min_flight_height)
                      .c_str());
  if (state_ != FlightState::kFlying)
    return refuse(std::string("goto refused: vehicle is ") + toString(state_) + ", goto needs flying");
  goal_ = target;
  goal_yaw_ = std::remainder(yaw, 2.0 * M_PI);  // (-pi, pi]: the status shows the heading, not the turns
  at_goal_ = false;
  trajectory_.reset();  // a go-to takes over from a trajectory
  pending_trajectory_ = false;
  return {true, "goal accepted"};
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
  const double offset = (tr->at(0.0).position - goal_).norm();
  if (offset > p_.max_trajectory_start_offset)
    return refuse("trajectory refused: starts " + std::to_string(offset) + " m from the current goal (limit " +
                  std::to_string(p_.max_trajectory_start_offset) + " m)");
  trajectory_ = std::move(tr);
  pending_trajectory_ = true;
  return {true, CommandMessage::format("following %s for %f s", trajectory_->name(), T)};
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
    event("envelope: on the ground while flying: landing");
  }
}

CommandResult FlightSupervisor::emergencyStop() {
  trajectory_.reset();
  state_ = FlightState::kEmergency;
  pending_takeoff_ = pending_land_ = false;
  fast_descent_ = false;
  return {true, "emergency stop: motors cut"};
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
  if (state_ != FlightState::kFlying) trajectory_.reset();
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
        speed = std::min(p_.climb_rate, climb_speed_ + p_.climb_accel * dt);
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
