// One rotor in axial flow: blade-element thrust closed with momentum theory
// and the power balance of [multicopter_tutorial] ("Control on Electronic Speed
// Controller", mu ~ 0). Dimensional form, per rotor:
//
//   blade element   T = a w^2 - K w u            u = v_i + v_c, total inflow
//   momentum        T = 2 rho A v_i u            (v_c: axial velocity of the
//                                                 rotor relative to the air,
//                                                 > 0 climbing, < 0 in an updraft)
//   power           P = k_P w^3 + T (kappa v_i + v_c)   profile + induced + climb
//
// K = 1/2 N_b rho c R^2 C_la is the blade's lift constant, kappa the induced
// power factor (1 for an ideal rotor). The two remaining constants follow
// from the static thrust test (v_c = 0): with T = k_F w^2 and P = k_M w^3 at
// every speed,
//   a   = k_F + K sqrt(k_F / (2 rho A))
//   k_P = k_M - kappa k_F^(3/2) / sqrt(2 rho A)
// so a rotor at zero airspeed has exactly the static coefficients that the
// rest of the model uses, and the inflow changes thrust and power from there.
// T, u follow in closed form (a quadratic in u); momentum theory is used
// through the vortex-ring region as well (it has no physical closure there:
// an approximation, smooth and monotonic, documented as such).
//
// The simulator evaluates this with the vehicle's truth; the thrust-control
// ESC inverts it with its own, identified constants ([multicopter_tutorial]: "computes
// C_T in real time on the electronic speed controller").
#pragma once
#include <algorithm>
#include <cmath>
#include <string>

#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct RotorInflowParams {
  double thrust_coefficient{5.7231e-6};   // static k_F [N s^2]
  double torque_coefficient{1.7169e-7};   // static k_M [N m s^2]
  double rotor_radius{0.1};               // R [m]
  double air_density{1.225};              // rho [kg/m^3]
  double blade_lift_constant{6.98e-4};    // K [N per (rad/s * m/s)]
  double induced_power_factor{1.15};      // kappa [-]
  // Fields "<prefix>.rotor_radius", ...; k_F and k_M under their own names;
  // k_M must leave a positive profile power.
  void validate(ParamCheck& check, const std::string& prefix, const std::string& thrust_field,
                const std::string& torque_field) const;
  // The rotor's own constants alone (radius, density, K, kappa).
  void validateRotor(ParamCheck& check, const std::string& prefix) const;
};

struct RotorAxialFlow {
  double thrust{0.0};             // T [N], >= 0
  double induced_velocity{0.0};   // v_i [m/s]
  double power{0.0};              // aerodynamic shaft power P [W]
  double torque{0.0};             // P / w [N m] (0 at w = 0)
};

class RotorInflowModel {
 public:
  explicit RotorInflowModel(const RotorInflowParams& p);

  // Thrust, induced velocity and power at rotor speed w >= 0 [rad/s] and
  // axial velocity relative to the air v_c [m/s].
  RotorAxialFlow at(double speed, double axial_velocity) const { return solve<false>(speed, axial_velocity, nullptr); }
  // The same, and dP/dv_c at fixed w [W per m/s] (<= 0: the power falls as
  // the rotor climbs), differentiated in closed form through the induced-
  // velocity root (what the ESC's inflow observer divides its residual by).
  RotorAxialFlow at(double speed, double axial_velocity, double& power_slope) const {
    return solve<true>(speed, axial_velocity, &power_slope);
  }
  // Rotor speed that gives `thrust` at axial velocity v_c (closed form).
  double speedForThrust(double thrust, double axial_velocity) const;
  // Axial velocity in [-limit, limit] at which the rotor at speed w draws
  // aerodynamic power P, found by bisection (P falls monotonically with v_c
  // at fixed w; the bracket end is returned when P lies outside it).
  double axialVelocityForPower(double speed, double power, double limit) const;

  double bladeThrustConstant() const { return a_; }    // a [N s^2]
  double profilePowerConstant() const { return kp_; }  // k_P [N m s^2]
  const RotorInflowParams& params() const { return p_; }

 private:
  // Inline, and the slope only where asked for: the simulator evaluates every
  // rotor in every RK4 stage (20 calls a tick), the ESC's estimator a few more.
  template <bool kSlope>
  RotorAxialFlow solve(double speed, double axial_velocity, double* power_slope) const;

  RotorInflowParams p_;
  double rho_a_;  // rho A
  double a_;
  double kp_;
};

template <bool kSlope>
RotorAxialFlow RotorInflowModel::solve(double speed, double axial_velocity, double* power_slope) const {
  RotorAxialFlow f;
  const double w = std::max(speed, 0.0);
  const double vc = axial_velocity;
  // 2 rho A u^2 + (K w - 2 rho A v_c) u - a w^2 = 0, the root with u > 0
  // (written without cancellation when b > 0).
  const double b = p_.blade_lift_constant * w - 2.0 * rho_a_ * vc;
  const double c = a_ * w * w;
  const double disc = std::sqrt(b * b + 8.0 * rho_a_ * c);
  const double u = b > 0.0 ? 2.0 * c / (b + disc) : (disc - b) / (4.0 * rho_a_);
  f.thrust = a_ * w * w - p_.blade_lift_constant * w * u;
  if (f.thrust < 0.0) {
    // Climbing faster than the blades can push: no thrust, no induced flow.
    f.thrust = 0.0;
    f.induced_velocity = 0.0;
    if (kSlope) *power_slope = 0.0;
  } else {
    f.induced_velocity = u - vc;
    if (kSlope) {
      // d/dv_c of the quadratic: (4 rho A u + b) du = 2 rho A u dv_c, and
      // 4 rho A u + b is the root's discriminant term.
      const double du = 2.0 * rho_a_ * u / disc;
      const double dthrust = -p_.blade_lift_constant * w * du;
      *power_slope = dthrust * (p_.induced_power_factor * f.induced_velocity + vc) +
                     f.thrust * (p_.induced_power_factor * (du - 1.0) + 1.0);
    }
  }
  const double flow = p_.induced_power_factor * f.induced_velocity + vc;
  f.power = kp_ * w * w * w + f.thrust * flow;
  // P / w without dividing: T / w = a w - K u while T > 0 (blade element),
  // and P = k_P w^3 alone when the thrust is clipped to zero.
  f.torque = kp_ * w * w + (f.thrust > 0.0 ? (a_ * w - p_.blade_lift_constant * u) * flow : 0.0);
  return f;
}

}  // namespace kestrel
