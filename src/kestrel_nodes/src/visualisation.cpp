#include "kestrel_nodes/visualisation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kestrel_nodes/ros_convert.hpp"

namespace kestrel_nodes {

using visualization_msgs::Marker;

namespace {
void rgba(Marker& m, float r, float g, float b, float a) {
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
}
}  // namespace

visualization_msgs::MarkerArray vehicleMarkers(const kestrel::VehicleParams& vehicle, const std::string& frame) {
  visualization_msgs::MarkerArray a;
  int id = 0;
  auto base = [&](const std::string& ns, int type) {
    Marker m;
    m.header.frame_id = frame;
    m.ns = ns;
    m.id = id++;
    m.type = type;
    m.action = Marker::ADD;
    m.frame_locked = true;
    m.pose.orientation.w = 1.0;
    m.color.a = 1.0f;
    return m;
  };
  Marker hub = base("body", Marker::CUBE);
  hub.scale.x = 0.10; hub.scale.y = 0.10; hub.scale.z = 0.04;
  rgba(hub, 0.85f, 0.85f, 0.9f, 1.0f);
  a.markers.push_back(hub);
  Marker front = base("body", Marker::ARROW);
  front.scale.x = 0.15; front.scale.y = 0.02; front.scale.z = 0.02;
  rgba(front, 1.0f, 0.2f, 0.2f, 1.0f);
  a.markers.push_back(front);
  for (const kestrel::RotorGeometry& r : vehicle.rotors) {
    Marker arm = base("arms", Marker::LINE_LIST);
    arm.scale.x = 0.015;
    rgba(arm, 0.6f, 0.6f, 0.6f, 1.0f);
    arm.points.push_back(toPoint(Eigen::Vector3d::Zero()));
    arm.points.push_back(toPoint(r.position));
    a.markers.push_back(arm);
  }
  return a;
}

std::array<float, 3> thrustColour(double fraction) {
  // matplotlib's plasma at 0, 1/4, 1/2, 3/4, 1, linear in between.
  static constexpr std::array<std::array<float, 3>, 5> kStops{{{0.050f, 0.030f, 0.528f},
                                                               {0.494f, 0.012f, 0.658f},
                                                               {0.798f, 0.280f, 0.470f},
                                                               {0.973f, 0.585f, 0.252f},
                                                               {0.940f, 0.975f, 0.131f}}};
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const double x = f * static_cast<double>(kStops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), kStops.size() - 2);
  const float w = static_cast<float>(x - static_cast<double>(i));
  std::array<float, 3> c{};
  for (size_t k = 0; k < 3; ++k) c[k] = (1.0f - w) * kStops[i][k] + w * kStops[i + 1][k];
  return c;
}

double thrustFraction(const kestrel::VehicleParams& vehicle, double thrust) {
  const double idle = vehicle.minRotorThrust(), max = vehicle.maxRotorThrust();
  return max > idle ? (thrust - idle) / (max - idle) : 0.0;
}

visualization_msgs::MarkerArray rotorMarkers(const kestrel::VehicleParams& vehicle, const std::string& frame,
                                             const Eigen::VectorXd& rotor_speeds) {
  visualization_msgs::MarkerArray a;
  const size_t n = std::min(vehicle.rotors.size(), static_cast<size_t>(rotor_speeds.size()));
  for (size_t i = 0; i < n; ++i) {
    const kestrel::RotorGeometry& r = vehicle.rotors[i];
    const double w = rotor_speeds[static_cast<Eigen::Index>(i)];
    const double thrust = std::isfinite(w) ? vehicle.thrust_coefficient * w * w : 0.0;
    const std::array<float, 3> c = thrustColour(thrustFraction(vehicle, thrust));
    const Eigen::Vector3d hub = r.position + Eigen::Vector3d(0, 0, 0.01);
    Marker disc;
    disc.header.frame_id = frame;
    disc.ns = "rotor_discs";
    disc.id = static_cast<int>(i);
    disc.type = Marker::CYLINDER;
    disc.action = Marker::ADD;
    disc.frame_locked = true;
    disc.pose.position = toPoint(hub);
    disc.pose.orientation.w = 1.0;
    disc.scale.x = disc.scale.y = 0.16;
    disc.scale.z = 0.01;
    rgba(disc, c[0], c[1], c[2], 0.9f);
    Marker arrow = disc;
    arrow.ns = "rotor_thrust";
    arrow.type = Marker::ARROW;
    arrow.pose.position = toPoint(Eigen::Vector3d::Zero());
    arrow.points = {toPoint(hub), toPoint(hub + Eigen::Vector3d(0, 0, kArrowMetresPerNewton * thrust))};
    arrow.scale.x = 0.012;  // shaft diameter
    arrow.scale.y = 0.03;   // head diameter
    arrow.scale.z = 0.03;   // head length
    rgba(arrow, c[0], c[1], c[2], 1.0f);
    a.markers.push_back(disc);
    a.markers.push_back(arrow);
  }
  return a;
}

