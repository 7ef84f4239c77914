// How every node process starts and runs: ROS up, the configuration read and
// validated (node_setup.hpp), the node built from it, ROS callbacks
// (services, supervisory topics, the 1 Hz timing diagnostics) on a spinner
// thread while the node's own loop runs on the main thread, its timing
// written at exit (timing_output.hpp); and the loop an event-driven node runs.
#pragma once
#include <ros/ros.h>

#include <functional>

#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/timing_output.hpp"

namespace kestrel_nodes {

// Node(nh, private nh, setup) with run() and report(TimingReport&) const;
// name: the ROS node name.
template <typename Node>
int nodeMain(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const NodeSetup setup = loadNodeSetup(name);
  Node node(nh, pnh, setup);
  TimingOutput timing(nh, name, setup, [&node](TimingReport& r) { node.report(r); });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  timing.loopStarted();
  node.run();
  timing.loopEnded();
  return 0;
}

// Waits up to 20 ms for LCM traffic, then computes every tick that is due,
// until ROS shuts down or stop() says so.
inline void runTicks(LcmBus& bus, TickScheduler& ticks, const TickScheduler::Compute& compute,
                     const std::function<bool()>& stop = {}) {
  while (ros::ok() && !(stop && stop())) {
    bus.poll(20);
    ticks.run(compute);
  }
}

}  // namespace kestrel_nodes
