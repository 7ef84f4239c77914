// The tick scheduler all five nodes share (kestrel_nodes/tick_scheduler.hpp),
// without ROS or LCM: messages are put by hand in the orders LCM may deliver
// them; what is computed, when, and what is asked to be resent.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kestrel_nodes/tick_scheduler.hpp"

using kestrel_nodes::Join;
using kestrel_nodes::Stream;
using kestrel_nodes::TickMessage;
using kestrel_nodes::TickScheduler;
using kestrel_nodes::Trigger;

namespace {

double timeOf(int64_t k) { return 0.001 * static_cast<double>(k); }

// An ESC-like node: a trigger and a join; records (tick, trigger value,
// join value or -1) for every computed tick.
struct JoinNode {
  explicit JoinNode(bool lockstep) : ticks(lockstep), trigger(ticks), join(ticks) {
    ticks.onResend([this] { ++resends; });
  }
  int run() {
    return ticks.run([this](int64_t k, double t) {
      const TickMessage<int>* a = trigger.forTick(k);
      const TickMessage<int>* b = join.forTick(k);
      computed.push_back({k, a ? a->value : -1, b ? b->value : -1});
      times.push_back(t);
    });
  }
  struct Row {
    int64_t tick;
    int trigger, join;
    bool operator==(const Row& o) const { return tick == o.tick && trigger == o.trigger && join == o.join; }
  };
  TickScheduler ticks;
  Trigger<int> trigger;
  Join<int> join;
  std::vector<Row> computed;
  std::vector<double> times;
  int resends{0};
};

std::ostream& operator<<(std::ostream& o, const JoinNode::Row& r) {
  return o << "(" << r.tick << ", " << r.trigger << ", " << r.join << ")";
}

int64_t counterOf(const TickScheduler& s, const std::string& name) {
  kestrel_nodes::TimingReport r;
  s.report(r);
  for (const auto& c : r.counters)
    if (c.first == name) return c.second;
  return 0;
}

}  // namespace

TEST(TickSchedulerLockstep, ComputesATickOnceAllItsInputsAreThereInTickOrder) {
  JoinNode n(true);
  n.trigger.put(0, timeOf(0), 100);
  EXPECT_EQ(n.run(), 0) << "the join of tick 0 is missing";
  n.join.put(1, timeOf(1), 201);  // LCM links are separate sockets: tick 1 of one may come first
  n.trigger.put(1, timeOf(1), 101);
  EXPECT_EQ(n.run(), 0) << "tick 0 still waits, and tick 1 may not pass it";
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 2);
  const std::vector<JoinNode::Row> want{{0, 100, 200}, {1, 101, 201}};
  EXPECT_EQ(n.computed, want);
  EXPECT_EQ(n.times, (std::vector<double>{timeOf(0), timeOf(1)})) << "t is the trigger's";
  EXPECT_EQ(n.ticks.next(), 2);
  EXPECT_EQ(n.resends, 0);
}

TEST(TickSchedulerLockstep, TheFirstTriggerMessageFixesTheFirstTick) {
  JoinNode n(true);  // started while the chain is at tick 41
  n.join.put(40, timeOf(40), 240);
  n.join.put(41, timeOf(41), 241);
  n.trigger.put(41, timeOf(41), 141);
  EXPECT_EQ(n.run(), 1);
  ASSERT_EQ(n.computed.size(), 1u);
  EXPECT_EQ(n.computed[0], (JoinNode::Row{41, 141, 241}));
  EXPECT_EQ(n.ticks.next(), 42);
}

TEST(TickSchedulerLockstep, AMessageForAComputedTickAsksOnceForTheLastOutputAgain) {
  JoinNode n(true);
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  n.run();
  // The simulator repeats tick 0 (our output for it was lost): both inputs again.
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 0);
  EXPECT_EQ(n.resends, 1) << "one resend per run, however many repeats came";
  EXPECT_EQ(n.run(), 0);
  EXPECT_EQ(n.resends, 1) << "the request is answered once";
  ASSERT_EQ(n.computed.size(), 1u) << "a repeated tick is not computed twice";
}

