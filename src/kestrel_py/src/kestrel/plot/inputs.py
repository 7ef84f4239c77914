"""A flight's logs read into named signals, whatever form they came in.

Inputs (docs/plotting.md):
  - a tick log: the CSV of `kestrel_batch --log` or of the simulator node's
    `sim_log:=FILE` (kestrel_log/tick_log.cpp writes both; the simulator's has
    no controller columns);
  - one CSV per LCM link, `<link>.csv` as `kestrel_lcm_to_csv` writes them
    (`log_utime`, then every field of the link's struct in
    kestrel_lcm.lcm, arrays flattened `name_0, name_1, ...`);
  - a run folder of `scripts/record`: any of the above, `lcm.log` (converted
    into the output folder when no link CSVs are there and the converter is
    built), `ros.bag` (the ESC telemetry and the position controller's
    status, read with rosbag), `manifest.json`;
  - loop timing: `NODE.json` files of `timing_dir:=DIR`, or one such file.
Each signal keeps its sim time, its values, and where it came from; the
first source that has a signal wins, in the order tick log, link CSVs, bag.
"""
import glob
import json
import os
import re
import shutil
import subprocess

import numpy as np


class InputError(Exception):
    """The input is missing, is not a Kestrel log, or is malformed: the message says which file and why."""


class Signal:
    """One quantity over sim time: t (N,) [s], values (N, k), labels (k column names), source (file)."""

    def __init__(self, t, values, labels, source):
        self.t = t
        self.values = values
        self.labels = labels
        self.source = source

    def width(self):
        return self.values.shape[1]


class FlightData:
    """Everything one input gave: signals by name, loop timing by node, provenance, notes."""

    def __init__(self, path):
        self.path = path
        self.signals = {}
        self.timing = {}            # node -> the node's timing JSON (docs/realtime.md)
        self.timing_sources = []
        self.provenance = []        # (what, value) rows for the index
        self.files = []             # (file, what was read from it)
        self.notes = []

    def has(self, name):
        if name == 'timing':
            return bool(self.timing)
        if name == 'intervals':   # the arrival intervals of any LCM link
            return any(n.startswith('interval_') for n in self.signals)
        return name in self.signals

    def add(self, name, signal):
        """Keeps the first source of a signal (the caller adds the most direct source first)."""
        if name not in self.signals and signal.t.size > 0:
            self.signals[name] = signal


# The columns every tick log has (TickLog's header up to the rotor columns).
TICK_LOG_COLUMNS = ('tick', 't', 'px', 'py', 'pz', 'vx', 'vy', 'vz', 'qw', 'qx', 'qy', 'qz', 'wx', 'wy', 'wz')

# The seven LCM links (config/links.yaml) and, for each, the signals its CSV
# gives: signal -> (column prefix or names, the boolean column a row must have
# set, or None, the time column).
LINKS = ('imu', 'mocap', 'rotor_feedback', 'state_estimate', 'attitude_setpoint', 'rotor_thrust_setpoint',
         'motor_command')
LINK_SIGNALS = {
    'imu': {'attitude': ('truth_attitude_', None, 't'), 'angular_velocity': ('truth_angular_velocity_', None, 't'),
            'gyro': ('gyro_', None, 't')},
    'mocap': {'mocap_position': ('position_', 'has_measurement', 'stamp')},
    'rotor_feedback': {'rotor_speed': ('speed_', None, 't')},
    'state_estimate': {'horizon': (['horizon'], 'valid', 't'), 'estimate_position': ('position_', 'valid', 't')},
    'attitude_setpoint': {'attitude_setpoint': ('attitude_', 'armed', 't'),
                          'rate_feedforward': ('angular_velocity_', 'armed', 't')},
    'rotor_thrust_setpoint': {'thrust_setpoint': ('thrust_', 'armed', 't')},
    'motor_command': {'motor_command': ('command_', None, 't'), 'speed_setpoint': ('speed_setpoint_', None, 't')},
}

