#!/usr/bin/env bash
# scripts/record in realtime: a 20 s demo flight (the mission, then hold)
# recorded into one run folder, converted (--convert). Checks: every file of
# the folder is there; ros.bag is a bag `rosbag info` reads, with the chain's
# topics; manifest.json names the scenario, the copied config files, git,
# the machine, start and end; the LCM log holds every tick of all seven
# links between its first and last (0 lost, 0 duplicated, 0 out of order),
# the recorder saw no socket drop; and the truth the IMU and motion capture
# carried equals the simulator's own log at the same tick, bit for bit.
# The chain runs with config/realtime_fifo.yaml (SCHED_FIFO as root): on a
# busy shared machine a plainly scheduled ESC misses ticks of its own (the
# simulator counts them, lost_motor_command), which no recorder can hold.
# The recorder itself stays plainly scheduled, so its 0 socket drops are
# measured under whatever else the machine runs.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run="$work/run"
rc=0
"$ROOT/scripts/record" --out "$run" --duration 20 --mode realtime --realtime-file "$ROOT/config/realtime_fifo.yaml" \
    --convert --timeout 240 >"$work/record.log" 2>&1 || rc=$?
tail -15 "$work/record.log"
[ "$rc" = 0 ] || { echo "scripts/record exited $rc (expected 0)"; tail -30 "$run/roslaunch.log" 2>/dev/null; exit 1; }
fail=0
for f in lcm.log recorder.json ros.bag sim.csv manifest.json result.txt config/scenarios/demo.yaml \
         config/vehicles/ardrone.yaml config/controllers/ardrone.yaml config/links.yaml csv/summary.json csv/imu.csv; do
  [ -s "$run/$f" ] || { echo "run folder: $f missing or empty (expected it)"; fail=1; }
done
[ "$(head -n1 "$run/result.txt")" = completed ] || { echo "result: $(head -n1 "$run/result.txt") (expected completed)"; fail=1; }
info=$(rosbag info "$run/ros.bag" 2>&1) || { echo "rosbag info ros.bag failed: $info"; fail=1; }
for topic in /clock /ardrone/status /tf; do
  grep -q " $topic " <<<"$info" || { echo "ros.bag: no topic $topic (rosbag info lists: $(grep -o ' /[^ ]* ' <<<"$info" | tr -d ' ' | tr '\n' ' '))"; fail=1; }
done
/usr/bin/python3 - "$run" <<'PY' || fail=1
import json, sys
run = sys.argv[1]
m = json.load(open(run + '/manifest.json'))
bad = []
def need(cond, what):
    if not cond:
        bad.append(what)
need(m['scenario']['copy'] == 'config/scenarios/demo.yaml', 'scenario copy %r (expected config/scenarios/demo.yaml)' % m['scenario'].get('copy'))
need(set(m['config_files']) == {'vehicle', 'controllers', 'links'}, 'config_files %r (expected vehicle, controllers, links)' % list(m['config_files']))
need(isinstance(m['git']['revision'], str) and len(m['git']['revision']) == 40, 'git revision %r (expected 40 hex digits)' % m['git']['revision'])
need(isinstance(m['git']['dirty'], bool), 'git dirty %r (expected true or false)' % m['git']['dirty'])
for k in ('hostname', 'kernel', 'cpu_model'):
    need(m['machine'].get(k), 'machine.%s empty' % k)
need(isinstance(m['machine'].get('cores'), int) and m['machine']['cores'] >= 1, 'machine.cores %r' % m['machine'].get('cores'))
need(m['started'] <= m['ended'], 'started %s after ended %s' % (m['started'], m['ended']))
need('--duration 20' in m['command'], 'command %r (expected the command line)' % m['command'])
need(m['mode'] == 'realtime' and m['result'] == 'completed', 'mode %r result %r' % (m['mode'], m['result']))
r = json.load(open(run + '/recorder.json'))
need(r['socket_drops'] == 0, 'recorder socket_drops %d (expected 0)' % r['socket_drops'])
need(r['write_failures'] == 0, 'recorder write_failures %d (expected 0)' % r['write_failures'])
need(len(r['sockets']) == 7, '%d sockets (expected one per port: 7)' % len(r['sockets']))
print('manifest: %s at %s (dirty %s) on %s, %s, %d cores; recorder: %d messages, %d socket drops, reader %.2f s CPU in %.1f s'
      % (m['scenario']['copy'], m['git']['revision'][:12], m['git']['dirty'], m['machine']['hostname'],
         m['machine']['cpu_model'], m['machine']['cores'], r['messages'], r['socket_drops'], r['reader_cpu_s'], r['wall_s']))
if bad:
    print('FAIL: ' + '; '.join(bad))
    sys.exit(1)
PY
/usr/bin/python3 "$ROOT/tests/integration/record_check.py" links "$run" || fail=1
/usr/bin/python3 "$ROOT/tests/integration/record_check.py" truth "$run" || fail=1
[ "$fail" = 0 ] || { echo "--- roslaunch.log (last 20 lines)"; tail -20 "$run/roslaunch.log"; exit 1; }
echo "record: run folder complete, every tick of the seven links, truth equal to sim.csv"
