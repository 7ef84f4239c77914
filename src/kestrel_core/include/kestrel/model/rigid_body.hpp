// Newton-Euler rigid body in the world ENU frame with body FLU axes, unit
// quaternion attitude (body -> world) and body angular velocity, integrated
// with fixed-step classical RK4 ([mishra2017] ch. 2, [multicopter_tutorial] SO(3) model).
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
  // One RK4 step of length dt with the wrench held; the quaternion is
  // renormalised afterwards.
  RigidBodyState step(const RigidBodyState& s, const BodyWrench& w, double dt) const;
  // The same RK4 step with a state-dependent wrench: w1 at s itself, and
  // wrench_at(stage state) for the three later stages (aerodynamic forces
  // that follow velocity and height through the step).
  template <typename WrenchAt>
  RigidBodyState step(const RigidBodyState& s, const BodyWrench& w1, WrenchAt&& wrench_at, double dt) const {
    const RigidBodyDerivative k1 = derivative(s, w1);
    const RigidBodyState s2 = advance(s, k1, 0.5 * dt);
    const RigidBodyDerivative k2 = derivative(s2, wrench_at(s2));
    const RigidBodyState s3 = advance(s, k2, 0.5 * dt);
    const RigidBodyDerivative k3 = derivative(s3, wrench_at(s3));
    const RigidBodyState s4 = advance(s, k3, dt);
    const RigidBodyDerivative k4 = derivative(s4, wrench_at(s4));
    return finish(s, k1, k2, k3, k4, dt);
  }

  double mass() const { return mass_; }
  double gravity() const { return gravity_; }

  // The RK4 pieces, public for an integrator that carries more state with
  // the body in the same stages (the simulator's rotor speeds).
  // s + h d (quaternion not renormalised: intermediate RK4 stage).
  static RigidBodyState advance(const RigidBodyState& s, const RigidBodyDerivative& d, double h);
  // s + dt (k1 + 2 k2 + 2 k3 + k4) / 6, quaternion renormalised.
  static RigidBodyState finish(const RigidBodyState& s, const RigidBodyDerivative& k1, const RigidBodyDerivative& k2,
                               const RigidBodyDerivative& k3, const RigidBodyDerivative& k4, double dt);

 private:
  double mass_;
  double inverse_mass_;  // multiplied, not divided: derivative() runs in every RK4 stage
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inertia_inv_;
  double gravity_;
};

}  // namespace kestrel