const nav_msgs::Path& Trail::add(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  if (path_.poses.empty() || (position - last_).norm() > 0.02) {
    path_.poses.push_back(toPoseStamped(t, position, attitude));
    last_ = position;
  }
  // The first pose kept is the newest one at least window_s old, so the
  // line reaches back the whole window while the vehicle holds still.
  size_t old = 0;
  while (old + 1 < path_.poses.size() && t - path_.poses[old + 1].header.stamp.toSec() >= window_s_) ++old;
  if (old > 0) path_.poses.erase(path_.poses.begin(), path_.poses.begin() + static_cast<std::ptrdiff_t>(old));
  path_.header.stamp = ros::Time(t);
  return path_;
}

visualization_msgs::MarkerArray horizonMarkers(double t, const kestrel::PoseMeasurement& newest,
                                               const kestrel::StateEstimate& predicted,
                                               std::optional<MeasuredLatency> latency) {
  Marker arrow;
  arrow.header.stamp = ros::Time(t);
  arrow.header.frame_id = "world";
  arrow.ns = "prediction_horizon";
  arrow.id = 0;
  arrow.type = Marker::ARROW;
  arrow.action = Marker::ADD;
  arrow.pose.orientation.w = 1.0;
  arrow.points = {toPoint(newest.position), toPoint(predicted.position)};
  arrow.scale.x = 0.01;  // shaft diameter
  arrow.scale.y = 0.02;
  arrow.scale.z = 0.02;
  rgba(arrow, 1.0f, 0.6f, 0.0f, 1.0f);
  Marker label = arrow;
  label.id = 1;
  label.type = Marker::TEXT_VIEW_FACING;
  label.points.clear();
  label.pose.position = arrow.points[1];
  label.pose.position.z += 0.15;
  label.scale.z = 0.04;  // small: the follow camera is about 1.6 m away (rviz/demo.rviz)
  char text[128];
  if (latency)
    std::snprintf(text, sizeof(text), "horizon %.0f ms, latency %.1f ms measured (uplink %.1f + mocap %.1f)",
                  1e3 * predicted.horizon, 1e3 * latency->total_s, 1e3 * latency->uplink_s, 1e3 * latency->measurement_s);
  else
    std::snprintf(text, sizeof(text), "horizon %.0f ms", 1e3 * predicted.horizon);
  label.text = text;
  visualization_msgs::MarkerArray a;
  a.markers = {arrow, label};
  return a;
}

visualization_msgs::MarkerArray referenceMarkers(const kestrel_msgs::FlightStatus& s,
                                                 const std::vector<Eigen::Vector3d>& ahead) {
  Marker goal;
  goal.header = s.header;
  goal.ns = "goal";
  goal.id = 0;
  goal.type = Marker::SPHERE;
  goal.action = Marker::ADD;
  goal.pose.position = s.goal;
  goal.pose.orientation.w = 1.0;
  goal.scale.x = goal.scale.y = goal.scale.z = 0.1;
  rgba(goal, 0.2f, 1.0f, 0.3f, 0.8f);
  Marker label = goal;
  label.ns = "state";
  label.type = Marker::TEXT_VIEW_FACING;
  label.pose.position.z += 0.25;
  label.scale.z = 0.08;
  rgba(label, 1.0f, 1.0f, 1.0f, 0.8f);
  label.text = s.state + (s.mission != "none" ? " | mission " + s.mission : "");
  Marker plan = goal;
  plan.ns = "reference_ahead";
  plan.type = Marker::LINE_STRIP;
  plan.pose.position = toPoint(Eigen::Vector3d::Zero());
  plan.scale.x = 0.02;  // line width
  rgba(plan, 0.3f, 1.0f, 0.5f, 0.9f);
  if (ahead.size() >= 2)
    for (const Eigen::Vector3d& p : ahead) plan.points.push_back(toPoint(p));
  else
    plan.action = Marker::DELETE;
  visualization_msgs::MarkerArray a;
  a.markers = {goal, label, plan};
  return a;
}

}  // namespace kestrel_nodes
