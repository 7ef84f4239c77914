#include "kestrel/model/aerodynamics.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/model/rotor_inflow.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

RotorDragModel rotorDragModel(const VehicleParams& vehicle) {
  RotorDragModel m;
  if (vehicle.aero.rotor_drag.enabled) m.coefficient = vehicle.aero.rotor_drag.coefficient;
  m.thrust_coefficient = vehicle.thrust_coefficient;
  m.rotors = static_cast<int>(vehicle.rotors.size());
  m.mass = vehicle.mass;
  return m;
}

RotorInflowParams inflowParams(const AxialInflowParams& p, double thrust_coefficient, double torque_coefficient) {
  RotorInflowParams r;
  r.thrust_coefficient = thrust_coefficient;
  r.torque_coefficient = torque_coefficient;
  r.rotor_radius = p.rotor_radius;
  r.air_density = p.air_density;
  r.blade_lift_constant = p.blade_lift_constant;
  r.induced_power_factor = p.induced_power_factor;
  return r;
}

FieldTable<RotorDragParams> RotorDragParams::fields() {
  using P = RotorDragParams;
  return FieldTable<P>().flag("enabled", &P::enabled, Need::kRequired).number("coefficient", &P::coefficient, between(0.0, 1.0));
}

FieldTable<BodyDragParams> BodyDragParams::fields() {
  using P = BodyDragParams;
  return FieldTable<P>().flag("enabled", &P::enabled, Need::kRequired).vector("coefficient", &P::coefficient, between(0.0, 100.0));
}

FieldTable<GroundEffectParams> GroundEffectParams::fields() {
  using P = GroundEffectParams;
  return FieldTable<P>()
      .flag("enabled", &P::enabled, Need::kRequired)
      .number("rotor_radius", &P::rotor_radius, between(1e-3, 10.0))
      .number("max_gain", &P::max_gain, between(1.0, 10.0), Need::kOptional);
}

FieldTable<AxialInflowParams> AxialInflowParams::fields() {
  using P = AxialInflowParams;
  return FieldTable<P>()
      .flag("enabled", &P::enabled, Need::kRequired)
      .number("rotor_radius", &P::rotor_radius, finiteOnly())
      .number("air_density", &P::air_density, finiteOnly())
      .number("blade_lift_constant", &P::blade_lift_constant, finiteOnly())
      .number("induced_power_factor", &P::induced_power_factor, finiteOnly());
}

void AeroParams::validate(ParamCheck& check, double thrust_coefficient, double torque_coefficient) const {
  ParamCheck rd("aerodynamics.rotor_drag"), bd("aerodynamics.body_drag"), ge("aerodynamics.ground_effect");
  RotorDragParams::fields().check(rotor_drag, rd);
  BodyDragParams::fields().check(body_drag, bd);
  GroundEffectParams::fields().check(ground_effect, ge);
  for (const ParamCheck* c : {&rd, &bd, &ge}) check.merge(*c);
  // k_F and k_M are the vehicle's fields, checked (and reported) there; the
  // consistency of the rotor with them matters only when the effect is on.
  const RotorInflowParams r = inflowParams(axial_inflow, thrust_coefficient, torque_coefficient);
  if (axial_inflow.enabled && thrust_coefficient > 0.0 && torque_coefficient > 0.0)
    r.validate(check, "aerodynamics.axial_inflow", "thrust_coefficient", "torque_coefficient");
  else
    r.validateRotor(check, "aerodynamics.axial_inflow");
}

double groundEffectGain(const GroundEffectParams& p, double height) {
  if (!(height > 0.25 * p.rotor_radius)) return p.max_gain;  // at or inside the pole (also NaN)
  // 1 / (1 - (R / 4z)^2), written with one division (it runs for every
  // rotor in every RK4 stage).
  const double z2 = 16.0 * height * height;
  return std::min(z2 / (z2 - p.rotor_radius * p.rotor_radius), p.max_gain);
}

void computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RigidBodyState& state,
                         const Eigen::VectorXd& rotor_speeds, const Eigen::Vector3d& wind_world, double ground_height,
                         AeroOutput& out) {
  const RotorInflowModel rotor(inflowParams(aero.axial_inflow, vehicle.thrust_coefficient, vehicle.torque_coefficient));
  computeAerodynamics(aero, vehicle, rotor, state, rotor_speeds, wind_world, ground_height, out);
}

void computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RotorInflowModel& rotor,
                         const RigidBodyState& state, const Eigen::VectorXd& rotor_speeds,
                         const Eigen::Vector3d& wind_world, double ground_height, AeroOutput& out) {
  const Eigen::Index n = static_cast<Eigen::Index>(vehicle.rotors.size());
  out.rotor_thrust.resize(n);
  out.ground_effect_gain.setOnes(n);
  out.rotor_inflow_torque.setZero(n);
  out.force_body.setZero();
  out.torque_body.setZero();
  const Eigen::Matrix3d rot = state.attitude.toRotationMatrix();  // body -> world
  const bool inflow = aero.axial_inflow.enabled;
  out.air_velocity_body = rot.transpose() * (state.velocity - wind_world);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& r = vehicle.rotors[static_cast<size_t>(i)].position;
    const double w = rotor_speeds[i];
    double thrust = vehicle.thrust_coefficient * w * w;
    if (!aero.rotor_drag.enabled && !aero.axial_inflow.enabled && !aero.ground_effect.enabled) {
      out.rotor_thrust[i] = thrust;
      continue;
    }
    const Eigen::Vector3d v_hub = out.air_velocity_body + state.angular_velocity.cross(r);
    if (inflow) {
      const RotorAxialFlow f = rotor.at(w, v_hub.z());
      thrust = f.thrust;
      out.rotor_inflow_torque[i] = f.torque - vehicle.torque_coefficient * w * w;
    }
    if (aero.ground_effect.enabled) {
      const double h = (state.position + rot * r).z() - ground_height;
      out.ground_effect_gain[i] = groundEffectGain(aero.ground_effect, h);
      thrust *= out.ground_effect_gain[i];
    }
    out.rotor_thrust[i] = thrust;
    if (aero.rotor_drag.enabled) {
      // In the rotor plane, (f_x, f_y, 0) at r: moment (-r_z f_y, r_z f_x, r_x f_y - r_y f_x).
      const double fx = -aero.rotor_drag.coefficient * w * v_hub.x();
      const double fy = -aero.rotor_drag.coefficient * w * v_hub.y();
      out.force_body.x() += fx;
      out.force_body.y() += fy;
      out.torque_body += Eigen::Vector3d(-r.z() * fy, r.z() * fx, r.x() * fy - r.y() * fx);
    }
  }
  if (aero.body_drag.enabled) {
    const Eigen::Vector3d& v = out.air_velocity_body;
    out.force_body -= aero.body_drag.coefficient.cwiseProduct(v.cwiseProduct(v.cwiseAbs()));
  }
}

AeroOutput computeAerodynamics(const AeroParams& aero, const VehicleParams& vehicle, const RigidBodyState& state,
                               const Eigen::VectorXd& rotor_speeds, const Eigen::Vector3d& wind_world,
                               double ground_height) {
  AeroOutput out;
  computeAerodynamics(aero, vehicle, state, rotor_speeds, wind_world, ground_height, out);
  return out;
}

}  // namespace kestrel