TEST(TickSchedulerLockstep, AStreamHandsEveryMessageUpToTheLagOnceInOrderBeforeTheTick) {
  TickScheduler ticks(true);
  Trigger<int> mocap(ticks);
  std::vector<std::string> events;
  Stream<int> commands(ticks, 1, [&](const TickMessage<int>& c) { events.push_back("command " + std::to_string(c.tick)); });
  int resends = 0;
  ticks.onResend([&] { ++resends; });
  auto run = [&] { return ticks.run([&](int64_t k, double) { events.push_back("tick " + std::to_string(k)); }); };

  mocap.put(0, timeOf(0), 0);
  EXPECT_EQ(run(), 1) << "tick 0 needs no command";
  mocap.put(1, timeOf(1), 0);
  EXPECT_EQ(run(), 0) << "tick 1 waits for the command of tick 0";
  commands.put(0, timeOf(0), 0);
  commands.put(1, timeOf(1), 0);  // already here, but for tick 2
  EXPECT_EQ(run(), 1);
  commands.put(0, timeOf(0), 0);  // a repeat: dropped, no resend
  mocap.put(2, timeOf(2), 0);
  EXPECT_EQ(run(), 1);
  const std::vector<std::string> want{"tick 0", "command 0", "tick 1", "command 1", "tick 2"};
  EXPECT_EQ(events, want);
  EXPECT_EQ(commands.handedUntil(), 1);
  EXPECT_EQ(resends, 0);
}

TEST(TickSchedulerLockstep, WaitsForTheNodesOwnCondition) {
  TickScheduler ticks(true);
  Trigger<int> in(ticks);
  int64_t allowed = 1;
  ticks.waitFor([&](int64_t k) { return k <= allowed; });
  for (int64_t k = 0; k < 4; ++k) in.put(k, timeOf(k), 0);
  std::vector<int64_t> done;
  auto run = [&] { return ticks.run([&](int64_t k, double) { done.push_back(k); }); };
  EXPECT_EQ(run(), 2);
  allowed = 3;
  EXPECT_EQ(run(), 2);
  EXPECT_EQ(done, (std::vector<int64_t>{0, 1, 2, 3}));
}

TEST(TickSchedulerLockstep, TheClockNodeAdvancesWhenItsInputOfTheTickIsThere) {
  TickScheduler ticks(true);
  Join<int> command(ticks);
  EXPECT_FALSE(ticks.ready());
  command.put(1, timeOf(1), 11);  // not the tick the clock is at
  EXPECT_FALSE(ticks.ready());
  command.put(0, timeOf(0), 10);
  ASSERT_TRUE(ticks.ready());
  EXPECT_EQ(command.forTick(0)->value, 10);
  ticks.advance();
  EXPECT_EQ(ticks.next(), 1);
  ASSERT_TRUE(ticks.ready());
  EXPECT_EQ(command.forTick(1)->value, 11);
  ticks.advance();
  command.put(0, timeOf(0), 10);  // a stale duplicate
  EXPECT_FALSE(ticks.ready());
}

TEST(TickSchedulerRealtime, EveryTriggerMessageComputesItsTickOnceWithTheNewestJoin) {
  JoinNode n(false);
  n.ticks.realtimeWait(0);  // a missing join is not waited for
  n.join.put(0, timeOf(0), 200);
  n.trigger.put(0, timeOf(0), 100);
  n.trigger.put(1, timeOf(1), 101);
  EXPECT_EQ(n.run(), 2);
  // The join of tick 1 comes after tick 1 was computed (it went through
  // more nodes): it is still the newest, and the next ticks fly it.
  n.join.put(1, timeOf(1), 201);
  n.trigger.put(2, timeOf(2), 102);
  n.trigger.put(1, timeOf(1), 101);  // older than the last computed: dropped
  EXPECT_EQ(n.run(), 1);
  const std::vector<JoinNode::Row> want{{0, 100, 200}, {1, 101, 200}, {2, 102, 201}};
  EXPECT_EQ(n.computed, want);
  EXPECT_EQ(n.resends, 0) << "resend is a lockstep protocol";
}

TEST(TickSchedulerRealtime, BeforeTheFirstJoinMessageTheTickSeesNone) {
  JoinNode n(false);
  n.trigger.put(5, timeOf(5), 105);
  EXPECT_EQ(n.run(), 1);
  EXPECT_EQ(n.computed[0], (JoinNode::Row{5, 105, -1}));
}

