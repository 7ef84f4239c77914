#!/usr/bin/env bash
# Two lockstep runs of the demo mission must give identical state logs
# (every tick: position, velocity, attitude, rates, rotor speeds, commands).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for run in 1 2; do
  timeout 300 roslaunch "$ROOT/launch/chain.launch" mode:=lockstep \
    scenario:="$ROOT/config/scenarios/demo.yaml" exit_when_mission_ends:=true \
    result_file:="$work/result$run.txt" sim_log:="$work/state$run.csv" > "$work/launch$run.log" 2>&1 || true
  if ! grep -q '^completed' "$work/result$run.txt" 2>/dev/null; then
    echo "run $run: mission did not complete (expected 'completed', got: $(cat "$work/result$run.txt" 2>/dev/null || echo nothing))"
    tail -20 "$work/launch$run.log"
    exit 1
  fi
done
lines=$(wc -l < "$work/state1.csv")
if cmp -s "$work/state1.csv" "$work/state2.csv"; then
  echo "identical state logs: $lines lines"
else
  echo "state logs differ (expected identical): first difference:"
  diff "$work/state1.csv" "$work/state2.csv" | head -4
  exit 1
fi
