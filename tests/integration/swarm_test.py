#!/usr/bin/env python3
"""rostest node of the fleet tests (tests/integration/swarm.sh, docs/swarm.md).

A fleet of N chains launched from one fleet file (kestrel_swarm) flies in lockstep:
  1. one /clock, published by the first vehicle's simulator only;
  2. takeoff, each to its own height (1.0 m, 1.6 m alternating), then a 5 s hover:
     each within the single vehicle's hover bound (max |p - goal| < 0.02 m,
     flight_test_node.cpp);
  3. crossing go-tos: pairs swap places along x at their two heights (1 m steps, the
     paths cross 0.6 m apart vertically): each within the single vehicle's step bound
     (settles into 5 cm in under 3 s, overshoot under 20 %);
  4. a go-to closer than supervisor.min_target_separation to another vehicle's target
     is refused with the vehicle and the limit named (service and Python API), and
     the goal stays;
  5. one time: no simulator ran more than its max lead ahead of its slowest peer
     (its own figure, peer_max_lead_us);
  6. no LCM traffic mixes: every node of every vehicle reports `foreign` 0 on its
     diagnostics (no message of another channel on its sockets: vehicle a's motor
     commands never reach b's simulator), and every simulator ticked;
then all land.
Arguments: the fleet file, and a file to write the measured figures to (JSON).
"""
import json
import math
import sys
import threading
import time
import unittest

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

import kestrel
from kestrel import fleet as fl
from kestrel_msgs.srv import GoTo

HOVER_BOUND = 0.02      # m, flight_test_node.cpp A_Hover
STEP_SETTLE = 3.0       # s into the 5 cm band, flight_test_node.cpp B_GoToStepSettles
STEP_BAND = 0.05
STEP_OVERSHOOT = 0.20
MAX_LEAD = 0.2          # s, the simulators' ~max_lead_s
NODES = ('simulator', 'esc', 'attitude_controller', 'predictor', 'position_controller')
FLEET_FILE = None
FIGURES_FILE = None
FIGURES = {}


def height(i):
    return 1.0 if i % 2 == 0 else 1.6


class Recorder:
    """Ground truth of every vehicle, (t, (x, y, z)) by sim time; latest sim_time of each."""

    def __init__(self, names):
        self.lock = threading.Lock()
        self.truth = {n: [] for n in names}
        self.sim_time = {n: None for n in names}
        self.spread = 0.0
        self.diag = {}
        self.subs = [rospy.Subscriber('/%s/ground_truth/odometry' % n, Odometry, self.on_odom, n, queue_size=1000)
                     for n in names]
        self.subs += [rospy.Subscriber('/%s/sim_time' % n, Clock, self.on_time, n, queue_size=100) for n in names]
        self.subs.append(rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=100))

    def on_odom(self, m, n):
        p = m.pose.pose.position
        with self.lock:
            self.truth[n].append((m.header.stamp.to_sec(), (p.x, p.y, p.z)))

    def on_time(self, m, n):
        with self.lock:
            self.sim_time[n] = m.clock.to_sec()
            known = [t for t in self.sim_time.values() if t is not None]
            if len(known) == len(self.sim_time) and min(known) > 1.0:
                self.spread = max(self.spread, max(known) - min(known))

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                self.diag[s.name] = {kv.key: kv.value for kv in s.values}

    def since(self, n, t0):
        with self.lock:
            return [s for s in self.truth[n] if s[0] >= t0]


def sim_sleep(seconds):
    end = rospy.get_time() + seconds
    while not rospy.is_shutdown() and rospy.get_time() < end:
        time.sleep(0.01)