TEST(TickSchedulerRealtime, AStreamHandsOverUpToTheLagInOrderAndCountsOneThatIsLate) {
  TickScheduler ticks(false);
  ticks.realtimeWait(0);  // a missing command is not waited for
  Trigger<int> mocap(ticks);
  std::vector<std::string> events;
  Stream<int> commands(ticks, 1, [&](const TickMessage<int>& c) { events.push_back("command " + std::to_string(c.tick)); });
  auto run = [&] { return ticks.run([&](int64_t k, double) { events.push_back("tick " + std::to_string(k)); }); };
  commands.put(3, timeOf(3), 0);
  commands.put(4, timeOf(4), 0);  // for tick 5 (lag 1), as in lockstep
  mocap.put(4, timeOf(4), 0);
  EXPECT_EQ(run(), 1);
  commands.put(4, timeOf(4), 0);  // a repeat
  mocap.put(5, timeOf(5), 0);
  mocap.put(6, timeOf(6), 0);  // command 5 has not come: tick 6 goes on, late
  EXPECT_EQ(run(), 2);
  EXPECT_EQ(commands.late(), 1);
  commands.put(5, timeOf(5), 0);  // arrives after its tick: handed over before the next
  mocap.put(7, timeOf(7), 0);
  EXPECT_EQ(run(), 1);
  EXPECT_EQ(events, (std::vector<std::string>{"command 3", "tick 4", "command 4", "tick 5", "tick 6", "command 5", "tick 7"}));
}

TEST(TickSchedulerRealtime, TheWatchdogTicksOnTheNewestJoinOnceTheTriggerIsSilentForItsTimeout) {
  JoinNode n(false);
  n.ticks.watchdog(n.join, 0.050);
  const int64_t t0 = kestrel_nodes::monotonicNs() - 1000000000LL;  // stamps 1 ms a tick, as the simulator's
  n.trigger.put(0, timeOf(0), 100, t0);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 1);
  for (int64_t k = 1; k <= 49; ++k) n.join.put(k, timeOf(k), 200 + static_cast<int>(k));
  EXPECT_EQ(n.run(), 0) << "49 ms is within the timeout";
  n.join.put(51, timeOf(51), 251);
  n.join.put(52, timeOf(52), 252);
  EXPECT_EQ(n.run(), 1) << "once per run, on the newest";
  ASSERT_EQ(n.computed.size(), 2u);
  EXPECT_EQ(n.computed[1], (JoinNode::Row{52, 100, 252})) << "the trigger reads as its newest";
  EXPECT_DOUBLE_EQ(n.times[1], timeOf(52)) << "t is the watchdog input's";
  EXPECT_EQ(n.run(), 0) << "nothing newer: nothing to compute";
  n.trigger.put(53, timeOf(53), 153, t0 + 53000000LL);  // setpoints are back
  n.join.put(53, timeOf(53), 253);
  EXPECT_EQ(n.run(), 1);
  EXPECT_EQ(n.computed[2], (JoinNode::Row{53, 153, 253}));
}

