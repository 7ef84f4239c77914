#!/usr/bin/env python3
"""scripts/plot (kestrel.plot) on real logs: a batch log of the demo scenario
cut to 5 s, the simulator-shaped log of an open-loop replay of its rotor
speeds, a folder of LCM link CSVs with a timing folder beside them, and bad
inputs. Every PNG is opened: not one colour, as many axes as the plot table
says, and drawn pixels inside the pixel box of every axes the PNG's metadata
records (legend left out)."""
import csv
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
from PIL import Image, PngImagePlugin

from kestrel.plot import PLOTS, load
from png_checks import axes_count, png_problems

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
BATCH = os.path.join(ROOT, 'devel', 'lib', 'kestrel_runner', 'kestrel_batch')
PLOT = os.path.join(ROOT, 'scripts', 'plot')
SCENARIO = os.path.join(ROOT, 'config', 'scenarios', 'demo.yaml')
# Loop timing of a realtime demo flight, as the nodes wrote it (timing_dir:=DIR).
TIMING_FIXTURE = os.path.join(os.path.dirname(os.path.realpath(__file__)), 'fixtures', 'timing')

# What a 4-rotor batch log gives, and the axes each plot has then.
BATCH_PLOTS = {'position': 3, 'tracking_error': 2, 'attitude': 3, 'body_rates': 3, 'rotor_thrust': 4,
               'rotor_speeds': 1, 'motor_commands': 1, 'predictor': 1}
# A simulator-shaped log (no controller columns).
SIM_PLOTS = {'position': 3, 'attitude': 3, 'body_rates': 3, 'rotor_speeds': 1, 'motor_commands': 1}


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


def read_rows(path):
    with open(path, newline='') as f:
        return list(csv.DictReader(f))


class PlotCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix='test_plot_')
        cls.batch_log = os.path.join(cls.work, 'batch.csv')
        r = run([BATCH, '--scenario', SCENARIO, '--duration', '5', '--log', cls.batch_log])
        assert r.returncode == 0, 'kestrel_batch failed (%d): %s' % (r.returncode, r.stderr)
        cls.rows = read_rows(cls.batch_log)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def plot(self, inp, name):
        out = os.path.join(self.work, name)
        r = run([PLOT, inp, '--out', out])
        self.assertEqual(r.returncode, 0, 'scripts/plot %s: exit %d\n%s%s' % (inp, r.returncode, r.stdout, r.stderr))
        return out, r

    def assert_plots(self, out, expected, data):
        made = sorted(f[:-4] for f in os.listdir(out) if f.endswith('.png'))
        self.assertEqual(made, sorted(expected), 'PNGs in %s: expected %s, got %s' % (out, sorted(expected), made))
        table = {p.name: p for p in PLOTS}
        for name, n in expected.items():
            path = os.path.join(out, name + '.png')
            self.assertEqual(png_problems(path), [], name)
            self.assertEqual(axes_count(path), n, '%s: expected %d axes, the PNG says %d' % (name, n, axes_count(path)))
            self.assertEqual(table[name].expected_axes(data), n, '%s: the plot table expects %d axes, this test %d'
                             % (name, table[name].expected_axes(data), n))

    def assert_index(self, out, drawn, skipped):
        with open(os.path.join(out, 'index.md')) as f:
            md = f.read()
        with open(os.path.join(out, 'index.html')) as f:
            page = f.read()
        for name in drawn:
            self.assertIn('![%s](%s.png)' % (name, name), md)
            self.assertIn('<img src="%s.png"' % name, page)
            caption = [p.caption for p in PLOTS if p.name == name][0]
            self.assertIn(caption, md)
        for name in skipped:
            self.assertRegex(md, r'- \*\*%s\*\*: no .+ in this input' % name, 'index.md of %s lists %s skipped' % (out, name))
        return md