# Tick log columns: signal -> column prefix (numbered per rotor) or names.
TICK_SIGNALS = {
    'position': ['px', 'py', 'pz'],
    'attitude': ['qw', 'qx', 'qy', 'qz'],
    'angular_velocity': ['wx', 'wy', 'wz'],
    'rotor_speed': 'rotor_speed',
    'motor_command': 'motor_command',
    'reference_position': ['ref_px', 'ref_py', 'ref_pz'],
    'reference_yaw': ['ref_yaw'],
    'estimate_position': ['est_px', 'est_py', 'est_pz'],
    'latency_estimate': ['est_latency'],
    'thrust_setpoint': 'thrust_sp',
}

TIMING_FILE_KEYS = ('node', 'mode', 'counters')
QUANTILE_KEYS = ('count', 'p50', 'p99', 'p999', 'max')


def workspace_root():
    """The catkin workspace root: $ROOT (scripts/env.sh) or five folders above this file."""
    here = os.path.dirname(os.path.realpath(__file__))
    return os.environ.get('ROOT') or os.path.realpath(os.path.join(here, '..', '..', '..', '..', '..'))


def read_csv(path, required=()):
    """(column names, float rows (N, k), the line number of a dropped last line
    or None) of a CSV with a header line. Empty cells (a variable-length array
    shorter than the longest) read as NaN; a last line cut short (a run
    stopped while writing) is dropped; any other malformed line is an
    InputError naming the line and the column."""
    try:
        with open(path, newline='') as f:
            header = f.readline().strip()
            lines = f.read().splitlines()
    except OSError as e:
        raise InputError('%s: cannot read: %s' % (path, e.strerror))
    except UnicodeDecodeError:
        raise InputError('%s: not a Kestrel log: not a text CSV file' % path)
    if not header:
        raise InputError('%s: not a Kestrel log: the file is empty (no header line)' % path)
    names = header.split(',')
    missing = [c for c in required if c not in names]
    if missing:
        raise InputError('%s: not a Kestrel log: missing columns %s (its header starts %s)'
                         % (path, ', '.join(missing), ','.join(names[:6])))
    while lines and not lines[-1].strip():
        lines.pop()
    rows, dropped = _parse_rows(path, names, lines)
    if rows.shape[0] == 0:
        raise InputError('%s: header only, no rows' % path)
    return names, rows, dropped


def _parse_rows(path, names, lines):
    if not lines:
        return np.zeros((0, len(names))), None
    try:
        # The fast path: numpy's C reader on the whole file.
        parsed = np.loadtxt(lines, delimiter=',', ndmin=2)
        if parsed.shape[1] == len(names):
            return parsed, None
    except ValueError:
        pass
    # The careful path, line by line: says where a file is malformed.
    rows = np.full((len(lines), len(names)), np.nan)
    for i, line in enumerate(lines):
        cells = line.split(',')
        if len(cells) != len(names):
            if i == len(lines) - 1 and len(cells) < len(names):
                return rows[:i], i + 2
            raise InputError('%s: line %d has %d columns, the header has %d' % (path, i + 2, len(cells), len(names)))
        for j, c in enumerate(cells):
            if c == '':
                continue
            try:
                rows[i, j] = float(c)
            except ValueError:
                raise InputError('%s: line %d, column %d (%s): %r is not a number' % (path, i + 2, j + 1, names[j], c))
    return rows, None


def _columns(names, rows, spec):
    """The columns of a signal: a list of names (all or nothing), or a prefix numbered 0, 1, ..."""
    if isinstance(spec, list):
        if not all(c in names for c in spec):
            return None, None
        cols = spec
    else:
        pattern = re.compile(re.escape(spec) + r'(\d+)$')
        numbered = sorted((int(m.group(1)), c) for c in names for m in [pattern.match(c)] if m)
        if not numbered or [k for k, _ in numbered] != list(range(len(numbered))):
            return None, None
        cols = [c for _, c in numbered]
    return rows[:, [names.index(c) for c in cols]], cols


