// What every node reads at start: the time mode (kestrel/mode) and the
// scenario: kestrel/scenario_file when set (a config/scenarios/*.yaml, the
// same file the batch runner takes), else the three files
// kestrel/{vehicle_file, controllers_file, links_file} with defaults for the
// rest. Loading goes through kestrel_config, which validates; a bad value
// stops the node with the field and the limit named.
#pragma once
#include <ros/ros.h>

#include <string>
#include <vector>

#include "kestrel_config/config.hpp"
#include "kestrel_config/link_loss.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_nodes/realtime_setup.hpp"

namespace kestrel_nodes {

enum class TimeMode { kRealtime, kLockstep };

struct NodeSetup {
  TimeMode mode{TimeMode::kLockstep};
  kestrel_config::Scenario scenario;
  // The loop thread's scheduling as the kernel granted it
  // (kestrel/realtime_file, realtime_setup.hpp); set by nodeMain before
  // the node is built.
  SchedulingGranted granted;
  // What roscpp's threads run with (read before the loop's settings): for a
  // thread of the node's own that runs ROS callbacks. Set by nodeMain.
  ThreadScheduling callbacks{ThreadScheduling::ofCallingThread()};
  // Sim time from which the loop counts its heap allocations
  // (kestrel/count_allocations_from_s; unset: never).
  double count_allocations_from_s{1e300};
  // Failure injection: link losses this node's receivers act out
  // (kestrel/inject_link_loss, kestrel_config/link_loss.hpp; none by default).
  std::vector<kestrel_config::LinkLossWindow> injected_loss;
  // Whether the simulator runs on this node's host (~simulator_on_this_host,
  // default true; chain.launch: false for the offboard half, part:=offboard):
  // if not, the origin stamps it receives are another host's clock
  // (LcmBus::setOriginsComparable).
  bool simulator_on_this_host{true};
  bool lockstep() const { return mode == TimeMode::kLockstep; }
  // The parts of the scenario every node reads.
  const kestrel::ChainConfig& chain() const { return scenario.chain; }
  const kestrel_config::LinksConfig& links() const { return scenario.links; }
  double dt() const { return scenario.chain.sim.dt; }
  // The vehicle's name, prefix of every LCM channel and tf frame.
  const std::string& vehicle() const { return scenario.chain.truth.name; }
};

// Exits the process with status 2 and a clear message on any error.
NodeSetup loadNodeSetup(const std::string& node_name);

// The other vehicles of a fleet, ~peers (their names, docs/swarm.md; none by
// default), each checked as a vehicle name; a bad one stops the node with
// status 2 and the name's fault.
std::vector<std::string> loadPeerNames(ros::NodeHandle& pnh, const std::string& node_name);

}  // namespace kestrel_nodes
