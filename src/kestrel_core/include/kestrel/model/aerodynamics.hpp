// Secondary aerodynamics of a multirotor ([multicopter_tutorial], "secondary aerodynamic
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
// (d) axial inflow: thrust and shaft power of rotor i from the blade-element
//     and momentum model of RotorInflowModel (rotor_inflow.hpp) at
//     v_ax,i = v_rel,i,z (positive climbing relative to the air): an updraft
//     raises thrust and torque at constant rotor speed, a climb lowers them;
//     at zero axial speed they are exactly k_F w^2 and k_M w^2.
// Thrust of rotor i: T_i = g_i * T_inflow(w_i, v_ax,i), along body +z.
#pragma once
#include <Eigen/Core>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/rotor_drag_model.hpp"
#include "kestrel/model/rigid_body.hpp"

namespace kestrel {

struct VehicleParams;
struct RotorInflowParams;
class RotorInflowModel;

struct RotorDragParams {
  bool enabled{false};
  double coefficient{0.0};  // c_rd [N per (rad/s * m/s)]
  // Its block of a vehicle file: `enabled` first, the rest required when enabled.
  static FieldTable<RotorDragParams> fields();
};

struct BodyDragParams {
  bool enabled{false};
  Eigen::Vector3d coefficient{Eigen::Vector3d::Zero()};  // c per body axis x, y, z [N/(m/s)^2]
  static FieldTable<BodyDragParams> fields();
};

struct GroundEffectParams {
  bool enabled{false};
  double rotor_radius{0.1};  // R_rotor [m]
  double max_gain{1.5};      // cap of the thrust gain, >= 1
  static FieldTable<GroundEffectParams> fields();
};

struct AxialInflowParams {
  bool enabled{false};
  // The rotor's blade-element and momentum constants (RotorInflowParams
  // without k_F, k_M, which are the vehicle's).
  double rotor_radius{0.1};            // R [m]
  double air_density{1.225};           // rho [kg/m^3]
  double blade_lift_constant{0.0};     // K = 1/2 N_b rho c R^2 C_la [N per (rad/s * m/s)]
  double induced_power_factor{1.15};   // kappa [-]
  // Keys and kinds only: the rotor constants are checked by RotorInflowParams.
  static FieldTable<AxialInflowParams> fields();
};

struct AeroParams {
  RotorDragParams rotor_drag;
  BodyDragParams body_drag;
  GroundEffectParams ground_effect;
  AxialInflowParams axial_inflow;

  bool anyEnabled() const {
    return rotor_drag.enabled || body_drag.enabled || ground_effect.enabled || axial_inflow.enabled;
  }
  // Fields "aerodynamics.rotor_drag.coefficient", ...; checked whether
  // enabled or not. k_F, k_M: the vehicle's (the inflow model needs them).
  void validate(ParamCheck& check, double thrust_coefficient, double torque_coefficient) const;
};

// The rotor inflow model's constants for a vehicle with these static
// coefficients.
RotorInflowParams inflowParams(const AxialInflowParams& p, double thrust_coefficient, double torque_coefficient);

// The controllers' linear model of this vehicle's rotor drag
// (rotor_drag_model.hpp): its coefficient when (a) is on, none otherwise.
RotorDragModel rotorDragModel(const VehicleParams& vehicle);

// Cheeseman-Bennett gain at rotor-hub height h above the ground, capped.
double groundEffectGain(const GroundEffectParams& p, double height);

struct AeroOutput {
  Eigen::VectorXd rotor_thrust;        // T_i along body +z [N]
  Eigen::VectorXd ground_effect_gain;  // g_i (1 when off)
  // Axial inflow's aerodynamic torque on each rotor beyond k_M w_i^2,
  // P_inflow(w_i, v_ax,i) / w_i - k_M w_i^2 (power balance of momentum
  // theory): positive in an updraft, negative climbing. Zero when axial
  // inflow is off. [N m]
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
// The same with the vehicle's rotor inflow model built once by the caller
// (inflowParams of aero.axial_inflow and the vehicle's k_F, k_M): the
// simulator evaluates the aerodynamics at every RK4 stage.
void computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RotorInflowModel& rotor,
                         const RigidBodyState& state, const Eigen::VectorXd& rotor_speeds,
                         const Eigen::Vector3d& wind_world, double ground_height, AeroOutput& out);
AeroOutput computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RigidBodyState& state,
                               const Eigen::VectorXd& rotor_speeds, const Eigen::Vector3d& wind_world,
                               double ground_height);

}  // namespace kestrel
