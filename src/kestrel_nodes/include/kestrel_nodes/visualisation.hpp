// What rviz draws, built from core values (the nodes only publish it):
// the vehicle (body, forward arrow, arms, rotor discs), the truth trail, the
// prediction horizon (arrow and label) and the reference (goal and flight
// state). Colours and sizes live here, nowhere else.
#pragma once
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <optional>
#include <string>

#include "kestrel/common/loop_messages.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_msgs/FlightStatus.h"

namespace kestrel_nodes {

// The vehicle in its body frame `frame` (frame-locked, so rviz moves it with
// tf): hub, red forward arrow, an arm and a disc per rotor (blue
// counter-clockwise, orange clockwise), from the vehicle's rotor geometry.
visualization_msgs::MarkerArray vehicleMarkers(const kestrel::VehicleParams& vehicle, const std::string& frame);

// The path flown: one pose per 5 cm travelled, the newest 5000 kept.
class Trail {
 public:
  Trail() { path_.header.frame_id = "world"; }
  // The pose at time t; returns the path to publish.
  const nav_msgs::Path& add(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);

 private:
  nav_msgs::Path path_;
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()};
};

// The predictor's measured latency [s]: the total and its parts, uplink
// (from the vehicle's echo) and motion capture (from the samples' stamps).
struct MeasuredLatency {
  double total_s;
  double uplink_s;
  double measurement_s;
};

// The prediction horizon at time t: an arrow from the newest delayed
// measurement to the predicted state, labelled "horizon N ms" and, when
// there is one, "latency N ms measured (uplink N + mocap N)".
visualization_msgs::MarkerArray horizonMarkers(double t, const kestrel::PoseMeasurement& newest,
                                               const kestrel::StateEstimate& predicted,
                                               std::optional<MeasuredLatency> latency);

// The reference of a flight status: the goal (green sphere) and, above it,
// the flight state and the mission's.
visualization_msgs::MarkerArray referenceMarkers(const kestrel_msgs::FlightStatus& status);

}  // namespace kestrel_nodes
