#include "kestrel/predictor.hpp"

#include <cmath>

namespace kestrel {

void PredictorParams::validate(ParamCheck& check) const {
  check.inRange("predictor.dt", dt, 1e-5, 0.02);
  check.inRange("predictor.uplink_delay_s", uplink_delay_s, 0.0, 1.0);
  check.positive("predictor.thrust_time_constant", thrust_time_constant);
  check.positive("predictor.attitude_time_constant", attitude_time_constant);
  check.inRange("predictor.gamma", gamma, 0.0, 1.0);
  check.inRange("predictor.alpha", alpha, 0.0, 1.0);
  check.inRange("predictor.beta", beta, 0.0, 2.0);
  check.inRange("predictor.max_horizon_s", max_horizon_s, 0.001, 5.0);
  check.positive("predictor.mass", mass);
  check.positive("predictor.gravity", gravity);
  check.finite("predictor.ground_height", ground_height);
}

const char* toString(PredictorStatus s) {
  switch (s) {
    case PredictorStatus::kOk: return "ok";
    case PredictorStatus::kNoMeasurement: return "no measurement yet";
    case PredictorStatus::kHorizonExceeded: return "prediction horizon exceeded";
  }
  return "?";
}

void Predictor::addCommand(const IssuedCommand& c) {
  if (!commands_.empty() && c.stamp < commands_.back().stamp) return;  // keep time order
  if (!commands_.empty() && c.stamp == commands_.back().stamp) commands_.back() = c;
  else commands_.push_back(c);
  // A command that arrives late (realtime mode) may act inside the span the
  // cached prediction already covers: predict from the fused state again.
  if (cache_valid_ && c.stamp + p_.uplink_delay_s < cached_.stamp - 1e-9) cache_valid_ = false;
  pruneCommands();
}

// Keep one command acting at the fused time and everything after it.
void Predictor::pruneCommands() {
  const double acting_from = fused_.stamp - p_.uplink_delay_s;
  while (commands_.size() > 1 && commands_[1].stamp <= acting_from) commands_.pop_front();
}

const IssuedCommand* Predictor::commandActingAt(double t) const {
  const IssuedCommand* acting = nullptr;
  for (const IssuedCommand& c : commands_) {
    if (c.stamp + p_.uplink_delay_s <= t + 1e-9) acting = &c;
    else break;
  }
  return acting;
}

void Predictor::propagate(ModelState& s, double until) const {
  const long steps = std::lround((until - s.stamp) / p_.dt);
  const double k_thrust = 1.0 - std::exp(-p_.dt / p_.thrust_time_constant);
  const double k_att = 1.0 - std::exp(-p_.dt / p_.attitude_time_constant);
  // Time only moves forward here, so the acting command is found by walking
  // the (time-ordered) history once instead of searching it every step.
  const IssuedCommand* acting = nullptr;
  size_t next = 0;
  for (long i = 0; i < steps; ++i) {
    // The command acting during (t, t+dt] is the one the vehicle holds at t.
    while (next < commands_.size() && commands_[next].stamp + p_.uplink_delay_s <= s.stamp + 1e-9) acting = &commands_[next++];
    const double thrust_cmd = acting ? acting->thrust : 0.0;
    s.thrust += k_thrust * (thrust_cmd - s.thrust);
    if (acting) {
      // First-order attitude lag: normalised linear step towards the command
      // (the same first-order response as slerp to O(k^2), far cheaper).
      const Eigen::Vector4d target = s.attitude.coeffs().dot(acting->attitude.coeffs()) < 0.0
                                         ? Eigen::Vector4d(-acting->attitude.coeffs())
                                         : Eigen::Vector4d(acting->attitude.coeffs());
      s.attitude.coeffs() += k_att * (target - s.attitude.coeffs());
      s.attitude.normalize();
    }
    Eigen::Vector3d a = s.attitude * Eigen::Vector3d(0.0, 0.0, s.thrust / p_.mass);
    a.z() -= p_.gravity;
    a += s.acceleration_bias;
    s.velocity += a * p_.dt;
    s.position += s.velocity * p_.dt;
    if (s.position.z() <= p_.ground_height && a.z() <= 0.0) {
      s.position.z() = p_.ground_height;
      s.velocity.setZero();
    }
    s.stamp += p_.dt;
  }
  s.stamp = until;
}

void Predictor::addMeasurement(const PoseMeasurement& m) {
  if (!initialised_) {
    fused_.position = m.position;
    fused_.velocity.setZero();
    fused_.attitude = m.attitude;
    const IssuedCommand* c = commandActingAt(m.stamp);
    fused_.thrust = c ? c->thrust : 0.0;
    fused_.stamp = m.stamp;
    initialised_ = true;
    cache_valid_ = false;
    return;
  }
  if (m.stamp <= fused_.stamp) {
    ++dropped_;
    return;
  }
  const double interval = m.stamp - fused_.stamp;
  ModelState s = fused_;
  propagate(s, m.stamp);
  const Eigen::Vector3d innovation = m.position - s.position;
  s.position += p_.alpha * innovation;
  s.velocity += (p_.beta / interval) * innovation;
  s.acceleration_bias += (p_.gamma / (interval * interval)) * innovation;
  s.attitude = m.attitude;
  fused_ = s;
  cache_valid_ = false;
  pruneCommands();
}

PredictorStatus Predictor::predict(double now, PredictedState& out) const {
  if (!initialised_) return PredictorStatus::kNoMeasurement;
  if (!p_.compensate) {
    out.stamp = fused_.stamp;
    out.horizon = 0.0;
    out.position = fused_.position;
    out.velocity = fused_.velocity;
    out.attitude = fused_.attitude;
    return PredictorStatus::kOk;
  }
  const double target = now + p_.uplink_delay_s;
  out.stamp = target;
  out.horizon = target - fused_.stamp;
  if (out.horizon > p_.max_horizon_s) {
    out.position = fused_.position;
    out.velocity = fused_.velocity;
    out.attitude = fused_.attitude;
    return PredictorStatus::kHorizonExceeded;
  }
  const bool reuse = cache_valid_ && cached_.stamp <= target + 1e-12 && cached_.stamp >= fused_.stamp;
  ModelState s = reuse ? cached_ : fused_;
  propagate(s, target);
  cached_ = s;
  cache_valid_ = true;
  out.position = s.position;
  out.velocity = s.velocity;
  out.attitude = s.attitude;
  return PredictorStatus::kOk;
}

}  // namespace kestrel
