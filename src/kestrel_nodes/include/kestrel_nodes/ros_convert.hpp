// Core values (Eigen) -> ROS messages: points, poses, transforms, odometry.
// The LCM side is lcm_codec.hpp; rviz markers are visualisation.hpp.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>

#include <string>
#include <vector>

namespace kestrel_nodes {

// Per-rotor values into a ROS array.
inline std::vector<double> toStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

inline geometry_msgs::Point toPoint(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x(); p.y = v.y(); p.z = v.z();
  return p;
}
inline geometry_msgs::Pose toPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geometry_msgs::Pose m;
  m.position = toPoint(p);
  m.orientation.w = q.w(); m.orientation.x = q.x(); m.orientation.y = q.y(); m.orientation.z = q.z();
  return m;
}
// A pose in the world frame, stamped with the time it was true.
inline geometry_msgs::PoseStamped toPoseStamped(double t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = "world";
  m.pose = toPose(p, q);
  return m;
}
inline geometry_msgs::TransformStamped toTransform(double t, const std::string& child, const Eigen::Vector3d& p,
                                                  const Eigen::Quaterniond& q) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = "world";
  m.child_frame_id = child;
  m.transform.translation.x = p.x(); m.transform.translation.y = p.y(); m.transform.translation.z = p.z();
  m.transform.rotation.w = q.w(); m.transform.rotation.x = q.x(); m.transform.rotation.y = q.y(); m.transform.rotation.z = q.z();
  return m;
}

// Odometry in the world frame; twist.linear in world, twist.angular in body
// (as nav_msgs documents twist in child_frame_id we store body rates there
// and world velocity rotated into the body).
inline nav_msgs::Odometry toOdometry(double t, const std::string& child, const Eigen::Vector3d& p,
                                     const Eigen::Vector3d& v_world, const Eigen::Quaterniond& q,
                                     const Eigen::Vector3d& w_body) {
  nav_msgs::Odometry o;
  o.header.stamp = ros::Time(t);
  o.header.frame_id = "world";
  o.child_frame_id = child;
  o.pose.pose = toPose(p, q);
  const Eigen::Vector3d v_body = q.conjugate() * v_world;
  o.twist.twist.linear.x = v_body.x(); o.twist.twist.linear.y = v_body.y(); o.twist.twist.linear.z = v_body.z();
  o.twist.twist.angular.x = w_body.x(); o.twist.twist.angular.y = w_body.y(); o.twist.twist.angular.z = w_body.z();
  return o;
}

}  // namespace kestrel_nodes
