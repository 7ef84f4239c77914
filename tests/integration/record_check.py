#!/usr/bin/python3
"""Checks a run folder of scripts/record (tests/integration/record.sh,
lcm_to_csv_lockstep.sh), converted into RUN/csv/ by kestrel_lcm_to_csv.

usage: record_check.py links RUN [--allow-duplicates]
         every one of the seven fast links is in csv/summary.json with
         messages, and none lost, out of order or undecodable (nor duplicated,
         unless --allow-duplicates: a lockstep resend repeats a tick on purpose)
       record_check.py truth RUN
         the simulator's truth as the IMU and motion capture carried it
         (csv/imu.csv, csv/mocap.csv) equals the simulator's own log
         (sim.csv) at the same tick, bit for bit (both files print doubles
         exactly: parsed, equal as doubles)
       record_check.py drop-event LOG OUT N
         writes LOG without its N-th event (0-based) into OUT, and prints that
         event's channel: a log with one message missing
Prints what it compared; exits 1 with what was expected and what came.
"""
import csv
import json
import os
import struct
import sys

LINKS = ['imu', 'mocap', 'rotor_feedback', 'state_estimate', 'attitude_setpoint', 'rotor_thrust_setpoint',
         'motor_command']


def fail(msg):
    print('FAIL: ' + msg)
    sys.exit(1)


def rows(path):
    with open(path, newline='') as f:
        return list(csv.DictReader(f))


def check_links(run, allow_duplicates):
    with open(os.path.join(run, 'csv', 'summary.json')) as f:
        s = json.load(f)
    bad = []
    for name in LINKS:
        l = s['links'].get(name)
        if l is None:
            bad.append('%s: not in the log (expected every fast link)' % name)
            continue
        print('%-22s messages %6d ticks %6d..%-6d lost %d duplicated %d out_of_order %d undecodable %d' % (
            name, l['messages'], l['first_tick'], l['last_tick'], l['lost'], l['duplicated'], l['out_of_order'],
            l['undecodable']))
        if l['messages'] < 1000:
            bad.append('%s: %d messages (expected at least a second of 1 kHz)' % (name, l['messages']))
        for key in ('lost', 'out_of_order', 'undecodable') + (() if allow_duplicates else ('duplicated',)):
            if l[key] != 0:
                bad.append('%s: %s = %d (expected 0)' % (name, key, l[key]))
    for key in ('unread_bytes', 'skipped_bytes'):
        if s[key] != 0:
            bad.append('log: %s = %d (expected 0: read to its end)' % (key, s[key]))
    if bad:
        fail('; '.join(bad))


def check_truth(run):
    sim = {int(r['tick']): r for r in rows(os.path.join(run, 'sim.csv'))}
    pairs = [('truth_attitude_0', 'qw'), ('truth_attitude_1', 'qx'), ('truth_attitude_2', 'qy'),
             ('truth_attitude_3', 'qz'), ('truth_angular_velocity_0', 'wx'), ('truth_angular_velocity_1', 'wy'),
             ('truth_angular_velocity_2', 'wz')]
    compared = 0
    for r in rows(os.path.join(run, 'csv', 'imu.csv')):
        k = int(r['tick'])
        if k not in sim:
            continue
        if float(r['t']) != float(sim[k]['t']):
            fail('imu tick %d: t %s, sim.csv has %s' % (k, r['t'], sim[k]['t']))
        for ours, theirs in pairs:
            if float(r[ours]) != float(sim[k][theirs]):
                fail('imu tick %d: %s = %s, sim.csv %s = %s (expected equal)' % (k, ours, r[ours], theirs,
                                                                                   sim[k][theirs]))
        compared += 1
    if compared < 1000:
        fail('imu: %d ticks also in sim.csv (expected the whole flight)' % compared)
    # A motion-capture sample is the pose of the tick it was true at (stamp),
    # released a delay later: compare it with that tick of sim.csv.
    dt = float(sim[1]['t']) - float(sim[0]['t'])
    samples = 0
    mpairs = [('position_0', 'px'), ('position_1', 'py'), ('position_2', 'pz'), ('attitude_0', 'qw'),
              ('attitude_1', 'qx'), ('attitude_2', 'qy'), ('attitude_3', 'qz')]
    for r in rows(os.path.join(run, 'csv', 'mocap.csv')):
        if r['has_measurement'] != '1':
            continue
        k = int(round(float(r['stamp']) / dt))
        if k not in sim:
            continue
        if float(sim[k]['t']) != float(r['stamp']):
            fail('mocap tick %s: stamp %s is no tick of sim.csv (tick %d has t %s)' % (r['tick'], r['stamp'], k,
                                                                                      sim[k]['t']))
        for ours, theirs in mpairs:
            if float(r[ours]) != float(sim[k][theirs]):
                fail('mocap tick %s (pose of tick %d): %s = %s, sim.csv %s = %s (expected equal)' % (
                    r['tick'], k, ours, r[ours], theirs, sim[k][theirs]))
        samples += 1
    if samples < 100:
        fail('mocap: %d samples compared (expected the whole flight at 200 Hz)' % samples)
    print('truth: %d imu ticks (attitude, body rate, t) and %d mocap samples (position, attitude) '
          'equal to sim.csv bit for bit' % (compared, samples))


# lcm_eventlog.c's framing: sync word, eventnum, timestamp, channel length,
# data length (big-endian), channel, data.
HEADER = struct.Struct('>IqqII')


def drop_event(log, out, n):
    with open(log, 'rb') as f:
        data = f.read()
    at, i = 0, 0
    while at + HEADER.size <= len(data):
        sync, _, _, clen, dlen = HEADER.unpack_from(data, at)
        if sync != 0xEDA1DA01:
            fail('%s: no event at byte %d' % (log, at))
        end = at + HEADER.size + clen + dlen
        if i == n:
            with open(out, 'wb') as f:
                f.write(data[:at] + data[end:])
            print(data[at + HEADER.size:at + HEADER.size + clen].decode())
            return
        at, i = end, i + 1
    fail('%s: has %d events, no event %d' % (log, i, n))


def main():
    a = sys.argv[1:]
    if a[:1] == ['links'] and len(a) in (2, 3):
        check_links(a[1], '--allow-duplicates' in a[2:])
    elif a[:1] == ['truth'] and len(a) == 2:
        check_truth(a[1])
    elif a[:1] == ['drop-event'] and len(a) == 4:
        drop_event(a[1], a[2], int(a[3]))
    else:
        print(__doc__)
        sys.exit(2)


if __name__ == '__main__':
    main()
