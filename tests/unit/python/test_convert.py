#!/usr/bin/env python3
"""Unit tests of kestrel's pure-Python parts (no ROS master): argument checks,
trajectory point conversion, the swarm file, the checks Vehicle and Swarm make
before they connect."""
import math
import os
import sys
import tempfile
import unittest

import kestrel
from kestrel import convert
from kestrel.errors import InvalidArgument, Refused, SwarmError, Timeout
from kestrel.swarm import parse_swarm_yaml


class Numbers(unittest.TestCase):
    def test_accepts_ints_and_floats(self):
        self.assertEqual(convert.number(2, 'h'), 2.0)
        self.assertIsInstance(convert.number(2, 'h'), float)
        self.assertEqual(convert.number(-1.5, 'h'), -1.5)

    def test_refuses_non_numbers_naming_the_argument(self):
        for bad in ('1.0', None, [1.0], True, complex(1, 0)):
            with self.assertRaises(InvalidArgument, msg='expected InvalidArgument for %r' % (bad,)) as c:
                convert.number(bad, 'height')
            self.assertIn('height', str(c.exception))

    def test_refuses_non_finite(self):
        for bad in (float('nan'), float('inf'), -float('inf')):
            with self.assertRaises(InvalidArgument) as c:
                convert.number(bad, 'x')
            self.assertIn('finite', str(c.exception))

    def test_invalid_argument_is_a_value_error(self):
        self.assertTrue(issubclass(InvalidArgument, ValueError))
        self.assertTrue(issubclass(InvalidArgument, kestrel.KestrelError))

    def test_positive(self):
        self.assertEqual(convert.positive(0.5, 't'), 0.5)
        for bad in (0, -1.0):
            with self.assertRaises(InvalidArgument):
                convert.positive(bad, 'timeout')


class Names(unittest.TestCase):
    def test_namespace(self):
        self.assertEqual(convert.namespace('ardrone'), '/ardrone')
        self.assertEqual(convert.namespace('/ardrone'), '/ardrone')
        self.assertEqual(convert.namespace('team/a1'), '/team/a1')

    def test_bad_names(self):
        for bad in ('', '/', '1abc', 'a b', 'a-b', 'a//b', 7, None):
            with self.assertRaises(InvalidArgument, msg='expected InvalidArgument for %r' % (bad,)):
                convert.namespace(bad)


class Targets(unittest.TestCase):
    def test_tuple_and_default_yaw(self):
        self.assertEqual(convert.target((1, 2, 3)), (1.0, 2.0, 3.0, 0.0))
        self.assertEqual(convert.target([1, 2, 3, 0.5]), (1.0, 2.0, 3.0, 0.5))

    def test_dict(self):
        self.assertEqual(convert.target({'x': 1, 'y': 2, 'z': 3}), (1.0, 2.0, 3.0, 0.0))
        self.assertEqual(convert.target({'x': 1, 'y': 2, 'z': 3, 'yaw': -1}), (1.0, 2.0, 3.0, -1.0))

    def test_bad_targets(self):
        cases = [((1, 2), '3 or 4 numbers, got 2'), ((1, 2, 3, 4, 5), 'got 5'), ('abc', 'sequence'),
                 ((1, float('nan'), 3), 'target[1]'), ({'x': 1, 'y': 2}, 'missing key(s) z'),
                 ({'x': 1, 'y': 2, 'z': 3, 'w': 1}, 'unknown key(s) w')]
        for bad, words in cases:
            with self.assertRaises(InvalidArgument, msg='expected InvalidArgument for %r' % (bad,)) as c:
                convert.target(bad)
            self.assertIn(words, str(c.exception), 'message for %r' % (bad,))


