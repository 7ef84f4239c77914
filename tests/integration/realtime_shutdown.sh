#!/usr/bin/env bash
# The five nodes in realtime mode with config/realtime_fifo.yaml (SCHED_FIFO
# when the test may have it: root, as scripts/test runs): every node logs
# the scheduling the kernel granted it, and every node ends on roslaunch's
# SIGINT, none needing the SIGTERM roslaunch escalates to when a node still
# runs 15 s after it. The simulator ending the run (its ~duration; the
# other four get SIGINT) and a Ctrl-C to roslaunch (all five get SIGINT),
# the latter also with every thread of every process at SCHED_FIFO (chrt).
# Before the ROS callback thread (docs/realtime.md "Shutdown"), roscpp's
# AsyncSpinner spun at SCHED_FIFO once ros::shutdown() began and starved the
# threads shutdown() waits for: two nodes never ended on SIGINT.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=("$ROOT/launch/chain.launch" mode:=realtime scenario:="$ROOT/config/scenarios/demo.yaml"
      realtime_file:="$ROOT/config/realtime_fifo.yaml")
nodes=(simulator esc attitude_controller predictor position_controller)
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1  # the nodes' start-up lines reach the log as they are written

check() {  # check LOG WHAT
  local log="$1" what="$2" fail=0 n
  for n in "${nodes[@]}"; do
    if ! grep -q "$n: scheduling " "$log"; then
      echo "$what: $n logged no 'scheduling ...' line (expected the granted scheduling at start)"; fail=1
    elif [ "$(id -u)" -eq 0 ] && ! grep -q "$n: scheduling fifo" "$log"; then
      echo "$what: $n runs without SCHED_FIFO as root: $(grep "$n: scheduling " "$log" | head -1)"; fail=1
    fi
  done
  if grep -E "escalating to SIG(TERM|KILL)" "$log"; then
    echo "$what: a node did not end on SIGINT (expected none of roslaunch's escalations)"; fail=1
  fi
  if [ "$fail" = 1 ]; then
    echo "--- $what: roslaunch log (last 40 lines)"; tail -40 "$log"; return 1
  fi
  echo "$what: all five nodes granted their scheduling and ended on SIGINT"
}

[ "$(id -u)" -eq 0 ] || echo "not root: SCHED_FIFO and the memory lock are refused; checking the fallback's shutdown"

# 1. The simulator ends the run after 4 s of flight; roslaunch stops the rest (required nodes).
timeout 300 roslaunch "${args[@]}" duration:=4 >"$work/duration.log" 2>&1 || true
check "$work/duration.log" "simulator ends the run"

# kill_tree PID: SIGKILL to PID and every process under it (a node left
# spinning at SCHED_FIFO would hold a core of the shared machine).
kill_tree() {
  local p q line pids=("$1") i=0
  local -A parent=()
  for p in /proc/[0-9]*; do
    { read -r line <"$p/stat"; } 2>/dev/null || continue
    line="${line##*) }"
    read -r _ q _ <<<"$line"
    parent[${p#/proc/}]="$q"
  done
  while [ "$i" -lt "${#pids[@]}" ]; do
    for p in "${!parent[@]}"; do [ "${parent[$p]}" = "${pids[$i]}" ] && pids+=("$p"); done
    i=$((i + 1))
  done
  kill -KILL "${pids[@]}" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
}

# Ctrl-C (SIGINT to roslaunch, which SIGINTs all five) once every node has
# started its loop: ctrl_c WHAT LOG [COMMAND PREFIX...].
ctrl_c() {
  local what="$1" log="$2" launch i n started rc=0
  shift 2
  "$@" roslaunch "${args[@]}" >"$log" 2>&1 &
  launch=$!
  for ((i = 0; i < 1200; ++i)); do
    started=0
    for n in "${nodes[@]}"; do grep -qs "$n: scheduling " "$log" && started=$((started + 1)); done
    [ "$started" -eq "${#nodes[@]}" ] && break
    kill -0 "$launch" 2>/dev/null || break
    sleep 0.1
  done
  if [ "$started" -ne "${#nodes[@]}" ]; then
    echo "$what: only $started of ${#nodes[@]} nodes logged their scheduling (expected all five before the SIGINT)"
    kill -INT "$launch" 2>/dev/null || true
    wait "$launch" || true
    tail -40 "$log"
    return 1
  fi
  sleep 2  # flying
  kill -INT "$launch" 2>/dev/null || true
  # roslaunch escalates after 15 s; a node spinning at SCHED_FIFO can starve roslaunch itself.
  timeout 60 tail --pid="$launch" -f /dev/null || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "$what: roslaunch still running 60 s after SIGINT (expected every node to end on it); killing it and its processes"
    kill_tree "$launch"
    tail -40 "$log"
    return 1
  fi
  wait "$launch" || true
  check "$log" "$what"
}

# 2. Ctrl-C.
ctrl_c "Ctrl-C" "$work/ctrl_c.log"

# 3. Ctrl-C with every thread of every process at SCHED_FIFO 50 (roslaunch
# under chrt, as a chrt launch prefix does): roscpp's own threads too, so a
# callback thread that spun during ros::shutdown() would starve them.
if [ "$(id -u)" -eq 0 ]; then
  ctrl_c "Ctrl-C, everything under chrt -f 50" "$work/ctrl_c_chrt.log" chrt -f 50
fi
