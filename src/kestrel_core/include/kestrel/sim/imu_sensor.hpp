// IMU error model ([multicopter_tutorial]: Omega_IMU = Omega + b_Omega + eta,
// a_IMU = R^T (dv/dt - g e3) + b_a + eta_a): per axis, additive white noise
// plus a bias that starts at a given value and drifts as a random walk.
//
// Continuous-time parameters as on IMU data sheets and in Kalibr/Allan
// variance terms, discretised for a sample period dt:
//   white noise  sigma_d = noise_density / sqrt(dt)           per sample
//   bias walk    b_{k+1} = b_k + bias_random_walk sqrt(dt) n_k per sample
// so the bias of the sample taken at t = k dt has variance rw^2 t about its
// initial value. measurement = truth + bias + white noise; the bias of the
// first sample is exactly the initial bias. Not modelled: scale factor and
// misalignment errors, g-sensitivity, quantisation, saturation, temperature
// drift, and the band-limiting anti-alias filter (the noise is white up to
// the Nyquist frequency 1 / (2 dt)).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/random.hpp"
#include "kestrel/common/loop_messages.hpp"  // ImuReading

namespace kestrel {

struct ImuNoiseParams {
  bool enabled{false};
  // Defaults: a consumer MEMS IMU (MPU-6000 class: 0.005 deg/s/sqrt(Hz),
  // 400 ug/sqrt(Hz)) with zero turn-on bias.
  double gyro_noise_density{8.7e-5};     // [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk{2.0e-5};  // [rad/s^2/sqrt(Hz)]
  Eigen::Vector3d gyro_bias_initial{Eigen::Vector3d::Zero()};  // [rad/s]
  double accel_noise_density{3.9e-3};    // [m/s^2/sqrt(Hz)]
  double accel_bias_random_walk{4.0e-4}; // [m/s^3/sqrt(Hz)]
  Eigen::Vector3d accel_bias_initial{Eigen::Vector3d::Zero()};  // [m/s^2]
  uint64_t seed{2};
  // dt: the IMU sample period; the per-sample white noise density / sqrt(dt)
  // must stay below 1 rad/s (gyro) and 10 m/s^2 (accelerometer).
  void validate(ParamCheck& check, double dt) const;
  static FieldTable<ImuNoiseParams> fields();  // names, limits, units (field_table.hpp)
};

class ImuSensor {
 public:
  ImuSensor(const ImuNoiseParams& p, double dt);

  // One sample per call, in time order. Disabled: returns truth exactly.
  // Random numbers per call: gyro noise xyz, accel noise xyz, then (from the
  // second call on) gyro bias step xyz, accel bias step xyz.
  ImuReading measure(const ImuReading& truth);

  // Biases contained in the most recent measure() (before any: the initial
  // ones; disabled: zero).
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  const Eigen::Vector3d& accelBias() const { return accel_bias_; }
  // Per-sample white-noise standard deviations density / sqrt(dt).
  double gyroNoiseSigma() const { return gyro_sigma_; }
  double accelNoiseSigma() const { return accel_sigma_; }

 private:
  ImuNoiseParams p_;
  GaussianSource rng_;
  double gyro_sigma_{0.0};
  double accel_sigma_{0.0};
  double gyro_walk_{0.0};   // rw sqrt(dt)
  double accel_walk_{0.0};
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  bool started_{false};
};

}  // namespace kestrel
