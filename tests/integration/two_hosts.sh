#!/usr/bin/env bash
# Two hosts (docs/two_hosts.md): the onboard half (simulator, ESC, attitude
# controller) and the offboard half (ROS master, predictor, position
# controller) in two network namespaces joined by a veth pair
# (scripts/twohost), every LCM link and all of ROS across the veth.
#  a. lockstep across the veth gives the simulator log of the one-host
#     lockstep run of the same scenario, every column of every tick of the
#     mission (the batch run's tick count: both runs must have at least
#     that many, lockstep_run_check.py), and the mission completes in both;
#  b. a realtime run across the veth completes the mission;
#  c. the same two runs with the onboard half's CLOCK_MONOTONIC 100000 s
#     ahead (a time namespace: another machine's clock counts from its own
#     boot): lockstep still gives the one-host log, realtime completes
#     (without ~simulator_on_this_host the offboard nodes refuse every
#     message as stamped in the future and nothing flies);
#  d. a control: the same split with every LCM link left on each
#     namespace's loopback does not complete the mission (what a and b
#     show is the veth carrying LCM, not something else).
# Needs root (namespaces and the veth); scripts/test runs it inside its own
# loopback namespace, which the one-host run uses.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
if [ "$(id -u)" -ne 0 ]; then echo "two_hosts: needs root for the namespaces and the veth pair (skipped: not run as root)"; exit 0; fi
[ "${KESTREL_NETNS:-}" = loopback ] || { echo "two_hosts: run it inside scripts/test's namespace (KESTREL_NETNS=loopback)"; exit 1; }
scenario="${1:-$ROOT/config/scenarios/demo.yaml}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1

# Every node of a half says it put its links on the veth.
on_the_veth() {  # on_the_veth LOG IFACE NODE...
  local log="$1" iface="$2" n; shift 2
  for n in "$@"; do
    grep -q "$n: every LCM link on interface $iface, ttl 1" "$log" ||
      { echo "$n did not say its links are on $iface ($log)"; fail=1; }
  done
}
check_two_host_run() {  # check_two_host_run WHAT DIR STATUS
  local what="$1" dir="$2" rc="$3"
  on_the_veth "$dir/onboard.log" kestrel_on simulator esc attitude_controller
  on_the_veth "$dir/offboard.log" kestrel_off predictor position_controller
  if grep -q "process\[ardrone/\(predictor\|position_controller\)-[0-9]*\]: started" "$dir/onboard.log"; then
    echo "$what: the onboard launch started an offboard node"; fail=1
  fi
  if grep -q "process\[ardrone/\(simulator\|esc\|attitude_controller\)-[0-9]*\]: started" "$dir/offboard.log"; then
    echo "$what: the offboard launch started an onboard node"; fail=1
  fi
  [ "$rc" = 0 ] || { echo "$what: scripts/twohost exited with status $rc (expected 0)"; fail=1; }
}

# The two-host lockstep log against the one-host one: every column of the
# first N ticks, N the batch run's (the mission's) length; both completed.
same_as_one_host() {  # same_as_one_host WHAT SIM_LOG RESULT
  /usr/bin/python3 - "$work/one.csv" "$2" "$work/one.batch.json" "$work/one.result" "$3" "$1" <<'PY' || fail=1
import csv, json, sys
with open(sys.argv[1]) as f: a = list(csv.reader(f))
with open(sys.argv[2]) as f: b = list(csv.reader(f))
with open(sys.argv[3]) as f: expected = json.load(f)['ticks']
results = []
for p in sys.argv[4:6]:
    try:
        with open(p) as f: results.append(f.read().strip())
    except OSError:
        results.append('no result')
if results != ['completed', 'completed']:
    print(sys.argv[6] + ": mission one host %s, two hosts %s (expected completed in both)" % tuple(results)); sys.exit(1)
if not a or not b or a[0] != b[0]:
    print(sys.argv[6] + ": the two simulator logs have different columns (or one is empty)"); sys.exit(1)
if expected <= 0 or len(a) - 1 < expected or len(b) - 1 < expected:
    print(sys.argv[6] + ": expected at least %d ticks in both runs, got one host %d, two hosts %d rows"
          % (expected, len(a) - 1, len(b) - 1)); sys.exit(1)
head = a[0]
for k in range(1, expected + 1):
    if a[k] != b[k]:
        if len(a[k]) != len(head) or len(b[k]) != len(head):
            print(sys.argv[6] + ": tick row %d has %d / %d columns, expected %d" % (k - 1, len(a[k]), len(b[k]), len(head))); sys.exit(1)
        for c, x, y in zip(head, a[k], b[k]):
            if x != y:
                print(sys.argv[6] + ": tick row %d differs first in column %s: one host %s, two hosts %s (expected identical)"
                      % (k - 1, c, x, y)); break
        sys.exit(1)
print(sys.argv[6] + ": identical: %d ticks x %d columns (%s ... %s), the whole mission; rows one host %d, two hosts %d; "
      "mission completed in both" % (expected, len(head), head[0], head[-1], len(a) - 1, len(b) - 1))
PY
}

