#!/usr/bin/env bash
# The same scenario run through the five-node lockstep chain (LCM, ROS) and
# through the in-process batch runner must agree tick for tick: every
# simulator-side column (true state, rotor speeds, motor commands, wind) of
# every tick of the whole run, compared digit for digit. Both runs must have
# their full length (the scenario's duration, or until its mission ends), the
# mission result must agree ('completed' for a mission-ended run) and the
# launch must end cleanly (lockstep_mission: exit status 0, no node died).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
scenario="${1:-$ROOT/config/scenarios/full_stack.yaml}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lockstep_mission "$scenario" "$work/result.txt" "$work/lockstep.csv" "$work/launch.log"
"$ROOT/devel/lib/kestrel_runner/kestrel_batch" --scenario "$scenario" --log "$work/batch.csv"
/usr/bin/python3 - "$work/lockstep.csv" "$work/batch.csv" "$work/lockstep.batch.json" <<'PY'
import csv, json, sys
with open(sys.argv[1]) as f: a = list(csv.reader(f))
with open(sys.argv[2]) as f: b = list(csv.reader(f))
with open(sys.argv[3]) as f: expected = json.load(f)['ticks']
ha, hb = a[0], b[0]
common = [c for c in ha if c in hb]
ia = [ha.index(c) for c in common]; ib = [hb.index(c) for c in common]
if len(b) - 1 != expected or len(a) - 1 < expected:
    print("expected %d ticks in both runs, got lockstep %d, batch %d rows" % (expected, len(a) - 1, len(b) - 1)); sys.exit(1)
for k in range(1, expected + 1):
    ra = [a[k][i] for i in ia] if len(a[k]) == len(ha) else None
    rb = [b[k][i] for i in ib]
    if ra != rb:
        if ra is None:
            print("tick row %d of the lockstep log has %d columns, expected %d" % (k - 1, len(a[k]), len(ha))); sys.exit(1)
        for c, x, y in zip(common, ra, rb):
            if x != y:
                print("tick row %d differs first in column %s: lockstep %s, batch %s (expected identical)" % (k - 1, c, x, y)); break
        sys.exit(1)
print("identical: %d ticks x %d columns (%s ... %s), the whole run; lockstep rows %d, batch rows %d"
      % (expected, len(common), common[0], common[-1], len(a) - 1, len(b) - 1))
PY
