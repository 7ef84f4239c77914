#!/usr/bin/env bash
# The same scenario run through the five-node lockstep chain (LCM, ROS) and
# through the in-process batch runner must agree tick for tick: every
# simulator-side column (true state, rotor speeds, motor commands, wind) of
# every tick both logs contain, compared digit for digit.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
scenario="${1:-$ROOT/config/scenarios/full_stack.yaml}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lockstep_launch "$scenario" "$work/result.txt" "$work/lockstep.csv" "$work/launch.log" || true
if [ ! -s "$work/lockstep.csv" ]; then
  echo "lockstep run wrote no log"; tail -20 "$work/launch.log"; exit 1
fi
"$ROOT/devel/lib/kestrel_runner/kestrel_batch" --scenario "$scenario" --log "$work/batch.csv"
/usr/bin/python3 - "$work/lockstep.csv" "$work/batch.csv" <<'PY'
import csv, sys
with open(sys.argv[1]) as f: a = list(csv.reader(f))
with open(sys.argv[2]) as f: b = list(csv.reader(f))
ha, hb = a[0], b[0]
common = [c for c in ha if c in hb]
ia = [ha.index(c) for c in common]; ib = [hb.index(c) for c in common]
n = min(len(a), len(b)) - 1
if n < 1000:
    print("expected at least 1000 common ticks, got %d (lockstep %d, batch %d rows)" % (n, len(a) - 1, len(b) - 1)); sys.exit(1)
for k in range(1, n + 1):
    ra = [a[k][i] for i in ia]; rb = [b[k][i] for i in ib]
    if ra != rb:
        for c, x, y in zip(common, ra, rb):
            if x != y:
                print("tick row %d differs first in column %s: lockstep %s, batch %s (expected identical)" % (k - 1, c, x, y)); break
        sys.exit(1)
print("identical: %d ticks x %d columns (%s ... %s); lockstep rows %d, batch rows %d" % (n, len(common), common[0], common[-1], len(a) - 1, len(b) - 1))
PY
