#!/usr/bin/env python3
"""rostest node (python_api.test): the Python API `kestrel` flies the lockstep chain.

One flight in order (the methods run by name: test_01_..., test_02_..., ...):
refusals on the ground, arm/disarm, takeoff, goto (waited, and not), a refused
goto, a trajectory, a refused trajectory, a goto cut short by hold, land, a
Swarm of one, a Swarm with a vehicle that is not there, an emergency stop.

Tolerances: the fly action ends once the *predicted* position is within
supervisor.arrival_tolerance (0.05 m, config/controllers/ardrone.yaml) of the
end point; the truth then differs from the prediction by the estimation error,
below 2 mm in this calm lockstep chain (hover error 0.58 mm, docs/benchmarks.md),
so the truth is asserted within 0.05 + 0.01 m. takeoff's `flying` means settled
at the height under the same tolerance, asserted the same way.
"""
import math
import os
import sys
import tempfile
import time
import unittest

import rospy
from nav_msgs.msg import Odometry

import kestrel

ARRIVAL = 0.05          # supervisor.arrival_tolerance [m]
TRUTH_MARGIN = 0.01     # estimate vs truth, with margin [m]
YAW_ARRIVAL = 0.1       # supervisor.yaw_arrival_tolerance [rad]


def dist(pose, xyz):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip((pose.x, pose.y, pose.z), xyz)))


def closest_on_segment(c, a, b):
    """(distance, time) of the point of the segment between samples a and b (each (t, Point))
    closest to c, linearly interpolated."""
    (ta, pa), (tb, pb) = a, b
    pa, pb = (pa.x, pa.y, pa.z), (pb.x, pb.y, pb.z)
    ab = [q - p for p, q in zip(pa, pb)]
    n = sum(v * v for v in ab)
    u = 0.0 if n == 0.0 else max(0.0, min(1.0, sum((ci - p) * v for ci, p, v in zip(c, pa, ab)) / n))
    q = [p + u * v for p, v in zip(pa, ab)]
    return math.sqrt(sum((qi - ci) ** 2 for qi, ci in zip(q, c))), ta + u * (tb - ta)