def note_cut_short(data, path, line):
    if line:
        data.notes.append('%s: line %d, the last, was cut short (a run stopped while writing): left out' % (path, line))


def read_tick_log(data, path):
    names, rows, dropped = read_csv(path, TICK_LOG_COLUMNS)
    t = rows[:, names.index('t')]
    for signal, spec in TICK_SIGNALS.items():
        values, cols = _columns(names, rows, spec)
        if values is not None:
            data.add(signal, Signal(t, values, cols, path))
    kind = 'batch log (controller columns)' if 'ref_px' in names else 'simulator tick log'
    data.files.append((path, '%s: %d ticks, t %.3f-%.3f s, %d columns' % (kind, rows.shape[0], t[0], t[-1], len(names))))
    note_cut_short(data, path, dropped)


def read_link_csv(data, path, link):
    names, rows, dropped = read_csv(path, ('log_utime', 'tick', 't'))
    for signal, (spec, flag, time_col) in LINK_SIGNALS[link].items():
        if time_col not in names:
            continue
        keep = np.ones(rows.shape[0], dtype=bool)
        if flag is not None:
            if flag not in names:
                continue
            keep = rows[:, names.index(flag)] == 1
        values, cols = _columns(names, rows, spec)
        if values is None or not keep.any():
            continue
        data.add(signal, Signal(rows[keep, names.index(time_col)], values[keep], cols, path))
    # The recorder's receive times (log_utime, us): the link's arrival intervals.
    utime = rows[:, names.index('log_utime')]
    if rows.shape[0] > 1:
        data.add('interval_' + link, Signal(rows[1:, names.index('t')], np.diff(utime)[:, None], ['log_utime'], path))
    data.files.append((path, 'LCM link %s: %d messages, t %.3f-%.3f s' % (link, rows.shape[0], rows[0, names.index('t')],
                                                                        rows[-1, names.index('t')])))
    note_cut_short(data, path, dropped)


