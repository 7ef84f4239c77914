#!/usr/bin/env python3
"""Tests of scripts/sweep (kestrel_sweep, docs/python.md "Sweeps"): the spec's
checks name the field; the design expands as specified; the shipped study's axes
(latency 0-100 ms x mass -20..+20 % x 5 seeds, 605 flights, cut to 10 s each) run
on the local Dask cluster on both cores, write the table and the heat map, and,
killed halfway and restarted, fly only the rest; refused and diverged flights are
rows with their reason; and 20 flights run on a Dask scheduler and a worker
started as separate processes on loopback."""
import csv
import json
import os
import signal
import socket
import subprocess
import tempfile
import time
import unittest

import yaml

from kestrel_sweep import SpecError, expand, load_spec

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
CONFIG = os.path.join(ROOT, 'config')
SWEEP = os.path.join(ROOT, 'scripts', 'sweep')
STUDY = os.path.join(CONFIG, 'sweeps', 'latency_mass.yaml')


def write_spec(tmp, **changes):
    with open(STUDY) as f:
        doc = yaml.safe_load(f)
    doc['sweep']['scenario'] = os.path.join(CONFIG, doc['sweep']['scenario'])
    for k, v in changes.items():
        if v is None:
            doc['sweep'].pop(k, None)
        else:
            doc['sweep'][k] = v
    path = os.path.join(tmp, 'spec.yaml')
    with open(path, 'w') as f:
        yaml.safe_dump(doc, f)
    return path


def short(tmp, seconds=4.0, **changes):
    with open(STUDY) as f:
        overrides = yaml.safe_load(f)['sweep']['overrides']
    overrides['scenario.duration_s'] = seconds
    return write_spec(tmp, overrides=overrides, **changes)


