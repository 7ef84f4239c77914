// How every node process starts and runs: ROS up, the configuration read and
// validated (node_setup.hpp), the node built from it, ROS callbacks
// (services, supervisory topics, the 1 Hz timing diagnostics) on a thread of
// their own while the node's own loop runs on the main thread, its timing
// written at exit (timing_output.hpp); and the loop an event-driven node runs.
#pragma once
#include <ros/ros.h>

#include <functional>

#include "kestrel_nodes/alloc_counter.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/network_containment.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/realtime_setup.hpp"
#include "kestrel_nodes/ros_callback_thread.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/timing_output.hpp"

namespace kestrel_nodes {

// A node starts only where its servers cannot be reached from another host
// (network_containment.hpp). Node(nh, private nh, setup) with run() and report(TimingReport&) const;
// name: the ROS node name.
//
// Which thread runs how (docs/realtime.md "Scheduling"): the first
// NodeHandle (and a first wall timer) start roscpp's threads while the
// process is still as it was started; the node's realtime settings (kestrel/realtime_file) then go on
// the main thread, before the node is built (the node's LCM sockets are
// read by that thread: there is no LCM receive thread); the ROS callback
// thread, started last, puts itself back to what roscpp's threads have.
template <typename Node>
int nodeMain(int argc, char** argv, const char* name) {
  refuseUnlessContained(name);  // before ros::init: nothing is served yet
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  // roscpp starts its wall-timer thread at the first wall timer; one started
  // and stopped here makes that thread now, with the process's scheduling,
  // not the loop's (the nodes' own timers come after the settings below).
  nh.createWallTimer(ros::WallDuration(3600.0), [](const ros::WallTimerEvent&) {}, true, true).stop();
  NodeSetup setup = loadNodeSetup(name);
  setup.callbacks = ThreadScheduling::ofCallingThread();
  setup.granted = setUpNodeScheduling(name);
  Node node(nh, pnh, setup);
  TimingOutput timing(nh, name, setup, [&node](TimingReport& r) { node.report(r); });
  const RosCallbackThread callbacks(setup.callbacks);
  timing.loopStarted();
  node.run();
  alloc::disarm();  // the report and shutdown allocate; the loop is over
  timing.loopEnded();
  return 0;
}

// The node's loop counts its allocations from kestrel/count_allocations_from_s
// of sim time on (tick_scheduler.hpp), with the counter linked into this executable.
inline void countAllocations(TickScheduler& ticks, const NodeSetup& setup) {
  ticks.countAllocationsFrom(setup.count_allocations_from_s, &alloc::arm, &alloc::count);
}

// Waits up to 20 ms for LCM traffic (or until a waiting tick gives up on
// its input), then computes every tick that is due, until ROS shuts down or
// stop() says so.
inline void runTicks(LcmBus& bus, TickScheduler& ticks, const TickScheduler::Compute& compute,
                     const std::function<bool()>& stop = {}) {
  while (ros::ok() && !(stop && stop())) {
    const int64_t until = ticks.waitUntilNs();
    if (until > 0) bus.pollUntil(until);
    else bus.poll(20);
    ticks.run(compute);
  }
  alloc::disarm();  // what follows the loop is shutdown
}

}  // namespace kestrel_nodes
