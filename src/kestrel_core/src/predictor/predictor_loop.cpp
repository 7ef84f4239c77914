#include "kestrel/predictor/predictor_loop.hpp"

namespace kestrel {

void PredictorLoop::addCommand(const AttitudeSetpoint& sp) {
  IssuedCommand c;
  c.stamp = sp.stamp;
  c.thrust = sp.armed ? sp.thrust : 0.0;
  c.attitude = sp.attitude;
  c.angular_velocity = sp.armed ? sp.angular_velocity : Eigen::Vector3d::Zero();
  // The position loop holds its command between updates (100 Hz) and it is
  // handed on every tick: a repeat of the last one changes nothing the
  // replay does (the earlier entry acts on), so it is not
  // stored again.
  if (has_last_ && c.thrust == last_command_.thrust && c.attitude.coeffs() == last_command_.attitude.coeffs() &&
      c.angular_velocity == last_command_.angular_velocity && c.stamp >= last_command_.stamp)
    return;
  last_command_ = c;
  has_last_ = true;
  predictor_.addCommand(c);
}

LatencyEstimatorParams PredictorLoop::latencyParams(const PredictorParams& p) {
  LatencyEstimatorParams l;
  l.dt = p.dt;
  return l;
}

StateEstimate PredictorLoop::update(double now, const std::optional<PoseMeasurement>& m) {
  if (m) {
    latency_.addMeasurement(now, m->stamp);
    predictor_.addMeasurement(*m);
    if (!last_ || m->stamp > last_->stamp) last_ = m;
  }
  PredictedState p;
  status_ = predictor_.predict(now, p);
  StateEstimate e;
  e.valid = status_ == PredictorStatus::kOk;
  e.stamp = p.stamp;
  e.horizon = p.horizon;
  e.position = p.position;
  e.velocity = p.velocity;
  e.attitude = p.attitude;
  e.external_acceleration = predictor_.accelerationBias();
  if (last_) {
    e.measured_valid = true;
    e.measured_stamp = last_->stamp;
    e.measured_attitude = last_->attitude;
  }
  return e;
}

}  // namespace kestrel
