// Seed 002's experiment on the constrained rig: the vehicle held at its
// centre of mass (translation locked, rotation free), released from a pitch
// disturbance, the attitude law bringing it back to level with the
// minimum-total-thrust allocation (seed 002 eq. 20-23) and the stock
// open-loop ESC map (eq. 24). The settling time is the time after the
// release from which |pitch| stays within band_fraction of the initial
// disturbance (2 %: 0.46 deg for seed 002's 23 deg).
#pragma once
#include <vector>

#include "kestrel/attitude_laws.hpp"
#include "kestrel/attitude_estimator.hpp"
#include "kestrel/esc_bank.hpp"
#include "kestrel/vehicle_params.hpp"

namespace kestrel {

struct RigExperimentParams {
  double initial_pitch{23.0 * 3.14159265358979323846 / 180.0};  // [rad]
  double duration{10.0};                                         // [s]
  double band_fraction{0.02};
  double dt{1e-3};
};

struct RigExperimentResult {
  double settling_time{-1.0};  // [s]; -1: not settled within the run
  double overshoot_deg{0.0};   // largest pitch beyond level on the other side [deg]
  double peak_command{0.0};    // largest motor command (the seed compares them, its figure 9)
  std::vector<double> t, pitch_deg;  // every 10 ms
};

RigExperimentResult runRigExperiment(const VehicleParams& truth, const VehicleParams& nominal,
                                     const ComplementaryFilterParams& estimator, const AttitudeLawParams& laws,
                                     AttitudeLawType law, const EscSpeedParams& esc, const EscThrustParams& esc_thrust,
                                     const RigExperimentParams& p);

}  // namespace kestrel
