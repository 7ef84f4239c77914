// Roll, pitch, yaw (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll)), the angles of the
// seeds' Euler-angle laws ([mishra2017] section 3, [ardrone_backstepping] section 5), and their
// kinematics: body rates w = E(eta) eta_dot with
//   E = [1, 0, -sin(pitch); 0, cos(roll), sin(roll) cos(pitch);
//        0, -sin(roll), cos(roll) cos(pitch)],
// singular at pitch = +/-90 deg; the inverse keeps |cos(pitch)| >= 0.05.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& q);  // (roll, pitch, yaw) [rad]
Eigen::Quaterniond quaternionFromEuler(const Eigen::Vector3d& rpy);
double wrapAngle(double a);  // to (-pi, pi]
Eigen::Matrix3d eulerRateMatrix(const Eigen::Vector3d& rpy);  // E
Eigen::Vector3d eulerRates(const Eigen::Vector3d& rpy, const Eigen::Vector3d& body_rate);  // E^-1 w
// Body angular acceleration for Euler accelerations: w_dot = E eta_ddot + E_dot eta_dot.
Eigen::Vector3d bodyAcceleration(const Eigen::Vector3d& rpy, const Eigen::Vector3d& euler_rate,
                                 const Eigen::Vector3d& euler_acceleration);

}  // namespace kestrel

namespace kestrel {

// Torque that gives the Euler accelerations eta_ddot at attitude eta, Euler
// rates eta_dot and body rate w: J (E eta_ddot + E_dot eta_dot) + w x J w.
// The Euler-angle laws use it so their error dynamics hold exactly, not only
// near hover (the seeds' p ~ phi_dot approximation).
Eigen::Vector3d eulerInverseDynamics(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& rpy,
                                     const Eigen::Vector3d& euler_rate, const Eigen::Vector3d& body_rate,
                                     const Eigen::Vector3d& euler_acceleration);

// The reference in Euler terms: angles, rates (from the desired body rate)
// and accelerations (from the desired body acceleration, E_dot term dropped).
struct EulerReference {
  Eigen::Vector3d angle, rate, acceleration;
};
EulerReference eulerReference(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rate,
                              const Eigen::Vector3d& body_acceleration);
// Wrapped angle error desired - current per axis (short way per angle).
Eigen::Vector3d eulerError(const Eigen::Vector3d& desired, const Eigen::Vector3d& current);

}  // namespace kestrel