def lines(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        out = []
        for line in f:
            try:
                out.append(json.loads(line))
            except ValueError:
                pass
        return out


def table(out):
    with open(os.path.join(out, 'table.csv')) as f:
        return list(csv.DictReader(f))


class SpecAndDesign(unittest.TestCase):
    def test_the_study_has_605_flights_with_stable_ids(self):
        spec = load_spec(STUDY, CONFIG)
        flights = expand(spec)
        self.assertEqual(len(flights), 11 * 11 * 5)
        self.assertEqual(len({f.id for f in flights}), len(flights))
        self.assertEqual([f.id for f in flights], [f.id for f in expand(load_spec(STUDY, CONFIG))])
        delays = sorted({f.inputs['scenario.latency.mocap_delay_s'] for f in flights})
        self.assertEqual((delays[0], delays[-1]), (0.0, 0.1))
        masses = sorted({f.inputs['scenario.truth.mass'] for f in flights})
        self.assertEqual((masses[0], masses[-1]), (0.8, 1.2))

    def test_random_design_is_seeded(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = write_spec(tmp, design='random', samples=50, seed=4, heatmap=None,
                           axes={'scenario.latency.mocap_delay_s': [0.0, 0.1], 'scenario.truth.mass': [0.8, 1.2]})
            a, b = expand(load_spec(p, CONFIG)), expand(load_spec(p, CONFIG))
            self.assertEqual([f.inputs for f in a], [f.inputs for f in b])
            self.assertEqual(len(a), 50)
            self.assertTrue(all(0.0 <= f.inputs['scenario.latency.mocap_delay_s'] <= 0.1 for f in a))

    def test_bad_specs_name_the_field(self):
        cases = [({'design': 'sobol'}, 'sweep.design: must be grid or random'),
                 ({'colour': 1}, 'sweep.colour: unknown key'),
                 ({'axes': {'scenario.duration_s.x': [1]}}, 'sweep.axes.scenario.duration_s.x: does not lead into a map'),
                 ({'axes': {'latency': [1]}}, "sweep.axes.latency: must be a dotted path"),
                 ({'axes': {'scenario.truth.mass': []}}, 'grid: must be a non-empty list'),
                 ({'design': 'random', 'samples': 0, 'heatmap': None, 'axes': {'scenario.truth.mass': [0.8, 1.2]}},
                  'sweep.samples: random: must be an integer'),
                 ({'design': 'random', 'samples': 5, 'heatmap': None, 'axes': {'scenario.truth.mass': [1.2, 0.8]}},
                  'sweep.axes.scenario.truth.mass: low must be <= high'),
                 ({'heatmap': {'x': 'scenario.truth.mass', 'y': 'scenario.nope', 'value': 'trajectory.rmse_m'}},
                  'sweep.heatmap.y: must be one of the axes'),
                 ({'scenario': 'scenarios/none.yaml'}, 'sweep.scenario: cannot read')]
        with tempfile.TemporaryDirectory() as tmp:
            for change, says in cases:
                with self.assertRaises(SpecError) as e:
                    load_spec(write_spec(tmp, **change), CONFIG)
                self.assertIn(says, str(e.exception), 'spec change %r' % (change,))
            r = subprocess.run([SWEEP, write_spec(tmp, design='sobol'), '--out', os.path.join(tmp, 'o')],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 2)
            self.assertIn('sweep.design: must be grid or random', r.stderr)
            self.assertNotIn('Traceback', r.stderr)


class LocalCluster(unittest.TestCase):
    def test_605_flights_killed_halfway_then_only_the_rest(self):
        with tempfile.TemporaryDirectory() as tmp:
            # 10 s flights: long enough for the kill to land while flights are still to fly.
            spec, out = short(tmp, seconds=10.0), os.path.join(tmp, 'out')
            results = os.path.join(out, 'results.jsonl')
            log = open(os.path.join(tmp, 'first.log'), 'w')
            first = subprocess.Popen([SWEEP, spec, '--out', out, '--workers', '2'], stdout=log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
            deadline = time.time() + 600
            while len(lines(results)) < 150 and first.poll() is None and time.time() < deadline:
                time.sleep(0.05)
            self.assertIsNone(first.poll(), 'the sweep ended before it was killed (%s)' % os.path.join(tmp, 'first.log'))
            seen = len(lines(results))
            os.killpg(first.pid, signal.SIGKILL)
            first.wait()
            time.sleep(0.5)
            done_before = {r['id'] for r in lines(results)}
            self.assertGreaterEqual(len(done_before), 150)
            self.assertLess(len(done_before), 605, 'killed halfway (%d rows when killed)' % seen)
            second = subprocess.run([SWEEP, spec, '--out', out, '--workers', '2'], capture_output=True, text=True,
                                    timeout=900)
            self.assertEqual(second.returncode, 0, second.stderr)
            self.assertIn('sweep: 605 flights, %d already done, %d to fly' % (len(done_before), 605 - len(done_before)),
                          second.stdout)
            rows = lines(results)
            ids = [r['id'] for r in rows]
            self.assertEqual(len(set(ids)), 605, 'every flight has its row')
            self.assertEqual(len(ids), 605, 'no flight flown twice (%d rows for 605 flights)' % len(ids))
            t = table(out)
            self.assertEqual(len(t), 605)
            statuses = {r['status'] for r in t}
            self.assertEqual(statuses, {'ok'}, 'every flight of the study flies: %s' % statuses)
            self.assertTrue(all(float(r['trajectory.rmse_m']) > 0.0 for r in t))
            self.assertEqual(len({r['worker_pid'] for r in rows if r['id'] not in done_before}), 2,
                             'the restarted sweep used both workers (two processes)')
            with open(os.path.join(out, 'summary.json')) as f:
                summary = json.load(f)
            self.assertEqual(summary['workers'], 2)
            self.assertEqual(summary['flown_this_run'], 605 - len(done_before))
            hm = os.path.join(out, 'heatmap.png')
            self.assertTrue(os.path.getsize(hm) > 5000, 'the heat map')

    def test_refused_and_diverged_flights_are_rows(self):
        with tempfile.TemporaryDirectory() as tmp:
            spec = short(tmp, seconds=3.0, heatmap=None, diverged_above_m=0.004,
                         axes={'scenario.truth.mass': [0.1, 0.9, 1.2]})
            out = os.path.join(tmp, 'out')
            r = subprocess.run([SWEEP, spec, '--out', out, '--workers', '1'], capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            rows = {float(x['scenario.truth.mass']): x for x in table(out)}
            self.assertEqual(rows[0.1]['status'], 'refused')
            self.assertIn('truth.mass', rows[0.1]['reason'])
            self.assertIn('[0.2, 5]', rows[0.1]['reason'])
            flown = [rows[0.9], rows[1.2]]
            self.assertTrue(all(x['status'] in ('ok', 'diverged') for x in flown))
            self.assertIn('diverged', [x['status'] for x in flown], 'a 4 mm limit: %s' % [x['position_max_error_m'] for x in flown])
            for x in flown:
                if x['status'] == 'diverged':
                    self.assertIn('limit 0.004 m', x['reason'])


class SeparateScheduler(unittest.TestCase):
    def test_20_flights_on_a_scheduler_and_worker_of_their_own(self):
        with socket.socket() as s:
            s.bind(('127.0.0.1', 0))
            port = s.getsockname()[1]
        address = 'tcp://127.0.0.1:%d' % port
        procs = []
        try:
            procs.append(subprocess.Popen(['/usr/bin/python3', '-m', 'distributed.cli.dask_scheduler', '--host',
                                           '127.0.0.1', '--port', str(port), '--no-dashboard'],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))
            procs.append(subprocess.Popen(['/usr/bin/python3', '-m', 'distributed.cli.dask_worker', address,
                                           '--nthreads', '1', '--nworkers', '1', '--no-dashboard', '--host', '127.0.0.1'],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))
            with tempfile.TemporaryDirectory() as tmp:
                spec = short(tmp, seconds=3.0, axes={'scenario.latency.mocap_delay_s': [0.0, 0.025, 0.05, 0.075, 0.1],
                                                     'scenario.truth.mass': [0.8, 0.9, 1.1, 1.2]})
                out = os.path.join(tmp, 'out')
                r = subprocess.run([SWEEP, spec, '--out', out, '--scheduler', address], capture_output=True, text=True,
                                   timeout=300)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                t = table(out)
                self.assertEqual(len(t), 20)
                self.assertEqual({x['status'] for x in t}, {'ok'})
                with open(os.path.join(out, 'summary.json')) as f:
                    summary = json.load(f)
                self.assertEqual(summary['scheduler'], address)
                self.assertEqual(summary['workers'], 1)
                self.assertEqual(len({x['worker_pid'] for x in t}), 1, 'the one external worker flew them')
                self.assertNotEqual(int(t[0]['worker_pid']), os.getpid())
        finally:
            for p in procs:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
            for p in procs:
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_sweep', '__main__')
