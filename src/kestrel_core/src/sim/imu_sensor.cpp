#include "kestrel/sim/imu_sensor.hpp"

#include <cmath>

namespace kestrel {

namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

FieldTable<ImuNoiseParams> ImuNoiseParams::fields() {
  using P = ImuNoiseParams;
  return FieldTable<P>()
      .flag("enabled", &P::enabled)
      .number("gyro_noise_density", &P::gyro_noise_density, nonNegative(), Need::kOptional)
      .number("gyro_bias_random_walk", &P::gyro_bias_random_walk, between(0.0, 1.0), Need::kOptional)
      .vector("gyro_bias_initial", &P::gyro_bias_initial, between(-1.0, 1.0), Need::kOptional)
      .number("accel_noise_density", &P::accel_noise_density, nonNegative(), Need::kOptional)
      .number("accel_bias_random_walk", &P::accel_bias_random_walk, between(0.0, 10.0), Need::kOptional)
      .vector("accel_bias_initial", &P::accel_bias_initial, between(-5.0, 5.0), Need::kOptional)
      .seed("seed", &P::seed);
}

void ImuNoiseParams::validate(ParamCheck& check, double dt) const {
  fields().check(*this, check);
  // A per-sample sigma above 1 rad/s or 10 m/s^2 is no IMU.
  if (!check.positive("dt", dt)) return;
  if (gyro_noise_density > 1.0 * std::sqrt(dt))
    check.inRange("gyro_noise_density", gyro_noise_density, 0.0, 1.0 * std::sqrt(dt));
  if (accel_noise_density > 10.0 * std::sqrt(dt))
    check.inRange("accel_noise_density", accel_noise_density, 0.0, 10.0 * std::sqrt(dt));
}

ImuSensor::ImuSensor(const ImuNoiseParams& p, double dt)
    : p_(p),
      rng_(p.seed),
      gyro_sigma_(p.gyro_noise_density / std::sqrt(dt)),
      accel_sigma_(p.accel_noise_density / std::sqrt(dt)),
      gyro_walk_(p.gyro_bias_random_walk * std::sqrt(dt)),
      accel_walk_(p.accel_bias_random_walk * std::sqrt(dt)),
      gyro_bias_(p.enabled ? p.gyro_bias_initial : Eigen::Vector3d::Zero()),
      accel_bias_(p.enabled ? p.accel_bias_initial : Eigen::Vector3d::Zero()) {}

ImuReading ImuSensor::measure(const ImuReading& truth) {
  if (!p_.enabled) return truth;
  const Eigen::Vector3d gyro_noise = rng_.gaussian3();
  const Eigen::Vector3d accel_noise = rng_.gaussian3();
  if (started_) {
    gyro_bias_ += gyro_walk_ * rng_.gaussian3();
    accel_bias_ += accel_walk_ * rng_.gaussian3();
  }
  started_ = true;
  ImuReading m;
  m.gyro = truth.gyro + gyro_bias_ + gyro_sigma_ * gyro_noise;
  m.specific_force = truth.specific_force + accel_bias_ + accel_sigma_ * accel_noise;
  return m;
}

}  // namespace kestrel
