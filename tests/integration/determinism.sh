#!/usr/bin/env bash
# Two lockstep runs of the demo mission must give identical state logs
# (every tick: position, velocity, attitude, rates, rotor speeds, commands).
# Each run must fly the whole mission ('completed', as many ticks as the
# batch run of the same scenario) and end cleanly (lockstep_mission).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for run in 1 2; do
  lockstep_mission "$ROOT/config/scenarios/demo.yaml" "$work/result$run.txt" "$work/state$run.csv" "$work/launch$run.log"
done
lines=$(wc -l < "$work/state1.csv")
if cmp -s "$work/state1.csv" "$work/state2.csv"; then
  echo "identical state logs: $lines lines"
else
  echo "state logs differ (expected identical): first difference:"
  diff "$work/state1.csv" "$work/state2.csv" | head -4
  exit 1
fi