// The ESC at start-up in realtime: rotor feedback comes every tick, the
// attitude controller is not up yet, so the watchdog computes each tick on
// the feedback. Once setpoints start, each one arrives after the feedback
// of its tick (the simulator sends the feedback first). The first of them
// is late for its own tick, but it must end the watchdog: from the next
// tick on, every tick is computed from its setpoint, not on the feedback
// with none (which once latched the ESC on "no setpoint" for a whole flight).
TEST(TickSchedulerRealtime, ATriggerBehindTheWatchdogInputStandsTheWatchdogDown) {
  JoinNode n(false);
  n.ticks.watchdog(n.join, 0.050);
  const int64_t t0 = kestrel_nodes::monotonicNs() - 1000000000LL;
  for (int64_t k = 0; k < 5; ++k) {
    n.join.put(k, timeOf(k), 200 + static_cast<int>(k), t0 + k * 1000000LL);
    EXPECT_EQ(n.run(), 1) << "tick " << k << ": no setpoint yet, the watchdog computes on the feedback";
  }
  n.join.put(5, timeOf(5), 205, t0 + 5000000LL);
  EXPECT_EQ(n.run(), 1) << "tick 5 on the watchdog: its setpoint is not here yet";
  n.trigger.put(5, timeOf(5), 105, t0 + 5000000LL);
  EXPECT_EQ(n.run(), 0) << "tick 5 was computed already: its setpoint is not flown late";
  EXPECT_EQ(n.trigger.stale(), 0) << "but it is kept, not dropped as stale";
  for (int64_t k = 6; k < 10; ++k) {
    n.join.put(k, timeOf(k), 200 + static_cast<int>(k), t0 + k * 1000000LL);
    EXPECT_EQ(n.run(), 0) << "tick " << k << ": the setpoints are back, the tick waits for its own";
    n.trigger.put(k, timeOf(k), 100 + static_cast<int>(k), t0 + k * 1000000LL);
    EXPECT_EQ(n.run(), 1) << "tick " << k << ": computed from its setpoint";
  }
  ASSERT_EQ(n.computed.size(), 10u);
  for (int64_t k = 0; k < 6; ++k)
    EXPECT_EQ(n.computed[static_cast<size_t>(k)].trigger, -1) << "tick " << k << " flew no setpoint (watchdog)";
  for (int64_t k = 6; k < 10; ++k)
    EXPECT_EQ(n.computed[static_cast<size_t>(k)], (JoinNode::Row{k, 100 + static_cast<int>(k), 200 + static_cast<int>(k)}));
  EXPECT_EQ(counterOf(n.ticks, "watchdog_ticks"), 6) << "the watchdog computed ticks 0-5 only";
}

TEST(TickSchedulerLockstep, HasNoWatchdog) {
  JoinNode n(true);
  n.ticks.watchdog(n.join, 0.050);
  for (int64_t k = 0; k <= 100; ++k) n.join.put(k, timeOf(k), 0);
  EXPECT_EQ(n.run(), 0) << "in lockstep the chain cannot advance without the trigger";
}

// The attitude controller's uplink input: a Join with lag d reads the
// setpoint of tick k - d at tick k.
struct UplinkNode {
  UplinkNode(bool lockstep, int64_t lag) : ticks(lockstep), imu(ticks), setpoint(ticks, lag) {}
  int run() {
    return ticks.run([this](int64_t k, double) {
      const TickMessage<int>* s = setpoint.forTick(k);
      flown.push_back({k, s ? static_cast<int>(s->tick) : -1});
    });
  }
  TickScheduler ticks;
  Trigger<int> imu;
  Join<int> setpoint;
  std::vector<std::pair<int64_t, int>> flown;  // (tick, setpoint tick read)
};

TEST(TickSchedulerLockstep, ALaggedJoinReadsTheMessageLagTicksOldWithoutWaitingForTheTicksOwn) {
  UplinkNode n(true, 3);
  n.imu.put(0, timeOf(0), 0);
  EXPECT_EQ(n.run(), 0) << "no setpoint has come yet: the offboard side is not up";
  n.setpoint.put(0, timeOf(0), 0);
  EXPECT_EQ(n.run(), 1) << "tick 0 reads tick -3: before the first, none";
  for (int64_t k = 1; k <= 4; ++k) n.imu.put(k, timeOf(k), 0);
  EXPECT_EQ(n.run(), 3) << "ticks 1 and 2 read none, tick 3 reads setpoint 0; tick 4 waits for setpoint 1";
  n.setpoint.put(1, timeOf(1), 0);
  EXPECT_EQ(n.run(), 1);
  const std::vector<std::pair<int64_t, int>> want{{0, -1}, {1, -1}, {2, -1}, {3, 0}, {4, 1}};
  EXPECT_EQ(n.flown, want);
}

TEST(TickSchedulerRealtime, ALateSetpointIsReplacedByTheNewestEarlierOneAndCounted) {
  // Realtime, lag 5: the setpoint of tick j has until IMU j + 5 to arrive.
  UplinkNode n(false, 5);
  for (int64_t k = 0; k < 12; ++k) {
    if (k != 4) n.setpoint.put(k, timeOf(k), 0);  // setpoint 4 is held up ...
    n.imu.put(k + 5, timeOf(k + 5), 0);
    if (k == 5) n.setpoint.put(4, timeOf(4), 0);  // ... and arrives after IMU 9 was computed
    n.run();
  }
  std::vector<std::pair<int64_t, int>> want;
  for (int64_t k = 5; k < 17; ++k) want.push_back({k, k == 9 ? 3 : static_cast<int>(k - 5)});
  EXPECT_EQ(n.flown, want) << "tick 9 flies setpoint 3 (the newest before 4), every other tick k flies k - 5";
  EXPECT_EQ(n.setpoint.late(), 1) << "one late setpoint, counted";
  EXPECT_EQ(n.setpoint.lost(), 0) << "it did come, late";
}

