// No heap allocation in the 1 kHz paths of the core after start-up: the
// in-process chain the batch runner flies (same classes and tick order as
// the nodes) flies every shipped scenario, and the same flight under every
// attitude law and each loop option the scenarios leave at its default. The
// first 2 s are warm-up (histories fill, buffers reach their size); from
// then to the end of the flight every stage of every tick is counted with
// the allocation counter (kestrel_nodes/alloc_counter.hpp), armed around
// that stage alone, so a failure names the stage, how often it allocated,
// and the first tick it did. Mission steps and supervisor events in that
// span count too: they happen mid-flight and allocate nothing either.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel_config/scenario.hpp"
#include "kestrel_nodes/alloc_counter.hpp"

namespace {

namespace alloc = kestrel_nodes::alloc;
using kestrel::ChainStage;

constexpr double kWarmUpS = 2.0;
constexpr double kMaxFlightS = 60.0;  // the long hover scenarios: a minute of them is plenty
constexpr size_t kStages = kestrel::kChainStageCount;

// Allocations per stage, counted while the stage runs.
class StageAllocations : public kestrel::ChainStageObserver {
 public:
  int64_t tick{-1};  // the tick being stepped (set by the flight)

  void begin(ChainStage) override {
    before_ = alloc::count();
    alloc::arm();
  }
  void end(ChainStage stage) override {
    alloc::disarm();
    const uint64_t n = alloc::count() - before_;
    if (n == 0) return;
    Tally& t = tally_[static_cast<size_t>(stage)];
    if (t.allocations == 0) t.first_tick = tick;
    t.allocations += n;
    if (t.last_tick != tick) ++t.ticks;  // a stage may run twice a tick (the predictor)
    t.last_tick = tick;
  }

  uint64_t total() const {
    uint64_t n = 0;
    for (const Tally& t : tally_) n += t.allocations;
    return n;
  }
  // One line per stage that allocated.
  std::string report(double dt) const {
    std::ostringstream o;
    for (size_t i = 0; i < kStages; ++i) {
      const Tally& t = tally_[i];
      if (t.allocations == 0) continue;
      o << "  stage " << toString(static_cast<ChainStage>(i)) << ": " << t.allocations << " allocations on " << t.ticks
        << " ticks, first on tick " << t.first_tick << " (t = " << static_cast<double>(t.first_tick) * dt << " s)\n";
    }
    return o.str();
  }

