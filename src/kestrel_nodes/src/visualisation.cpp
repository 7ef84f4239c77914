#include "kestrel_nodes/visualisation.hpp"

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
    Marker disc = base("rotors", Marker::CYLINDER);
    disc.pose.position = toPoint(r.position + Eigen::Vector3d(0, 0, 0.01));
    disc.scale.x = disc.scale.y = 0.16; disc.scale.z = 0.01;
    // Counter-clockwise rotors blue, clockwise rotors orange.
    if (r.spin > 0) rgba(disc, 0.2f, 0.5f, 1.0f, 0.7f);
    else rgba(disc, 1.0f, 0.55f, 0.1f, 0.7f);
    a.markers.push_back(disc);
  }
  return a;
}

const nav_msgs::Path& Trail::add(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  if (path_.poses.empty() || (position - last_).norm() > 0.05) {
    path_.poses.push_back(toPoseStamped(t, position, attitude));
    if (path_.poses.size() > 5000) path_.poses.erase(path_.poses.begin());
    last_ = position;
  }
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
  label.scale.z = 0.06;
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

visualization_msgs::MarkerArray referenceMarkers(const kestrel_msgs::FlightStatus& s) {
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
  label.scale.z = 0.12;
  rgba(label, 1.0f, 1.0f, 1.0f, 0.8f);
  label.text = s.state + (s.mission != "none" ? " | mission " + s.mission : "");
  visualization_msgs::MarkerArray a;
  a.markers = {goal, label};
  return a;
}

}  // namespace kestrel_nodes