TEST(TickSchedulerRealtime, ALaggedJoinNeverReadsASetpointNewerThanItsTick) {
  UplinkNode n(false, 2);
  n.setpoint.put(0, timeOf(0), 0);
  n.setpoint.put(1, timeOf(1), 0);
  n.setpoint.put(2, timeOf(2), 0);  // already here, but due at tick 4
  n.imu.put(3, timeOf(3), 0);
  n.run();
  ASSERT_EQ(n.flown.size(), 1u);
  EXPECT_EQ(n.flown[0].second, 1) << "tick 3 flies setpoint 1 even though 2 is here: the uplink delay is modelled, not raced";
}

TEST(TickSchedulerRealtime, ATickWaitsBrieflyForAnInputOfItsOwnTickThenGoesOnWithoutIt) {
  JoinNode n(false);  // the ESC: thrust setpoint (trigger) and rotor feedback of the same tick
  n.ticks.realtimeWait(50000000);  // 50 ms, so the test's own timing cannot reach it
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 1);
  n.trigger.put(1, timeOf(1), 101);  // the setpoint of tick 1 overtook its feedback
  EXPECT_EQ(n.run(), 0) << "tick 1 waits for feedback 1";
  EXPECT_GT(n.ticks.waitUntilNs(), 0) << "and says until when the node should poll";
  n.join.put(1, timeOf(1), 201);
  EXPECT_EQ(n.run(), 1);
  EXPECT_EQ(n.ticks.waitUntilNs(), 0);
  EXPECT_EQ(n.computed.back(), (JoinNode::Row{1, 101, 201})) << "it flies the feedback of its own tick, as in lockstep";
  EXPECT_EQ(n.join.late(), 0);

  n.ticks.realtimeWait(1);  // 1 ns: the wait is over at once
  n.trigger.put(2, timeOf(2), 102);
  EXPECT_EQ(n.run(), 1) << "past the wait, tick 2 goes on without feedback 2";
  EXPECT_EQ(n.computed.back(), (JoinNode::Row{2, 102, 201})) << "with the newest earlier feedback";
  EXPECT_EQ(n.join.late(), 1) << "counted late";
}

TEST(TickSchedulerRealtime, ASilentInputIsNeitherWaitedForNorCountedLate) {
  JoinNode n(false);
  n.ticks.realtimeWait(50000000);
  const int64_t t0 = kestrel_nodes::monotonicNs() - 1000000000LL;
  n.join.put(0, timeOf(0), 200, t0);
  n.trigger.put(0, timeOf(0), 100, t0);
  EXPECT_EQ(n.run(), 1);
  n.trigger.put(500, timeOf(500), 600, t0 + 500000000LL);  // the join's sender stopped 500 ticks (0.5 s) ago
  EXPECT_EQ(n.run(), 1) << "no wait for an input silent for longer than kSilentTicks";
  EXPECT_EQ(n.join.late(), 0);
}

// wakesFor: a node wakes for its trigger, and for another input only while
// a tick waits on it (every socket is read at each wake-up, so an input that
// does not wake the node is collected with the next trigger).
TEST(TickSchedulerLockstep, WakesForTheTriggerAndForAnInputOnlyWhileTheTickWaitsOnIt) {
  JoinNode n(true);
  EXPECT_TRUE(n.trigger.wakesNode());
  EXPECT_TRUE(n.join.wakesNode()) << "before the first tick every input wakes";
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 1);
  EXPECT_TRUE(n.trigger.wakesNode());
  EXPECT_FALSE(n.join.wakesNode()) << "tick 1's trigger is not here: its join need not wake the node";
  n.join.put(1, timeOf(1), 201);
  EXPECT_FALSE(n.join.wakesNode()) << "join 1 is here already";
  n.trigger.put(2, timeOf(2), 102);  // lost: tick 1's trigger never comes, 2 comes
  n.trigger.put(1, timeOf(1), 101);
  EXPECT_EQ(n.run(), 1);
  EXPECT_TRUE(n.join.wakesNode()) << "tick 2's trigger is here and its join is not: wake for it";
  n.join.put(2, timeOf(2), 202);
  EXPECT_FALSE(n.join.wakesNode());
  EXPECT_EQ(n.run(), 1);
}

