// Where a node's loop timing goes (loop_timing.hpp): diagnostic_msgs on
// /diagnostics once a second (wall clock, from the ROS spinner thread, so
// the loop never builds a ROS message; the status: diagnostic_status.hpp),
// and at exit a one-line summary in
// the log and, when kestrel/timing_dir is set, <timing_dir>/<node>.json
// (schema in docs/realtime.md; read by scripts/bench).
#pragma once
#include <ros/ros.h>

#include <functional>
#include <string>

#include "kestrel_nodes/diagnostic_status.hpp"
#include "kestrel_nodes/loop_timing.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/realtime_setup.hpp"

namespace kestrel_nodes {

class TimingOutput {
 public:
  using Fill = std::function<void(TimingReport&)>;
  TimingOutput(ros::NodeHandle& nh, const std::string& node, const NodeSetup& setup, Fill fill);
  // Around the node's loop, on its thread.
  void loopStarted();
  void loopEnded();

 private:
  void publishDiagnostics();
  std::string node_;
  bool lockstep_;
  Fill fill_;
  std::string timing_dir_;
  ros::Publisher diagnostics_pub_;
  ros::WallTimer timer_;
  SchedulingGranted scheduling_;  // the loop thread's, from the kernel, at loop start
  double wall_start_{0.0}, cpu_start_{0.0};
  // The counters at the previous diagnostics and when (wall [s]; 0: none
  // yet): the rates and the level are of the last second.
  PreviousCounters previous_;
  double previous_wall_{0.0};
};

}  // namespace kestrel_nodes
