#!/usr/bin/env bash
# No node's 1 kHz loop allocates after start-up (docs/realtime.md "The 1 kHz
# path does not allocate"): the five-node chain hovers (hover_calm.yaml, cut
# at 8 s of sim time, mid-hold) in lockstep and in realtime, every loop
# thread counting its heap allocations from 5 s of sim time on
# (count_allocations_from_s). Each node's timing file must show at least
# 5500 ticks and 0 allocations.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for mode in lockstep realtime; do
  mkdir -p "$work/$mode"
  rc=0
  timeout 300 roslaunch "$ROOT/launch/chain.launch" mode:="$mode" scenario:="$ROOT/config/scenarios/hover_calm.yaml" \
    duration:=8.0 timing_dir:="$work/$mode" count_allocations_from_s:=5.0 >"$work/$mode.log" 2>&1 || rc=$?
  /usr/bin/python3 - "$work/$mode" "$mode" "$rc" <<'PY' || { status=1; tail -20 "$work/$mode.log"; }
import json, os, sys
folder, mode, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
ok = True
for node in ('simulator', 'esc', 'attitude_controller', 'predictor', 'position_controller'):
    path = os.path.join(folder, node + '.json')
    if not os.path.exists(path):
        print('%s %s: no timing file (expected %s: the node did not end its loop)' % (mode, node, path)); ok = False; continue
    c = json.load(open(path))['counters']
    ticks, allocs = c.get('ticks', 0), c.get('allocations')
    if allocs is None or ticks < 5500:
        print('%s %s: allocation count not armed or run cut short (expected >= 5500 ticks and a count, got %d ticks, %s)'
              % (mode, node, ticks, allocs)); ok = False
    elif allocs != 0:
        print('%s %s: %d allocations in the loop after 5 s (expected 0)' % (mode, node, allocs)); ok = False
    else:
        print('%s %s: %d ticks, 0 allocations after 5 s' % (mode, node, ticks))
sys.exit(0 if ok else 1)
PY
done
exit $status