 private:
  struct Tally {
    uint64_t allocations{0};
    uint64_t ticks{0};
    int64_t first_tick{-1};
    int64_t last_tick{-1};
  };
  std::array<Tally, kStages> tally_{};
  uint64_t before_{0};
};

struct Flight {
  int64_t counted_ticks{0};
  uint64_t allocations{0};
  std::string report;
  kestrel::MissionStatus mission{kestrel::MissionStatus::kIdle};  // at the end (idle: none)
};

// Flies the scenario as the batch runner does (its duration, or until the
// mission ends; at most kMaxFlightS), counting from kWarmUpS on.
Flight fly(const kestrel_config::Scenario& s) {
  kestrel::InProcessChain chain(s.chain);
  if (s.mission) chain.position().setMission(*s.mission);
  const double dt = s.chain.sim.dt;
  const double end = std::min(kMaxFlightS, s.duration_s > 0.0 ? std::min(s.duration_s, s.max_duration_s) : s.max_duration_s);
  const int64_t warm_up = std::llround(kWarmUpS / dt), last = std::llround(end / dt);
  StageAllocations counted;
  Flight f;
  while (chain.sim().tick() < last) {
    const int64_t tick = chain.sim().tick();
    if (tick < warm_up) {
      chain.step();
    } else {
      counted.tick = tick;
      chain.step(&counted);
      ++f.counted_ticks;
    }
    if (s.duration_s <= 0.0 && chain.position().mission()) {
      const kestrel::MissionStatus st = chain.position().mission()->status();
      if (st == kestrel::MissionStatus::kCompleted || st == kestrel::MissionStatus::kFailed) break;
    }
  }
  f.allocations = counted.total();
  f.report = counted.report(dt);
  if (chain.position().mission()) f.mission = chain.position().mission()->status();
  return f;
}

Flight expectNoAllocation(const kestrel_config::Scenario& s, const std::string& what) {
  const Flight f = fly(s);
  EXPECT_GT(f.counted_ticks, 1000) << what << ": too short a flight to count anything";
  EXPECT_EQ(f.allocations, 0u) << what << ": expected no allocation in " << f.counted_ticks
                               << " ticks after the warm-up, got " << f.allocations << ":\n"
                               << f.report;
  return f;
}

std::vector<std::string> shippedScenarios() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(KESTREL_CONFIG_DIR) + "/scenarios"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

kestrel_config::Scenario loadShipped(const std::string& name) {
  return kestrel_config::loadScenario(std::string(KESTREL_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
}

}  // namespace

TEST(NoAllocation, TheCounterSeesAnAllocatingStage) {
  // The observer itself: an allocation inside an armed stage is reported
  // under that stage, with its tick.
  StageAllocations counted;
  counted.tick = 42;
  counted.begin(ChainStage::kAttitude);
  std::vector<double>* v = new std::vector<double>(8, 1.0);
  asm volatile("" : : "g"(v) : "memory");  // kept: GCC may drop an unused new/delete pair
  counted.end(ChainStage::kAttitude);
  delete v;
  EXPECT_EQ(counted.total(), 2u) << "the vector and its storage";
  EXPECT_NE(counted.report(0.001).find("stage attitude: 2 allocations on 1 ticks, first on tick 42"), std::string::npos)
      << counted.report(0.001);
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, FliesWithoutAllocating) { expectNoAllocation(loadShipped(GetParam()), GetParam()); }

INSTANTIATE_TEST_SUITE_P(AllOfConfigScenarios, ShippedScenario, ::testing::ValuesIn(shippedScenarios()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// What no shipped scenario flies, each on the demo flight (take-off, a
// trajectory, landing) and, for the laws, the full stack (every model on).
TEST(NoAllocation, EveryAttitudeLaw) {
  for (const char* base : {"demo", "full_stack"}) {
    for (const kestrel::AttitudeLawType law : kestrel::allAttitudeLaws()) {
      kestrel_config::Scenario s = loadShipped(base);
      s.chain.attitude.law = law;
      expectNoAllocation(s, std::string(base) + " with attitude law " + toString(law));
    }
  }
}

// The demo mission flown twice over: the second take-off, its steps and
// its landing all fall in the counted span (the first flight's take-off is
// in the warm-up).
TEST(NoAllocation, ASecondFlightFromTheGround) {
  kestrel_config::Scenario s = loadShipped("demo");
  ASSERT_TRUE(s.mission);
  const std::vector<kestrel::MissionStep> once = s.mission->steps;
  ASSERT_EQ(once.front().action, kestrel::MissionStep::Action::kTakeoff);
  ASSERT_EQ(once.back().action, kestrel::MissionStep::Action::kLand);
  s.mission->steps.insert(s.mission->steps.end(), once.begin(), once.end());
  const Flight twice = expectNoAllocation(s, "demo flown twice");
  EXPECT_EQ(twice.mission, kestrel::MissionStatus::kCompleted) << "both flights flown: " << toString(twice.mission);
  EXPECT_GT(twice.counted_ticks, 2 * fly(loadShipped("demo")).counted_ticks) << "the second flight is counted whole";
}

TEST(NoAllocation, EveryLoopOption) {
  const std::vector<std::pair<std::string, std::function<void(kestrel::ChainConfig&)>>> options = {
      {"setpoint_mode thrust_vector_yaw", [](kestrel::ChainConfig& c) { c.setpoint_mode = kestrel::AttitudeSetpointMode::kThrustVectorYaw; }},
      {"position law linear_hover", [](kestrel::ChainConfig& c) { c.position.law = kestrel::PositionLawType::kLinearHover; }},
      {"allocation minimum_thrust", [](kestrel::ChainConfig& c) { c.allocation = kestrel::AllocationMode::kMinimumThrust; }},
      {"estimator source imu", [](kestrel::ChainConfig& c) { c.estimator.source = kestrel::AttitudeSource::kImu; }},
      {"estimator source truth", [](kestrel::ChainConfig& c) { c.estimator.source = kestrel::AttitudeSource::kTruth; }},
      {"esc mode open_loop", [](kestrel::ChainConfig& c) { c.esc_bank.mode = kestrel::EscMode::kOpenLoop; }},
      {"predictor without compensation", [](kestrel::ChainConfig& c) { c.predictor.compensate = false; }},
  };
  for (const auto& [name, apply] : options) {
    kestrel_config::Scenario s = loadShipped("demo");
    apply(s.chain);
    expectNoAllocation(s, "demo with " + name);
  }
}
