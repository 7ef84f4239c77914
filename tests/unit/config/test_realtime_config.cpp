// The realtime file (kestrel_config/realtime.hpp, config/realtime*.yaml):
// the shipped files load as documented, a node block overrides the
// defaults key by key, and every bad value is refused naming the file, the
// field and the limit or the expected names.
#include <gtest/gtest.h>

#include "kestrel_config/realtime.hpp"
#include "vehicle_yaml_fixture.hpp"

namespace {

using kestrel_config::NodeScheduling;
using kestrel_config::SchedulerPolicy;

const std::string kConfig = KESTREL_CONFIG_DIR;

// The refusal of a realtime file with this text, "" if it loads.
std::string refusal(const std::string& text) {
  vehicle_yaml::TempYaml f("realtime", text);
  try {
    kestrel_config::loadRealtime(f.path);
  } catch (const kestrel_config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RealtimeConfig, ShippedDefaultIsPlainScheduling) {
  const kestrel_config::RealtimeConfig r = kestrel_config::loadRealtime(kConfig + "/realtime.yaml");
  ASSERT_EQ(r.nodes.size(), kestrel_config::realtimeNodeNames().size());
  for (const std::string& node : kestrel_config::realtimeNodeNames()) {
    const NodeScheduling& s = r.forNode(node);
    EXPECT_EQ(s.scheduler, SchedulerPolicy::kOther) << node;
    EXPECT_FALSE(s.lock_memory) << node;
    EXPECT_TRUE(s.cpus.empty()) << node;
    EXPECT_EQ(s.timer_slack_ns, 50000.0) << node << ": the kernel's default slack";
  }
}

TEST(RealtimeConfig, ShippedFifoPutsTheFastLoopAboveTheOuterLoop) {
  const kestrel_config::RealtimeConfig r = kestrel_config::loadRealtime(kConfig + "/realtime_fifo.yaml");
  for (const std::string& node : kestrel_config::realtimeNodeNames()) {
    const NodeScheduling& s = r.forNode(node);
    if (node == "bridge") {  // no loop: it must never preempt one
      EXPECT_EQ(s.scheduler, SchedulerPolicy::kOther) << node;
      EXPECT_FALSE(s.lock_memory) << node;
      EXPECT_TRUE(s.cpus.empty()) << node;
      continue;
    }
    EXPECT_EQ(s.scheduler, SchedulerPolicy::kFifo) << node;
    EXPECT_TRUE(s.lock_memory) << node;
    EXPECT_EQ(s.timerSlackForPrctl(), 1UL) << node << ": timer_slack_ns 0 asks prctl for 1 ns, not its reset-to-default 0";
  }
  for (const char* fast : {"simulator", "esc", "attitude_controller"})
    for (const char* outer : {"predictor", "position_controller"})
      EXPECT_GT(r.forNode(fast).priority, r.forNode(outer).priority) << fast << " vs " << outer;
  // The onboard loop shares CPU 0 (one process after the other each tick), the outer loop has CPU 1.
  for (const char* fast : {"simulator", "esc", "attitude_controller"})
    EXPECT_EQ(r.forNode(fast).cpus, std::vector<int>{0}) << fast;
  for (const char* outer : {"predictor", "position_controller"})
    EXPECT_EQ(r.forNode(outer).cpus, std::vector<int>{1}) << outer;
}

TEST(RealtimeConfig, NodeBlockOverridesDefaultsKeyByKey) {
  vehicle_yaml::TempYaml f("realtime_override",
                           "defaults: {scheduler: fifo, priority: 40, lock_memory: true, cpus: [1], timer_slack_ns: 1000}\n"
                           "esc: {priority: 70}\n"
                           "predictor: {scheduler: other, cpus: []}\n");
  const kestrel_config::RealtimeConfig r = kestrel_config::loadRealtime(f.path);
  const NodeScheduling& esc = r.forNode("esc");
  EXPECT_EQ(esc.priority, 70);
  EXPECT_EQ(esc.scheduler, SchedulerPolicy::kFifo);
  EXPECT_TRUE(esc.lock_memory);
  EXPECT_EQ(esc.cpus, std::vector<int>{1});
  EXPECT_EQ(esc.timer_slack_ns, 1000.0);
  const NodeScheduling& predictor = r.forNode("predictor");
  EXPECT_EQ(predictor.scheduler, SchedulerPolicy::kOther);
  EXPECT_TRUE(predictor.cpus.empty()) << "an empty list in a node block unpins it";
  EXPECT_EQ(predictor.priority, 40);
  EXPECT_EQ(r.forNode("simulator").priority, 40) << "a node without a block takes the defaults";
  EXPECT_THROW(r.forNode("rviz"), kestrel_config::ConfigError);
}

TEST(RealtimeConfig, EmptyFileIsPlainScheduling) {
  EXPECT_EQ(refusal(""), "");
  vehicle_yaml::TempYaml f("realtime_empty", "");
  EXPECT_EQ(kestrel_config::loadRealtime(f.path).forNode("esc").scheduler, SchedulerPolicy::kOther);
}

struct Case {
  const char* yaml;
  const char* expect;  // substring of the refusal
};

class RealtimeRefusal : public ::testing::TestWithParam<Case> {};

TEST_P(RealtimeRefusal, NamesFileFieldAndLimit) {
  const Case& c = GetParam();
  const std::string e = refusal(c.yaml);
  EXPECT_NE(e.find(c.expect), std::string::npos) << "expected a refusal containing '" << c.expect << "', got: '" << e << "'";
  EXPECT_NE(e.find("/tmp/kestrel_test_realtime_"), std::string::npos) << "the file is named: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Limits, RealtimeRefusal,
    ::testing::Values(
        Case{"defaults: {priority: 0}\n", "defaults.priority: must be in [1, 99] (got 0)"},
        Case{"simulator: {priority: 100}\n", "simulator.priority: must be in [1, 99] (got 100)"},
        Case{"esc: {priority: 50.5}\n", "field 'esc.priority' must be a whole number"},
        Case{"defaults: {scheduler: rr}\n", "field 'defaults.scheduler' must be one of other or fifo (got 'rr')"},
        Case{"predictor: {lock_memory: maybe}\n", "field 'predictor.lock_memory' must be true or false"},
        Case{"defaults: {timer_slack_ns: -1}\n", "defaults.timer_slack_ns: must be in [0, 1e+09] (got -1)"},
        Case{"esc: {timer_slack_ns: 2e9}\n", "esc.timer_slack_ns: must be in [0, 1e+09] (got 2e+09)"},
        Case{"esc: {timer_slack_ns: 0.5}\n", "esc.timer_slack_ns: must be a whole number of ns (got 0.5"},
        Case{"attitude_controller: {cpus: [0, -1]}\n", "field 'attitude_controller.cpus[1]' must be a whole number in [0, 1023] (got -1"},
        Case{"attitude_controller: {cpus: [1024]}\n", "field 'attitude_controller.cpus[0]' must be a whole number in [0, 1023] (got 1024"},
        Case{"position_controller: {cpus: [1, 1]}\n", "position_controller.cpus[1]: CPU 1 is listed twice"},
        Case{"defaults: {cpus: 1}\n", "field 'defaults.cpus' must be a list"},
        Case{"defaults: {prio: 50}\n", "field 'defaults.prio' is not known (expected one of scheduler, priority, lock_memory, timer_slack_ns, cpus)"},
        Case{"simulater: {}\n", "field 'simulater' is not known (expected one of defaults, simulator, esc, attitude_controller, predictor, position_controller, bridge)"},
        Case{"esc: fifo\n", "field 'esc' must be a map"}));

}  // namespace
