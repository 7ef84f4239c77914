// A StartTrajectory request -> a trajectory of the core library, with every
// parameter checked by the trajectory's own validation (the message names
// the field and the limit).
#pragma once
#include <memory>
#include <string>

#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"
#include "kestrel_msgs/StartTrajectory.h"

namespace kestrel_nodes {

// Null with `error` set when the request is refused.
inline std::shared_ptr<const kestrel::Trajectory> trajectoryFromRequest(const kestrel_msgs::StartTrajectory::Request& r,
                                                                       std::string& error) {
  kestrel::ParamCheck chk;
  const Eigen::Vector3d center(r.center.x, r.center.y, r.center.z);
  auto point = [](const geometry_msgs::Point& p) { return Eigen::Vector3d(p.x, p.y, p.z); };
  std::shared_ptr<const kestrel::Trajectory> out;
  if (r.type == "helix" || r.type == "circle") {
    kestrel::HelixParams h;
    h.center = center;
    h.radius = r.radius;
    h.angular_rate = r.angular_rate;
    h.climb_rate = r.type == "circle" ? 0.0 : r.climb_rate;
    h.duration = r.duration;
    h.ramp_time = r.ramp_time;
    h.start_angle = r.start_angle;
    h.yaw = r.yaw;
    h.validate(chk, r.type);
    if (chk.ok()) out = std::make_shared<kestrel::HelixTrajectory>(h);
  } else if (r.type == "figure_eight") {
    kestrel::FigureEightParams e;
    e.center = center;
    e.amplitude = r.amplitude;
    e.angular_rate = r.angular_rate;
    e.duration = r.duration;
    e.ramp_time = r.ramp_time;
    e.yaw = r.yaw;
    e.validate(chk, "figure_eight");
    if (chk.ok()) out = std::make_shared<kestrel::FigureEightTrajectory>(e);
  } else if (r.type == "minimum_snap") {
    std::vector<kestrel::Waypoint> w(r.waypoints.size());
    for (size_t i = 0; i < w.size(); ++i) {
      w[i].position = point(r.waypoints[i]);
      w[i].yaw = r.yaw;
    }
    kestrel::MinimumSnapTrajectory::validate(w, r.segment_times, chk);
    if (chk.ok()) out = std::make_shared<kestrel::MinimumSnapTrajectory>(w, r.segment_times);
  } else if (r.type == "quintic") {
    if (r.waypoints.size() != 2) chk.fail("waypoints", "quintic needs [from, to]");
    chk.inRange("duration", r.duration, 0.05, 1e4);
    if (chk.ok()) {
      chk.finite("waypoints", point(r.waypoints[0]));
      chk.finite("waypoints", point(r.waypoints[1]));
    }
    if (chk.ok()) {
      kestrel::TrajectoryEnd a, b;
      a.position = point(r.waypoints[0]);
      b.position = point(r.waypoints[1]);
      a.yaw = b.yaw = r.yaw;
      out = std::make_shared<kestrel::QuinticTrajectory>(a, b, r.duration);
    }
  } else {
    error = "trajectory refused: type '" + r.type + "' is not known (expected helix, circle, figure_eight, minimum_snap or quintic)";
    return nullptr;
  }
  if (!chk.ok()) {
    error = "trajectory refused: " + chk.summary() + "; nothing changed";
    return nullptr;
  }
  return out;
}

}  // namespace kestrel_nodes