class Points(unittest.TestCase):
    def test_tuples(self):
        p = convert.points([(0, 0, 0, 1), (2.0, 1, 0, 1, 0.5)])
        self.assertEqual(p[0], {'t': 0.0, 'position': [0.0, 0.0, 1.0], 'yaw': 0.0, 'velocity': None,
                                'acceleration': None})
        self.assertEqual(p[1]['yaw'], 0.5)
        self.assertEqual(p[1]['position'], [1.0, 0.0, 1.0])

    def test_dicts_with_velocity_and_acceleration(self):
        p = convert.points([{'t': 1, 'x': 1, 'y': 2, 'z': 3, 'velocity': (0.1, 0.2, 0.3)},
                            {'t': 2, 'position': (4, 5, 6), 'yaw': 1, 'acceleration': (1, 2, 3, 4)}])
        self.assertEqual(p[0]['velocity'], [0.1, 0.2, 0.3, 0.0])
        self.assertIsNone(p[0]['acceleration'])
        self.assertEqual(p[1]['position'], [4.0, 5.0, 6.0])
        self.assertEqual(p[1]['acceleration'], [1.0, 2.0, 3.0, 4.0])

    def test_bad_points(self):
        cases = [([], 'at least one point'), ((1, 2, 3, 4), 'points[0]'),
                 ([(0, 0, 0)], 'points[0]'), ([(1, 0, 0, 1), (1, 0, 0, 1)], 'increase strictly'),
                 ([(2, 0, 0, 1), (1, 0, 0, 1)], 'got 1 after 2'), ([(-1, 0, 0, 1)], 'expected >= 0 s'),
                 ([(4000, 0, 0, 1)], 'at most 3600'), ([{'x': 0, 'y': 0, 'z': 1}], 'missing key t'),
                 ([{'t': 0, 'x': 0, 'y': 0}], 'missing key(s) z'),
                 ([{'t': 0, 'x': 0, 'y': 0, 'z': 1, 'position': (0, 0, 1)}], 'not both'),
                 ([{'t': 0, 'x': 0, 'y': 0, 'z': 1, 'vel': (0, 0, 0)}], 'unknown key(s) vel'),
                 ([{'t': 0, 'x': 0, 'y': 0, 'z': 1, 'velocity': (0, 0)}], 'velocity'),
                 ([(0, 0, float('inf'), 1)], 'finite'), ([(0, 0, 0, 1)] * 1001, 'at most 1000 points'),
                 ({'t': 0}, 'expected a list'), ('0 0 0 1', 'expected a list')]
        for bad, words in cases:
            with self.assertRaises(InvalidArgument, msg='expected InvalidArgument for %r' % (bad,)) as c:
                convert.points(bad)
            self.assertIn(words, str(c.exception), 'message for %.60r' % (bad,))

    def test_to_trajectory(self):
        msg = convert.to_trajectory([(0.5, 1, 2, 3, math.pi / 2),
                                     {'t': 2.25, 'x': 4, 'y': 5, 'z': 6, 'velocity': (0, 0, 0, 0.25)}])
        self.assertEqual(msg.header.frame_id, 'world')
        self.assertEqual(len(msg.points), 2)
        a, b = msg.points
        self.assertEqual(len(a.transforms), 1)
        self.assertEqual((a.transforms[0].translation.x, a.transforms[0].translation.y, a.transforms[0].translation.z),
                         (1.0, 2.0, 3.0))
        self.assertAlmostEqual(convert.quaternion_yaw(a.transforms[0].rotation), math.pi / 2, places=12)
        q = a.transforms[0].rotation
        self.assertAlmostEqual(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0, places=12)
        self.assertEqual(a.velocities, [], 'a point without velocity sends none (zero on the node)')
        self.assertEqual(a.accelerations, [])
        self.assertAlmostEqual(a.time_from_start.to_sec(), 0.5, places=9)
        self.assertAlmostEqual(b.time_from_start.to_sec(), 2.25, places=9)
        self.assertEqual(b.velocities[0].angular.z, 0.25)
        self.assertEqual(len(b.accelerations), 1, 'velocities and accelerations are sent together')
        self.assertEqual(b.accelerations[0].linear.x, 0.0)

    def test_yaw_round_trip(self):
        for yaw in (-3.0, -1.0, 0.0, 0.3, 2.9):
            got = convert.quaternion_yaw(convert.yaw_quaternion(yaw))
            self.assertAlmostEqual(got, yaw, places=12, msg='yaw %g: expected %g, got %g' % (yaw, yaw, got))


