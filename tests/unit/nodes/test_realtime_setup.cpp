// applyScheduling (kestrel_nodes/realtime_setup.hpp) on a thread of the
// test: what SchedulingGranted reports is what the kernel has for the
// thread; a refusal (a CPU that is not there, SCHED_FIFO and mlockall
// without the privileges for them) is listed with the setting and the errno
// text and the rest still applies. (A node's LCM sockets are read by the
// thread these settings are on: test_lcm_bus shows no receive thread starts.)
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "kestrel_nodes/realtime_setup.hpp"

namespace {

using kestrel_config::NodeScheduling;
using kestrel_config::SchedulerPolicy;
using kestrel_nodes::SchedulingGranted;

// Runs f on a fresh thread (the test's own thread keeps its scheduling).
void onThread(const std::function<void()>& f) { std::thread(f).join(); }

bool refusedContains(const SchedulingGranted& g, const std::string& text) {
  return std::any_of(g.refused.begin(), g.refused.end(), [&](const std::string& r) { return r.find(text) != std::string::npos; });
}

std::string refusedText(const SchedulingGranted& g) {
  std::string s;
  for (const std::string& r : g.refused) s += "[" + r + "] ";
  return s;
}

std::vector<int> onlineCpus() {
  std::vector<int> out;
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

TEST(RealtimeSetup, PlainSettingsAreGrantedAsAsked) {
  NodeScheduling want;  // other, no lock, no pinning
  want.timer_slack_ns = 20000;
  onThread([&] {
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    EXPECT_TRUE(g.refused.empty()) << refusedText(g);
    EXPECT_EQ(g.policy, "other");
    EXPECT_EQ(g.priority, 0);
    EXPECT_FALSE(g.memory_locked);
    EXPECT_EQ(g.timer_slack_ns, 20000UL);
    EXPECT_EQ(static_cast<unsigned long>(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0)), 20000UL) << "the kernel's value";
    EXPECT_EQ(g.cpus, onlineCpus()) << "not pinned: every CPU the process may use";
  });
}

TEST(RealtimeSetup, ZeroTimerSlackIsTheMinimumNotTheDefault) {
  NodeScheduling want;
  want.timer_slack_ns = 0;
  onThread([&] {
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    EXPECT_EQ(g.timer_slack_ns, 1UL) << "prctl(PR_SET_TIMERSLACK, 0) would have reset it to the default";
  });
}

TEST(RealtimeSetup, PinsToTheCpusAskedAndNamesTheOnesThatAreNotThere) {
  const int first = onlineCpus().front();
  onThread([&] {
    NodeScheduling want;
    want.cpus = {first};
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    EXPECT_TRUE(g.refused.empty()) << refusedText(g);
    EXPECT_EQ(g.cpus, std::vector<int>{first});
  });
  onThread([&] {
    const std::vector<int> before = onlineCpus();
    NodeScheduling want;
    want.cpus = {kestrel_config::kMaxCpu};  // no such CPU here
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    EXPECT_TRUE(refusedContains(g, "cpus 1023 (Invalid argument)")) << refusedText(g);
    EXPECT_EQ(g.cpus, before) << "a refused pinning leaves the thread where it was";
  });
  onThread([&] {
    NodeScheduling want;
    want.cpus = {first, kestrel_config::kMaxCpu};
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    EXPECT_TRUE(refusedContains(g, "only " + std::to_string(first) + " available")) << refusedText(g);
    EXPECT_EQ(g.cpus, std::vector<int>{first});
  });
}

// SCHED_FIFO as the kernel gives it to this process: granted (root,
// CAP_SYS_NICE, RLIMIT_RTPRIO) or refused, SchedulingGranted agrees with
// the kernel either way.
TEST(RealtimeSetup, FifoIsReportedAsTheKernelHasIt) {
  onThread([&] {
    NodeScheduling want;
    want.scheduler = SchedulerPolicy::kFifo;
    want.priority = 10;
    const SchedulingGranted g = kestrel_nodes::applyScheduling(want, "test");
    int policy = -1;
    sched_param p{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    if (policy == SCHED_FIFO) {
      EXPECT_EQ(g.policy, "fifo");
      EXPECT_EQ(g.priority, 10);
      EXPECT_EQ(p.sched_priority, 10);
      EXPECT_TRUE(g.refused.empty()) << refusedText(g);
    } else {
      EXPECT_EQ(g.policy, "other");
      EXPECT_TRUE(refusedContains(g, "scheduler fifo priority 10 (")) << refusedText(g);
    }
  });
}

// In a child process without CAP_SYS_NICE and CAP_IPC_LOCK and with
// RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0 (as an unprivileged user): fifo and
// lock_memory are refused with their errno text, the timer slack and the
// pinning still apply. The child writes describe() to a pipe.
TEST(RealtimeSetup, WithoutPrivilegesTheNodeGoesOnWithWhatItGets) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const int first = onlineCpus().front();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    const rlimit zero{0, 0};
    setrlimit(RLIMIT_RTPRIO, &zero);
    setrlimit(RLIMIT_MEMLOCK, &zero);
    __user_cap_header_struct h{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct d[2]{};
    syscall(SYS_capget, &h, d);
    for (int cap : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
      d[cap / 32].effective &= ~(1u << (cap % 32));
      d[cap / 32].permitted &= ~(1u << (cap % 32));
    }
    syscall(SYS_capset, &h, d);
    NodeScheduling want;
    want.scheduler = SchedulerPolicy::kFifo;
    want.priority = 60;
    want.lock_memory = true;
    want.cpus = {first};
    want.timer_slack_ns = 0;
    const std::string text = kestrel_nodes::applyScheduling(want, "test").describe();
    const ssize_t n = write(fds[1], text.data(), text.size());
    _exit(n == static_cast<ssize_t>(text.size()) ? 0 : 1);
  }
  close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof(buf))) > 0;) text.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  const std::string expect = "other, memory not locked, cpus " + std::to_string(first) +
                             ", timer slack 1 ns; refused: lock_memory (";
  EXPECT_EQ(text.rfind(expect, 0), 0u) << "expected it to start with '" << expect << "', got: " << text;
  EXPECT_NE(text.find("; scheduler fifo priority 60 (Operation not permitted)"), std::string::npos) << text;
}

TEST(RealtimeSetup, DescribeFoldsCpuRunsAndListsRefusals) {
  SchedulingGranted g;
  g.policy = "fifo";
  g.priority = 60;
  g.memory_locked = true;
  g.cpus = {0, 1, 2, 5};
  g.timer_slack_ns = 0;
  g.refused = {"cpus 7 (only 0-2,5 available)"};
  EXPECT_EQ(g.describe(), "fifo 60, memory locked, cpus 0-2,5, timer slack 0 ns; refused: cpus 7 (only 0-2,5 available)");
}

TEST(RealtimeSetup, ThreadSchedulingPutsAThreadBack) {
  onThread([] {
    const kestrel_nodes::ThreadScheduling before = kestrel_nodes::ThreadScheduling::ofCallingThread();
    NodeScheduling want;
    want.timer_slack_ns = 7;
    want.cpus = {onlineCpus().front()};
    kestrel_nodes::applyScheduling(want, "test");
    ASSERT_TRUE(before.applyToCallingThread());
    const kestrel_nodes::ThreadScheduling after = kestrel_nodes::ThreadScheduling::ofCallingThread();
    EXPECT_EQ(after.policy, before.policy);
    EXPECT_EQ(after.timer_slack_ns, before.timer_slack_ns);
    EXPECT_TRUE(CPU_EQUAL(&after.cpus, &before.cpus));
  });
}

}  // namespace
