# shellcheck shell=bash
# Common environment for the quadrotor workspace scripts.  Source it, do not run it:
#     source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
#
# Defines:
#   ROOT                    absolute path of the repository / catkin workspace root
#   in_loopback_netns CMD…  runs CMD inside a fresh network namespace that only has
#                           loopback (with a multicast route), for root and other
#                           users alike (KESTREL_NO_NETNS=1: in the host namespace)
#   reexec_in_loopback_netns "$0" "$@"
#                           re-runs the calling script inside that namespace unless
#                           it already runs there; use as the first action of a script
#   log MSG…                prints "[script] MSG" to stderr

# --- workspace root --------------------------------------------------------
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)"
export ROOT

log() { printf '[%s] %s\n' "${KESTREL_SCRIPT_NAME:-$(basename "$0")}" "$*" >&2; }

# --- PATH: ROS tools need Debian's /usr/bin/python3, not a pyenv/venv python ---
_kestrel_path_front() {   # /usr/bin first, then the rest of PATH without duplicates
    local out="/usr/bin:/bin:/usr/sbin:/sbin" d parts
    IFS=: read -ra parts <<<"$PATH"
    for d in "${parts[@]}"; do
        [ -n "$d" ] || continue
        case ":$out:" in *":$d:"*) ;; *) out="$out:$d" ;; esac
    done
    export PATH="$out"
}
_kestrel_path_front
unset PYTHONHOME VIRTUAL_ENV 2>/dev/null || true

# --- ROS networking: everything stays on loopback -------------------------
export ROS_HOSTNAME=localhost
export ROS_MASTER_URI=http://localhost:11311
unset ROS_IP 2>/dev/null || true
# Keep ROS logs inside the workspace (ignored by git) unless the caller chose otherwise.
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROOT/logs/ros}"

# --- catkin devel space ------------------------------------------------------
if [ -f "$ROOT/devel/setup.bash" ]; then
    # catkin's setup scripts are not 'set -u' clean
    case $- in *u*) _kestrel_had_u=1; set +u ;; *) _kestrel_had_u=0 ;; esac
    # source from inside a function so that the caller's arguments ("$@") are
    # not handed on to catkin's setup script, which would parse them
    _kestrel_source_devel() {
        # shellcheck disable=SC1091
        source "$ROOT/devel/setup.bash"
    }
    _kestrel_source_devel
    unset -f _kestrel_source_devel
    [ "$_kestrel_had_u" = 1 ] && set -u
    unset _kestrel_had_u
    # setup.bash may prepend things; /usr/bin must still win over pyenv shims
    _kestrel_path_front
fi

# --- loopback-only network namespace ---------------------------------------
# KESTREL_NETNS is exported to the child: "loopback" inside the private namespace,
# "host" when running in the host namespace (disabled with KESTREL_NO_NETNS=1).
# Scripts use it to avoid re-executing themselves twice.  Root gets a network
# namespace (unshare -n); any other user a user namespace with one (unshare -rn:
# root there, with no more rights on the host than before).  The nodes refuse to
# start where an interface other than loopback is up unless the network is
# allowed (KESTREL_ALLOW_NETWORK=1; src/kestrel_nodes/.../network_containment.hpp),
# so the host namespace is for a trusted network only.
in_loopback_netns() {
    if [ "$#" -eq 0 ]; then
        echo "in_loopback_netns: no command given" >&2
        return 2
    fi
    if [ -n "${KESTREL_NETNS:-}" ]; then
        "$@"               # already decided (nested call): just run it
        return $?
    fi
    local how=(-n)
    [ "$(id -u)" -eq 0 ] || how=(-r -n)
    if [ "${KESTREL_NO_NETNS:-0}" = 1 ]; then
        log "KESTREL_NO_NETNS=1: running in the host network namespace; the nodes serve ROS" \
            "on its interfaces (KESTREL_ALLOW_NETWORK=1): use it on a trusted network only"
        export KESTREL_ALLOW_NETWORK=1
    elif unshare "${how[@]}" -- true 2>/dev/null; then
        KESTREL_NETNS=loopback unshare "${how[@]}" -- /bin/bash -c '
            set -e
            ip link set lo up
            ip link set lo multicast on
            ip route add 224.0.0.0/4 dev lo
            export KESTREL_NETNS_PID=$$    # the command keeps this pid after exec
            exec "$@"' in_loopback_netns "$@"
        return $?
    else
        log "cannot create a loopback-only network namespace (unshare ${how[*]} failed:" \
            "no user namespaces here?). To run on this host's network anyway, on a network" \
            "you trust, set KESTREL_NO_NETNS=1"
        return 2
    fi
    KESTREL_NETNS=host "$@"
}

reexec_in_loopback_netns() {
    # usage: reexec_in_loopback_netns "$0" "$@"   (returns only when already inside)
    local script="$1"; shift
    if [ -z "${KESTREL_NETNS:-}" ]; then
        in_loopback_netns /bin/bash "$script" "$@"
        exit $?
    fi
}