TEST(TickSchedulerRealtime, WakesForAnInputOfItsOwnTickWhileTheTickWaitsAndForTheWatchdogWhenItMayFire) {
  JoinNode n(false);
  n.ticks.realtimeWait(50000000);
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 1);
  EXPECT_FALSE(n.join.wakesNode()) << "no tick waits";
  n.trigger.put(1, timeOf(1), 101);
  EXPECT_EQ(n.run(), 0);
  EXPECT_TRUE(n.join.wakesNode()) << "tick 1 waits for join 1";
  n.join.put(1, timeOf(1), 201);
  EXPECT_EQ(n.run(), 1);
  EXPECT_FALSE(n.join.wakesNode());

  JoinNode w(false);
  w.ticks.watchdog(w.join, 0.050);
  EXPECT_TRUE(w.join.wakesNode()) << "before the first trigger the watchdog input wakes";
  w.join.put(0, timeOf(0), 200);
  EXPECT_EQ(w.run(), 1) << "the watchdog computes on it";
  EXPECT_TRUE(w.join.wakesNode()) << "still no trigger: the watchdog may fire on each message";
  w.trigger.put(1, timeOf(1), 101);
  w.join.put(1, timeOf(1), 201);
  EXPECT_EQ(w.run(), 1);
  EXPECT_FALSE(w.join.wakesNode()) << "a trigger came just now: the watchdog cannot fire";
  const int64_t two_ticks_ns = 2000000;
  const int64_t since = kestrel_nodes::monotonicNs();
  while (kestrel_nodes::monotonicNs() - since <= two_ticks_ns) {
  }
  EXPECT_TRUE(w.join.wakesNode()) << "two ticks without a trigger: the watchdog input wakes again";
}

// A message with a tick far ahead latched its receiver: in lockstep it
// waited for that tick forever, in realtime every real message after it was
// dropped as older. Refused, counted, and the node flies on.
TEST(TickSchedulerLockstep, AMessageFarAheadOfTheChainIsRefusedAndCounted) {
  JoinNode n(true);
  n.trigger.setName("trigger");
  for (int64_t k = 0; k < 3; ++k) {
    n.join.put(k, timeOf(k), 200 + static_cast<int>(k));
    n.trigger.put(k, timeOf(k), 100 + static_cast<int>(k));
  }
  EXPECT_EQ(n.run(), 3);
  n.trigger.put(1000000, timeOf(1000000), 999);
  n.join.put(3, timeOf(3), 203);
  n.trigger.put(3, timeOf(3), 103);
  EXPECT_EQ(n.run(), 1) << "tick 3 is computed: the far one was not kept";
  EXPECT_EQ(n.computed.back(), (JoinNode::Row{3, 103, 203}));
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 1);
  EXPECT_EQ(counterOf(n.ticks, "lost_trigger"), 0) << "a refused message opens no gap";
  n.trigger.put(3 + TickScheduler::kFutureTicks, timeOf(103), 1);
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 1) << "within the window it is kept (a lost stretch)";
}

