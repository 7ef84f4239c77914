#!/usr/bin/env bash
# Containment (docs/safety.md, "The network"): with the shipped settings
# nothing sent from another host reaches a node, and no node's ROS server
# answers there. Two network namespaces joined by a veth pair: this one
# ("A", 10.77.0.1) and "B" (10.77.0.2, a multicast route on its veth), B
# playing the other host on the LAN. Needs root (namespaces and the veth);
# scripts/test runs it inside its own loopback namespace.
#  1. roslaunch in A, whose veth is up: every node refuses to start, naming
#     the interface and what to do.
#  2. scripts/launch from A (the chain in a loopback namespace of its own,
#     "C"): LCM from B to every link's group and port, multicast and
#     unicast, reaches no node; no port a node listens on answers from B;
#     the same LCM probe sent inside C on one link is refused and counted
#     by its receiver exactly (the probe does reach a node when it can).
#  3. allow_network:=true in A (a trusted network): the nodes' ROS servers
#     answer from B, as documented, but LCM from B still reaches no node
#     (joined and sent on loopback only), while the probe on A's lo does.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
if [ "$(id -u)" -ne 0 ]; then echo "containment: needs root for the veth pair (skipped: not run as root)"; exit 0; fi
[ "${KESTREL_NETNS:-}" = loopback ] || { echo "containment: run it inside scripts/test's namespace (KESTREL_NETNS=loopback)"; exit 1; }
work=$(mktemp -d)
probe=(/usr/bin/python3 "$ROOT/tests/integration/containment_probe.py")
links="$ROOT/config/links.yaml"
scenario="$ROOT/config/scenarios/hover_calm.yaml"
nodes=(simulator esc attitude_controller predictor position_controller)
unshare -n sleep 600 & b_pid=$!
cleanup() { kill "$b_pid" 2>/dev/null || true; ip link del kva 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
sleep 0.2
ip link add kva type veth peer name kvb netns "$b_pid"
ip addr add 10.77.0.1/24 dev kva
ip link set kva up
nsenter -t "$b_pid" -n sh -c 'ip link set lo up; ip addr add 10.77.0.2/24 dev kvb; ip link set kvb up; ip route add 224.0.0.0/4 dev kvb'
in_b() { nsenter -t "$b_pid" -n "$@"; }  # B reaching A at all is shown by check 3
fail=0

# What a node refused: "refused undecodable" from its timing report (a probe
# message, too short for its link, counts in both).
refused_of() {  # refused_of TIMING_DIR NODE
  /usr/bin/python3 - "$1/$2.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))['counters']
print(c.get('refused', 0), c.get('undecodable', 0))
PY
}
# Waits until all five nodes run (their processes exist and their loops started).
wait_for_nodes() {  # wait_for_nodes LOG
  local i n up
  for ((i = 0; i < 600; ++i)); do
    up=0
    for n in "${nodes[@]}"; do grep -qs "$n: vehicle " "$1" && up=$((up + 1)); done
    [ "$up" -eq "${#nodes[@]}" ] && { sleep 1; return 0; }
    sleep 0.1
  done
  echo "containment: only $up of ${#nodes[@]} nodes started (log $1):"; tail -30 "$1"; return 1
}
# Ports the chain's node processes listen on, from inside their namespace.
node_ports() {  # node_ports PID_IN_THAT_NAMESPACE
  nsenter -t "$1" -n ss -ltnpH | grep -E '"(simulator|esc|attitude|predictor|position)_node"' |
    awk '{n=split($4,a,":"); print a[n]}' | sort -u
}
check_counts() {  # check_counts WHAT TIMING_DIR EXPECTED_PREDICTOR
  local n got want
  for n in "${nodes[@]}"; do
    if [ ! -f "$2/$n.json" ]; then echo "$1: $n wrote no timing report (did it run to the end?)"; fail=1; continue; fi
    got=$(refused_of "$2" "$n")
    want="0 0"; [ "$n" = predictor ] && want="$3 $3"
    if [ "$got" != "$want" ]; then
      echo "$1: $n refused / undecodable $got, expected $want (the probe inside the chain's namespace only)"; fail=1
    fi
  done
}
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1

# 1. Shipped launch file, A's veth up.
timeout 120 roslaunch "$ROOT/launch/chain.launch" scenario:="$scenario" duration:=5 >"$work/1.log" 2>&1 || true
# roslaunch ends the launch when the (required) simulator exits: the nodes it
# started by then must each have refused, none may have run.
started=0
for n in "${nodes[@]}"; do
  grep -q "process\[ardrone/$n-[0-9]*\]: started" "$work/1.log" || continue
  started=$((started + 1))
  if ! grep -q "\[FATAL\] $n: refusing to start: this network namespace reaches beyond this host (interfaces kva up)" "$work/1.log"; then
    echo "1: $n did not refuse to start with kva up (expected the FATAL naming the interface)"; fail=1
  fi
  if grep -q "$n: vehicle " "$work/1.log"; then echo "1: $n read its configuration (ran) with kva up"; fail=1; fi
done
grep -q "\[FATAL\] simulator: refusing to start" "$work/1.log" || { echo "1: the simulator did not refuse"; fail=1; }
if pgrep -f "kestrel_nodes/(simulator|esc|attitude|predictor|position)_node" >/dev/null; then
  echo "1: a node process still runs after refusing"; fail=1
fi
[ "$fail" = 0 ] && echo "1: the $started nodes roslaunch started all refused to start with kva up"

# 2. scripts/launch: the chain in a loopback namespace of its own.
mkdir -p "$work/t2"
( unset KESTREL_NETNS KESTREL_NETNS_PID; exec "$ROOT/scripts/launch" "$ROOT/launch/chain.launch" \
    scenario:="$scenario" duration:=60 timing_dir:="$work/t2" ) >"$work/2.log" 2>&1 &
launch=$!
wait_for_nodes "$work/2.log"
sim=$(pgrep -f "kestrel_nodes/simulator_node" | head -1)
mapfile -t ports < <(node_ports "$sim")
[ "${#ports[@]}" -ge 5 ] || { echo "2: found ${#ports[@]} listening ports of the nodes (expected XML-RPC and TCPROS of each)"; fail=1; }
in_b "${probe[@]}" lcm "$links" ardrone 50 --unicast 10.77.0.1 >/dev/null
answered=$(in_b "${probe[@]}" ros 10.77.0.1 "${ports[@]}" | grep -c answered || true)
[ "$answered" = 0 ] || { echo "2: $answered of the nodes' ${#ports[@]} ports answered from B (expected none)"; fail=1; }
nsenter -t "$sim" -n "${probe[@]}" lcm "$links" ardrone 5 --only mocap --lo >/dev/null
wait "$launch" || true
check_counts 2 "$work/t2" 5
[ "$fail" = 0 ] && echo "2: scripts/launch: nothing from B reached a node (${#ports[@]} ports closed to B); the probe inside was refused 5 of 5"

# 3. allow_network:=true in A.
mkdir -p "$work/t3"
timeout 300 roslaunch "$ROOT/launch/chain.launch" scenario:="$scenario" duration:=60 timing_dir:="$work/t3" \
    allow_network:=true >"$work/3.log" 2>&1 &
launch=$!
wait_for_nodes "$work/3.log"
mapfile -t ports < <(node_ports $$)
in_b "${probe[@]}" lcm "$links" ardrone 50 --unicast 10.77.0.1 >/dev/null
answered=$(in_b "${probe[@]}" ros 10.77.0.1 "${ports[@]}" | grep -c answered || true)
[ "$answered" -ge 5 ] || { echo "3: only $answered of the nodes' ${#ports[@]} ports answered from B with allow_network:=true (expected all: that is what it allows)"; fail=1; }
"${probe[@]}" lcm "$links" ardrone 5 --only mocap --lo >/dev/null
wait "$launch" || true
check_counts 3 "$work/t3" 5
[ "$fail" = 0 ] && echo "3: allow_network: ROS answered from B on $answered ports, LCM from B reached no node; the probe on lo was refused 5 of 5"
if [ "$fail" != 0 ]; then
  for f in 1 2 3; do echo "--- roslaunch log $f (last 25 lines)"; tail -25 "$work/$f.log"; done
  exit 1
fi
echo "containment: all three checks hold"
