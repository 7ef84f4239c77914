// One node's /diagnostics status from its timing report (docs/diagnostics.md):
// every counter, the loop rate and each link's message rates over the last
// interval, the watchdog's state, and a level that follows them (ERROR while
// the watchdog is tripped, WARN while messages or ticks go wrong, OK once
// they stop). A pure function of the report and the previous one, so the
// rules are unit-tested without ROS running (tests/unit/nodes).
#pragma once
#include <diagnostic_msgs/DiagnosticStatus.h>

#include <cstdint>
#include <map>
#include <string>

#include "kestrel_nodes/loop_timing.hpp"

namespace kestrel_nodes {

// The counters of the previous status and how long ago it was.
struct PreviousCounters {
  std::map<std::string, int64_t> counters;
  double span_s{0.0};  // wall time since the previous status [s]; 0: none (no rates yet)
};

// name, hardware_id: the status's. Returns the status; `previous` becomes
// this report's counters (span_s is the caller's to set before the next).
diagnostic_msgs::DiagnosticStatus diagnosticStatus(const TimingReport& r, const std::string& name,
                                                   const std::string& hardware_id, PreviousCounters& previous);

}  // namespace kestrel_nodes