def yaw_error(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


class PythonApi(unittest.TestCase):
    v = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node('python_api_test')
        cls.v = kestrel.Vehicle('ardrone', connect_timeout=120.0)

    def assertAt(self, xyz, what, tol=ARRIVAL + TRUTH_MARGIN):
        p = self.v.pose
        d = dist(p, xyz)
        print('%s: truth %.4f m from %s' % (what, d, xyz), file=sys.stderr)
        self.assertLess(d, tol, '%s: expected the truth within %.3f m of %s, got %.4f m away at (%.3f, %.3f, %.3f)'
                        % (what, tol, xyz, d, p.x, p.y, p.z))

    def assertState(self, expected, what):
        self.assertEqual(self.v.state, expected, '%s: expected state %s, got %s (status message: %s)'
                         % (what, expected, self.v.state, self.v.status.message))

    def test_01_on_the_ground(self):
        self.assertState('landed', 'at start')
        self.assertLess(self.v.pose.z, 0.05, 'at start: expected on the ground, got z %.3f m' % self.v.pose.z)
        self.assertEqual(self.v.pose_source, 'ground_truth')

    def test_02_refusals_on_the_ground(self):
        with self.assertRaises(kestrel.Refused) as c:
            self.v.takeoff(-1.0, 3.0)
        self.assertIn('takeoff refused: height must be a finite number > 0 m (got -1)', c.exception.message)
        self.assertEqual(c.exception.vehicle, 'ardrone')
        self.assertEqual(c.exception.call, 'takeoff')
        with self.assertRaises(kestrel.Refused) as c:
            self.v.goto(1.0, 0.0, 1.0)
        self.assertIn('refused: only while flying (state landed)', c.exception.message)
        with self.assertRaises(kestrel.Refused) as c:
            self.v.disarm()
        self.assertIn('disarm refused: vehicle is landed', c.exception.message)
        with self.assertRaises(kestrel.Refused) as c:
            self.v.hold()
        self.assertIn('hold refused: only while flying', c.exception.message)
        # bad input is refused here, before anything is sent, and nothing dies
        rospy.sleep(0.3)  # 3 status periods: the count of the refusals above is in
        refused_before = self.v.status.refused
        for bad in [lambda: self.v.takeoff(float('nan'), 3.0), lambda: self.v.goto(1.0, 'a', 1.0),
                    lambda: self.v.trajectory([(0.0, 1.0, 1.0)]), lambda: self.v.land(timeout=-1.0)]:
            with self.assertRaises(kestrel.InvalidArgument):
                bad()
        rospy.sleep(0.3)
        self.assertEqual(self.v.status.refused, refused_before,
                         'InvalidArgument must not reach the node: refused counter expected %d, got %d'
                         % (refused_before, self.v.status.refused))
        self.assertState('landed', 'after the refusals')

    def test_03_arm_disarm(self):
        s = self.v.arm()
        self.assertEqual(s.state, 'armed', 'arm() returns the status that reached armed, got %s' % s.state)
        self.assertTrue(self.v.status.armed, 'armed: expected status.armed true')
        with self.assertRaises(kestrel.Refused) as c:
            self.v.arm()
        self.assertIn('arm refused: vehicle is armed', c.exception.message)
        self.v.disarm()
        self.assertState('landed', 'after disarm')
        self.assertFalse(self.v.status.armed, 'disarmed: expected status.armed false')

    def test_04_takeoff(self):
        t0 = rospy.get_time()
        s = self.v.takeoff(1.0, 3.0)
        took = rospy.get_time() - t0
        self.assertEqual(s.state, 'flying')
        self.assertState('flying', 'after takeoff')
        self.assertGreaterEqual(took, 3.0, 'takeoff(1.0, 3.0): the climb lasts 3 s, expected >= 3 s of ROS time, '
                                'got %.2f s' % took)
        self.assertLess(took, 13.0, 'takeoff(1.0, 3.0): expected flying within 13 s of ROS time, got %.2f s' % took)
        p = self.v.pose
        self.assertGreaterEqual(p.stamp, s.header.stamp.to_sec(), 'takeoff: the pose expected as recent as the status')
        self.assertLess(abs(p.z - 1.0), ARRIVAL + TRUTH_MARGIN, 'at flying: expected z 1 m, got %.4f m' % p.z)
        # then it settles: 2 s later within 2 cm (the 1 m step settles into 5 cm in 1.8 s, the
        # hover error is 0.6 mm: docs/benchmarks.md)
        rospy.sleep(2.0)
        p = self.v.pose
        self.assertLess(abs(p.z - 1.0), 0.02, '2 s after takeoff: expected z within 0.02 m of 1 m, got %.4f m' % p.z)
        with self.assertRaises(kestrel.Refused) as c:
            self.v.takeoff(1.0, 3.0)
        self.assertIn('takeoff refused: vehicle is flying', c.exception.message)

    def test_05_goto_waits_and_arrives(self):
        feedback = []
        r = self.v.goto(1.0, 0.0, 1.0, yaw=0.5, on_progress=feedback.append)
        self.assertTrue(r.success, 'goto: expected success, got %r' % (r,))
        self.assertLessEqual(r.final_error, ARRIVAL, 'goto: final_error expected <= %.2f m, got %.4f'
                             % (ARRIVAL, r.final_error))
        self.assertTrue(self.v.status.at_goal, 'goto returned: expected status at_goal')
        self.assertAt((1.0, 0.0, 1.0), 'goto (1, 0, 1)')
        self.assertLess(yaw_error(self.v.pose.yaw, 0.5), YAW_ARRIVAL + 0.02,
                        'goto yaw 0.5: got %.3f rad' % self.v.pose.yaw)
        self.assertGreater(len(feedback), 5, 'goto: expected progress feedback at 10 Hz, got %d' % len(feedback))
        prog = [f.progress for f in feedback]
        self.assertEqual(prog, sorted(prog), 'goto: progress expected non-decreasing, got %s' % prog)
        # the last feedback of the plan is at most 0.1 s (10 Hz) before its end, of a plan of
        # about 2.4 s (1 m at fly_speed / fly_accel 1): progress >= 0.95; the feedback at 1.0
        # may come after the result (another topic)
        self.assertGreater(prog[-1], 0.9, 'goto: the last progress expected > 0.9, got %s' % prog[-1])
        self.assertLess(feedback[0].distance_to_go, 1.1, 'distance_to_go at start: expected ~1 m, got %.3f'
                        % feedback[0].distance_to_go)
        self.assertGreater(feedback[0].distance_to_go, 0.8)

    def test_06_goto_outside_the_fence_is_refused(self):
        refused_before = self.v.status.refused
        with self.assertRaises(kestrel.Refused) as c:
            self.v.goto(10.0, 0.0, 1.0)
        self.assertIn('fly goto refused: target (10  0  1) outside the geofence [-5 -5  0] .. [5 5 8]',
                      c.exception.message)
        self.assertIn('ardrone: goto refused: fly goto refused', str(c.exception))
        self.v.wait_until(lambda v: v.status.refused > refused_before, 2.0, 'the refusal counted')
        self.assertState('flying', 'after the refused goto')
        self.assertAt((1.0, 0.0, 1.0), 'after the refused goto (unchanged)')

    def test_07_goto_without_waiting(self):
        t0 = rospy.get_time()
        f = self.v.goto(0.0, 1.0, 1.2, wait=False)
        self.assertIsInstance(f, kestrel.Flight)
        self.assertFalse(f.done, 'goto(wait=False) expected to return before the flight ends')
        self.assertLess(rospy.get_time() - t0, 1.0, 'goto(wait=False) expected to return at once')
        r = f.wait()
        self.assertTrue(r.success, 'goto (0, 1, 1.2): expected success, got %r' % (r,))
        self.assertTrue(f.done)
        self.assertIsNotNone(f.feedback)
        self.assertAt((0.0, 1.0, 1.2), 'goto (0, 1, 1.2)')

    def test_08_trajectory_flies(self):
        pts = [(2.0, 0.5, 0.5, 1.0), {'t': 4.0, 'x': 0.0, 'y': 0.0, 'z': 1.0, 'velocity': (0.0, -0.3, 0.0)},
               (6.0, -0.5, -0.5, 1.1, 0.3)]
        trail = []  # every ground-truth odometry (50 Hz of sim time) while it flies
        sub = rospy.Subscriber('/ardrone/ground_truth/odometry', Odometry,
                               lambda m: trail.append((m.header.stamp.to_sec(), m.pose.pose.position)),
                               queue_size=10000)
        progress = []
        # Timed on the status stamps (the node's sim time at a tick), not on
        # rospy's clock: in lockstep /clock comes at 100 Hz of wall time, so
        # rospy.get_time() may lag the sim by a tenth of a second (5.99 s was
        # once read for a call that did wait the whole 6 s).
        t0 = self.v.status.header.stamp.to_sec()
        r = self.v.trajectory(pts, on_progress=lambda fb: progress.append(fb.progress))
        took = self.v.status.header.stamp.to_sec() - t0
        sub.unregister()
        self.assertTrue(r.success, 'trajectory: expected success, got %r' % (r,))
        self.assertGreaterEqual(took, 6.0, 'trajectory of 6 s: expected >= 6 s of ROS time, got %.2f' % took)
        self.assertGreater(len(progress), 10, 'trajectory: expected progress feedback, got %d' % len(progress))
        self.assertAt((-0.5, -0.5, 1.1), 'trajectory end')
        # it passes the middle point at its time (the Hermite curve goes through every point at
        # its time; ros_inputs measures knots within 2.3 mm). The truth arrives every ~0.1 s of
        # sim time in lockstep (drained on the wall clock), so the distance is taken to the
        # polyline through the samples: at <= 0.5 m/s the chords are within a few mm of the
        # path; asserted within 3 cm, about 4 s after the start
        self.assertGreater(len(trail), 20, 'expected the truth during the 6 s, got %d poses' % len(trail))
        d, t = min(closest_on_segment((0.0, 0.0, 1.0), a, b) for a, b in zip(trail, trail[1:]))
        print('trajectory: truth %.4f m from (0, 0, 1) at %.2f s after the call (%d poses)'
              % (d, t - t0, len(trail)), file=sys.stderr)
        self.assertLess(d, 0.03, 'trajectory: expected to pass within 0.03 m of (0, 0, 1), closest %.4f m' % d)
        self.assertLess(abs(t - t0 - 4.0), 0.5, 'trajectory: expected at (0, 0, 1) 4 s after the start, '
                        'got %.2f s' % (t - t0))

    def test_09_trajectory_refused(self):
        with self.assertRaises(kestrel.Refused) as c:
            self.v.trajectory([(0.0, 3.0, 3.0, 1.0), (2.0, 3.0, 3.0, 1.0)])
        self.assertIn('refused', c.exception.message)
        self.assertIn('start', c.exception.message)
        self.assertState('flying', 'after the refused trajectory')

    def test_10_hold_cuts_a_goto_short(self):
        f = self.v.goto(1.5, -0.5, 1.0, wait=False)
        self.v.wait_until(lambda v: f.feedback is not None and f.feedback.progress > 0.3, 10.0, 'progress 0.3')
        self.assertIn('hold', self.v.hold())
        with self.assertRaises(kestrel.Aborted) as c:
            f.wait()
        self.assertIn('another command took over', c.exception.message)
        self.assertState('flying', 'after hold')
        p = self.v.pose
        self.assertGreater(dist(p, (1.5, -0.5, 1.0)), 0.3, 'after hold: expected short of the goto target')

    def test_11_land(self):
        s = self.v.land()
        self.assertEqual(s.state, 'landed')
        self.assertLess(self.v.pose.z, 0.05, 'after land: expected on the ground, got z %.3f' % self.v.pose.z)
        self.assertFalse(self.v.status.armed, 'after land: expected disarmed')
        with self.assertRaises(kestrel.Refused) as c:
            self.v.land()
        self.assertIn('land refused: vehicle is landed', c.exception.message)

    def test_12_swarm_of_one(self):
        s = kestrel.Swarm(['ardrone'], connect_timeout=30.0)
        self.assertEqual(s.names, ['ardrone'])
        self.assertEqual(len(s), 1)
        self.assertEqual(s.states, {'ardrone': 'landed'})
        r = s.takeoff(1.0, 3.0)
        self.assertEqual(r['ardrone'].state, 'flying')
        r = s.goto({'ardrone': (0.5, 0.5, 1.0, 0.0)})
        self.assertTrue(r['ardrone'].success, 'swarm goto: expected success, got %r' % (r,))
        self.assertAt((0.5, 0.5, 1.0), 'swarm goto')
        self.assertLess(dist(s['ardrone'].pose, (0.5, 0.5, 1.0)), ARRIVAL + TRUTH_MARGIN)
        with self.assertRaises(kestrel.SwarmError) as c:
            s.goto({'ardrone': (0.0, 0.0, 20.0)})
        self.assertIsInstance(c.exception.errors['ardrone'], kestrel.Refused)
        self.assertIn('outside the geofence', str(c.exception))
        with self.assertRaises(kestrel.InvalidArgument) as c:
            s.goto({'ghost': (0.0, 0.0, 1.0)})
        self.assertIn("no vehicle 'ghost' in this swarm", str(c.exception))
        with self.assertRaises(KeyError):
            s['ghost']
        # the same vehicle from a swarm file, its pose from the predictor's estimate:
        # within 1 cm of the truth in a hover (the prediction error is below 2 mm here)
        path = os.path.join(tempfile.mkdtemp(), 'swarm.yaml')
        with open(path, 'w') as fh:
            fh.write('vehicles:\n  ardrone: {pose_source: estimate}\n')
        s2 = kestrel.Swarm.from_yaml(path, connect_timeout=30.0)
        self.assertEqual(s2.names, ['ardrone'])
        est, truth = s2['ardrone'].pose, s['ardrone'].pose
        self.assertEqual(s2['ardrone'].pose_source, 'estimate')
        d = dist(est, (truth.x, truth.y, truth.z))
        self.assertLess(d, 0.01, 'estimate vs truth in a hover: expected within 0.01 m, got %.4f m' % d)
        s.land()
        self.assertEqual(s.states, {'ardrone': 'landed'})
        self.assertEqual(s2.states, {'ardrone': 'landed'})

    def test_13_swarm_with_a_missing_vehicle(self):
        t0 = time.monotonic()
        with self.assertRaises(kestrel.SwarmError) as c:
            kestrel.Swarm(['ardrone', 'ghost'], connect_timeout=3.0)
        e = c.exception
        self.assertEqual(list(e.errors), ['ghost'], 'expected only ghost to fail, got %s' % e.errors)
        self.assertIsInstance(e.errors['ghost'], kestrel.Timeout)
        self.assertIn('service /ghost/', str(e))
        self.assertIn('is a vehicle "ghost" launched', str(e))
        self.assertLess(time.monotonic() - t0, 30.0, 'connect_timeout 3 s: expected to give up within 30 s')

    def test_14_emergency_stop(self):
        self.v.takeoff(1.0, 3.0)
        self.v.goto(0.0, 0.0, 0.6)
        s = self.v.emergency_stop()
        self.assertEqual(s.state, 'emergency')
        self.assertFalse(self.v.status.armed, 'after emergency_stop: expected the motors cut (armed false)')
        self.v.wait_until(lambda v: v.pose.z < 0.05, 10.0, 'the vehicle down')
        with self.assertRaises(kestrel.Refused) as c:
            self.v.goto(0.0, 0.0, 1.0)
        self.assertIn('refused: only while flying (state emergency)', c.exception.message)


if __name__ == '__main__':
    import rostest
    rostest.rosrun('kestrel_py', 'python_api', PythonApi)
