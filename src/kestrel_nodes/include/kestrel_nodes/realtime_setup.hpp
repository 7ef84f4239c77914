// A node's scheduling (config/realtime.yaml through kestrel/realtime_file,
// docs/realtime.md "Scheduling") applied to its loop thread: scheduling
// class and priority, CPU pinning and timer slack for the calling thread,
// memory locking for the process. What the kernel refuses (EPERM without
// root or CAP_SYS_NICE / CAP_IPC_LOCK, a CPU that is not there) is a
// ROS_WARN naming the setting and the errno text; the node goes on with
// what it got, and SchedulingGranted says what that is, read back from the
// kernel.
//
// Threads inherit their creator's scheduling class, priority, CPUs and
// timer slack: applied on the main thread, which runs the loop and reads
// the node's LCM sockets, it does not reach roscpp's threads (started with
// the first NodeHandle, before). The thread
// that runs ROS callbacks puts itself back to what roscpp's threads have
// (ThreadScheduling, ros_callback_thread.hpp).
#pragma once
#include <sched.h>

#include <optional>
#include <string>
#include <vector>

#include "kestrel_config/realtime.hpp"

namespace kestrel_nodes {

// What the node's loop thread runs with, as the kernel reports it after
// applyScheduling(); the lead's timing summary records it.
struct SchedulingGranted {
  std::string policy{"other"};  // other | fifo | rr | batch | idle
  int priority{0};              // the SCHED_FIFO / SCHED_RR priority, 0 for the others
  bool memory_locked{false};    // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::vector<int> cpus{};      // the CPUs the thread may run on (every CPU when not pinned)
  unsigned long timer_slack_ns{0};
  // One line per setting the kernel refused or cut: the setting, what was
  // asked and why (the errno text).
  std::vector<std::string> refused{};
  // "fifo 60, memory locked, cpus 0-1, timer slack 0 ns" (+ "; refused: ...").
  std::string describe() const;
};

// The scheduling class, priority, CPUs and timer slack of one thread.
struct ThreadScheduling {
  int policy{SCHED_OTHER};
  int priority{0};
  cpu_set_t cpus{};
  unsigned long timer_slack_ns{0};
  static ThreadScheduling ofCallingThread();
  // Puts the calling thread to this; false (errno set) when the kernel refuses part of it.
  bool applyToCallingThread() const;
};

// The calling thread's scheduling as SchedulingGranted (nothing refused, memory_locked as given).
SchedulingGranted readGranted(bool memory_locked);

// Applies `want` to the calling thread (and mlockall to the process):
// memory lock, CPUs, timer slack, then the scheduling class. Every refusal
// is a ROS_WARN "<node>: ..." and a line of refused.
SchedulingGranted applyScheduling(const kestrel_config::NodeScheduling& want, const std::string& node_name);

// The node's block of kestrel/realtime_file; nullopt when the parameter is
// unset or empty (plain scheduling, nothing applied, no warning). A file
// that does not load stops the node (status 2) with the field and the limit
// named, as a bad scenario does.
std::optional<kestrel_config::NodeScheduling> loadNodeScheduling(const std::string& node_name);

// loadNodeScheduling, then applyScheduling when there is a block; without
// one, what the thread already has (a chrt launch prefix, say).
SchedulingGranted setUpNodeScheduling(const std::string& node_name);

}  // namespace kestrel_nodes
