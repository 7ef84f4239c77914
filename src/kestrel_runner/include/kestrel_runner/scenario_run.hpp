// One scenario flown through the whole hierarchy in this process, a tick at a
// time: the chain, and beside it what the batch runner judges (flight and
// tracking metrics, the latency estimate against the delivered total) and
// the tick's log row. kestrel_batch runs it to the end (runScenario); the
// Python module (src/kestrel_pybind) steps it, so both fly the same code in
// the same order and their logs agree bit for bit.
#pragma once
#include <cstdint>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/eval/flight_metrics.hpp"
#include "kestrel/eval/tracking_metrics.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_log/tick_log.hpp"
#include "kestrel_runner/batch_run.hpp"

namespace kestrel_runner {

class ScenarioRun {
 public:
  explicit ScenarioRun(const kestrel_config::Scenario& s);
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;

  // Whether the run is over: its duration (or max_duration_s) reached, or,
  // without a duration, the mission completed or failed.
  bool done() const { return ended_ || chain_.sim().tick() >= last_tick_; }
  // One tick of the chain (also after done(): the caller decides). With a
  // record, the tick's log row (the state before the step, the commands
  // applied over it, the controller side) is written into it.
  void step(kestrel_log::TickRecord* record = nullptr);
  // What the run measured so far (wall_time is the caller's to set).
  BatchResult result() const;

  kestrel::InProcessChain& chain() { return chain_; }
  const kestrel::InProcessChain& chain() const { return chain_; }
  const kestrel_config::Scenario& scenario() const { return scenario_; }
  int64_t lastTick() const { return last_tick_; }
  size_t rotors() const { return rotors_; }

 private:
  kestrel_config::Scenario scenario_;
  kestrel::InProcessChain chain_;
  size_t rotors_;
  int64_t last_tick_;
  double hover_share_;
  double delivered_latency_;
  kestrel::FlightMetrics metrics_;
  kestrel::TrackingMetrics tracking_;
  double latency_error_{0.0};
  double latency_;
  double latency_min_;
  double latency_max_;
  int latency_missing_{0};
  bool latency_judged_{false};
  bool ended_{false};
};

}  // namespace kestrel_runner
