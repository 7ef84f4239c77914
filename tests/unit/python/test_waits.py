#!/usr/bin/env python3
"""Unit tests of kestrel's waits without a ROS master: the state sequence a call
waits for (what counts as done, as failed, stale statuses), the ROS-time
timeout and the wall-clock guard, with a fake ROS clock."""
import collections
import threading
import time
import unittest
from unittest import mock

import rospy
from kestrel_msgs.msg import FlightStatus
from nav_msgs.msg import Odometry

import kestrel
from kestrel import vehicle as kv


class FakeClock:
    """rospy.get_rostime stand-in: frozen, or advancing `rate` s of ROS time per s of wall time."""

    def __init__(self, rate):
        self.rate, self.w0 = rate, time.monotonic()

    def __call__(self):
        return rospy.Time.from_sec(100.0 + self.rate * (time.monotonic() - self.w0))


def fake_vehicle(guard_factor=0.1, guard_min=0.2):
    v = object.__new__(kestrel.Vehicle)  # no node, no connection: the wait machinery only
    v.name, v.ns, v.pose_source = 'ardrone', '/ardrone', 'ground_truth'
    v.wall_guard_factor, v.wall_guard_min = guard_factor, guard_min
    v._cv = threading.Condition()
    v._statuses = collections.deque(maxlen=1000)
    v._seq, v._status = 0, None
    v._odom = Odometry()
    v._odom.header.stamp = rospy.Time.from_sec(1e6)  # always fresh
    return v


def status(state, t=0.0, message=''):
    s = FlightStatus(state=state, message=message)
    s.header.stamp = rospy.Time.from_sec(t)
    return s


class StateWaits(unittest.TestCase):
    def setUp(self):
        self.v = fake_vehicle()
        self.v._on_status(status('landed'))
        self.clock = mock.patch.object(kv.rospy, 'get_rostime', FakeClock(10.0))
        self.clock.start()

    def tearDown(self):
        self.clock.stop()

    def takeoff_wait(self):
        return kv._Wait(self.v, 'takeoff', self.v._mark(), 'flying', 5.0, started_by='taking_off',
                        fail=('landing', 'landed', 'emergency'))

    def test_reaches_the_target_state(self):
        w = self.takeoff_wait()
        for s in ('landed', 'armed', 'taking_off', 'flying'):
            self.v._on_status(status(s, 1.0))
        got = w.wait()
        self.assertEqual(got.state, 'flying', 'expected the status that reached flying, got %s' % got.state)

    def test_stale_states_before_the_start_are_not_failures(self):
        self.v._on_status(status('emergency'))      # before the call: not seen by the wait
        w = self.takeoff_wait()
        self.v._on_status(status('emergency'))      # still the old state, before taking_off
        self.v._on_status(status('landed'))
        self.v._on_status(status('taking_off'))
        self.v._on_status(status('flying', 2.0))
        self.assertEqual(w.wait().state, 'flying')

    def test_a_failure_state_after_the_start_aborts(self):
        w = self.takeoff_wait()
        self.v._on_status(status('taking_off'))
        self.v._on_status(status('emergency', 1.0, 'emergency stop: motors cut'))
        with self.assertRaises(kestrel.Aborted) as c:
            w.wait()
        self.assertIn('became emergency before it was flying', str(c.exception))
        self.assertIn('emergency stop: motors cut', str(c.exception))
        self.assertEqual(c.exception.vehicle, 'ardrone')

    def test_flying_before_taking_off_is_not_done(self):
        w = kv._Wait(self.v, 'takeoff', self.v._mark(), 'flying', 0.5, started_by='taking_off')
        self.v._on_status(status('flying'))   # e.g. a stale status: no taking_off seen yet
        t0 = time.monotonic()
        with self.assertRaises(kestrel.Timeout) as c:
            w.wait()
        self.assertIn('state flying not reached within 0.5 s of ROS time', str(c.exception))
        self.assertLess(time.monotonic() - t0, 2.0, 'a 0.5 s ROS timeout at 10x: expected to end within 2 s')


class Clock(unittest.TestCase):
    def test_ros_time_timeout(self):
        v = fake_vehicle(guard_factor=2.0, guard_min=10.0)
        v._on_status(status('landed'))
        with mock.patch.object(kv.rospy, 'get_rostime', FakeClock(10.0)):
            t0 = time.monotonic()
            with self.assertRaises(kestrel.Timeout) as c:
                v._wait('goto', lambda: False, 2.0, 'the thing')
            wall = time.monotonic() - t0
        self.assertIn('the thing not reached within 2 s of ROS time (state landed)', str(c.exception))
        self.assertGreater(wall, 0.15, '2 s of ROS time at 10x: expected ~0.2 s of wall time, got %.3f' % wall)
        self.assertLess(wall, 1.5, '2 s of ROS time at 10x: expected ~0.2 s of wall time, got %.3f' % wall)

    def test_wall_clock_guard_when_ros_time_stops(self):
        v = fake_vehicle(guard_factor=0.1, guard_min=0.2)   # guard: 0.1 * 5 + 0.2 = 0.7 s
        v._on_status(status('landed'))
        with mock.patch.object(kv.rospy, 'get_rostime', FakeClock(0.0)):
            t0 = time.monotonic()
            with self.assertRaises(kestrel.Timeout) as c:
                v._wait('land', lambda: False, 5.0, 'state landed')
            wall = time.monotonic() - t0
        self.assertIn('wall-clock guard', str(c.exception))
        self.assertIn('ROS time advanced 0.00 s of the 5 s timeout', str(c.exception))
        self.assertGreater(wall, 0.65, 'guard 0.7 s: expected to give up after 0.7 s, got %.3f' % wall)
        self.assertLess(wall, 2.0, 'guard 0.7 s: expected to give up after 0.7 s, got %.3f' % wall)

    def test_returns_what_the_check_returns(self):
        v = fake_vehicle()
        calls = []

        def check():
            calls.append(1)
            return 'done' if len(calls) >= 3 else None
        with mock.patch.object(kv.rospy, 'get_rostime', FakeClock(1.0)):
            self.assertEqual(v._wait('x', check, 5.0, 'x'), 'done')
        self.assertEqual(len(calls), 3)

    def test_bad_timeouts(self):
        v = fake_vehicle()
        w = kv._Wait(v, 'land', 0, 'landed', 1.0)
        for bad in (0, -1, float('nan'), 'soon'):
            with self.assertRaises(kestrel.InvalidArgument):
                w.wait(bad)
        with self.assertRaises(kestrel.InvalidArgument):
            v.wait_until(lambda _: True, -1.0)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_waits', '__main__')
