#!/usr/bin/env bash
# scripts/plot on a run folder of a real flight: the lockstep demo mission
# (launch/demo.launch) with the simulator's sim_log, every node's loop timing
# (timing_dir) and a rosbag of the ESC telemetry and the flight status
# recorded from before the nodes start. The folder must give the plots of
# its data: position, tracking error (the reference from the bag's status),
# attitude, body rates, per-rotor thrust with the ESC's estimate (from the
# bag), rotor speeds, motor commands, loop timing of all five nodes; the
# predictor's plot is skipped (its horizon is on the LCM link only). Every
# PNG is checked as test_plot.py checks them (tests/unit/python).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
run="$work/run"
mkdir -p "$run/timing"
# Our own master first, so that the bag subscribes before anything is published.
roscore -p 11311 >"$work/roscore.log" 2>&1 &
pids+=($!)
for ((i = 0; i < 300; ++i)); do rosparam list >/dev/null 2>&1 && break; sleep 0.1; done
rosbag record -O "$run/ros.bag" /ardrone/esc/telemetry /ardrone/status >"$work/bag.log" 2>&1 &
bag=$!
pids+=("$bag")
for ((i = 0; i < 300; ++i)); do grep -q 'Subscribing to /ardrone/status' "$work/bag.log" 2>/dev/null && break; sleep 0.1; done
rc=0
timeout 600 roslaunch "$ROOT/launch/demo.launch" mode:=lockstep rviz:=false exit_when_mission_ends:=true \
    result_file:="$work/result.txt" sim_log:="$run/sim.csv" timing_dir:="$run/timing" >"$work/launch.log" 2>&1 </dev/null || rc=$?
kill -INT "$bag"
wait "$bag" || true
if [ "$rc" != 0 ] || [ "$(head -n1 "$work/result.txt" 2>/dev/null)" != completed ]; then
  echo "the lockstep demo did not complete (roslaunch exit $rc, result '$(head -n1 "$work/result.txt" 2>/dev/null)')"
  tail -30 "$work/launch.log"; exit 1
fi
"$ROOT/scripts/plot" "$run" --out "$work/plots" | tee "$work/plot.out"
/usr/bin/python3 - "$run" "$work/plots" "$ROOT/tests/unit/python" <<'PY'
import os, sys
import numpy as np
sys.path.insert(0, sys.argv[3])
from png_checks import axes_count, png_problems
from kestrel.plot import load
run, out = sys.argv[1], sys.argv[2]
ESC_MEDIAN_ERROR_N = 0.02   # hover thrust per rotor is about 0.82 N
expected = {'position': 3, 'tracking_error': 2, 'attitude': 3, 'body_rates': 3, 'rotor_thrust': 4,
            'rotor_speeds': 1, 'motor_commands': 1, 'loop_timing': 5}
made = sorted(f[:-4] for f in os.listdir(out) if f.endswith('.png'))
fail = []
if made != sorted(expected):
    fail.append('PNGs: expected %s, got %s' % (sorted(expected), made))
for name, n in expected.items():
    p = os.path.join(out, name + '.png')
    if os.path.exists(p):
        fail += png_problems(p)
        if axes_count(p) != n:
            fail.append('%s: expected %d axes, got %d' % (name, n, axes_count(p)))
d = load(run)
nodes = sorted(d.timing)
if nodes != ['attitude_controller', 'esc', 'position_controller', 'predictor', 'simulator']:
    fail.append('timing of %s, expected the five nodes' % nodes)
# The ESC's estimate tracks its setpoint: the bag's telemetry, sample by sample.
sp, est = d.signals.get('thrust_setpoint'), d.signals.get('thrust_estimate')
if sp is None or est is None or 'ros.bag' not in est.source:
    fail.append('no ESC thrust estimate read from the bag')
else:
    sim_end = d.signals['position'].t[-1]
    # The sim log has no thrust setpoints: both come from the same telemetry messages.
    err = np.abs(est.values - sp.values) if sp.source == est.source else np.array([np.inf])
    if est.t[0] > 1.0 or est.t[-1] < sim_end - 1.0:
        fail.append('ESC telemetry from t %.2f to %.2f s, expected the flight (armed at 0.5 s, the log ends at %.2f s)'
                    % (est.t[0], est.t[-1], sim_end))
    if not np.median(err) < ESC_MEDIAN_ERROR_N:
        fail.append('ESC estimate - setpoint: median %.4f N, expected below %.3f N (setpoint from %s)'
                    % (np.median(err), ESC_MEDIAN_ERROR_N, sp.source))
    print('ESC telemetry: %d samples, t %.2f-%.2f s; |estimate - setpoint| median %.4f N, max %.4f N' %
          (est.t.size, est.t[0], est.t[-1], np.median(err), err.max()))
ref = d.signals.get('reference_position')
if ref is None or 'ros.bag' not in ref.source:
    fail.append('no reference read from the bag\'s flight status')
with open(os.path.join(out, 'index.md')) as f:
    md = f.read()
if '- **predictor**: no horizon or latency_estimate in this input' not in md:
    fail.append('index.md does not list the predictor as skipped')
if fail:
    print('\n'.join(fail)); sys.exit(1)
print('run folder: %d plots, every axes drawn; timing of %d nodes' % (len(made), len(nodes)))
PY
