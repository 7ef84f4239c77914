// Newton-Euler rigid body in the world ENU frame with body FLU axes, unit
// quaternion attitude (body -> world) and body angular velocity, integrated
// with fixed-step classical RK4 (seed 001 ch. 2, seed 004 SO(3) model).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

struct RigidBodyState {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};          // world [m]
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};          // world [m/s]
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};  // body -> world
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};  // body [rad/s]
};

struct RigidBodyDerivative {
  Eigen::Vector3d velocity;              // dp/dt
  Eigen::Vector3d acceleration;          // dv/dt
  Eigen::Vector4d attitude_rate;         // dq/dt as (w, x, y, z)
  Eigen::Vector3d angular_acceleration;  // dw/dt
};

// Body-frame wrench plus the rotor angular momentum that couples into
// Euler's equation. Held constant over one integration step.
struct BodyWrench {
  Eigen::Vector3d force_body{Eigen::Vector3d::Zero()};   // [N]
  Eigen::Vector3d torque_body{Eigen::Vector3d::Zero()};  // [N m]
  Eigen::Vector3d rotor_momentum_body{Eigen::Vector3d::Zero()};  // sum of J_r * w_i, body [N m s]
};

class RigidBody {
 public:
  RigidBody(double mass, const Eigen::Matrix3d& inertia, double gravity);

  RigidBodyDerivative derivative(const RigidBodyState& s, const BodyWrench& w) const;
  // One RK4 step of length dt; the quaternion is renormalised afterwards.
  RigidBodyState step(const RigidBodyState& s, const BodyWrench& w, double dt) const;

  double mass() const { return mass_; }
  double gravity() const { return gravity_; }

 private:
  double mass_;
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inertia_inv_;
  double gravity_;
};

}  // namespace kestrel
