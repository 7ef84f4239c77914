#!/usr/bin/env python3
"""rostest node (mission_example.test): runs scripts/mission_example.py against the
lockstep chain and checks, from the ground truth and the status it recorded
meanwhile, that the mission flew: exit status 0, up to 1.5 m, the three go-to
points visited (within the arrival tolerance 0.05 m + 0.01 m estimate vs truth,
as python_api_test.py), the circle's quarter points passed within the same
0.06 m, landed at the end."""
import math
import os
import subprocess
import sys
import threading
import unittest

import rospy
from kestrel_msgs.msg import FlightStatus
from nav_msgs.msg import Odometry

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPT = os.path.join(HERE, '..', '..', 'scripts', 'mission_example.py')
TOL = 0.06
CORNERS = [(1.0, 0.0, 1.5), (1.0, 1.0, 1.5), (0.0, 1.0, 1.5)]
# mission_example.py's circle: radius 0.5 from (0, 1, 1.5), centre (-0.5, 1, 1.5)
CIRCLE = [(-0.5, 1.5, 1.5), (-1.0, 1.0, 1.5), (-0.5, 0.5, 1.5)]
HEIGHT = 1.5


def segment_distance(c, a, b):
    """Distance of c from the segment a-b (3-tuples)."""
    ab = [q - p for p, q in zip(a, b)]
    n = sum(v * v for v in ab)
    u = 0.0 if n == 0.0 else max(0.0, min(1.0, sum((ci - p) * v for ci, p, v in zip(c, a, ab)) / n))
    return math.sqrt(sum((p + u * v - ci) ** 2 for p, v, ci in zip(a, ab, c)))


class MissionExample(unittest.TestCase):
    def test_mission_example_flies(self):
        rospy.init_node('mission_example_test')
        lock = threading.Lock()
        trail, states = [], []

        def on_odom(m):
            p = m.pose.pose.position
            with lock:
                trail.append((p.x, p.y, p.z))

        def on_status(m):
            with lock:
                if not states or states[-1] != m.state:
                    states.append(m.state)

        rospy.Subscriber('/ardrone/ground_truth/odometry', Odometry, on_odom)
        rospy.Subscriber('/ardrone/status', FlightStatus, on_status)
        try:
            run = subprocess.run([sys.executable, os.path.realpath(SCRIPT), '--vehicle', 'ardrone'],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
        except subprocess.TimeoutExpired as e:
            self.fail('mission_example.py: expected to end within 300 s of wall time; output:\n%s' % (e.output,))
        out = run.stdout
        self.assertEqual(run.returncode, 0, 'mission_example.py: expected exit status 0, got %d; output:\n%s'
                         % (run.returncode, out))
        self.assertIn('ardrone: landed', out)
        rospy.sleep(0.5)
        with lock:
            trail_, states_ = list(trail), list(states)
        self.assertGreater(len(trail_), 100, 'expected ground truth during the mission, got %d poses' % len(trail_))
        top = max(z for _, _, z in trail_)
        self.assertGreater(top, HEIGHT - TOL, 'expected the mission up to %.1f m, highest %.3f m' % (HEIGHT, top))
        for c in CORNERS + CIRCLE:
            # to the polyline through the samples (the truth arrives every ~0.1 s of sim time)
            d = min(segment_distance(c, a, b) for a, b in zip(trail_, trail_[1:]))
            print('corner %s: truth %.4f m from it' % (c, d), file=sys.stderr)
            self.assertLess(d, TOL, 'corner %s: expected within %.2f m, closest %.3f m' % (c, TOL, d))
        for s in ('armed', 'taking_off', 'flying', 'landing', 'landed'):
            self.assertIn(s, states_, 'expected state %s during the mission, states seen: %s' % (s, states_))
        self.assertEqual(states_[-1], 'landed', 'expected landed at the end, states seen: %s' % states_)
        self.assertLess(trail_[-1][2], 0.05, 'expected on the ground at the end, z %.3f m' % trail_[-1][2])


if __name__ == '__main__':
    import rostest
    rostest.rosrun('kestrel_py', 'mission_example', MissionExample)
