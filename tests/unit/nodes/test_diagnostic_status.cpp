// The /diagnostics status of a node from its timing report
// (kestrel_nodes/diagnostic_status.hpp): rates over the interval, the
// watchdog's state, and a level that follows the last interval.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "kestrel_nodes/diagnostic_status.hpp"

namespace {

using diagnostic_msgs::DiagnosticStatus;
using kestrel_nodes::PreviousCounters;
using kestrel_nodes::TimingReport;
using kestrel_nodes::WatchdogState;

std::map<std::string, std::string> values(const DiagnosticStatus& st) {
  std::map<std::string, std::string> v;
  for (const auto& kv : st.values) v[kv.key] = kv.value;
  return v;
}

TimingReport report(int64_t ticks, int64_t in, int64_t late, int64_t refused_nan, WatchdogState w) {
  TimingReport r;
  r.counters = {{"ticks", ticks}, {"in_imu", in}, {"out_motor_command", ticks}, {"late_imu", late},
                {"refused_imu_not_finite", refused_nan}, {"refused", refused_nan}};
  r.watchdog = w;
  return r;
}

TEST(DiagnosticStatus, RatesAreOverTheIntervalAndTheFirstStatusHasTotalsOnly) {
  PreviousCounters prev;
  DiagnosticStatus st = kestrel_nodes::diagnosticStatus(report(500, 500, 0, 0, WatchdogState::kArmed), "/a/esc: loop timing", "esc", prev);
  auto v = values(st);
  EXPECT_EQ(v["ticks"], "500");
  EXPECT_EQ(v.count("loop_rate_hz"), 0u) << "no interval yet: no rate";
  EXPECT_EQ(st.hardware_id, "esc");
  EXPECT_EQ(st.name, "/a/esc: loop timing");
  prev.span_s = 2.0;
  st = kestrel_nodes::diagnosticStatus(report(2500, 2300, 0, 0, WatchdogState::kArmed), "n", "esc", prev);
  v = values(st);
  EXPECT_EQ(v["loop_rate_hz"], "1000.0") << "2000 ticks in 2 s";
  EXPECT_EQ(v["in_imu_per_s"], "900.0") << "1800 messages in 2 s";
  EXPECT_EQ(v["out_motor_command_per_s"], "1000.0");
  EXPECT_EQ(v["in_imu"], "2300");
  EXPECT_EQ(v["watchdog"], "armed");
  EXPECT_EQ(st.level, DiagnosticStatus::OK) << st.message;
  EXPECT_EQ(st.message, "on time");
}

TEST(DiagnosticStatus, LevelFollowsTheLastIntervalAndTheTotalsStayInTheMessage) {
  PreviousCounters prev;
  kestrel_nodes::diagnosticStatus(report(1000, 1000, 0, 0, WatchdogState::kArmed), "n", "attitude_controller", prev);
  prev.span_s = 1.0;
  DiagnosticStatus st = kestrel_nodes::diagnosticStatus(report(2000, 2000, 3, 0, WatchdogState::kArmed), "n", "x", prev);
  EXPECT_EQ(st.level, DiagnosticStatus::WARN) << "3 late messages in the interval: " << st.message;
  EXPECT_NE(st.message.find("3 late, lost, stale or missed"), std::string::npos) << st.message;
  st = kestrel_nodes::diagnosticStatus(report(3000, 3000, 3, 0, WatchdogState::kArmed), "n", "x", prev);
  EXPECT_EQ(st.level, DiagnosticStatus::OK) << "nothing new went wrong: " << st.message;
  EXPECT_NE(st.message.find("3 late, lost, stale or missed messages/ticks so far"), std::string::npos) << st.message;
  st = kestrel_nodes::diagnosticStatus(report(4000, 4000, 3, 2, WatchdogState::kArmed), "n", "x", prev);
  EXPECT_EQ(st.level, DiagnosticStatus::WARN) << "2 refused in the interval: " << st.message;
  EXPECT_NE(st.message.find("2 messages refused or dropped so far"), std::string::npos)
      << "refused_<link>_<reason> counted once, not again through the total `refused`: " << st.message;
  st = kestrel_nodes::diagnosticStatus(report(5000, 5000, 3, 2, WatchdogState::kTripped), "n", "x", prev);
  EXPECT_EQ(st.level, DiagnosticStatus::ERROR) << st.message;
  EXPECT_EQ(values(st)["watchdog"], "tripped");
  st = kestrel_nodes::diagnosticStatus(report(6000, 6000, 3, 2, WatchdogState::kArmed), "n", "x", prev);
  EXPECT_EQ(st.level, DiagnosticStatus::OK) << "the watchdog released: " << st.message;
}

TEST(DiagnosticStatus, WatchdogKeyOnlyWhereTheNodeHasOne) {
  PreviousCounters prev;
  TimingReport r = report(10, 10, 0, 0, WatchdogState::kNone);
  EXPECT_EQ(values(kestrel_nodes::diagnosticStatus(r, "n", "predictor", prev)).count("watchdog"), 0u);
  r.watchdog = WatchdogState::kWaiting;
  const DiagnosticStatus st = kestrel_nodes::diagnosticStatus(r, "n", "esc", prev);
  EXPECT_EQ(values(st)["watchdog"], "waiting");
  EXPECT_EQ(st.level, DiagnosticStatus::OK) << "waiting for the first setpoint is no fault: " << st.message;
}

}  // namespace
