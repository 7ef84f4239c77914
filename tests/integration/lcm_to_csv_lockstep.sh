#!/usr/bin/env bash
# kestrel_lcm_to_csv on a log lcm_recorder wrote in a lockstep demo flight
# (scripts/record --mode lockstep, deterministic): every link's ticks whole
# and the truth equal to sim.csv; the same log with one event removed
# reports exactly 1 lost tick on that link (and --strict fails); cut short
# mid-event it converts what is whole and says what was not read; a file
# that is no log at all is a clear error, never a crash.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run="$work/run"
convert="$ROOT/devel/lib/kestrel_record/kestrel_lcm_to_csv"
check="$ROOT/tests/integration/record_check.py"
rc=0
"$ROOT/scripts/record" --out "$run" --mode lockstep --convert --timeout 240 >"$work/record.log" 2>&1 || rc=$?
tail -12 "$work/record.log"
[ "$rc" = 0 ] || { echo "scripts/record --mode lockstep exited $rc (expected 0)"; tail -30 "$run/roslaunch.log" 2>/dev/null; exit 1; }
# A lockstep simulator repeats a tick the chain has not answered in time
# (the start, while the nodes come up; a stalled process): a duplicate on
# purpose, so duplicates are allowed here and counted; nothing may be lost.
/usr/bin/python3 "$check" links "$run" --allow-duplicates
/usr/bin/python3 "$check" truth "$run"

fail=0
# One event out of the middle of the log: exactly one lost tick, on its link.
events=$(/usr/bin/python3 -c "import json; print(json.load(open('$run/csv/summary.json'))['events'])")
channel=$(/usr/bin/python3 "$check" drop-event "$run/lcm.log" "$work/gap.log" $((events / 2)))
link=${channel#*/}
"$convert" "$work/gap.log" --out "$work/gap" >"$work/gap.out"
lost=$(/usr/bin/python3 -c "import json; s = json.load(open('$work/gap/summary.json')); print(' '.join('%s=%d' % (k, v['lost']) for k, v in sorted(s['links'].items()) if v['lost']))")
[ "$lost" = "$link=1" ] || { echo "one $link event removed: lost ticks $lost (expected $link=1 only)"; fail=1; }
strict=0
"$convert" "$work/gap.log" --out "$work/gap" --strict >/dev/null || strict=$?
[ "$strict" = 1 ] || { echo "--strict on a log with a lost tick exited $strict (expected 1)"; fail=1; }
# The whole log is clean unless the simulator repeated a tick (a duplicate):
# --strict says which, as the summary does.
clean=$(/usr/bin/python3 -c "import json; print(int(json.load(open('$run/csv/summary.json'))['clean']))")
strict=0
"$convert" "$run/lcm.log" --out "$work/whole" --strict >/dev/null || strict=$?
[ "$strict" = $((1 - clean)) ] || { echo "--strict on the whole log (clean $clean) exited $strict (expected $((1 - clean)))"; fail=1; }

# Cut short 100 bytes into the middle of an event: the whole events are converted.
bytes=$(stat -c %s "$run/lcm.log")
head -c $((bytes / 2 + 100)) "$run/lcm.log" >"$work/cut.log"
rc=0
"$convert" "$work/cut.log" --out "$work/cut" >"$work/cut.out" 2>&1 || rc=$?
[ "$rc" = 0 ] || { echo "a log cut short: exit $rc (expected 0, converted and counted)"; cat "$work/cut.out"; fail=1; }
/usr/bin/python3 - "$work/cut/summary.json" "$events" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
events = int(sys.argv[2])
ok = 0 < s['events'] < events and s['unread_bytes'] > 0 and 'stopped_because' in s and not s['clean']
ok = ok and all(l['lost'] == 0 and l['undecodable'] == 0 for l in s['links'].values())
print('cut short: %d of %d events read, %d bytes unread (%s)' % (s['events'], events, s['unread_bytes'], s.get('stopped_because')))
if not ok:
    print('FAIL: expected some but not all events, unread bytes, a reason, no lost tick')
    sys.exit(1)
PY
# Not a log at all: converted to nothing, said so; a missing file: exit 2.
head -c 5000 /dev/urandom >"$work/noise.log"
"$convert" "$work/noise.log" --out "$work/noise" >"$work/noise.out" 2>&1 || { echo "random bytes: exit $? (expected 0 and counted)"; fail=1; }
grep -q "NOT clean" "$work/noise.out" || { echo "random bytes: the output does not say NOT clean"; cat "$work/noise.out"; fail=1; }
rc=0
"$convert" "$work/none.log" --out "$work/none" 2>"$work/none.err" || rc=$?
[ "$rc" = 2 ] && grep -q "no such log file" "$work/none.err" || { echo "missing log: exit $rc, '$(cat "$work/none.err")' (expected 2, no such log file)"; fail=1; }
[ "$fail" = 0 ] || exit 1
echo "lcm_to_csv: lockstep log whole; one $link event removed -> 1 lost; cut short and noise counted, no crash"
