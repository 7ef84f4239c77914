// What rviz draws, built from core values (the nodes only publish it):
// the vehicle (body, forward arrow, arms), its rotors (discs coloured by
// thrust, a thrust arrow each), the truth trail, the prediction horizon
// (arrow and label) and the reference (goal, flight state and the plan
// ahead). Colours and sizes live here, nowhere else.
#pragma once
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/common/loop_messages.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_msgs/FlightStatus.h"

namespace kestrel_nodes {

// The vehicle in its body frame `frame` (frame-locked, so rviz moves it with
// tf): hub, red forward arrow and an arm per rotor, from the vehicle's rotor
// geometry. Drawn once (latched); the rotors move with their thrust
// (rotorMarkers).
visualization_msgs::MarkerArray vehicleMarkers(const kestrel::VehicleParams& vehicle, const std::string& frame);

// The thrust colour map (matplotlib's "plasma", perceptually uniform):
// fraction 0 (idle thrust) deep blue-violet, through purple and pink at
// hover, orange, to yellow at 1 (maximum thrust); clamped to [0, 1].
// Red, green, blue in [0, 1].
std::array<float, 3> thrustColour(double fraction);

// Where rotor thrust T sits between idle (the motor's command_min) and
// maximum (command_max), both in free air: (T - T_idle) / (T_max - T_idle).
double thrustFraction(const kestrel::VehicleParams& vehicle, double thrust);

// The rotors at rotor speeds w [rad/s] (T = k_F w^2, free air), in the body
// frame `frame`: per rotor a disc coloured by its thrust (thrustColour) and
// an arrow along the body z axis, kArrowMetresPerNewton long per newton.
inline constexpr double kArrowMetresPerNewton = 0.25;
visualization_msgs::MarkerArray rotorMarkers(const kestrel::VehicleParams& vehicle, const std::string& frame,
                                             const Eigen::VectorXd& rotor_speeds);

// The path flown over the last window_s seconds: a pose per 2 cm travelled,
// the poses older than window_s before the newest dropped.
class Trail {
 public:
  explicit Trail(double window_s) : window_s_(window_s) { path_.header.frame_id = "world"; }
  // The pose at time t; returns the path to publish.
  const nav_msgs::Path& add(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);

 private:
  double window_s_;
  nav_msgs::Path path_;
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()};
};
inline constexpr double kDefaultTrailWindow = 10.0;  // [s]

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
// the flight state and the mission's; and the plan ahead of the reference
// (a line through `ahead`, world [m]: the supervisor's path for the next
// seconds; fewer than two points: the line is deleted).
visualization_msgs::MarkerArray referenceMarkers(const kestrel_msgs::FlightStatus& status,
                                                 const std::vector<Eigen::Vector3d>& ahead);

}  // namespace kestrel_nodes
