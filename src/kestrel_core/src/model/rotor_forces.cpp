#include "kestrel/model/rotor_forces.hpp"

namespace kestrel {

BodyWrench rotorWrench(const VehicleParams& p, const Eigen::VectorXd& thrusts, const Eigen::VectorXd& speeds,
                       const Eigen::VectorXd& accelerations, const Eigen::VectorXd* extra_drag_torque) {
  BodyWrench w;
  double spin_momentum = 0.0;
  double spin_accel = 0.0;
  for (size_t i = 0; i < p.rotors.size(); ++i) {
    const RotorGeometry& r = p.rotors[i];
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    const double wi = speeds[k];
    // The thrust (0, 0, T) at r: force T z, moment r x T z = (r_y T, -r_x T, 0).
    const double t = thrusts[k];
    w.force_body.z() += t;
    w.torque_body.x() += r.position.y() * t;
    w.torque_body.y() -= r.position.x() * t;
    // Air drag on a rotor spinning about +z (spin = +1) pushes the body about -z.
    w.torque_body.z() -= r.spin * p.torque_coefficient * wi * wi;
    if (extra_drag_torque) w.torque_body.z() -= r.spin * (*extra_drag_torque)[k];
    spin_momentum += r.spin * wi;
    spin_accel += r.spin * accelerations[k];
  }
  w.rotor_momentum_body = Eigen::Vector3d(0.0, 0.0, p.rotor_inertia * spin_momentum);
  // Speeding a rotor up takes motor torque whose reaction acts on the body.
  w.torque_body.z() -= p.rotor_inertia * spin_accel;
  return w;
}


}  // namespace kestrel
