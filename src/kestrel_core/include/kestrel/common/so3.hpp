// Small attitude helpers shared by estimators and controllers.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

// Heading of the body x axis projected on the world xy plane [rad].
double yawOf(const Eigen::Quaterniond& q);

// Attitude whose body z axis is thrust_dir (world) and whose heading (body x
// projected on the horizontal plane) is exactly yaw.
Eigen::Quaterniond attitudeFromThrustAndYaw(const Eigen::Vector3d& thrust_dir, double yaw);

// The attitude a thrust-vector setpoint (world force, heading) asks for:
// attitudeFromThrustAndYaw, or level at yaw when the vector is zero or not
// finite (no direction to align with).
Eigen::Quaterniond attitudeOfThrustVector(const Eigen::Vector3d& thrust_vector, double yaw);

// Rotation vector (body frame) that takes `current` to `desired`, taken the
// short way round (|angle| <= pi).
Eigen::Vector3d attitudeError(const Eigen::Quaterniond& current, const Eigen::Quaterniond& desired);

// Exponential map: quaternion of the rotation vector v.
Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& v);

}  // namespace kestrel
