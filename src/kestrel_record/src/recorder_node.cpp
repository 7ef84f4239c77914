// lcm_recorder: the ROS node that records every LCM link of one chain into
// one event log (link_recorder.hpp), started and stopped with the chain
// (chain.launch record:=DIR). It reads the chain's configuration as every
// node does (kestrel_nodes::loadNodeSetup: the links file, the vehicle name
// prefix, kestrel/slot and ~lcm_interface), so it listens where the chain
// talks. Its main thread only reads and appends; ROS callbacks (the 1 Hz
// diagnostics) run on a thread of their own. On SIGINT (roslaunch's stop,
// Ctrl-C) it reads the sockets dry, closes the log and writes the summary.
//
// Parameters (private): log_file (required), summary_file (JSON, optional),
// lcm_interface.
#include <ros/ros.h>

#include <fstream>

#include "kestrel_nodes/network_containment.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/ros_callback_thread.hpp"
#include "kestrel_nodes/timing_output.hpp"
#include "kestrel_record/link_recorder.hpp"

int main(int argc, char** argv) {
  using namespace kestrel_nodes;
  const char* name = "lcm_recorder";
  refuseUnlessContained(name);
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const NodeSetup setup = loadNodeSetup(name);
  std::string log_file, summary_file;
  pnh.param<std::string>("log_file", log_file, "");
  pnh.param<std::string>("summary_file", summary_file, "");
  if (log_file.empty()) {
    ROS_FATAL("%s: refusing to start: ~log_file is not set (the LCM event log to write)", name);
    return 2;
  }
  std::unique_ptr<kestrel_record::LinkRecorder> recorder;
  try {
    recorder = std::make_unique<kestrel_record::LinkRecorder>(setup.links(), setup.vehicle(), log_file);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: refusing to start: %s", name, e.what());
    return 2;
  }
  for (const auto& line : recorder->bufferShortfalls()) ROS_WARN("%s: %s", name, line.c_str());
  ROS_INFO("%s: recording %zu links of '%s' into %s", name, setup.links().links.size(), setup.vehicle().c_str(),
           log_file.c_str());
  TimingOutput timing(nh, name, setup, [&recorder](TimingReport& r) { recorder->report(r); });
  {
    const RosCallbackThread callbacks(ThreadScheduling::ofCallingThread());
    timing.loopStarted();
    recorder->run([] { return ros::ok(); });
    timing.loopEnded();
  }
  const nlohmann::json summary = recorder->summary();
  ROS_INFO("%s: %lld messages in %s, %lld socket drops, %lld write failures, reader %.2f s CPU in %.1f s", name,
           static_cast<long long>(summary["messages"].get<int64_t>()), log_file.c_str(),
           static_cast<long long>(summary["socket_drops"].get<int64_t>()),
           static_cast<long long>(summary["write_failures"].get<int64_t>()), summary["reader_cpu_s"].get<double>(),
           summary["wall_s"].get<double>());
  if (!summary_file.empty()) {
    std::ofstream f(summary_file);
    f << summary.dump(2) << '\n';
    if (!f) {
      ROS_ERROR("%s: cannot write the summary %s", name, summary_file.c_str());
      return 1;
    }
  }
  return 0;
}
