#!/usr/bin/env bash
# multicopter_tutorial's "height comparison in updraft", on the whole stack (five nodes,
# LCM, lockstep): hover at 1 m, a 2 m/s updraft switches on at t = 8 s, with
# the ESC in speed mode and then in thrust mode (config/scenarios/
# updraft_{speed,thrust}_esc.yaml, otherwise identical). The altitude
# deviation max |z - 1 m| over the 8 s after the onset must be at most half
# as large with thrust control as with speed control.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for mode in speed thrust; do
  lockstep_mission "$ROOT/config/scenarios/updraft_${mode}_esc.yaml" "$work/result_$mode.txt" "$work/state_$mode.csv" \
    "$work/launch_$mode.log"
done
/usr/bin/python3 - "$work/state_speed.csv" "$work/state_thrust.csv" <<'PY'
import csv, sys
def deviation(path, t0, t1):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r['t']) < t1]
    if not rows:
        sys.exit('%s: no samples between %.1f and %.1f s' % (path, t0, t1))
    return max(abs(float(r['pz']) - 1.0) for r in rows)
speed_pre, thrust_pre = deviation(sys.argv[1], 5.0, 8.0), deviation(sys.argv[2], 5.0, 8.0)
speed, thrust = deviation(sys.argv[1], 8.0, 16.0), deviation(sys.argv[2], 8.0, 16.0)
print('max |z - 1 m| before the updraft (5-8 s): speed %.4f m, thrust %.4f m' % (speed_pre, thrust_pre))
print('max |z - 1 m| in the 2 m/s updraft (8-16 s): speed control %.4f m, thrust control %.4f m (ratio %.2f, bound 0.5)'
      % (speed, thrust, thrust / speed))
if speed < 0.05:
    sys.exit('speed control deviated only %.4f m: the updraft did not act (expected > 0.05 m)' % speed)
if thrust > 0.5 * speed:
    sys.exit('thrust control deviation %.4f m is more than half of speed control\'s %.4f m' % (thrust, speed))
PY
