// The standard ROS inputs of the position node (command/trajectory,
// command/pose, cmd_vel, rviz's 2D Nav Goal, the fly action's goals) ->
// values of the core library, every field checked first: a refusal names the
// field and the limit (kestrel::ParamCheck), and nothing reaches the
// supervisor. What is checked here is what only the message has (its frame,
// its quaternions, its array shapes); the supervisor and the trajectory
// library check the rest (the fence, the envelope, the times).
#pragma once
#include <geometry_msgs/Quaternion.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <cmath>
#include <string>
#include <vector>

#include "kestrel/common/param_check.hpp"
#include "kestrel/common/so3.hpp"
#include "kestrel/trajectory/hermite_trajectory.hpp"

namespace kestrel_nodes {

// A quaternion is a rotation when its norm is within this of 1.
constexpr double kUnitQuaternionTolerance = 1e-3;
// Every command is in the world frame; an empty frame_id is refused too (a
// pose whose frame nobody wrote is not known to be in the world).
constexpr const char* kCommandFrame = "world";

inline bool checkFrame(const std::string& frame_id, kestrel::ParamCheck& c) {
  if (frame_id == kCommandFrame) return true;
  c.fail("header.frame_id", std::string("must be '") + kCommandFrame + "' (got '" + frame_id + "')");
  return false;
}

// The yaw of a unit quaternion (ZYX heading), or false with `field` named.
inline bool yawOfUnit(const geometry_msgs::Quaternion& m, const std::string& field, double& yaw, kestrel::ParamCheck& c) {
  const Eigen::Quaterniond q(m.w, m.x, m.y, m.z);
  const double n = q.norm();
  if (!std::isfinite(n)) {
    c.fail(field, "must be finite numbers");
    return false;
  }
  if (std::abs(n - 1.0) > kUnitQuaternionTolerance) {
    c.fail(field, "must be a unit quaternion (norm within " + std::to_string(kUnitQuaternionTolerance) + " of 1; got " +
                      std::to_string(n) + ")");
    return false;
  }
  yaw = kestrel::yawOf(q.normalized());
  return true;
}

// A MultiDOFJointTrajectory (one body: transforms[0], velocities[0] and
// accelerations[0] of each point; velocities and accelerations may be
// empty: zero) -> timed points. Yaw from the rotation, yaw rate and yaw
// acceleration from angular.z. False with the fields named (points[i].<field>).
inline bool timedPointsFrom(const trajectory_msgs::MultiDOFJointTrajectory& m, std::vector<kestrel::TimedPoint>& out,
                            kestrel::ParamCheck& c) {
  checkFrame(m.header.frame_id, c);
  if (m.points.empty()) c.fail("points", "needs at least one point (got 0)");
  if (m.points.size() > kestrel::HermiteTrajectory::kMaxPoints)
    c.fail("points", "at most " + std::to_string(kestrel::HermiteTrajectory::kMaxPoints) + " points (got " +
                         std::to_string(m.points.size()) + ")");
  if (!c.ok()) return false;
  out.assign(m.points.size(), kestrel::TimedPoint{});
  for (size_t i = 0; i < m.points.size(); ++i) {
    const auto& p = m.points[i];
    const std::string f = "points[" + std::to_string(i) + "].";
    auto one = [&](size_t n, const char* name) {
      if (n == 1) return true;
      c.fail(f + name, "needs exactly one entry, the vehicle's (got " + std::to_string(n) + ")");
      return false;
    };
    kestrel::TimedPoint& k = out[i];
    k.time = p.time_from_start.toSec();
    if (one(p.transforms.size(), "transforms")) {
      const auto& tr = p.transforms[0].translation;
      k.position = Eigen::Vector3d(tr.x, tr.y, tr.z);
      yawOfUnit(p.transforms[0].rotation, f + "transforms[0].rotation", k.yaw, c);
    }
    if (!p.velocities.empty() && one(p.velocities.size(), "velocities")) {
      const auto& v = p.velocities[0];
      k.velocity = Eigen::Vector3d(v.linear.x, v.linear.y, v.linear.z);
      k.yaw_rate = v.angular.z;
    }
    if (!p.accelerations.empty() && one(p.accelerations.size(), "accelerations")) {
      const auto& a = p.accelerations[0];
      k.acceleration = Eigen::Vector3d(a.linear.x, a.linear.y, a.linear.z);
      k.yaw_acceleration = a.angular.z;
    }
  }
  return c.ok();
}

}  // namespace kestrel_nodes