class SwarmFile(unittest.TestCase):
    def test_forms(self):
        self.assertEqual(parse_swarm_yaml('[a, b]'), {'a': {}, 'b': {}})
        self.assertEqual(parse_swarm_yaml('vehicles: [a, /b]'), {'a': {}, 'b': {}})
        self.assertEqual(parse_swarm_yaml('vehicles:\n  a: {pose_source: estimate}\n  b:\n'),
                         {'a': {'pose_source': 'estimate'}, 'b': {}})

    def test_bad_files_name_the_file(self):
        cases = [('', 'non-empty'), ('[a, a]', 'distinct'), ('vehicles: []', 'non-empty'),
                 ('fleet: [a]', 'unknown key(s) fleet'), ('{}', 'missing key vehicles'),
                 ('[1abc]', 'ROS name'), ('vehicles: {a: {speed: 1}}', 'unknown option(s) speed'),
                 ('vehicles: [a', 'not YAML'), ('vehicles: {a: 3}', 'mapping of options')]
        for text, words in cases:
            with self.assertRaises(InvalidArgument, msg='expected InvalidArgument for %r' % text) as c:
                parse_swarm_yaml(text, 'swarm.yaml')
            self.assertIn(words, str(c.exception), 'message for %r' % text)

    def test_from_yaml_missing_file(self):
        path = os.path.join(tempfile.mkdtemp(), 'none.yaml')
        with self.assertRaises(InvalidArgument) as c:
            kestrel.Swarm.from_yaml(path)
        self.assertIn(path, str(c.exception))


class BeforeConnecting(unittest.TestCase):
    """Vehicle and Swarm check their arguments before they start a node or connect."""

    def test_vehicle_arguments(self):
        for args, kw, words in [(('1abc',), {}, 'ROS name'), (('a',), {'pose_source': 'gps'}, 'pose_source'),
                                (('a',), {'connect_timeout': 0}, 'connect_timeout'),
                                (('a',), {'wall_guard_factor': float('nan')}, 'wall_guard_factor')]:
            with self.assertRaises(InvalidArgument, msg='Vehicle(*%r, **%r)' % (args, kw)) as c:
                kestrel.Vehicle(*args, **kw)
            self.assertIn(words, str(c.exception))

    def test_swarm_arguments(self):
        for names, words in [([], 'at least one'), (['a', '/a'], 'given twice'), ('ab', 'list of vehicle names'),
                             (['ok', 'b c'], 'ROS name')]:
            with self.assertRaises(InvalidArgument, msg='Swarm(%r)' % (names,)) as c:
                kestrel.Swarm(names)
            self.assertIn(words, str(c.exception))


class Errors(unittest.TestCase):
    def test_messages(self):
        r = Refused('ardrone', 'goto', 'goto refused: outside the geofence')
        self.assertEqual(r.message, 'goto refused: outside the geofence')
        self.assertEqual(str(r), 'ardrone: goto refused: goto refused: outside the geofence')
        t = Timeout('b', 'connect', 'service /b/arm did not appear')
        s = SwarmError('connect', {'b': t})
        self.assertIs(s.errors['b'], t)
        self.assertIn('b: connect: service /b/arm did not appear', str(s))


class Circle(unittest.TestCase):
    def test_points_lie_on_the_circle_with_tangent_velocity(self):
        pts = convert.circle_points((1.0, 2.0, 1.5), 0.3, 0.5, 6.0)
        self.assertEqual(len(pts), 8)
        w = 2 * math.pi / 6.0
        for p in pts:
            self.assertAlmostEqual(math.hypot(p['x'] - 0.5, p['y'] - 2.0), 0.5, places=12)
            self.assertEqual(p['z'], 1.5)
            self.assertEqual(p['yaw'], 0.3)
        for p in pts[:-1]:
            self.assertAlmostEqual(math.hypot(*p['velocity'][:2]), 0.5 * w, places=12)
            # tangent: orthogonal to the radius
            self.assertAlmostEqual((p['x'] - 0.5) * p['velocity'][0] + (p['y'] - 2.0) * p['velocity'][1], 0.0, places=12)
        last = pts[-1]
        self.assertNotIn('velocity', last, 'the last point is at rest')
        self.assertAlmostEqual(last['x'], 1.0, places=12)
        self.assertAlmostEqual(last['y'], 2.0, places=12)
        # a turn takes the period, plus one segment for the speed-up and one for the slow-down
        self.assertAlmostEqual(last['t'], 6.0 + 2 * 6.0 / 8, places=9)
        self.assertTrue(all(b['t'] > a['t'] for a, b in zip(pts, pts[1:])))
        convert.to_trajectory(pts)  # what trajectory() sends

    def test_refusals(self):
        for args, says in [((0.0, 6.0), 'radius'), ((0.5, -1.0), 'period'), ((11.0, 6.0), 'at most 10 m'),
                           ((0.5, 6.0, 0.1), 'turns'), ((0.5, float('nan')), 'period')]:
            with self.assertRaises(InvalidArgument) as c:
                convert.circle_points((0.0, 0.0, 1.0), 0.0, *args)
            self.assertIn(says, str(c.exception), args)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_convert', '__main__')