# Ends every process left in our private loopback namespace (everything there was
# started by this script tree), except the calling shell.  Acts only when called by
# the namespace's first process (the command given to in_loopback_netns); no-op
# elsewhere, e.g. in the host namespace or in a test script run inside.
netns_cleanup() {
    [ "${KESTREL_NETNS:-}" = loopback ] && [ "${KESTREL_NETNS_PID:-}" = "$$" ] || return 0
    local sig p n pids
    for sig in TERM TERM KILL; do
        pids=()
        for p in /proc/[0-9]*; do
            p="${p#/proc/}"
            [ "$p" = "$$" ] || [ "$p" = "$BASHPID" ] && continue
            [[ /proc/$p/ns/net -ef /proc/$$/ns/net ]] && pids+=("$p")
        done
        [ "${#pids[@]}" -eq 0 ] && return 0
        kill "-$sig" "${pids[@]}" 2>/dev/null || true
        for n in 1 2 3 4 5 6 7 8 9 10; do      # up to 2 s for them to go
            sleep 0.2
            local alive=0
            for p in "${pids[@]}"; do [ -e "/proc/$p" ] && alive=1 && break; done
            [ "$alive" = 0 ] && return 0
        done
    done
}

# Runs the five-node chain in lockstep on a scenario until its mission ends:
# lockstep_launch SCENARIO RESULT_FILE SIM_LOG LAUNCH_LOG [TIMEOUT_S]; returns
# roslaunch's exit status (124: timed out, default 600 s).
# Test hook, off by default: with KESTREL_TEST_KILL_NODE=NAME (simulator, esc,
# attitude, predictor, position) the NAME_node process this launch started is
# sent KESTREL_TEST_KILL_SIGNAL (default KILL; INT stops it as Ctrl-C does) by
# pid, KESTREL_TEST_KILL_AFTER_S seconds (default 1) after it started: a run
# cut short, which every equality test must reject.
lockstep_launch() {
    local rc pid killer=""
    rm -f "$2"
    timeout "${5:-600}" roslaunch "$ROOT/launch/chain.launch" mode:=lockstep scenario:="$1" exit_when_mission_ends:=true \
        result_file:="$2" sim_log:="$3" >"$4" 2>&1 &
    pid=$!
    if [ -n "${KESTREL_TEST_KILL_NODE:-}" ]; then
        _kestrel_kill_node_after "$pid" "$KESTREL_TEST_KILL_NODE" "${KESTREL_TEST_KILL_AFTER_S:-1}" &
        killer=$!
    fi
    rc=0
    wait "$pid" || rc=$?
    if [ -n "$killer" ]; then
        kill "$killer" 2>/dev/null || true
        wait "$killer" 2>/dev/null || true
    fi
    return "$rc"
}

# _kestrel_node_pids ROOT_PID NAME: the pids of the processes named NAME_node
# among the descendants of ROOT_PID.
_kestrel_node_pids() {
    local root="$1" node="$2" s p q line hops cmd
    local -A parent=()
    for s in /proc/[0-9]*/stat; do
        p="${s#/proc/}"
        p="${p%/stat}"
        { read -r line <"$s"; } 2>/dev/null || continue
        line="${line##*) }"            # the fields after "(comm) ": state ppid ...
        read -r _ q _ <<<"$line"
        parent[$p]="$q"
    done
    for p in "${!parent[@]}"; do
        q="$p"
        hops=0
        while [ -n "$q" ] && [ "$q" -gt 1 ] && [ "$hops" -lt 64 ]; do
            q="${parent[$q]:-}"
            hops=$((hops + 1))
            [ "$q" = "$root" ] || continue
            cmd="$({ tr '\0' '\n' <"/proc/$p/cmdline"; } 2>/dev/null | head -1 || true)"
            [ "$(basename -- "$cmd")" = "${node}_node" ] && echo "$p"
            break
        done
    done
}

# _kestrel_kill_node_after ROOT_PID NAME SECONDS: once NAME_node runs under
# ROOT_PID (polled for up to 120 s), waits SECONDS and kills it (test hook).
_kestrel_kill_node_after() {
    local root="$1" node="$2" pids="" i
    for ((i = 0; i < 1200; ++i)); do
        pids="$(_kestrel_node_pids "$root" "$node" || true)"
        [ -n "$pids" ] && break
        sleep 0.1
    done
    if [ -z "$pids" ]; then
        echo "[test hook] KESTREL_TEST_KILL_NODE=$node: no ${node}_node process started" >&2
        return 0
    fi
    sleep "$3"
    for i in $pids; do
        echo "[test hook] KESTREL_TEST_KILL_NODE=$node: SIG${KESTREL_TEST_KILL_SIGNAL:-KILL} to ${node}_node (pid $i) $3 s after it started" >&2
        kill -"${KESTREL_TEST_KILL_SIGNAL:-KILL}" "$i" 2>/dev/null || true
    done
}

# Flies a scenario through the five-node chain in lockstep until its mission
# ends (or its duration): lockstep_mission SCENARIO RESULT_FILE SIM_LOG LAUNCH_LOG.
# Returns 1, saying why and showing the launch log's tail, unless the run had
# its full length and ended cleanly (tests/integration/lockstep_run_check.py:
# roslaunch exit status 0, no node died, the mission result of the in-process
# batch run of the same scenario ('completed' for a mission-ended run), at
# least as many ticks as that batch run / the scenario's duration). The batch
# run's metrics are kept beside SIM_LOG (<SIM_LOG without .csv>.batch.json).
lockstep_mission() {
    local rc=0 brc=0 metrics="${3%.csv}.batch.json"
    lockstep_launch "$1" "$2" "$3" "$4" 600 || rc=$?
    "$ROOT/devel/lib/kestrel_runner/kestrel_batch" --scenario "$1" --metrics "$metrics" >"${metrics%.json}.log" 2>&1 || brc=$?
    /usr/bin/python3 "$ROOT/tests/integration/lockstep_run_check.py" --scenario "$1" --batch-metrics "$metrics" \
        --batch-status "$brc" --sim-log "$3" --result "$2" --launch-log "$4" --launch-status "$rc"
}
