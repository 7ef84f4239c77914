// How accurately Simulator::step integrates a vehicle with its motors and
// aerodynamics in the loop (issue 16): the same 2 s open-loop manoeuvre
// flown at several step sizes against a far finer one.
//
// The manoeuvre: commands around the hover command (a collective swell,
// roll, pitch and yaw doublets through each rotor's position and spin),
// piecewise constant on a 1 ms grid so that every step size integrates
// exactly the same input, in a (2, 1, 0.5) m/s wind, 50 m above the ground.
// With a fourth-order integrator the error falls about 16-fold per halving.
#pragma once
#include <vector>

#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

struct IntegratorConvergence {
  // Largest position error over the manoeuvre at a step of 1, 1/2, 1/4 ms
  // against the 1/32 ms flight [m].
  std::vector<double> errors_m;
  double against_16x_m{0.0};  // the 1 ms flight against the 1/16 ms one [m]
  double travel_m{0.0};       // how far the reference flight moved [m]
  double turn_rad{0.0};       // and turned [rad]
  // errors_m[i] / errors_m[i + 1].
  std::vector<double> ratios() const;
};

IntegratorConvergence integratorConvergence(const VehicleParams& vehicle);

}  // namespace kestrel
