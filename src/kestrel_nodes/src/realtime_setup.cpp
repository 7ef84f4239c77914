#include "kestrel_nodes/realtime_setup.hpp"

#include <pthread.h>
#include <ros/ros.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>

namespace kestrel_nodes {
namespace {

std::string errnoText(int err) { return std::generic_category().message(err); }

const char* policyName(int policy) {
  switch (policy) {
    case SCHED_OTHER: return "other";
    case SCHED_FIFO: return "fifo";
    case SCHED_RR: return "rr";
    case SCHED_BATCH: return "batch";
    case SCHED_IDLE: return "idle";
  }
  return "unknown";
}

std::vector<int> cpuList(const cpu_set_t& set) {
  std::vector<int> out;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

// "0-3,6": runs of consecutive CPUs folded.
std::string cpuText(const std::vector<int>& cpus) {
  std::string out;
  for (size_t i = 0; i < cpus.size();) {
    size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(cpus[i]);
    if (j > i) out += "-" + std::to_string(cpus[j]);
    i = j + 1;
  }
  return out.empty() ? "none" : out;
}

}  // namespace

std::string SchedulingGranted::describe() const {
  std::string s = policy;
  if (policy == "fifo" || policy == "rr") s += " " + std::to_string(priority);
  s += memory_locked ? ", memory locked" : ", memory not locked";
  s += ", cpus " + cpuText(cpus) + ", timer slack " + std::to_string(timer_slack_ns) + " ns";
  for (size_t i = 0; i < refused.size(); ++i) s += (i == 0 ? "; refused: " : "; ") + refused[i];
  return s;
}

ThreadScheduling ThreadScheduling::ofCallingThread() {
  ThreadScheduling t;
  sched_param p{};
  if (pthread_getschedparam(pthread_self(), &t.policy, &p) == 0) t.priority = p.sched_priority;
  CPU_ZERO(&t.cpus);
  pthread_getaffinity_np(pthread_self(), sizeof(t.cpus), &t.cpus);
  const int slack = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  t.timer_slack_ns = slack < 0 ? 0UL : static_cast<unsigned long>(slack);
  return t;
}

bool ThreadScheduling::applyToCallingThread() const {
  // The class first: leaving SCHED_FIFO is what lets the kernel (6.x) keep
  // a timer slack again.
  sched_param p{};
  p.sched_priority = priority;
  int err = pthread_setschedparam(pthread_self(), policy, &p);
  if (CPU_COUNT(&cpus) > 0) {
    const int e = pthread_setaffinity_np(pthread_self(), sizeof(cpus), &cpus);
    if (err == 0) err = e;
  }
  // prctl's 0 means "the default"; a slack of 0 read from a FIFO thread means that too.
  if (prctl(PR_SET_TIMERSLACK, timer_slack_ns, 0, 0, 0) != 0 && err == 0) err = errno;
  if (err != 0) errno = err;
  return err == 0;
}

SchedulingGranted readGranted(bool memory_locked) {
  const ThreadScheduling t = ThreadScheduling::ofCallingThread();
  SchedulingGranted g;
  g.policy = policyName(t.policy);
  g.priority = t.priority;
  g.memory_locked = memory_locked;
  g.cpus = cpuList(t.cpus);
  g.timer_slack_ns = t.timer_slack_ns;
  return g;
}

SchedulingGranted applyScheduling(const kestrel_config::NodeScheduling& want, const std::string& node_name) {
  std::vector<std::string> refused;
  auto refuse = [&](const std::string& setting, const std::string& why, const std::string& consequence) {
    refused.push_back(setting + " (" + why + ")");
    ROS_WARN("%s: realtime: %s refused (%s); %s", node_name.c_str(), setting.c_str(), why.c_str(), consequence.c_str());
  };

  // Process-wide: every thread's pages, present and future, stay resident.
  bool locked = false;
  if (want.lock_memory) {
    locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!locked) refuse("lock_memory", errnoText(errno), "memory may page-fault");
  }

  if (!want.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : want.cpus) CPU_SET(c, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    const std::string asked = "cpus " + cpuText(want.cpus);
    if (err != 0) {
      refuse(asked, errnoText(err), "the thread is not pinned");
    } else {
      // The kernel keeps the CPUs that exist and are online: say which it dropped.
      cpu_set_t got;
      CPU_ZERO(&got);
      pthread_getaffinity_np(pthread_self(), sizeof(got), &got);
      if (!CPU_EQUAL(&got, &set))
        refuse(asked, "only " + cpuText(cpuList(got)) + " available", "pinned to " + cpuText(cpuList(got)));
    }
  }

  // Before the class: a SCHED_FIFO thread keeps no slack (the kernel
  // ignores the call), a thread the FIFO request fails for keeps this one.
  if (prctl(PR_SET_TIMERSLACK, want.timerSlackForPrctl(), 0, 0, 0) != 0)
    refuse("timer_slack_ns " + std::to_string(want.timerSlackForPrctl()), errnoText(errno), "the slack stays as it was");

  sched_param p{};
  const bool fifo = want.scheduler == kestrel_config::SchedulerPolicy::kFifo;
  p.sched_priority = fifo ? want.priority : 0;
  const int err = pthread_setschedparam(pthread_self(), fifo ? SCHED_FIFO : SCHED_OTHER, &p);
  if (err != 0) {
    const ThreadScheduling now = ThreadScheduling::ofCallingThread();
    refuse(std::string("scheduler ") + kestrel_config::kSchedulerPolicyNames.toString(want.scheduler) +
               (fifo ? " priority " + std::to_string(want.priority) : std::string()),
           errnoText(err), std::string("the loop thread stays ") + policyName(now.policy));
  }

  SchedulingGranted g = readGranted(locked);
  g.refused = std::move(refused);
  return g;
}

std::optional<kestrel_config::NodeScheduling> loadNodeScheduling(const std::string& node_name) {
  std::string file;
  ros::param::get("kestrel/realtime_file", file);
  if (file.empty()) return std::nullopt;
  try {
    return kestrel_config::loadRealtime(file).forNode(node_name);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: refusing to start: %s", node_name.c_str(), e.what());
    std::exit(2);
  }
}

SchedulingGranted setUpNodeScheduling(const std::string& node_name) {
  const std::optional<kestrel_config::NodeScheduling> want = loadNodeScheduling(node_name);
  if (!want) return readGranted(false);
  SchedulingGranted g = applyScheduling(*want, node_name);
  ROS_INFO("%s: scheduling %s", node_name.c_str(), g.describe().c_str());
  return g;
}

}  // namespace kestrel_nodes
