#!/usr/bin/env bash
# The end of a mission is quiet: the lockstep demo mission (launch/demo.launch,
# as scripts/demo runs it, mode:=lockstep), held 10 s of sim time after it
# ends, then ended as scripts/demo ends it (SIGINT once the result is
# written). After "mission completed": no WARN or ERROR, no red "REQUIRED
# process has died", and no line logged per tick (at most the nodes' exit
# summaries); the result says completed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1
roslaunch "$ROOT/launch/demo.launch" mode:=lockstep rviz:=false result_file:="$work/result.txt" \
    >"$work/launch.log" 2>&1 </dev/null &
launch=$!
for ((i = 0; i < 1200; ++i)); do
  [ -s "$work/result.txt" ] && break
  kill -0 "$launch" 2>/dev/null || break
  sleep 0.1
done
[ -s "$work/result.txt" ] || { echo "no result file after 120 s (expected the demo mission to end)"; tail -30 "$work/launch.log"; exit 1; }
# 10 s of sim time in hold after the end (lockstep: about 1 s of wall time).
end_t=$(grep -o 'mission completed at t = [0-9.]*' "$work/launch.log" | grep -o '[0-9.]*$')
for ((i = 0; i < 600; ++i)); do
  now=$(timeout 5 rostopic echo -n1 /clock/clock/secs 2>/dev/null | head -1 || echo 0)
  awk -v n="${now:-0}" -v e="$end_t" 'BEGIN{exit !(n >= e + 10)}' && break
  sleep 0.1
done
kill -INT "$launch"
wait "$launch" || true
fail=0
[ "$(head -n1 "$work/result.txt")" = completed ] || { echo "result: $(head -n1 "$work/result.txt") (expected completed)"; fail=1; }
after=$(awk '/mission completed/{f=1; next} f' "$work/launch.log" | sed 's/\x1b\[[0-9;]*m//g')
if grep -E 'WARN|ERROR|REQUIRED process' <<<"$after"; then
  echo "the lines above were logged after the mission ended (expected none)"; fail=1
fi
# Per-tick logging would be hundreds of lines in 10 s; the nodes' exit
# summaries and roslaunch's shutdown are about twenty.
lines=$(grep -c . <<<"$after" || true)
if [ "$lines" -gt 40 ]; then
  echo "$lines lines after the mission ended (expected at most 40: exit summaries and shutdown)"
  grep -v 'timing:' <<<"$after" | sort | uniq -c | sort -rn | head -5
  fail=1
fi
[ "$fail" = 0 ] || { echo "--- roslaunch log (last 30 lines)"; tail -30 "$work/launch.log"; exit 1; }
echo "mission completed at t = $end_t s; $lines lines after it in 10 s of hold and the shutdown, none WARN, ERROR or red"
