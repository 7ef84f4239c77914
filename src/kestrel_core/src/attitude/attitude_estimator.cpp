#include "kestrel/attitude/attitude_estimator.hpp"

#include <cmath>

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<ComplementaryFilterParams> ComplementaryFilterParams::fields() {
  using P = ComplementaryFilterParams;
  return FieldTable<P>()
      .choice("source", &P::source, kAttitudeSourceNames)
      .number("k_p", &P::k_p, between(1e-3, 100.0))
      .number("k_i", &P::k_i, nonNegative())
      .number("k_mocap", &P::k_mocap, nonNegative())
      .number("accel_gate", &P::accel_gate, between(0.0, 1.0))
      .number("history_s", &P::history_s, between(0.0, 5.0), Need::kOptional)
      .number("gravity", &P::gravity, positive(), Need::kDerived);
}

void ComplementaryFilterParams::validate(ParamCheck& check) const { fields().check(*this, check); }

void ComplementaryFilter::addAttitudeMeasurement(const Eigen::Quaterniond& m, double stamp) {
  if (p_.source != AttitudeSource::kImuMocap || !initialised_ || !(stamp > last_mocap_stamp_) ||
      !m.coeffs().allFinite() || history_count_ == 0 || stamp < historyAt(0).first - 1e-9)
    return;
  last_mocap_stamp_ = stamp;
  // The estimate the filter had when the pose was true (the newest stored
  // sample at or before the stamp).
  const Eigen::Quaterniond* then = &historyAt(history_count_ - 1).second;
  for (size_t i = history_count_; i-- > 0;) {
    then = &historyAt(i).second;
    if (historyAt(i).first <= stamp + 1e-9) break;
  }
  mocap_error_ = attitudeError(*then, m.normalized());
}

void ComplementaryFilter::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& a, double dt, double t,
                                 double initial_yaw) {
  if (!initialised_) {
    const Eigen::Vector3d up_body = a.norm() > 1e-6 ? a.normalized() : Eigen::Vector3d::UnitZ();
    // Level attitude: body z maps to world up; then apply the initial heading.
    const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(up_body, Eigen::Vector3d::UnitZ());
    reset(Eigen::Quaterniond(Eigen::AngleAxisd(initial_yaw, Eigen::Vector3d::UnitZ())) * tilt);
  }
  Eigen::Vector3d w_mes = Eigen::Vector3d::Zero();
  const double norm = a.norm();
  // A multirotor's accelerometer reads its thrust axis (plus drag), not
  // gravity, whenever it accelerates: on a 1 m circle at 0.2 Hz (9 degrees
  // of tilt, |a| / g = 1.013, inside any gate) it pulled the estimate 2.4
  // mrad towards level and cost the Crazyflie 0.8 cm of tracking error. So
  // while motion-capture attitudes arrive it is not used at all; it levels
  // the filter before they do, and is the tilt reference of source imu.
  const bool mocap_fresh = p_.source == AttitudeSource::kImuMocap && t - last_mocap_stamp_ <= p_.history_s;
  if (!mocap_fresh && norm > 1e-6 && std::abs(norm / p_.gravity - 1.0) < p_.accel_gate) {
    const Eigen::Vector3d v_meas = a / norm;
    const Eigen::Vector3d v_est = q_.conjugate() * Eigen::Vector3d::UnitZ();
    w_mes = v_meas.cross(v_est);
  }
  // The held motion-capture error, shrunk by the correction applied since
  // the sample, so one sample is not applied over and over.
  if (p_.source == AttitudeSource::kImuMocap) {
    w_mes += (p_.k_mocap / p_.k_p) * mocap_error_;
    mocap_error_ *= std::exp(-p_.k_mocap * dt);
  }
  bias_ -= p_.k_i * w_mes * dt;
  const Eigen::Vector3d w = gyro - bias_ + p_.k_p * w_mes;
  q_ = (q_ * quaternionExp(w * dt)).normalized();
  if (history_.empty()) history_.resize(static_cast<size_t>(std::ceil(p_.history_s / dt)) + 2);
  if (history_count_ == history_.size()) {  // full: the oldest goes
    history_oldest_ = (history_oldest_ + 1) % history_.size();
    --history_count_;
  }
  history_[(history_oldest_ + history_count_) % history_.size()] = {t, q_};
  ++history_count_;
  while (history_count_ > 0 && historyAt(0).first < t - p_.history_s) {
    history_oldest_ = (history_oldest_ + 1) % history_.size();
    --history_count_;
  }
}

}  // namespace kestrel
