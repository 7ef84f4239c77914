#include "kestrel/predictor/predictor.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/predictor/tracker_gains.hpp"

namespace kestrel {

FieldTable<PredictorParams> PredictorParams::fields() {
  using P = PredictorParams;
  return FieldTable<P>()
      .number("thrust_time_constant", &P::thrust_time_constant, positive())
      .number("attitude_time_constant", &P::attitude_time_constant, positive())
      .number("attitude_feedforward_lag", &P::attitude_feedforward_lag, nonNegative(), Need::kOptional)
      .number("alpha", &P::alpha, between(0.0, 1.0), Need::kOptional)
      .number("beta", &P::beta, between(0.0, 2.0), Need::kOptional)
      .number("gamma", &P::gamma, between(0.0, 1.0), Need::kOptional)
      .choice("gains", &P::gains, kPredictorGainsNames, Need::kOptional)
      .number("measurement_sigma_m", &P::measurement_sigma_m, between(1e-6, 1.0), Need::kOptional)
      .number("disturbance_jerk_psd", &P::disturbance_jerk_psd, between(1e-6, 1e9), Need::kOptional)
      .number("max_horizon_s", &P::max_horizon_s, between(0.001, 5.0))
      .number("imu_bias_time_constant", &P::imu_bias_time_constant, positive(), Need::kOptional)
      .count("reorder_depth", &P::reorder_depth, between(0.0, 1000.0))  // fusions kept for late measurements
      .flag("imu_telemetry", &P::imu_telemetry)
      .flag("compensate", &P::compensate)
      .number("dt", &P::dt, between(1e-5, 0.02), Need::kDerived)
      .number("uplink_delay_s", &P::uplink_delay_s, between(0.0, 1.0), Need::kDerived)
      .number("mass", &P::mass, positive(), Need::kDerived)
      .number("gravity", &P::gravity, positive(), Need::kDerived)
      .number("ground_height", &P::ground_height, finiteOnly(), Need::kDerived);
}

FieldTable<PredictorParams> PredictorParams::tunableFields() {
  return fields().subset({"compensate", "gains", "alpha", "beta", "gamma", "measurement_sigma_m", "disturbance_jerk_psd",
                          "max_horizon_s"});
}

void PredictorParams::validate(ParamCheck& check) const {
  fields().check(*this, check);
  if (attitude_feedforward_lag > attitude_time_constant)  // at most the whole lag is led
    check.inRange("attitude_feedforward_lag", attitude_feedforward_lag, 0.0, attitude_time_constant);
}

void PredictorParams::deriveGains(double measurement_interval_s) {
  if (gains != PredictorGains::kKalman) return;
  const TrackerGains g = steadyStateTrackerGains(measurement_interval_s, measurement_sigma_m, disturbance_jerk_psd);
  alpha = g.alpha;
  beta = g.beta;
  gamma = g.gamma;
}

void PredictorParams::checkTuning(const PredictorParams& before, double interval_s, ParamCheck& check) {
  if (gains == PredictorGains::kKalman && before.gains == PredictorGains::kKalman) {
    const double PredictorParams::*written[3] = {&PredictorParams::alpha, &PredictorParams::beta, &PredictorParams::gamma};
    const char* names[3] = {"alpha", "beta", "gamma"};
    for (int i = 0; i < 3; ++i)
      if (!(this->*written[i] == before.*written[i]))
        check.fail(names[i], "is derived with gains: kalman (from measurement_sigma_m and disturbance_jerk_psd); "
                             "set gains to manual to write it");
  }
  validate(check);
  if (check.ok()) deriveGains(interval_s);
}

void Predictor::retune(const PredictorParams& p) {
  p_.alpha = p.alpha;
  p_.beta = p.beta;
  p_.gamma = p.gamma;
  p_.gains = p.gains;
  p_.measurement_sigma_m = p.measurement_sigma_m;
  p_.disturbance_jerk_psd = p.disturbance_jerk_psd;
  p_.compensate = p.compensate;
  p_.max_horizon_s = p.max_horizon_s;
  cache_valid_ = false;
}

Predictor::Predictor(const PredictorParams& p)
    : p_(p), response_(p.response()), history_(static_cast<size_t>(std::max(0, p.reorder_depth))) {
  refuse_.reserve(static_cast<size_t>(std::max(0, p.reorder_depth)) + 1);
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
  const StampedCommand sc{c.stamp, response_.command(c.thrust, c.attitude, c.angular_velocity)};
  if (!commands_.empty() && c.stamp == commands_.back().stamp) commands_.back() = sc;
  else commands_.push_back(sc);
  // A command that arrives late (realtime mode) may act inside the span the
  // cached prediction already covers: predict from the fused state again.
  if (cache_valid_ && c.stamp + p_.uplink_delay_s < cached_.stamp - 1e-9) cache_valid_ = false;
  pruneCommands();
}

// Keep one command acting at the oldest state a late measurement may rewind
// to, and everything after it.
void Predictor::pruneCommands() {
  const double oldest = history_.empty() ? fused_.stamp : history_.front().before.stamp;
  const double acting_from = oldest - p_.uplink_delay_s;
  while (commands_.size() > 1 && commands_[1].stamp <= acting_from) commands_.pop_front();
}

const Predictor::StampedCommand* Predictor::commandActingAt(double t) const {
  const StampedCommand* acting = nullptr;
  for (size_t i = 0; i < commands_.size(); ++i) {
    const StampedCommand& c = commands_[i];
    if (c.stamp + p_.uplink_delay_s <= t + 1e-9) acting = &c;
    else break;
  }
  return acting;
}

void Predictor::propagate(ModelState& s, double until, bool learn) const {
  const long steps = std::lround((until - s.stamp) / p_.dt);
  // Time only moves forward here, so the acting command (and the IMU
  // sample) is found by walking the time-ordered history once instead of
  // searching it every step.
  const ResponseCommand* acting = nullptr;
  size_t next = 0;
  size_t imu = 0;
  const bool use_imu = p_.imu_telemetry && !imu_.empty();
  const double k_bias = std::min(1.0, p_.dt / p_.imu_bias_time_constant);
  for (long i = 0; i < steps; ++i) {
    // The command acting during (t, t+dt] is the one the vehicle holds at t.
    while (next < commands_.size() && commands_[next].stamp + p_.uplink_delay_s <= s.stamp + 1e-9)
      acting = &commands_[next++].command;
    // The IMU sample measured at t, if telemetry has brought it.
    const ImuSample* measured = nullptr;
    if (use_imu) {
      while (imu < imu_.size() && imu_[imu].stamp < s.stamp - 0.5 * p_.dt) ++imu;
      if (imu < imu_.size() && imu_[imu].stamp <= s.stamp + 0.5 * p_.dt) measured = &imu_[imu];
    }
    Eigen::Vector3d a;
    if (measured) {
      // Measured: the body rate turns the attitude, the specific force is
      // the acceleration; the response model's thrust state runs along so
      // the modelled span after it starts from the commanded thrust.
      const Eigen::Quaterniond q = s.response.attitude;
      response_.step(s.response, acting);
      a = q * measured->specific_force;
      if (learn) {
        const Eigen::Vector3d z_body = q * Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d modelled = z_body * (s.response.thrust / p_.mass) +
                                         p_.rotor_drag.acceleration(s.response.thrust, z_body, s.velocity);
        s.acceleration_bias += k_bias * (a - modelled - s.acceleration_bias);
      }
      const Eigen::Vector3d turn = measured->gyro * p_.dt;
      const double angle = turn.norm();
      s.response.attitude =
          angle > 1e-12 ? (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle))).normalized() : q;
      a.z() -= p_.gravity;
    } else {
      a = response_.step(s.response, acting);
      if (p_.rotor_drag.active())
        a += p_.rotor_drag.acceleration(s.response.thrust, s.response.attitude * Eigen::Vector3d::UnitZ(), s.velocity);
      a.z() -= p_.gravity;
      a += s.acceleration_bias;
    }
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

void Predictor::addImu(const ImuSample& sample) {
  if (!p_.imu_telemetry || !sample.gyro.allFinite() || !sample.specific_force.allFinite()) return;
  if (!imu_.empty() && sample.stamp <= imu_.back().stamp) return;
  imu_.push_back(sample);
  // Samples inside the span the cached prediction covers change it.
  if (cache_valid_ && sample.stamp < cached_.stamp) cache_valid_ = false;
  const double oldest = history_.empty() ? fused_.stamp : history_.front().before.stamp;
  while (imu_.size() > 1 && imu_[1].stamp <= oldest) imu_.pop_front();
}

// Fuse one measurement newer than the fused state.
void Predictor::fuse(const PoseMeasurement& m) {
  history_.push_back(Fusion{fused_, m});  // the oldest goes when full
  const double interval = m.stamp - fused_.stamp;
  ModelState s = fused_;
  propagate(s, m.stamp, true);
  const Eigen::Vector3d innovation = m.position - s.position;
  s.position += p_.alpha * innovation;
  s.velocity += (p_.beta / interval) * innovation;
  // With IMU telemetry the model error is learnt from the IMU instead.
  if (!p_.imu_telemetry) s.acceleration_bias += (p_.gamma / (interval * interval)) * innovation;
  s.response.attitude = m.attitude;
  fused_ = s;
}

void Predictor::addMeasurement(const PoseMeasurement& m) {
  if (!initialised_) {
    fused_.position = m.position;
    fused_.velocity.setZero();
    fused_.response.attitude = m.attitude;
    const StampedCommand* c = commandActingAt(m.stamp);
    fused_.response.thrust = c ? c->command.thrust : 0.0;
    fused_.stamp = m.stamp;
    initialised_ = true;
    cache_valid_ = false;
    return;
  }
  if (m.stamp > fused_.stamp) {
    fuse(m);
  } else {
    // Late: find the first fusion newer than it, rewind to the state before
    // that one, and fuse it and the newer ones again in time order.
    size_t i = 0;
    while (i < history_.size() && history_[i].measurement.stamp < m.stamp) ++i;
    const bool repeat = i < history_.size() && history_[i].measurement.stamp == m.stamp;
    if (i == history_.size() || repeat || history_[i].before.stamp >= m.stamp) {
      ++dropped_;  // older than the history reaches, or already fused
      return;
    }
    ++reordered_;
    // The measurements to fuse again, oldest first (copied out: fuse()
    // rebuilds the history; the buffer is sized once in the constructor).
    refuse_.clear();
    refuse_.push_back(m);
    for (size_t k = i; k < history_.size(); ++k) refuse_.push_back(history_[k].measurement);
    fused_ = history_[i].before;
    history_.truncate(i);
    for (const PoseMeasurement& r : refuse_) fuse(r);
  }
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
    out.attitude = fused_.response.attitude;
    return PredictorStatus::kOk;
  }
  const double target = now + p_.uplink_delay_s;
  out.stamp = target;
  out.horizon = target - fused_.stamp;
  if (out.horizon > p_.max_horizon_s) {
    out.position = fused_.position;
    out.velocity = fused_.velocity;
    out.attitude = fused_.response.attitude;
    return PredictorStatus::kHorizonExceeded;
  }
  const bool reuse = cache_valid_ && cached_.stamp <= target + 1e-12 && cached_.stamp >= fused_.stamp;
  ModelState s = reuse ? cached_ : fused_;
  propagate(s, target);
  cached_ = s;
  cache_valid_ = true;
  out.position = s.position;
  out.velocity = s.velocity;
  out.attitude = s.response.attitude;
  return PredictorStatus::kOk;
}

}  // namespace kestrel