class BatchLog(PlotCase):
    def test_every_plot_a_batch_log_supports(self):
        out, r = self.plot(self.batch_log, 'batch')
        self.assert_plots(out, BATCH_PLOTS, load(self.batch_log))
        md = self.assert_index(out, BATCH_PLOTS, [p.name for p in PLOTS if p.name not in BATCH_PLOTS])
        self.assertIn('| input | %s |' % self.batch_log, md)
        self.assertIn('%d ticks' % len(self.rows), md)
        self.assertIn('wrote %d plots' % len(BATCH_PLOTS), r.stdout)

    def test_the_check_fails_on_a_blank_axes(self):
        out = os.path.join(self.work, 'blanked')
        self.assertEqual(run([PLOT, self.batch_log, '--out', out, '--only', 'position']).returncode, 0)
        path = os.path.join(out, 'position.png')
        self.assertEqual(png_problems(path), [])
        image = Image.open(path)
        boxes = json.loads(image.text['kestrel_axes'])
        x0, y0, x1, y1 = boxes[1]['box']
        pixels = np.asarray(image.convert('RGB')).copy()
        pixels[y0 + 1:y1 - 1, x0 + 1:x1 - 1] = 255           # the y axes wiped
        info = PngImagePlugin.PngInfo()
        for k, v in image.text.items():
            info.add_text(k, v)
        Image.fromarray(pixels).save(path, pnginfo=info)
        problems = png_problems(path)
        self.assertEqual(len(problems), 1, problems)
        self.assertIn('axes 1', problems[0])
        Image.fromarray(np.full_like(pixels, 255)).save(path, pnginfo=info)
        self.assertTrue(any('one colour' in p for p in png_problems(path)), png_problems(path))

    def test_only_and_the_tracking_error_figure(self):
        out = os.path.join(self.work, 'only')
        r = run([PLOT, self.batch_log, '--out', out, '--only', 'tracking_error'])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(out)), ['index.html', 'index.md', 'tracking_error.png'])
        # The legend's RMS is the log's own: sqrt(mean |p - ref|^2) over every tick.
        e = [sum((float(row['p' + a]) - float(row['ref_p' + a])) ** 2 for a in 'xyz') for row in self.rows]
        from kestrel.plot.figures import tracking_error
        _, got = tracking_error(load(self.batch_log))
        self.assertAlmostEqual(float(np.sqrt(np.mean(np.sum(got ** 2, axis=1)))), float(np.sqrt(np.mean(e))), places=12)


class SimulatorLog(PlotCase):
    """The simulator node's sim_log shape (no controller columns): what an
    open-loop replay (kestrel_batch --replay) of the batch run's rotor speeds writes."""

    def test_plots_of_a_log_without_controller_columns(self):
        speeds = os.path.join(self.work, 'speeds.csv')
        with open(speeds, 'w') as f:
            f.write('t,w1,w2,w3,w4\n')
            for row in self.rows:
                f.write('%s,%s\n' % (row['t'], ','.join(row['rotor_speed%d' % i] for i in range(4))))
        sim_log = os.path.join(self.work, 'sim.csv')
        r = run([BATCH, '--replay', speeds, '--vehicle', os.path.join(ROOT, 'config', 'vehicles', 'ardrone.yaml'),
                 '--log', sim_log])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(sim_log) as f:
            self.assertNotIn('ref_px', f.readline())
        out, _ = self.plot(sim_log, 'sim')
        self.assert_plots(out, SIM_PLOTS, load(sim_log))
        md = self.assert_index(out, SIM_PLOTS, ['tracking_error', 'rotor_thrust', 'predictor', 'loop_timing'])
        self.assertIn('reference_position', md)


def write_link_csv(path, header, rows):
    with open(path, 'w') as f:
        f.write(','.join(header) + '\n')
        for r in rows:
            f.write(','.join(r) + '\n')


class RunFolder(PlotCase):
    """A recording-like folder: link CSVs in kestrel_lcm_to_csv's layout
    (docs/recording.md) made from the batch run, with only the columns of that
    layout the batch log has values for (log_utime: the tick's sim time in us
    stands in for the recorder's clock), the timing fixture, a manifest."""

    def make_folder(self):
        run_dir = os.path.join(self.work, 'run')
        csvs = os.path.join(run_dir, 'csv')
        os.makedirs(csvs)
        rows = self.rows
        base = [lambda r: str(int(round(float(r['t']) * 1e6))), lambda r: r['tick'], lambda r: r['t']]
        links = {
            'imu': (['truth_attitude_%d' % i for i in range(4)] + ['truth_angular_velocity_%d' % i for i in range(3)],
                    lambda r: [r[c] for c in ('qw', 'qx', 'qy', 'qz', 'wx', 'wy', 'wz')]),
            'rotor_feedback': (['n'] + ['speed_%d' % i for i in range(4)],
                               lambda r: ['4'] + [r['rotor_speed%d' % i] for i in range(4)]),
            'rotor_thrust_setpoint': (['armed', 'n'] + ['thrust_%d' % i for i in range(4)],
                                      lambda r: [r['armed'], '4'] + [r['thrust_sp%d' % i] for i in range(4)]),
            'motor_command': (['n'] + ['command_%d' % i for i in range(4)],
                              lambda r: ['4'] + [r['motor_command%d' % i] for i in range(4)]),
        }
        for link, (cols, values) in links.items():
            write_link_csv(os.path.join(csvs, link + '.csv'), ['log_utime', 'tick', 't'] + cols,
                           [[b(r) for b in base] + values(r) for r in rows])
        shutil.copytree(TIMING_FIXTURE, os.path.join(run_dir, 'timing'))
        with open(os.path.join(run_dir, 'manifest.json'), 'w') as f:
            json.dump({'scenario': SCENARIO, 'git': {'revision': 'test', 'dirty': False}}, f)
        return run_dir

    def test_link_csvs_and_timing(self):
        run_dir = self.make_folder()
        out, _ = self.plot(run_dir, 'run')
        data = load(run_dir)
        timing = sorted(json.load(open(os.path.join(TIMING_FIXTURE, f)))['node'] for f in os.listdir(TIMING_FIXTURE))
        self.assertEqual(sorted(data.timing), timing)
        metrics = [m for m in ('period_jitter_us', 'compute_us', 'imu_to_motor_us', 'imu_to_motor_loop_us',
                               'setpoint_age_ticks') if any(m in data.timing[n] for n in data.timing)]
        expected = {'attitude': 3, 'body_rates': 3, 'rotor_thrust': 4, 'rotor_speeds': 1, 'motor_commands': 1,
                    'loop_timing': len(metrics), 'link_intervals': 4}
        self.assert_plots(out, expected, data)
        md = self.assert_index(out, expected, ['position', 'tracking_error', 'predictor'])
        self.assertIn('| scenario | %s |' % SCENARIO, md)
        self.assertIn('| git.dirty | False |', md)
        # The signals are the batch log's own numbers, read back from the link CSVs.
        self.assertEqual(data.signals['thrust_setpoint'].source, os.path.join(run_dir, 'csv', 'rotor_thrust_setpoint.csv'))
        armed = [r for r in self.rows if r['armed'] == '1']
        self.assertEqual(data.signals['thrust_setpoint'].values.shape, (len(armed), 4))
        self.assertEqual(data.signals['thrust_setpoint'].values[-1, 2], float(armed[-1]['thrust_sp2']))

    def test_timing_folder_alone(self):
        out, _ = self.plot(TIMING_FIXTURE, 'timing')
        made = sorted(f for f in os.listdir(out) if f.endswith('.png'))
        self.assertEqual(made, ['loop_timing.png'])
        self.assertEqual(png_problems(os.path.join(out, 'loop_timing.png')), [])


