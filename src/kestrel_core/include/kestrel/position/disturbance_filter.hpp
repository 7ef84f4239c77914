// Conditioning of the disturbance observer's estimate before the position
// law cancels it (position.disturbance_*).
//
// The predictor's model-error state (alpha-beta-gamma) moves in steps at
// each motion-capture innovation and lags a changing disturbance: a ramp of
// rate r is followed r * beta T / gamma behind (T the measurement interval),
// it is learnt at the measurement's time stamp (the motion-capture delay),
// and the command that cancels it acts only after the uplink delay and the
// attitude response. Flying a helix through a crosswind the drag changes
// with the vehicle's velocity at the helix rate, and that lag alone left
// about 2 cm of tracking error on the AR.Drone ([mishra2017] benchmark).
//
// Here: a first-order low-pass on the estimate (time_constant), its rate of
// change low-passed again (rate_time_constant: long enough that a step in
// the disturbance does not become a kick), and the estimate extrapolated
// along that rate by lead_s, the lag of the chain above. The rate is also
// handed to the flatness feed-forward, so the attitude re-tilts with the
// disturbance instead of lagging it by the attitude loop's 2 zeta / wn.
#pragma once
#include <Eigen/Core>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct DisturbanceFilterParams {
  double time_constant{0.05};       // low-pass on the estimate [s]; 0: none
  double rate_time_constant{0.3};   // low-pass on its rate [s]; 0: none
  double lead_s{0.0};               // extrapolation along the rate [s]; 0: none
  void validate(ParamCheck& check) const;
  static FieldTable<DisturbanceFilterParams> fields();  // names, limits, units (field_table.hpp)
};

class DisturbanceFilter {
 public:
  explicit DisturbanceFilter(const DisturbanceFilterParams& p) : p_(p) {}
  // One step of length dt [s] with the observer's raw estimate [m/s^2];
  // starts from zero (armed on the ground, nothing to cancel yet).
  void update(const Eigen::Vector3d& raw, double dt);
  void reset();
  // New time constants and lead from the next update (live tuning); the
  // filtered estimate and its rate are kept.
  void retune(const DisturbanceFilterParams& p) { p_ = p; }
  // The estimate to cancel: low-passed and led [m/s^2].
  Eigen::Vector3d acceleration() const { return filtered_ + p_.lead_s * rate_; }
  // Its rate of change [m/s^3].
  const Eigen::Vector3d& rate() const { return rate_; }

 private:
  DisturbanceFilterParams p_;
  Eigen::Vector3d filtered_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d rate_{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
