// Secondary aerodynamics of a multirotor (seed 004, "secondary aerodynamic
// effects"), four effects, each switched on separately and all off by
// default (the seeds give no numbers). Air-relative velocities:
//   v_rel      = R^T (v - v_wind)               at the centre of mass, body axes
//   v_rel,i    = v_rel + omega x r_i            at rotor i's hub
//
// (a) rotor drag / blade flapping (horizontal, linear in speed):
//       F_i = -c_rd w_i (v_rel,i,x, v_rel,i,y, 0),  moment r_i x F_i
// (b) parasitic body drag (quadratic), per body axis k, at the centre of mass:
//       F_k = -c_k v_rel,k |v_rel,k|
// (c) ground effect (Cheeseman-Bennett), per rotor thrust gain
//       g_i = 1 / (1 - (R_rotor / (4 h_i))^2),  capped at max_gain,
//     h_i = world height of rotor i's hub above the ground plane (tilt of the
//     disc is ignored); g_i = max_gain where the formula exceeds it or h_i <= R/4.
// (d) axial inflow (inflow damping): T_i = k_F w_i^2 - c_ax w_i v_ax,i,
//     v_ax,i = v_rel,i,z (positive climbing relative to the air), T_i >= 0:
//     an updraft raises the thrust at constant rotor speed, a climb lowers it.
// Thrust of rotor i: T_i = g_i * max(0, k_F w_i^2 - c_ax w_i v_ax,i), along body +z.
#pragma once
#include <Eigen/Core>

#include "kestrel/param_check.hpp"
#include "kestrel/rigid_body.hpp"

namespace kestrel {

struct VehicleParams;

struct RotorDragParams {
  bool enabled{false};
  double coefficient{0.0};  // c_rd [N per (rad/s * m/s)]
};

struct BodyDragParams {
  bool enabled{false};
  Eigen::Vector3d coefficient{Eigen::Vector3d::Zero()};  // c per body axis x, y, z [N/(m/s)^2]
};

struct GroundEffectParams {
  bool enabled{false};
  double rotor_radius{0.1};  // R_rotor [m]
  double max_gain{1.5};      // cap of the thrust gain, >= 1
};

struct AxialInflowParams {
  bool enabled{false};
  double coefficient{0.0};  // c_ax [N per (rad/s * m/s)]
};

struct AeroParams {
  RotorDragParams rotor_drag;
  BodyDragParams body_drag;
  GroundEffectParams ground_effect;
  AxialInflowParams axial_inflow;

  bool anyEnabled() const {
    return rotor_drag.enabled || body_drag.enabled || ground_effect.enabled || axial_inflow.enabled;
  }
  // Fields "aerodynamics.rotor_drag.coefficient", ...; checked whether enabled or not.
  void validate(ParamCheck& check) const;
};

// Cheeseman-Bennett gain at rotor-hub height h above the ground, capped.
double groundEffectGain(const GroundEffectParams& p, double height);

struct AeroOutput {
  Eigen::VectorXd rotor_thrust;        // T_i along body +z [N]
  Eigen::VectorXd ground_effect_gain;  // g_i (1 when off)
  // Axial inflow's extra aerodynamic torque on each rotor, T_i v_ax,i / w_i:
  // climbing relative to the air, a rotor does work T v on it (power
  // balance of momentum theory), so it needs more shaft power; in an
  // updraft, less. Zero when axial inflow is off. [N m]
  Eigen::VectorXd rotor_inflow_torque;
  Eigen::Vector3d force_body{Eigen::Vector3d::Zero()};   // rotor drag + body drag [N]
  Eigen::Vector3d torque_body{Eigen::Vector3d::Zero()};  // moments of the rotor drag forces [N m]
  Eigen::Vector3d air_velocity_body{Eigen::Vector3d::Zero()};  // v_rel at the centre of mass [m/s]
};

// Per-rotor thrusts and the extra body wrench for the given state.
// rotor_speeds [rad/s]; wind_world: air velocity in the world frame [m/s];
// ground_height: world z of the ground plane [m]. With every effect off the
// thrusts are exactly k_F w_i^2 and the extra force and torque exactly zero.
void computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RigidBodyState& state,
                         const Eigen::VectorXd& rotor_speeds, const Eigen::Vector3d& wind_world, double ground_height,
                         AeroOutput& out);
AeroOutput computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RigidBodyState& state,
                               const Eigen::VectorXd& rotor_speeds, const Eigen::Vector3d& wind_world,
                               double ground_height);

}  // namespace kestrel