class Swarm(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('swarm_test')
        cls.fleet = fl.load_fleet(FLEET_FILE)
        cls.names = [v.name for v in cls.fleet]
        cls.rec = Recorder(cls.names)
        cls.swarm = kestrel.Swarm.from_yaml(FLEET_FILE, connect_timeout=240.0)
        cls.goto = {n: rospy.ServiceProxy('/%s/goto' % n, GoTo) for n in cls.names}
        cls.start = (time.time(), rospy.get_time())

    def goal(self, i):
        v = self.fleet[i]
        return (v.start[0], v.start[1], height(i))

    def partner(self, i):
        """Pairs in file order swap places: (0, 1), (2, 3), ..."""
        return i + 1 if i % 2 == 0 else i - 1

    def test_1_one_clock(self):
        state = rosgraph.Master('/swarm_test').getSystemState()
        clock = [nodes for topic, nodes in state[0] if topic == '/clock']
        self.assertEqual(clock, [['/%s/simulator' % self.names[0]]],
                         'expected /clock published by the first vehicle\'s simulator only, got %r' % clock)

    def test_2_takeoff_and_hover(self):
        self.swarm.arm()
        self.swarm.takeoff({n: height(i) for i, n in enumerate(self.names)}, duration=0.0, timeout=120.0)
        t0 = rospy.get_time()
        sim_sleep(5.0)
        for i, n in enumerate(self.names):
            samples = self.rec.since(n, t0)
            self.assertGreater(len(samples), 200, '%s: too few ground-truth samples over 5 s' % n)
            worst = max(math.dist(p, self.goal(i)) for _, p in samples)
            FIGURES.setdefault('hover_max_error_m', {})[n] = round(worst, 5)
            self.assertLess(worst, HOVER_BOUND, '%s: hover max |p - %s| = %.4f m, expected < %.2f m'
                            % (n, self.goal(i), worst, HOVER_BOUND))

    def test_3_crossing_gotos(self):
        if len(self.names) < 2:
            self.skipTest('one vehicle')
        t0 = rospy.get_time()
        targets = {}
        for i, n in enumerate(self.names):
            j = self.partner(i)
            if j >= len(self.names):
                continue
            other = self.fleet[j]
            targets[n] = (other.start[0], other.start[1], height(i))
        for n, t in targets.items():
            r = self.goto[n](position=Point(*t), yaw=0.0)
            self.assertTrue(r.accepted, '%s: crossing go-to to %s refused: %s' % (n, t, r.message))
        sim_sleep(5.0)
        for n, goal in targets.items():
            i = self.names.index(n)
            start = self.goal(i)
            samples = self.rec.since(n, t0)
            self.assertGreater(len(samples), 200, '%s: too few samples over the step' % n)
            outside = [t for t, p in samples if math.dist(p, goal) > STEP_BAND]
            settled = (outside[-1] - t0) if outside else 0.0
            FIGURES.setdefault('step_settling_s', {})[n] = round(settled, 3)
            self.assertLess(settled, STEP_SETTLE, '%s: settled into %.2f m after %.2f s, expected < %.1f s (final %.4f m)'
                            % (n, STEP_BAND, settled, STEP_SETTLE, math.dist(samples[-1][1], goal)))
            d = [g - s for g, s in zip(goal, start)]
            length = math.sqrt(sum(x * x for x in d))
            past = max(sum((p[k] - goal[k]) * d[k] for k in range(3)) / length for _, p in samples)
            FIGURES.setdefault('step_overshoot_pct', {})[n] = round(100 * past / length, 2)
            self.assertLess(past / length, STEP_OVERSHOOT, '%s: overshoot %.1f %%, expected < %.0f %%'
                            % (n, 100 * past / length, 100 * STEP_OVERSHOOT))
        self.__class__.after_step = targets

    def test_4_too_close_refused(self):
        if len(self.names) < 2:
            self.skipTest('one vehicle')
        a, b = self.names[0], self.names[1]
        b_goal = self.swarm[b].status.goal
        a_goal = self.swarm[a].status.goal
        close = Point(b_goal.x + 0.2, b_goal.y, b_goal.z)
        r = self.goto[a](position=close, yaw=0.0)
        self.assertFalse(r.accepted, 'a go-to 0.2 m from %s\'s target was accepted' % b)
        for part in ("vehicle '%s'" % b, 'min_target_separation', 'goal unchanged'):
            self.assertIn(part, r.message)
        with self.assertRaises(kestrel.Refused) as c:
            self.swarm[a].goto(close.x, close.y, close.z, timeout=30.0)
        self.assertIn('min_target_separation', c.exception.message)
        sim_sleep(0.5)
        g = self.swarm[a].status.goal
        self.assertLess(math.dist((g.x, g.y, g.z), (a_goal.x, a_goal.y, a_goal.z)), 1e-9, '%s\'s goal moved' % a)

    def diagnostics(self, nodes):
        """{status name: {key: value}} once every node in `nodes` has reported (30 s at most)."""
        want = ['/%s/%s: loop timing' % (n, node) for n in self.names for node in nodes]
        deadline = time.time() + 30.0
        while time.time() < deadline:
            with self.rec.lock:
                if all(w in self.rec.diag for w in want):
                    break
            time.sleep(0.2)
        with self.rec.lock:
            diag = dict(self.rec.diag)
        for w in want:
            self.assertIn(w, diag, 'no diagnostics from %s' % w)
        return want, diag

    def test_5_one_time(self):
        # Each simulator's own figure: its largest lead over the slowest peer at a tick
        # start, by the peers' reported times (which are never ahead of the true ones):
        # at most the max lead while every peer stays in the barrier. What this node sees
        # of the sim_time topics is printed beside it, not judged: under load its own
        # view of each simulator lags by more than the simulators do.
        want, diag = self.diagnostics(('simulator',))
        FIGURES['sim_time_spread_seen_by_test_s'] = round(self.rec.spread, 4)
        leads = {w.split(':')[0]: int(diag[w].get('peer_max_lead_us', '-1')) for w in want}
        FIGURES['peer_max_lead_us'] = leads
        if len(self.names) < 2:
            return
        if rospy.get_param('/%s/kestrel/mode' % self.names[0], 'lockstep') != 'lockstep':
            self.skipTest('realtime: the simulators only start together, then each follows the wall clock')
        for w, lead in leads.items():
            self.assertGreater(lead, 0, '%s: no lead over its peers measured (peer_max_lead_us %d)' % (w, lead))
            self.assertLessEqual(lead, MAX_LEAD * 1e6 + 1000, '%s: ran %d us of sim time ahead of its slowest peer, '
                                 'expected at most the max lead %.0f us (+ one tick)' % (w, lead, MAX_LEAD * 1e6))

    def test_6_links_do_not_mix(self):
        want, diag = self.diagnostics(NODES)
        for w in want:
            self.assertEqual(diag[w].get('foreign'), '0', '%s: foreign LCM messages on its sockets: %s'
                             % (w, diag[w].get('foreign')))
        FIGURES['foreign'] = {w.split(':')[0]: int(diag[w].get('foreign', -1)) for w in want}
        for n in self.names:
            ticks = int(diag['/%s/simulator: loop timing' % n].get('ticks', '0'))
            self.assertGreater(ticks, 10000, '%s: simulator ticks %d' % (n, ticks))

    def test_7_land(self):
        self.swarm.land(timeout=120.0)

    @classmethod
    def tearDownClass(cls):
        wall, sim = time.time() - cls.start[0], rospy.get_time() - cls.start[1]
        FIGURES['flight_sim_s'], FIGURES['flight_wall_s'] = round(sim, 2), round(wall, 2)
        FIGURES['speed_x_real_time'] = round(sim / wall, 2) if wall > 0 else None
        if FIGURES_FILE:
            with open(FIGURES_FILE, 'w') as f:
                json.dump(FIGURES, f, indent=1, sort_keys=True)


if __name__ == '__main__':
    args = rospy.myargv(sys.argv)
    FLEET_FILE = args[1]
    FIGURES_FILE = args[2] if len(args) > 2 else None
    import rostest
    rostest.rosrun('kestrel_py', 'swarm', Swarm, sys.argv)
