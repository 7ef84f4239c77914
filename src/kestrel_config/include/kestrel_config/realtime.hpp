// How each node process asks Linux to schedule it (config/realtime.yaml,
// docs/realtime.md "Scheduling"): the scheduling class and priority of its
// loop thread, locking its memory, the CPUs it may run on and the timer
// slack. A `defaults` block, then one optional block per node whose keys
// override the defaults one by one. Read by the nodes through
// kestrel/realtime_file; applying it is kestrel_nodes/realtime_setup.hpp.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel_config/config.hpp"

namespace kestrel_config {

// other: SCHED_OTHER (the kernel's fair scheduler, priority unused);
// fifo: SCHED_FIFO at `priority`.
enum class SchedulerPolicy { kOther, kFifo };
inline constexpr kestrel::EnumNames<SchedulerPolicy, 2> kSchedulerPolicyNames{
    {{{SchedulerPolicy::kOther, "other"}, {SchedulerPolicy::kFifo, "fifo"}}}};

struct NodeScheduling {
  SchedulerPolicy scheduler{SchedulerPolicy::kOther};
  int priority{50};          // 1..99, SCHED_FIFO's range; used with fifo only
  bool lock_memory{false};   // mlockall(MCL_CURRENT | MCL_FUTURE): no page fault in the loop
  std::vector<int> cpus{};   // the CPUs the loop thread may run on; empty: no pinning
  // prctl(PR_SET_TIMERSLACK) of the loop thread, ns. 0 asks for the minimum
  // (1 ns): prctl's own 0 would reset the slack to the default instead.
  // 50000 is the kernel's default for a normal thread. The kernel gives a
  // SCHED_FIFO thread no slack whatever this says. A double only because
  // the table's numbers are; validate() wants a whole number.
  double timer_slack_ns{50000.0};

  // scheduler, priority, lock_memory, timer_slack_ns (cpus, a list, is read
  // and checked beside the table: kMaxCpu).
  static kestrel::FieldTable<NodeScheduling> fields();
  void validate(kestrel::ParamCheck& c) const;
  // The slack to hand to prctl (0 -> 1).
  unsigned long timerSlackForPrctl() const {
    return timer_slack_ns < 1.0 ? 1UL : static_cast<unsigned long>(timer_slack_ns);
  }
};

// A CPU index is at most this (glibc's cpu_set_t holds 1024).
inline constexpr int kMaxCpu = 1023;

struct RealtimeConfig {
  NodeScheduling defaults{};
  std::map<std::string, NodeScheduling> nodes{};  // every node in realtimeNodeNames(), defaults filled in
  // The settings of `node` (one of realtimeNodeNames()); throws ConfigError for another name.
  const NodeScheduling& forNode(const std::string& node) const;
};

// simulator, esc, attitude_controller, predictor, position_controller and
// bridge (bridge:=true, docs/bridge.md): the ROS node names, and the blocks a
// realtime file may have beside `defaults`.
const std::vector<std::string>& realtimeNodeNames();

// Throws ConfigError naming the file, the field and the limit.
RealtimeConfig loadRealtime(const std::string& path);

}  // namespace kestrel_config
