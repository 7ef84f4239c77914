#include "kestrel_config/realtime.hpp"

#include <cmath>
#include <set>

#include "section.hpp"

namespace kestrel_config {
namespace {

// Reads the keys a block gives over `s` (every key optional: a node block
// overrides the defaults one key at a time), then checks the result.
void readBlock(const Section& block, NodeScheduling& s) {
  block.read(NodeScheduling::fields(), s, true, {"cpus"});
  if (block.has("cpus")) {
    s.cpus.clear();
    for (const Section& cpu : block.list("cpus")) {
      const double v = cpu.selfNumber();
      // Whole and in range here, so that the cast below is exact; duplicates in validate().
      if (v != std::floor(v) || v < 0.0 || v > kMaxCpu)
        throw ConfigError(block.file() + ": field '" + cpu.path() + "' must be a whole number in [0, " +
                          std::to_string(kMaxCpu) + "] (got " + std::to_string(v) + ")");
      s.cpus.push_back(static_cast<int>(v));
    }
  }
  block.validate(s);
}

}  // namespace

kestrel::FieldTable<NodeScheduling> NodeScheduling::fields() {
  using S = NodeScheduling;
  using kestrel::Need;
  return kestrel::FieldTable<S>()
      .choice("scheduler", &S::scheduler, kSchedulerPolicyNames, Need::kOptional)
      .count("priority", &S::priority, kestrel::between(1.0, 99.0), Need::kOptional)
      .flag("lock_memory", &S::lock_memory, Need::kOptional)
      .number("timer_slack_ns", &S::timer_slack_ns, kestrel::between(0.0, 1e9), Need::kOptional);
}

void NodeScheduling::validate(kestrel::ParamCheck& c) const {
  fields().check(*this, c);
  if (timer_slack_ns != std::floor(timer_slack_ns)) c.fail("timer_slack_ns", "must be a whole number of ns (got " +
                                                                std::to_string(timer_slack_ns) + ")");
  std::set<int> seen;
  for (size_t i = 0; i < cpus.size(); ++i) {
    const std::string name = "cpus[" + std::to_string(i) + "]";
    c.inRange(name, cpus[i], 0.0, kMaxCpu);
    if (!seen.insert(cpus[i]).second) c.fail(name, "CPU " + std::to_string(cpus[i]) + " is listed twice");
  }
}

const std::vector<std::string>& realtimeNodeNames() {
  static const std::vector<std::string> names = {"simulator", "esc", "attitude_controller", "predictor",
                                                 "position_controller", "bridge"};
  return names;
}

const NodeScheduling& RealtimeConfig::forNode(const std::string& node) const {
  auto it = nodes.find(node);
  if (it == nodes.end()) throw ConfigError("realtime: no node named '" + node + "'");
  return it->second;
}

RealtimeConfig loadRealtime(const std::string& path) {
  const Section root = Section::load(path);
  std::vector<std::string> known = {"defaults"};
  known.insert(known.end(), realtimeNodeNames().begin(), realtimeNodeNames().end());
  root.onlyKeys(known);
  RealtimeConfig r;
  if (const auto d = root.optionalChild("defaults")) readBlock(*d, r.defaults);
  for (const std::string& node : realtimeNodeNames()) {
    NodeScheduling s = r.defaults;
    if (root.has(node)) {
      // `simulator: {}` is a node that takes the defaults; a scalar is refused by child().
      const Section block = root.child(node);
      readBlock(block, s);
    }
    r.nodes[node] = s;
  }
  return r;
}

}  // namespace kestrel_config
