#include "kestrel_nodes/timing_output.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kestrel_nodes/diagnostic_status.hpp"

namespace kestrel_nodes {

namespace {

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double wallSeconds() { return 1e-9 * static_cast<double>(monotonicNs()); }

nlohmann::json toJson(const Histogram::Summary& h) {
  return {{"count", h.count}, {"p50", h.p50}, {"p99", h.p99}, {"p999", h.p999}, {"max", h.max}};
}

}  // namespace

TimingOutput::TimingOutput(ros::NodeHandle& nh, const std::string& node, const NodeSetup& setup, Fill fill)
    : node_(node), lockstep_(setup.lockstep()), fill_(std::move(fill)), scheduling_(setup.granted) {
  ros::param::get("kestrel/timing_dir", timing_dir_);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 2);
  timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
}

void TimingOutput::loopStarted() {
  // Read back again on the loop thread, the refusals as set-up found them.
  const std::vector<std::string> refused = scheduling_.refused;
  scheduling_ = readGranted(scheduling_.memory_locked);
  scheduling_.refused = refused;
  wall_start_ = wallSeconds();
  cpu_start_ = cpuSeconds();
}

void TimingOutput::publishDiagnostics() {
  TimingReport r;
  fill_(r);
  const double now = wallSeconds();
  previous_.span_s = previous_wall_ > 0.0 ? now - previous_wall_ : 0.0;  // the last second, as the timer kept it
  previous_wall_ = now;
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  a.status.push_back(diagnosticStatus(r, ros::this_node::getNamespace() + "/" + node_ + ": loop timing", node_, previous_));
  diagnostics_pub_.publish(a);
}

void TimingOutput::loopEnded() {
  const double wall = wallSeconds() - wall_start_;
  const double cpu = cpuSeconds() - cpu_start_;
  TimingReport r;
  fill_(r);
  std::ostringstream line;
  line << node_ << " timing: " << wall << " s wall, " << cpu << " s CPU (" << scheduling_.describe() << ")";
  for (const auto& h : r.histograms)
    line << "; " << h.first << " p50 " << h.second.p50 << " p99 " << h.second.p99 << " max " << h.second.max;
  for (const auto& c : r.counters)
    if (c.second != 0) line << "; " << c.first << " " << c.second;
  ROS_INFO("%s", line.str().c_str());
  if (timing_dir_.empty()) return;
  nlohmann::json j;
  j["node"] = node_;
  j["mode"] = lockstep_ ? "lockstep" : "realtime";
  j["wall_s"] = wall;
  j["cpu_s"] = cpu;
  j["scheduling"] = {{"policy", scheduling_.policy},
                     {"priority", scheduling_.priority},
                     {"memory_locked", scheduling_.memory_locked},
                     {"cpus", scheduling_.cpus},
                     {"timer_slack_ns", scheduling_.timer_slack_ns},
                     {"refused", scheduling_.refused}};
  nlohmann::json counters = nlohmann::json::object();
  for (const auto& c : r.counters) counters[c.first] = c.second;
  j["counters"] = counters;
  j["ticks"] = counters.value("ticks", int64_t{0});
  for (const auto& h : r.histograms) j[h.first] = toJson(h.second);
  const std::string path = timing_dir_ + "/" + node_ + ".json";
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) ROS_ERROR("%s: cannot write the timing file %s", node_.c_str(), path.c_str());
}

}  // namespace kestrel_nodes
