// Failure injection of a link loss (docs/safety.md, "Link loss"), as PX4's
// `failure` command injects sensor failures: the receivers of a link drop
// its messages whose sim time falls in a window, so a failsafe can be tried
// in lockstep (deterministic: by the messages' own time) and in realtime
// alike, with no network tool. Off unless kestrel/inject_link_loss is set:
//   "LINK[@NODE]:FROM_S:DURATION_S[,...]"
// e.g. "rotor_thrust_setpoint:6:1" (every receiver of the link, from sim
// t = 6 s for 1 s) or "attitude_setpoint@attitude_controller:6:1" (the
// vehicle's side of the uplink only).
#pragma once
#include <string>
#include <vector>

namespace kestrel_config {

struct LinkLossWindow {
  std::string link;
  std::string node;  // empty: every receiver
  double from_s{0.0};
  double duration_s{0.0};
  bool covers(double t) const { return t >= from_s && t < from_s + duration_s; }
};

// Parses text into out; links: the known link names. Returns "" on success,
// else what is wrong, naming the entry and the limit (out unchanged).
std::string parseLinkLoss(const std::string& text, const std::vector<std::string>& links,
                          std::vector<LinkLossWindow>& out);

}  // namespace kestrel_config