# A lockstep run across the veth: the one-host run's checks (full length,
# the batch run's ticks from its metrics beside one.csv; mission completed;
# no node died), then the log against the one-host one.
lockstep_two() {  # lockstep_two WHAT NAME [twohost options...]
  local what="$1" d="$work/$2" rc=0; shift 2
  "$ROOT/scripts/twohost" --scenario "$scenario" --mode lockstep --sim-log "$d.csv" --result "$d.result" \
    --out "$d" --timeout 600 "$@" >"$d.out" 2>&1 || rc=$?
  cat "$d.out"
  check_two_host_run "$what" "$d" "$rc"
  cat "$d/offboard.log" "$d/onboard.log" >"$d.log"
  /usr/bin/python3 "$ROOT/tests/integration/lockstep_run_check.py" --scenario "$scenario" \
    --batch-metrics "$work/one.batch.json" --batch-status 0 --sim-log "$d.csv" --result "$d.result" \
    --launch-log "$d.log" --launch-status "$rc" || { echo "$what: the two-host lockstep run was rejected"; fail=1; }
  same_as_one_host "$what" "$d.csv" "$d.result"
}
# A realtime run across the veth: the mission completes; its loop timing.
realtime_two() {  # realtime_two WHAT NAME [twohost options...]
  local what="$1" d="$work/$2" rc=0 result; shift 2
  mkdir -p "$d.timing"
  "$ROOT/scripts/twohost" --scenario "$scenario" --mode realtime --sim-log "$d.csv" --result "$d.result" \
    --timing-dir "$d.timing" --out "$d" --timeout 300 "$@" >"$d.out" 2>&1 || rc=$?
  cat "$d.out"
  check_two_host_run "$what" "$d" "$rc"
  result="$(cat "$d.result" 2>/dev/null || echo "no result")"
  [ "$result" = completed ] || { echo "$what: realtime mission across the veth: $result (expected completed)"; fail=1; }
  /usr/bin/python3 - "$d.timing" "$d.csv" "$result" "$what" <<'PY' || fail=1
import json, os, sys
d, log, result, what = sys.argv[1:5]
rows = sum(1 for _ in open(log)) - 1 if os.path.exists(log) else 0
print("%s: realtime across the veth: mission %s, %d ticks logged" % (what, result, rows))
missing = []
for n in ('simulator', 'esc', 'attitude_controller', 'predictor', 'position_controller'):
    p = os.path.join(d, n + '.json')
    if not os.path.exists(p):
        missing.append(n); continue
    c = json.load(open(p)).get('counters', {})
    keys = ['ticks', 'zoh_ticks', 'missed_ticks', 'socket_drops', 'refused', 'undecodable', 'send_failures']
    keys += sorted(k for k in c if k.startswith(('late_', 'lost_', 'stale_')) and c[k])
    print("   %-19s %s" % (n, ', '.join('%s %s' % (k, c[k]) for k in keys if k in c)))
if missing:
    print("%s: no timing report from %s (did they run to the end?)" % (what, ', '.join(missing))); sys.exit(1)
PY
}

# a. One host, then two, in lockstep.
lockstep_mission "$scenario" "$work/one.result" "$work/one.csv" "$work/one.log" ||
  { echo "a: the one-host lockstep run was rejected (above)"; exit 1; }
lockstep_two a two
# b. Realtime across the veth.
realtime_two b rt
# c. The onboard host's clock far ahead of the offboard host's.
lockstep_two c-lockstep two_clock --onboard-clock-ahead 100000
realtime_two c-realtime rt_clock --onboard-clock-ahead 100000
for d in two_clock rt_clock; do
  for n in predictor position_controller; do
    grep -q "$n: the simulator runs on another host" "$work/$d/offboard.log" ||
      { echo "c: $n did not say the simulator runs on another host ($d)"; fail=1; }
  done
done
# d. Control: the links on each namespace's loopback, the mission cannot complete.
rc=0
"$ROOT/scripts/twohost" --scenario "$scenario" --mode lockstep --lcm-on-loopback --result "$work/lo.result" \
  --out "$work/lo" --timeout 20 >"$work/lo.out" 2>&1 || rc=$?
lo_result="$(cat "$work/lo.result" 2>/dev/null || echo "no result")"
lo_rows=$(($(wc -l <"$work/lo/sim.csv" 2>/dev/null || echo 1) - 1))
if [ "$rc" = 0 ] || [ "$lo_result" = completed ]; then
  echo "d: with the LCM links on loopback the split run still completed (status $rc, mission $lo_result): the veth is not what carried a and b"
  fail=1
else
  echo "d: control, LCM on each namespace's loopback: scripts/twohost status $rc, mission: $lo_result, $lo_rows ticks logged in 20 s (expected: no completion)"
fi

if [ "$fail" != 0 ]; then
  for f in two/offboard two/onboard rt/offboard rt/onboard two_clock/offboard rt_clock/offboard; do
    [ -f "$work/$f.log" ] && { echo "--- $f.log (last 20 lines)"; tail -20 "$work/$f.log"; }
  done
  exit 1
fi
echo "two_hosts: lockstep across the veth = one host tick for tick (also with the onboard clock 100000 s ahead); realtime across the veth completed (both clocks); LCM on loopback instead: no flight"
