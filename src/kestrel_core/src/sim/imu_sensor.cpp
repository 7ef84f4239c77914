#include "kestrel/sim/imu_sensor.hpp"

#include <cmath>

namespace kestrel {

namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

void ImuNoiseParams::validate(ParamCheck& check, double dt) const {
  if (!check.positive("imu_noise.dt", dt)) return;
  const double root_dt = std::sqrt(dt);
  check.inRange("imu_noise.gyro_noise_density", gyro_noise_density, 0.0, 1.0 * root_dt);
  check.inRange("imu_noise.gyro_bias_random_walk", gyro_bias_random_walk, 0.0, 1.0);
  check.inRange("imu_noise.accel_noise_density", accel_noise_density, 0.0, 10.0 * root_dt);
  check.inRange("imu_noise.accel_bias_random_walk", accel_bias_random_walk, 0.0, 10.0);
  for (int i = 0; i < 3; ++i) {
    check.inRange(std::string("imu_noise.gyro_bias_initial.") + kAxis[i], gyro_bias_initial[i], -1.0, 1.0);
    check.inRange(std::string("imu_noise.accel_bias_initial.") + kAxis[i], accel_bias_initial[i], -5.0, 5.0);
  }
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
