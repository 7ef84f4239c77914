#include "kestrel_nodes/diagnostic_status.hpp"

#include <cstdio>
#include <utility>

namespace kestrel_nodes {

namespace {

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Counters of messages or ticks that went wrong: late, lost, stale or
// missed (trouble), refused at the door or undeliverable (refusals; the
// bus's `refused` is the sum of its refused_<link>_<reason>, not counted twice).
bool isTrouble(const std::string& c) {
  return startsWith(c, "late_") || startsWith(c, "lost_") || startsWith(c, "stale_") || c == "missed_ticks";
}
bool isRefusal(const std::string& c) {
  return (startsWith(c, "refused_") || c == "undecodable" || c == "socket_drops" || c == "send_failures");
}
// Counters whose rate a user reads: the loop's ticks, each link's messages in and out.
bool hasRate(const std::string& c) { return c == "ticks" || startsWith(c, "in_") || startsWith(c, "out_"); }

diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

std::string oneDecimal(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", x);
  return text;
}

}  // namespace

diagnostic_msgs::DiagnosticStatus diagnosticStatus(const TimingReport& r, const std::string& name,
                                                   const std::string& hardware_id, PreviousCounters& previous) {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = name;
  st.hardware_id = hardware_id;
  int64_t trouble = 0, refused = 0, new_trouble = 0, new_refused = 0;
  std::map<std::string, int64_t> counters;
  for (const auto& c : r.counters) {
    counters[c.first] = c.second;
    const auto before = previous.counters.find(c.first);
    const int64_t grew = before == previous.counters.end() ? c.second : c.second - before->second;
    if (isTrouble(c.first)) {
      trouble += c.second;
      new_trouble += grew;
    }
    if (isRefusal(c.first)) {
      refused += c.second;
      new_refused += grew;
    }
    st.values.push_back(keyValue(c.first, std::to_string(c.second)));
    // Over the last interval (wall clock): the loop's rate, each link's
    // messages in and out (the bridge's ROS topics too, out_ros_<topic>).
    if (previous.span_s > 0.0 && hasRate(c.first))
      st.values.push_back(keyValue(c.first == "ticks" ? "loop_rate_hz" : c.first + "_per_s",
                                   oneDecimal(static_cast<double>(grew) / previous.span_s)));
  }
  for (const auto& h : r.histograms) {
    char text[160];
    std::snprintf(text, sizeof text, "p50 %.0f p99 %.0f p99.9 %.0f max %.0f (n %lld)", h.second.p50, h.second.p99,
                  h.second.p999, h.second.max, static_cast<long long>(h.second.count));
    st.values.push_back(keyValue(h.first, text));
  }
  if (r.watchdog != WatchdogState::kNone) st.values.push_back(keyValue("watchdog", toString(r.watchdog)));
  // The level follows the last interval: ERROR while a failsafe acts, WARN
  // while messages or ticks go wrong, OK once they stop (the totals stay in
  // the values and the message).
  const bool going_wrong = new_trouble > 0 || new_refused > 0;
  if (r.watchdog == WatchdogState::kTripped) {
    st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    st.message = "watchdog tripped: failsafe acting";
  } else if (going_wrong) {
    st.level = diagnostic_msgs::DiagnosticStatus::WARN;
    st.message = "messages or ticks going wrong in the last second";
  } else {
    st.level = diagnostic_msgs::DiagnosticStatus::OK;
    st.message = "on time";
  }
  if (trouble > 0) st.message += "; " + std::to_string(trouble) + " late, lost, stale or missed messages/ticks so far";
  if (refused > 0) st.message += "; " + std::to_string(refused) + " messages refused or dropped so far (refused_<link>_<reason>)";
  previous.counters = std::move(counters);
  return st;
}

}  // namespace kestrel_nodes