def read_json(path, what):
    """The JSON document of a file, or an InputError saying it is not `what`."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError('%s: cannot read: %s' % (path, e))
    except json.JSONDecodeError as e:
        raise InputError('%s: not %s: malformed JSON (%s)' % (path, what, e))


def read_timing_file(data, path):
    j = read_json(path, 'a timing file')
    if not isinstance(j, dict) or not all(k in j for k in TIMING_FILE_KEYS):
        raise InputError('%s: not a timing file: missing keys %s (docs/realtime.md)'
                         % (path, ', '.join(k for k in TIMING_FILE_KEYS if not isinstance(j, dict) or k not in j)))
    node = j['node']
    if not isinstance(node, str) or not node:
        raise InputError('%s: not a timing file: "node" is %r, expected a node name' % (path, node))
    for key, value in j.items():
        if isinstance(value, dict) and 'p50' in value:
            bad = [q for q in QUANTILE_KEYS if not isinstance(value.get(q), (int, float)) or isinstance(value.get(q), bool)
                   or not np.isfinite(value.get(q))]
            if bad:
                raise InputError('%s: %s.%s is %r, expected a finite number' % (path, key, bad[0], value.get(bad[0])))
    data.timing[node] = j
    data.timing_sources.append(path)
    data.files.append((path, 'loop timing of %s (%s, %s ticks)' % (node, j.get('mode'), j.get('ticks'))))


def is_timing_file(path):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError):
        return False
    return isinstance(j, dict) and 'node' in j and 'counters' in j


def read_bag(data, path):
    """The ESC telemetry (per-rotor thrust estimate) and the position
    controller's status (the reference it tracks) from a recording's ros.bag."""
    try:
        import rosbag
    except ImportError:
        data.notes.append('%s: not read (python3-rosbag is not installed)' % path)
        return
    try:
        bag = rosbag.Bag(path)
    except Exception as e:  # rosbag raises its own ROSBagException, and OSError, for unreadable files
        data.notes.append('%s: not read: %s' % (path, e))
        return
    with bag:
        topics = bag.get_type_and_topic_info().topics
        telemetry = sorted(n for n, i in topics.items() if i.msg_type == 'kestrel_msgs/EscTelemetry')
        status = sorted(n for n, i in topics.items() if i.msg_type == 'kestrel_msgs/FlightStatus')
        for found, what in ((telemetry, 'ESC telemetry'), (status, 'flight status')):
            if len(found) > 1:
                data.notes.append('%s: %d %s topics (%s): plotted %s only' % (path, len(found), what, ', '.join(found), found[0]))
        if telemetry:
            t, est, sp = [], [], []
            for _, m, _ in bag.read_messages(topics=[telemetry[0]]):
                if m.armed and len(m.thrust_estimate) > 0 and len(m.thrust_estimate) == len(m.thrust_setpoint):
                    t.append(m.header.stamp.to_sec())
                    est.append(list(m.thrust_estimate))
                    sp.append(list(m.thrust_setpoint))
            if t and len({len(r) for r in est}) == 1:
                n = len(est[0])
                src = '%s (%s)' % (path, telemetry[0])
                data.add('thrust_setpoint', Signal(np.array(t), np.array(sp), ['thrust_setpoint_%d' % i for i in range(n)], src))
                data.add('thrust_estimate', Signal(np.array(t), np.array(est), ['thrust_estimate_%d' % i for i in range(n)], src))
        if status:
            t, ref = [], []
            for _, m, _ in bag.read_messages(topics=[status[0]]):
                if m.state in ('taking_off', 'flying', 'landing'):
                    t.append(m.reference_time)
                    ref.append([m.reference.x, m.reference.y, m.reference.z])
            if t:
                data.add('reference_position', Signal(np.array(t), np.array(ref), ['reference.x', 'reference.y', 'reference.z'],
                                                      '%s (%s)' % (path, status[0])))
        data.files.append((path, 'ROS bag: %d messages, %s' % (bag.get_message_count(),
                                                               ', '.join('%s (%s)' % (n, topics[n].message_count)
                                                                         for n in telemetry[:1] + status[:1]) or
                                                               'no ESC telemetry or flight status topic')))


def read_manifest(data, path):
    m = read_json(path, 'a run manifest')
    if not isinstance(m, dict):
        raise InputError('%s: not a run manifest: expected a JSON object, got %s' % (path, type(m).__name__))
    for key, value in m.items():
        if isinstance(value, dict):
            for k, v in value.items():
                data.provenance.append(('%s.%s' % (key, k), _text(v)))
        else:
            data.provenance.append((key, _text(value)))
    data.files.append((path, 'run manifest'))


def _text(v):
    if isinstance(v, (list, tuple)):
        return ', '.join(_text(x) for x in v)
    if isinstance(v, dict):
        return json.dumps(v, sort_keys=True)
    return str(v)


def find_converter():
    found = shutil.which('kestrel_lcm_to_csv')
    if found:
        return found
    for c in sorted(glob.glob(os.path.join(workspace_root(), 'devel', 'lib', '*', 'kestrel_lcm_to_csv'))):
        if os.access(c, os.X_OK):
            return c
    return None


def convert_lcm_log(data, log, out_dir):
    """Link CSVs of an LCM log, written into out_dir (the input folder is left as it is), or None."""
    converter = find_converter()
    if converter is None:
        data.notes.append('%s: not converted (kestrel_lcm_to_csv is not built: scripts/setup)' % log)
        return None
    os.makedirs(out_dir, exist_ok=True)
    run = subprocess.run([converter, log, '--out', out_dir], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    if not any(os.path.exists(os.path.join(out_dir, link + '.csv')) for link in LINKS):
        data.notes.append('%s: kestrel_lcm_to_csv wrote no link CSV (exit status %d): %s'
                          % (log, run.returncode, run.stdout.strip()[-300:]))
        return None
    if run.returncode != 0:
        data.notes.append('%s: kestrel_lcm_to_csv exit status %d (see %s/summary.json): %s'
                          % (log, run.returncode, out_dir, run.stdout.strip()[-300:]))
    data.files.append((log, 'LCM log, converted by %s into %s' % (converter, out_dir)))
    return out_dir


def _header(path):
    try:
        with open(path, newline='') as f:
            return f.readline().strip().split(',')
    except (OSError, UnicodeDecodeError):
        return []


def _is_tick_log(path):
    return _header(path)[:2] == ['tick', 't']


def _link_csvs(folder):
    """link -> CSV path, in folder or one level below (the converter's --out folder)."""
    found = {}
    for d in [folder] + sorted(p for p in glob.glob(os.path.join(folder, '*')) if os.path.isdir(p)):
        for link in LINKS:
            p = os.path.join(d, link + '.csv')
            if link not in found and os.path.isfile(p) and _header(p)[:1] == ['log_utime']:
                found[link] = p
    return found


def read_folder(data, folder, work_dir):
    subdirs = [folder] + sorted(p for p in glob.glob(os.path.join(folder, '*')) if os.path.isdir(p))
    manifest = os.path.join(folder, 'manifest.json')
    if os.path.isfile(manifest):
        read_manifest(data, manifest)
    links = _link_csvs(folder)
    tick_logs = sorted(p for p in glob.glob(os.path.join(folder, '*.csv'))
                       if p not in links.values() and _is_tick_log(p))
    if tick_logs:
        read_tick_log(data, tick_logs[0])
        for other in tick_logs[1:]:
            data.notes.append('%s: a second tick log, not plotted (one flight per index)' % other)
    lcm_log = os.path.join(folder, 'lcm.log')
    if not links and os.path.isfile(lcm_log) and work_dir is not None:
        converted = convert_lcm_log(data, lcm_log, os.path.join(work_dir, 'lcm_csv'))
        if converted:
            links = _link_csvs(converted)
    for link in LINKS:
        if link in links:
            read_link_csv(data, links[link], link)
    for bag in sorted(glob.glob(os.path.join(folder, '*.bag'))):
        read_bag(data, bag)
    for d in subdirs:
        for j in sorted(glob.glob(os.path.join(d, '*.json'))):
            if os.path.basename(j) not in ('manifest.json', 'summary.json') and is_timing_file(j):
                read_timing_file(data, j)
    if not data.files:
        raise InputError('%s: no Kestrel logs in this folder (looked for a tick-log CSV, <link>.csv of the LCM links, '
                         'lcm.log, *.bag, NODE.json timing files, manifest.json)' % folder)


def load(path, work_dir=None):
    """FlightData of a tick log, a link CSV, a timing JSON, an LCM log, or a
    folder holding any of them. work_dir: where an LCM log found alone is
    converted (the plot folder); without it such a log is not converted."""
    if not os.path.exists(path):
        raise InputError('%s: no such file or folder' % path)
    data = FlightData(os.path.abspath(path))
    data.provenance.append(('input', os.path.abspath(path)))
    if os.path.isdir(path):
        read_folder(data, path, work_dir)
    elif path.endswith('.json'):
        read_timing_file(data, path)
    elif path.endswith('.bag'):
        read_bag(data, path)
    elif os.path.basename(path) == 'lcm.log' or path.endswith('.lcmlog'):
        converted = convert_lcm_log(data, path, os.path.join(work_dir, 'lcm_csv')) if work_dir else None
        if converted is None:
            raise InputError('%s: an LCM log, and it could not be converted (%s)' % (path, '; '.join(data.notes) or
                                                                                      'no output folder'))
        for link, p in _link_csvs(converted).items():
            read_link_csv(data, p, link)
    else:
        stem = os.path.splitext(os.path.basename(path))[0]
        if stem in LINKS and _header(path)[:1] == ['log_utime']:
            read_link_csv(data, path, stem)
        else:
            read_tick_log(data, path)
    return data