TEST(TickSchedulerRealtime, ATickAheadOfItsOriginStampIsRefusedAStallOrACatchUpIsNot) {
  JoinNode n(false);
  n.trigger.setName("trigger");
  n.ticks.realtimeWait(0);
  const int64_t t0 = kestrel_nodes::monotonicNs() - 1000000000LL;  // a second ago
  auto origin = [t0](double after_s) { return t0 + static_cast<int64_t>(after_s * 1e9); };
  n.trigger.put(0, timeOf(0), 100, origin(0.0));
  EXPECT_EQ(n.run(), 1);
  n.trigger.put(1000, timeOf(1000), 999, origin(0.001));  // 1000 ticks in 1 ms of wall time: forged
  EXPECT_EQ(n.run(), 0);
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 1);
  n.trigger.put(1, timeOf(1), 101, origin(0.5));  // after a 0.5 s stall: one tick later, much later on the wall
  for (int64_t k = 2; k <= 11; ++k)                // the simulator catching up 10 ms of ticks back-to-back
    n.trigger.put(k, timeOf(k), 100 + static_cast<int>(k), origin(0.5001));
  EXPECT_EQ(n.run(), 11) << "a stall and a catch-up burst are the simulator's own";
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 1);
  n.trigger.put(12, timeOf(12), 112, kestrel_nodes::monotonicNs() + 5000000000LL);  // 5 s in the future
  EXPECT_EQ(n.run(), 0);
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 2) << "no sample comes from the future";
  n.trigger.put(12, timeOf(12), 112, origin(0.502));
  EXPECT_EQ(n.run(), 1);
  n.trigger.put(5000, timeOf(5000), 1, 0);  // no origin stamp: judged by this node's own receive times
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 3);
  n.trigger.put(20, timeOf(20), 120, 0);  // 8 ticks on: within the slack
  EXPECT_EQ(n.run(), 1);
  EXPECT_EQ(counterOf(n.ticks, "refused_trigger_tick"), 3);
}

// A trigger older than the last computed tick (realtime) is dropped and
// counted as stale; in lockstep the same message is a resend request.
TEST(TickSchedulerRealtime, AMessageForATickAlreadyPastIsDroppedAndCountedStale) {
  JoinNode n(false);
  n.trigger.setName("trigger");
  n.ticks.realtimeWait(0);
  n.trigger.put(0, timeOf(0), 100);
  n.trigger.put(1, timeOf(1), 101);
  EXPECT_EQ(n.run(), 2);
  n.trigger.put(0, timeOf(0), 100);
  EXPECT_EQ(n.run(), 0);
  EXPECT_EQ(counterOf(n.ticks, "stale_trigger"), 1);
  EXPECT_EQ(n.resends, 0);
  JoinNode l(true);
  l.trigger.setName("trigger");
  l.trigger.put(0, timeOf(0), 100);
  l.join.put(0, timeOf(0), 200);
  EXPECT_EQ(l.run(), 1);
  l.trigger.put(0, timeOf(0), 100);
  l.run();
  EXPECT_EQ(l.resends, 1) << "lockstep: a repeat asks for the last output again";
  EXPECT_EQ(counterOf(l.ticks, "stale_trigger"), 0) << "and is not stale";
}

// Failure injection (docs/safety.md, "Link loss"): a dropped message is not
// waited for in lockstep; its tick reads the newest before it, and the
// counters say injected, not lost.
TEST(TickSchedulerLockstep, ADroppedTriggerOrJoinMessageIsNotWaitedForAndReadsTheNewestBefore) {
  JoinNode n(true);
  n.trigger.setName("trigger");
  n.join.setName("join");
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  n.trigger.drop(1, timeOf(1));  // the trigger of tick 1 dropped
  n.join.put(1, timeOf(1), 201);
  n.trigger.put(2, timeOf(2), 102);
  n.join.drop(2, timeOf(2));  // the join of tick 2 dropped
  n.trigger.put(3, timeOf(3), 103);
  n.join.put(3, timeOf(3), 203);
  EXPECT_EQ(n.run(), 4) << "no tick waits for a dropped message";
  const std::vector<JoinNode::Row> want{{0, 100, 200}, {1, 100, 201}, {2, 102, 201}, {3, 103, 203}};
  EXPECT_EQ(n.computed, want);
  EXPECT_DOUBLE_EQ(n.times[1], timeOf(1)) << "a dropped trigger's tick keeps its own time";
  EXPECT_EQ(counterOf(n.ticks, "injected_loss_trigger"), 1);
  EXPECT_EQ(counterOf(n.ticks, "injected_loss_join"), 1);
  EXPECT_EQ(counterOf(n.ticks, "lost_trigger") + counterOf(n.ticks, "lost_join"), 0)
      << "what was dropped on purpose is not lost";
  EXPECT_EQ(n.resends, 0);
}

