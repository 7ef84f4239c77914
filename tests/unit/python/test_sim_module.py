#!/usr/bin/env python3
"""Unit tests of kestrel_sim, the pybind11 module over the core library and the
batch runner (docs/python.md): the whole chain and the plant alone agree bit for
bit with kestrel_batch on the same input, stepping equals running, the log is a
view, setpoints can be injected, and bad input raises ValueError naming the field."""
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np
import yaml

import kestrel_sim as ks

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
CONFIG = os.path.join(ROOT, 'config')
BATCH = os.path.join(ROOT, 'devel', 'lib', 'kestrel_runner', 'kestrel_batch')
FULL_STACK = os.path.join(CONFIG, 'scenarios', 'full_stack.yaml')
ARDRONE = os.path.join(CONFIG, 'vehicles', 'ardrone.yaml')
# Metrics that are timings of the run, not its results.
WALL_CLOCK_KEYS = ('wall_time_s', 'realtime_factor')


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(',')
    return header, np.loadtxt(path, delimiter=',', skiprows=1, ndmin=2)


def batch(*args):
    r = subprocess.run([BATCH] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError('kestrel_batch %s failed (%d): %s' % (' '.join(args), r.returncode, r.stderr))


def full_stack(duration):
    """The full-stack scenario with its duration overridden, as a dict."""
    with open(FULL_STACK) as f:
        d = yaml.safe_load(f)
    d['scenario']['duration_s'] = duration
    return d


class AgreesWithKestrelBatch(unittest.TestCase):
    def assertLogsEqual(self, columns, rows, path):
        header, expected = read_csv(path)
        self.assertEqual(columns, header)
        self.assertEqual(rows.shape, expected.shape, 'ticks x columns: module vs kestrel_batch')
        for j, name in enumerate(header):
            same = np.array_equal(rows[:, j], expected[:, j], equal_nan=True)
            if not same:
                k = int(np.argmax(~((rows[:, j] == expected[:, j]) | (np.isnan(rows[:, j]) & np.isnan(expected[:, j])))))
                self.fail('column %s first differs at row %d: module %r, kestrel_batch %r' % (name, k, rows[k, j], expected[k, j]))

    def test_whole_chain_equals_kestrel_batch_bit_for_bit(self):
        # Every model on (turbulence, noise, electromechanical motors, all four
        # aerodynamic effects), 10 s.
        with tempfile.TemporaryDirectory() as tmp:
            log, metrics = os.path.join(tmp, 'batch.csv'), os.path.join(tmp, 'batch.json')
            batch('--scenario', FULL_STACK, '--duration', '10', '--log', log, '--metrics', metrics)
            chain = ks.Chain(ks.Scenario.from_dict(full_stack(10.0), FULL_STACK), log=True)
            ticks = chain.run()
            self.assertEqual(ticks, 10000)
            self.assertTrue(chain.done)
            self.assertLogsEqual(chain.columns, chain.log(), log)
            import json
            with open(metrics) as f:
                expected = json.load(f)
            got = chain.metrics()
            for key in WALL_CLOCK_KEYS:
                expected.pop(key)
                got.pop(key)
            self.assertEqual(got, expected)

    def test_a_mission_ends_where_kestrel_batch_ends_it(self):
        demo = os.path.join(CONFIG, 'scenarios', 'demo.yaml')
        with tempfile.TemporaryDirectory() as tmp:
            log = os.path.join(tmp, 'demo.csv')
            batch('--scenario', demo, '--log', log)
            chain = ks.Chain(ks.Scenario.load(demo), log=True)
            chain.run()
            self.assertEqual(chain.metrics()['mission'], 'completed')
            self.assertLogsEqual(chain.columns, chain.log(), log)

    def replay(self, ideal):
        with tempfile.TemporaryDirectory() as tmp:
            speeds_csv, log = os.path.join(tmp, 'speeds.csv'), os.path.join(tmp, 'replay.csv')
            times = [k * 0.01 for k in range(201)]
            speeds = [[379.0 + 20.0 * math.sin(0.7 * t + r) for r in range(4)] for t in times]
            with open(speeds_csv, 'w') as f:
                f.write('t,w1,w2,w3,w4\n')
                for t, w in zip(times, speeds):
                    f.write('%.2f,%s\n' % (t, ','.join('%.4f' % x for x in w)))
            args = ['--replay', speeds_csv, '--vehicle', ARDRONE, '--duration', '2', '--log', log]
            batch(*(args + (['--ideal-motors'] if ideal else [])))
            # The same zero-order hold of the file's rows as kestrel_batch, read back as it reads them.
            _, table = read_csv(speeds_csv)
            plant = ks.Plant(ARDRONE, ideal_motors=ideal, log=True)
            row = 0
            while plant.tick < 2000:
                while row + 1 < len(table) and table[row + 1, 0] <= plant.t + 1e-12:
                    row += 1
                plant.step(plant.command_for_speed(table[row, 1:]))
            self.assertLogsEqual(plant.columns, plant.log(), log)

    def test_plant_replay_equals_kestrel_batch_replay_ideal_motors(self):
        self.replay(ideal=True)

    def test_plant_replay_equals_kestrel_batch_replay_with_the_motors(self):
        self.replay(ideal=False)


class Stepping(unittest.TestCase):
    def test_a_thousand_steps_equal_one_second_run(self):
        s = ks.Scenario.from_dict(full_stack(5.0), FULL_STACK)
        one_call, ticks, ran = ks.Chain(s), ks.Chain(s), ks.Chain(s)
        one_call.step(1000)
        for _ in range(1000):
            ticks.step()
        self.assertEqual(ran.run(seconds=1.0), 1000)
        a, b, c = one_call.state(), ticks.state(), ran.state()
        self.assertEqual(a['tick'], 1000)
        for key in a:
            self.assertTrue(np.array_equal(a[key], b[key]) and np.array_equal(a[key], c[key]),
                            '%s: step(1000) %r, 1000 x step() %r, run(1 s) %r' % (key, a[key], b[key], c[key]))

    def test_the_log_is_a_read_only_view_that_stays_valid(self):
        chain = ks.Chain(ks.Scenario.from_dict(full_stack(5.0), FULL_STACK), log=True)
        chain.step(10)
        first = chain.log()
        self.assertEqual(first.shape, (10, len(chain.columns)))
        self.assertFalse(first.flags.writeable)
        self.assertFalse(first.flags.owndata, 'a view of the module buffer, not a copy')
        before = first.copy()
        chain.step(5000)  # past the first buffer's 1024 rows: the buffer moves
        self.assertTrue(np.array_equal(first, before, equal_nan=True), 'an earlier view keeps its rows')
        later = chain.log()
        self.assertEqual(later.shape[0], 5010)
        self.assertTrue(np.array_equal(later[:10], before, equal_nan=True))
        self.assertEqual(list(later[:, chain.columns.index('tick')][:3]), [0.0, 1.0, 2.0])


class Injection(unittest.TestCase):
    def test_position_level_commands_go_through_the_supervisor(self):
        chain = ks.Chain(ks.Scenario.from_dict({'scenario': {'vehicle': 'vehicles/ardrone.yaml', 'duration_s': 30.0}}))
        with self.assertRaisesRegex(ValueError, 'refused: .*flying'):
            chain.goto(1.0, 0.0, 1.0)
        chain.takeoff(1.0)
        chain.run(seconds=6.0)
        self.assertEqual(chain.flight_state, 'flying')
        chain.goto(0.5, 0.0, 1.0)
        chain.run(seconds=5.0)
        self.assertLess(np.linalg.norm(chain.state()['position'] - [0.5, 0.0, 1.0]), 0.05)

    def test_attitude_level_setpoint_replaces_the_position_loop(self):
        s = ks.Scenario.from_dict({'scenario': {'vehicle': 'vehicles/ardrone.yaml', 'duration_s': 30.0}})
        weight = 0.335 * 9.81  # the AR.Drone's mass (config/vehicles/ardrone.yaml)
        climbs, rests = ks.Chain(s), ks.Chain(s)
        climbs.set_attitude_setpoint(1.3 * weight, [1.0, 0.0, 0.0, 0.0])
        rests.set_attitude_setpoint(0.5 * weight, [1.0, 0.0, 0.0, 0.0])
        climbs.run(seconds=2.0)
        rests.run(seconds=2.0)
        self.assertGreater(climbs.state()['position'][2], 0.5, '1.3 x weight for 2 s climbs')
        self.assertLess(rests.state()['position'][2], 0.01, 'half the weight stays on the ground')
        climbs.clear_attitude_setpoint()
        climbs.step(10)


class BadInput(unittest.TestCase):
    def test_bad_scenarios_name_the_field(self):
        with self.assertRaisesRegex(ValueError, r'dt.*\[1e-05, 0.02\]|dt: must'):
            ks.Scenario.from_dict({'scenario': {'dt': 1.0, 'duration_s': 1.0}})
        with self.assertRaisesRegex(ValueError, 'nonexistent.yaml'):
            ks.Scenario.load('/nonexistent.yaml')
        with self.assertRaisesRegex(ValueError, 'duration_s'):
            ks.Scenario.from_dict({'scenario': {'duration_s': -1.0}})
        with self.assertRaisesRegex(ValueError, 'cannot read YAML'):
            ks.Scenario.from_yaml('scenario: [unclosed')

    def test_bad_commands_name_the_field_and_change_nothing(self):
        plant = ks.Plant(ARDRONE)
        with self.assertRaisesRegex(ValueError, 'motor_commands: expected 4 values, got 3'):
            plant.step([100.0, 100.0, 100.0])
        with self.assertRaisesRegex(ValueError, r'motor_commands\[1\]: must be finite'):
            plant.step([100.0, float('nan'), 100.0, 100.0])
        self.assertEqual(plant.tick, 0, 'a refused step does not step')
        chain = ks.Chain(ks.Scenario.from_dict(full_stack(1.0), FULL_STACK))
        with self.assertRaisesRegex(ValueError, 'attitude: must be a unit quaternion'):
            chain.set_attitude_setpoint(3.0, [2.0, 0.0, 0.0, 0.0])
        with self.assertRaisesRegex(ValueError, r'thrust: must be a finite number in \[0'):
            chain.set_attitude_setpoint(float('inf'), [1.0, 0.0, 0.0, 0.0])
        with self.assertRaisesRegex(ValueError, 'seconds: must be'):
            chain.run(seconds=-1.0)
        with self.assertRaisesRegex(ValueError, 'log=False'):
            chain.log()
        self.assertEqual(chain.tick, 0)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_sim_module', '__main__')