class BadInput(PlotCase):
    def refused(self, args, words):
        out = os.path.join(self.work, 'refused')
        r = run([PLOT] + args + ['--out', out])
        self.assertEqual(r.returncode, 2, 'expected exit 2 for %s, got %d: %s' % (args, r.returncode, r.stderr))
        self.assertIn(words, r.stderr)
        self.assertNotIn('Traceback', r.stderr)
        self.assertFalse(os.path.exists(out), 'a refused input must write nothing')

    def test_missing_and_unknown_inputs(self):
        self.refused([os.path.join(self.work, 'nope.csv')], 'no such file or folder')
        other = os.path.join(self.work, 'other.csv')
        with open(other, 'w') as f:
            f.write('a,b,c\n1,2,3\n')
        self.refused([other], 'not a Kestrel log: missing columns tick, t, px')
        empty = os.path.join(self.work, 'empty.csv')
        open(empty, 'w').close()
        self.refused([empty], 'the file is empty')
        folder = os.path.join(self.work, 'empty_folder')
        os.makedirs(folder)
        self.refused([folder], 'no Kestrel logs in this folder')
        bad_json = os.path.join(self.work, 'bad.json')
        with open(bad_json, 'w') as f:
            f.write('{"node": ')
        self.refused([bad_json], 'malformed JSON')

    def test_malformed_rows(self):
        with open(self.batch_log) as f:
            lines = f.read().splitlines()
        bad = os.path.join(self.work, 'bad_cell.csv')
        cells = lines[3].split(',')
        cells[5] = 'x'
        with open(bad, 'w') as f:
            f.write('\n'.join(lines[:3] + [','.join(cells)] + lines[4:10]))
        self.refused([bad], "line 4, column 6 (vx): 'x' is not a number")
        short = os.path.join(self.work, 'short_middle.csv')
        with open(short, 'w') as f:
            f.write('\n'.join(lines[:3] + [lines[3].rsplit(',', 2)[0]] + lines[4:10]))
        self.refused([short], 'line 4 has')
        # A last line cut short (a run killed while writing) is left out, with a note.
        cut = os.path.join(self.work, 'cut.csv')
        with open(cut, 'w') as f:
            f.write('\n'.join(lines[:200] + [lines[200][:20]]))
        out, r = self.plot(cut, 'cut')
        self.assertIn('line 201, the last, was cut short', r.stderr)
        self.assertEqual(load(cut).signals['position'].t.size, 199)

    def test_bad_options(self):
        r = run([PLOT, self.batch_log, '--out', os.path.join(self.work, 'x'), '--only', 'positon'])
        self.assertEqual(r.returncode, 2)
        self.assertIn('unknown plot name(s) positon', r.stderr)
        r = run([PLOT, '--help'])
        self.assertEqual(r.returncode, 0)
        for p in PLOTS:
            self.assertIn(p.name, r.stdout)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_plot', '__main__')
