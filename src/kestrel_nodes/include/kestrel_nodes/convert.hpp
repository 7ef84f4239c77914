// Conversions between LCM arrays, core structs and ROS messages.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>

#include <vector>

namespace kestrel_nodes {

inline void toArray(const Eigen::Vector3d& v, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
inline void toArray(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.w(); out[1] = q.x(); out[2] = q.y(); out[3] = q.z();
}
inline Eigen::Vector3d vec3(const double in[3]) { return Eigen::Vector3d(in[0], in[1], in[2]); }
// Quaternions cross the LCM boundary as the sender computed them (already
// unit): re-normalising here would change the last bits and break the
// tick-for-tick equality of the multi-process and in-process chains.
inline Eigen::Quaterniond quat(const double in[4]) { return Eigen::Quaterniond(in[0], in[1], in[2], in[3]); }
inline std::vector<double> toStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
// Into an existing vector: resized only when the length changes, so a loop
// that reuses `out` does not allocate.
inline void assign(const std::vector<double>& v, Eigen::VectorXd& out) {
  if (out.size() != static_cast<Eigen::Index>(v.size())) out.resize(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
}
// Into a vector of fixed length n: zeros when the message has another length.
inline void assignOrZero(const std::vector<double>& v, Eigen::Index n, Eigen::VectorXd& out) {
  if (out.size() != n) out.resize(n);
  if (static_cast<Eigen::Index>(v.size()) != n) out.setZero();
  else for (Eigen::Index i = 0; i < n; ++i) out[i] = v[static_cast<size_t>(i)];
}

inline Eigen::VectorXd toEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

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
