#include "kestrel/model/rigid_body.hpp"

namespace kestrel {

RigidBody::RigidBody(double mass, const Eigen::Matrix3d& inertia, double gravity)
    : mass_(mass), inverse_mass_(1.0 / mass), inertia_(inertia), inertia_inv_(inertia.inverse()), gravity_(gravity) {}

RigidBodyDerivative RigidBody::derivative(const RigidBodyState& s, const BodyWrench& w) const {
  RigidBodyDerivative d;
  d.velocity = s.velocity;
  d.acceleration = s.attitude * w.force_body * inverse_mass_ - Eigen::Vector3d(0.0, 0.0, gravity_);
  // q_dot = 1/2 q (x) (0, omega)
  const Eigen::Quaterniond omega_q(0.0, s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z());
  const Eigen::Quaterniond qd = s.attitude * omega_q;
  d.attitude_rate = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  // Euler: J w_dot = tau - w x (J w + h_rotors)
  const Eigen::Vector3d h = inertia_ * s.angular_velocity + w.rotor_momentum_body;
  d.angular_acceleration = inertia_inv_ * (w.torque_body - s.angular_velocity.cross(h));
  return d;
}

RigidBodyState RigidBody::advance(const RigidBodyState& s, const RigidBodyDerivative& d, double h) {
  RigidBodyState r;
  r.position = s.position + h * d.velocity;
  r.velocity = s.velocity + h * d.acceleration;
  r.attitude = Eigen::Quaterniond(s.attitude.w() + h * d.attitude_rate[0], s.attitude.x() + h * d.attitude_rate[1],
                                  s.attitude.y() + h * d.attitude_rate[2], s.attitude.z() + h * d.attitude_rate[3]);
  r.angular_velocity = s.angular_velocity + h * d.angular_acceleration;
  return r;
}

RigidBodyState RigidBody::finish(const RigidBodyState& s, const RigidBodyDerivative& k1, const RigidBodyDerivative& k2,
                                 const RigidBodyDerivative& k3, const RigidBodyDerivative& k4, double dt) {
  RigidBodyDerivative sum;
  sum.velocity = (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity) / 6.0;
  sum.acceleration = (k1.acceleration + 2.0 * k2.acceleration + 2.0 * k3.acceleration + k4.acceleration) / 6.0;
  sum.attitude_rate = (k1.attitude_rate + 2.0 * k2.attitude_rate + 2.0 * k3.attitude_rate + k4.attitude_rate) / 6.0;
  sum.angular_acceleration = (k1.angular_acceleration + 2.0 * k2.angular_acceleration +
                              2.0 * k3.angular_acceleration + k4.angular_acceleration) / 6.0;
  RigidBodyState r = advance(s, sum, dt);
  r.attitude.normalize();
  return r;
}

RigidBodyState RigidBody::step(const RigidBodyState& s, const BodyWrench& w, double dt) const {
  return step(s, w, [&w](const RigidBodyState&) -> const BodyWrench& { return w; }, dt);
}

}  // namespace kestrel
