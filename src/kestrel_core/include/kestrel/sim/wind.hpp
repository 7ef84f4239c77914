// World-frame wind: a constant part, an optional step ([mishra2017]'s benchmark:
// 5, 5, 5 m/s switched on at t = 25 s) and optional Dryden-type turbulence.
//
// Turbulence model. Each world axis i carries an independent first-order
// Gauss-Markov process u_i with standard deviation sigma_i and correlation
// time tau_i = L_i / V (Taylor's frozen-turbulence hypothesis: the vehicle
// flies through a fixed gust field at the mean relative airspeed V). Its
// spectrum Phi(w) = 2 sigma^2 tau / (1 + (tau w)^2) is the first-order
// ("low-order") form of the Dryden spectra: it equals the longitudinal Dryden
// spectrum and replaces the second-order lateral/vertical Dryden spectra by
// the same first-order shape (same variance and integral scale, slightly
// different high-frequency roll-off). It is discretised exactly, not by Euler:
//   u_{k+1} = a u_k + sigma sqrt(1 - a^2) n_k,   a = exp(-V dt / L),  n_k ~ N(0,1)
// so the stationary standard deviation is exactly sigma at any dt and the
// lag-one autocorrelation is exactly a; u_0 is drawn from the stationary
// distribution N(0, sigma^2), so there is no start-up transient.
//
// Limits: sigma, L and V are constants (no altitude dependence of the
// MIL-F-8785C / MIL-HDBK-1797 scales, no change with the vehicle's actual
// airspeed); one value per axis for the whole vehicle (no spatial structure,
// no gust gradients across the rotors, no rotational turbulence); axes are
// independent and expressed in the world frame rather than the mean-wind
// frame; at hover (V -> 0) the frozen-field assumption breaks down, so choose
// V as the gust-field advection speed you want (e.g. the mean wind speed).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/random.hpp"

namespace kestrel {

struct WindParams {
  Eigen::Vector3d constant{Eigen::Vector3d::Zero()};  // world air velocity [m/s]
  Eigen::Vector3d step{Eigen::Vector3d::Zero()};      // added from step_time on [m/s]
  double step_time{-1.0};                             // [s]; negative: no step
  struct Turbulence {
    bool enabled{false};
    Eigen::Vector3d sigma{Eigen::Vector3d::Zero()};  // standard deviation per world axis [m/s]
    // Integral length scales [m]; defaults: MIL-F-8785C low-altitude scales at
    // h = 10 m (L_u = L_v = h / (0.177 + 0.000823 h)^1.2 in ft, L_w = h).
    Eigen::Vector3d length_scale{67.0, 67.0, 10.0};
    double airspeed{5.0};  // mean relative airspeed V that sets tau = L / V [m/s]
  } turbulence;
  uint64_t seed{1};
  void validate(ParamCheck& check) const;
  static FieldTable<WindParams> fields();
  static FieldTable<Turbulence> turbulenceFields();  // names, limits, units (field_table.hpp)
};

class WindModel {
 public:
  WindModel(const WindParams& p, double dt);

  // World air velocity at time t [m/s]. Call once per tick, in tick order:
  // the first call returns the initial turbulence sample, each later call
  // advances the turbulence by one dt (t only decides the step, which is on
  // for t >= step_time, with 1 ns of slack so that t = tick * dt rounding
  // never delays it by a tick).
  Eigen::Vector3d update(double t);

  // Turbulence part of the most recent update() (before any: the initial sample).
  const Eigen::Vector3d& turbulence() const { return turbulence_; }
  // Per-axis a = exp(-V dt / L) of the discrete process (zero when disabled).
  const Eigen::Vector3d& correlation() const { return a_; }
  const WindParams& params() const { return p_; }

 private:
  WindParams p_;
  double dt_;
  GaussianSource rng_;
  Eigen::Vector3d a_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d drive_{Eigen::Vector3d::Zero()};  // sigma sqrt(1 - a^2)
  Eigen::Vector3d turbulence_{Eigen::Vector3d::Zero()};
  bool started_{false};
};

}  // namespace kestrel
