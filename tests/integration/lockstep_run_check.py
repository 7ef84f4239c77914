#!/usr/bin/python3
"""Checks that a lockstep run of a scenario through the five nodes ran its
full length and ended cleanly, so that an equality test compares whole runs
and not the prefix of one that was cut short (scripts/env.sh lockstep_mission).

The expected length comes from the scenario and the in-process batch run of
the same scenario (its --metrics JSON): with duration_s > 0 the run lasts
round(duration_s / dt) ticks, and the batch run must say so; with
duration_s = 0 the mission ends the run, the batch mission must be
'completed', and its tick count is the length.

A lockstep run passes when
  - roslaunch exited with status 0 (124: the timeout),
  - no node died: no "process has died" in the launch log, and the only
    "REQUIRED process [...] has died!" is the node that ends the run (the
    position controller at the mission's end, the simulator at the end of
    the duration), followed by "process has finished cleanly",
  - the mission result matches the batch run's: 'completed' when the batch
    mission completed (always, for a run that ends with its mission); no
    result when the batch mission was still running at the end of the
    duration,
  - the simulator log has at least the expected number of ticks (rows),
    starting at tick 0.

usage: lockstep_run_check.py --scenario YAML --batch-metrics JSON --batch-status N
           --sim-log CSV --result FILE --launch-log LOG --launch-status N
Prints "lockstep run ok: ..." or every problem (and the launch log's tail);
exit status 1 on a problem.
"""
import argparse
import json
import os
import re
import sys

import yaml

ENDERS = ('position_controller', 'simulator')


def expected_length(scenario_path, metrics_path, batch_status):
    """(ticks, mission the lockstep run must report or None, description, problems)"""
    problems = []
    with open(scenario_path) as f:
        sc = (yaml.safe_load(f) or {}).get('scenario', {}) or {}
    dt = float(sc.get('dt', 0.001))
    duration = float(sc.get('duration_s', 0) or 0)
    try:
        with open(metrics_path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        return None, None, '', ['batch run of the scenario wrote no metrics (%s; exit status %s)' % (e, batch_status)]
    if batch_status != 0:
        problems.append('batch run exited with status %d (mission: %s)' % (batch_status, m.get('mission')))
    ticks, mission = int(m.get('ticks', -1)), m.get('mission', 'none')
    if duration > 0:
        n = int(round(duration / dt))
        if ticks != n:
            problems.append('batch run: expected %d ticks (duration %g s / dt %g s), got %d' % (n, duration, dt, ticks))
        what = '%d ticks (duration %g s)' % (n, duration)
        want = 'completed' if mission == 'completed' else None
    else:
        n = ticks
        if mission != 'completed':
            problems.append("batch run: expected mission 'completed', got '%s'" % mission)
        what = '%d ticks (until the mission ends, as the batch run)' % n
        want = 'completed'
    return n, want, what, problems


def check_launch(log_text, status):
    problems = []
    if status != 0:
        problems.append('roslaunch exited with status %d%s (expected 0)' % (
            status, ' (timed out)' if status in (124, 137) else ''))
    lines = log_text.splitlines()
    for i, line in enumerate(lines):
        m = re.search(r'(?:\[([^\]]*)\] )?process has died \[pid (\d+), exit code (-?\d+)', line)
        if m:
            node = m.group(1)
            if not node:  # roslaunch names a required node on the line before
                r = re.search(r'REQUIRED process \[([^\]]*)\]', lines[i - 1]) if i > 0 else None
                node = r.group(1) if r else '?'
            problems.append('node %s died (pid %s, exit code %s): "process has died"' % (node, m.group(2), m.group(3)))
            continue
        m = re.search(r'REQUIRED process \[([^\]]*)\] has died!', line)
        if m and i + 1 < len(lines) and 'process has finished cleanly' in lines[i + 1]:
            base = re.sub(r'-\d+$', '', m.group(1).split('/')[-1])
            if base not in ENDERS:
                problems.append('REQUIRED process [%s] ended the run (it finished cleanly, but only %s end a run)'
                                % (m.group(1), ' or '.join(ENDERS)))
    return problems


def sim_log_rows(path):
    """(rows, first tick) of the simulator's CSV log, (0, None) if none."""
    try:
        with open(path) as f:
            header = f.readline()
            first = f.readline()
            rows = (1 if first else 0) + sum(1 for _ in f)
    except OSError:
        return 0, None
    if not header.startswith('tick,') or not first:
        return rows, None
    try:
        return rows, int(first.split(',', 1)[0])
    except ValueError:
        return rows, None


def main():
    p = argparse.ArgumentParser()
    for a in ('--scenario', '--batch-metrics', '--sim-log', '--result', '--launch-log'):
        p.add_argument(a, required=True)
    p.add_argument('--batch-status', type=int, required=True)
    p.add_argument('--launch-status', type=int, required=True)
    a = p.parse_args()
    name = os.path.basename(a.scenario)
    n, want, what, problems = expected_length(a.scenario, a.batch_metrics, a.batch_status)
    try:
        with open(a.launch_log, errors='replace') as f:
            log_text = f.read()
    except OSError:
        log_text = ''
    problems += check_launch(log_text, a.launch_status)
    try:
        with open(a.result) as f:
            result = f.read().strip()
    except OSError:
        result = None
    if want == 'completed' and result != 'completed':
        problems.append("mission: expected 'completed', got %s" % ("'%s'" % result if result is not None else 'no result'))
    elif want is None and result is not None:
        problems.append("mission: expected still running at the end of the duration (as the batch run), got '%s'" % result)
    rows, first = sim_log_rows(a.sim_log)
    if n is not None:
        if rows < n:
            problems.append('run cut short: expected %s, got %d' % (what, rows))
        if rows and first != 0:
            problems.append('simulator log does not start at tick 0 (first: %s)' % first)
    if problems:
        print('%s: lockstep run rejected:' % name)
        for pr in problems:
            print('  - ' + pr)
        print('last lines of the launch log:')
        for line in log_text.splitlines()[-15:]:
            print('    ' + line)
        return 1
    print('%s: lockstep run ok: %d ticks logged (expected %s), mission %s, roslaunch exit 0' % (
        name, rows, what, result or 'still running at the end (as the batch run)'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