TEST(TickSchedulerLockstep, ALossLongerThanTheRingStillReadsTheLastMessageBeforeIt) {
  JoinNode n(true);
  n.trigger.put(0, timeOf(0), 100);
  n.join.put(0, timeOf(0), 200);
  const int64_t loss = 3 * TickScheduler::kCapacity;
  int computed = n.run();
  for (int64_t k = 1; k <= loss; ++k) {
    n.trigger.put(k, timeOf(k), 100);
    n.join.drop(k, timeOf(k));
    computed += n.run();
  }
  EXPECT_EQ(computed, loss + 1);
  EXPECT_EQ(n.computed.back(), (JoinNode::Row{loss, 100, 200})) << "the ESC's view: the setpoint before the loss";
}

TEST(TickSchedulerLockstep, ADroppedLaggedJoinOrStreamMessageIsNotWaitedFor) {
  TickScheduler ticks(true);
  Trigger<int> trigger(ticks);
  Join<int> uplink(ticks, 5);
  std::vector<int> handed;
  Stream<int> history(ticks, 1, [&handed](const TickMessage<int>& m) { handed.push_back(m.value); });
  std::vector<int> read;
  for (int64_t k = 0; k < 10; ++k) {
    trigger.put(k, timeOf(k), static_cast<int>(k));
    if (k >= 3 && k <= 5) {
      uplink.drop(k, timeOf(k));
      history.drop(k, timeOf(k));
    } else {
      uplink.put(k, timeOf(k), 100 + static_cast<int>(k));
      history.put(k, timeOf(k), 200 + static_cast<int>(k));
    }
  }
  ticks.run([&](int64_t k, double) {
    const TickMessage<int>* m = uplink.forTick(k);
    read.push_back(m ? m->value : -1);
  });
  EXPECT_EQ(read, (std::vector<int>{-1, -1, -1, -1, -1, 100, 101, 102, 102, 102}))
      << "ticks 8..10 read tick 2's setpoint: 3..5 were dropped";
  EXPECT_EQ(handed, (std::vector<int>{200, 201, 202, 206, 207, 208, 209}))
      << "the stream skips what was dropped (209: handed over as tick 10 starts, before it waits for its trigger)";
}

// Realtime: a dropped trigger is never computed, so the watchdog acts as for
// a silent sender (the ESC's setpoint loss in scripts/faults).
TEST(TickSchedulerRealtime, ADroppedTriggerIsNotComputedAndTheWatchdogActs) {
  JoinNode n(false);
  n.ticks.watchdog(n.join, 0.050);
  const int64_t t0 = kestrel_nodes::monotonicNs() - 1000000000LL;
  n.trigger.put(0, timeOf(0), 100, t0);
  n.join.put(0, timeOf(0), 200);
  EXPECT_EQ(n.run(), 1);
  for (int64_t k = 1; k <= 60; ++k) {
    n.trigger.drop(k, timeOf(k), t0 + k * 1000000LL);
    n.join.put(k, timeOf(k), 200 + static_cast<int>(k));
  }
  EXPECT_EQ(n.run(), 1) << "the watchdog's tick, none for the dropped triggers";
  ASSERT_EQ(n.computed.size(), 2u);
  EXPECT_EQ(n.computed[1], (JoinNode::Row{60, 100, 260}));
  EXPECT_EQ(counterOf(n.ticks, "watchdog_ticks"), 1);
  EXPECT_EQ(counterOf(n.ticks, "injected_loss_input"), 60);
}

// The simulator (a clock node, no trigger) after a motor-command loss longer
// than kFutureTicks: the first command after it is the sender's next, not a
// message from the future (the dropped ticks count as the sender's).
TEST(TickSchedulerLockstep, TheClockNodeTakesTheFirstMessageAfterALongLoss) {
  TickScheduler ticks(true);
  Join<int> command(ticks);
  command.setName("command");
  const int64_t loss = 3 * TickScheduler::kFutureTicks;
  for (int64_t k = 0; k <= loss + 1; ++k) {
    if (k == 0 || k == loss + 1) command.put(k, timeOf(k), static_cast<int>(k));
    else command.drop(k, timeOf(k));
    ASSERT_TRUE(ticks.ready()) << "tick " << k;
    ticks.prepare();
    ticks.advance();
  }
  EXPECT_EQ(counterOf(ticks, "refused_command_tick"), 0);
  EXPECT_EQ(counterOf(ticks, "injected_loss_command"), loss);
}
