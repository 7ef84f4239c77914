// The loop's side of live tuning allocates nothing (the 1 kHz rule,
// docs/realtime.md): taking the newest accepted parameters out of the
// LoopHandoff and retuning the position loop, the attitude loop (every law)
// and the predictor in place, counted with the allocation counter armed
// around exactly what a node's tick does (the ROS thread's push is not).
#include <gtest/gtest.h>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/position/position_loop.hpp"
#include "kestrel/predictor/predictor.hpp"
#include "kestrel_nodes/alloc_counter.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "shipped_config.hpp"

namespace {

namespace alloc = kestrel_nodes::alloc;

// What the nodes' tick does: pop everything, retune with the newest.
template <class P, class Loop>
uint64_t allocationsOfTakingAndRetuning(kestrel_nodes::LoopHandoff<P>& handoff, P& tuned, Loop& loop) {
  const uint64_t before = alloc::count();
  alloc::arm();
  bool got = false;
  while (handoff.pop(tuned)) got = true;
  if (got) loop.retune(tuned);
  alloc::disarm();
  EXPECT_TRUE(got) << "expected a change in the handoff";
  return alloc::count() - before;
}

TEST(TuningNoAllocation, PositionAttitudeAndPredictorRetuneInPlace) {
  const kestrel::ChainConfig c = shipped::ardroneChain();
  kestrel::PositionLoop position(c.nominal, c.position, c.supervisor, c.sim.dt, 10);
  kestrel_nodes::LoopHandoff<kestrel::PdPositionParams> ph(8, c.position);
  kestrel::PdPositionParams p = c.position, pt = c.position;
  p.natural_frequency.x() = 1.1;
  p.disturbance_compensation = false;
  ASSERT_TRUE(ph.push(p));
  ASSERT_TRUE(ph.push(p));
  EXPECT_EQ(allocationsOfTakingAndRetuning(ph, pt, position), 0u) << "position: allocations on the loop's side";

  for (const kestrel::AttitudeLawType law : kestrel::allAttitudeLaws()) {
    kestrel::AttitudeLawParams laws = c.attitude;
    laws.law = law;
    kestrel::AttitudeLoop attitude(c.nominal, c.estimator, laws, c.sim.dt);
    kestrel_nodes::LoopHandoff<kestrel::AttitudeLawParams> ah(8, laws);
    kestrel::AttitudeLawParams a = laws, at = laws;
    a.quaternion_pd.natural_frequency.x() = 14.0;
    a.euler_pid.kp *= 1.1;
    a.indi.damping.y() = 0.7;
    ASSERT_TRUE(ah.push(a));
    EXPECT_EQ(allocationsOfTakingAndRetuning(ah, at, attitude), 0u) << kestrel::toString(law) << ": allocations";
  }

  kestrel::Predictor predictor(c.predictor);
  kestrel_nodes::LoopHandoff<kestrel::PredictorParams> rh(8, c.predictor);
  kestrel::PredictorParams r = c.predictor, rt = c.predictor;
  r.compensate = false;
  r.max_horizon_s = 0.3;
  ASSERT_TRUE(rh.push(r));
  EXPECT_EQ(allocationsOfTakingAndRetuning(rh, rt, predictor), 0u) << "predictor: allocations on the loop's side";
  EXPECT_FALSE(predictor.compensating());
  EXPECT_EQ(predictor.params().max_horizon_s, 0.3);
}

// The counter does count here (a test that could not fail is no test).
TEST(TuningNoAllocation, TheCounterSeesAnAllocation) {
  const uint64_t before = alloc::count();
  alloc::arm();
  std::vector<int>* v = new std::vector<int>(100);
  alloc::disarm();
  delete v;
  EXPECT_GE(alloc::count() - before, 1u);
}

}  // namespace
