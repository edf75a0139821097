#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot (tools/fault-table, tests/sil/test_fault_bridge.sh):
# every row of a fault table, each a SIL flight with plant_node on vcan0, fc_node on vcan1
# and sil/nodes/can_fault_bridge the only path between them.
#   fault_guest.sh OUT BUILD ROWS_FILE
# ROWS_FILE: one row a line, "NAME MODE DURATION_S STATE_FORMAT BRIDGE_ARGS..." ('#' lines skipped;
# BRIDGE_ARGS "direct": no bridge, both nodes on vcan0).
# BRIDGE_ARGS may also hold guest actions, words starting with '@' (taken out before the bridge
# sees the rest), timed in wall seconds from the start of the row's flight:
#   @link-down=IFACE:AT_S:FOR_S        ip link set IFACE down at AT_S, up again FOR_S later
#                                      (vcan has no error counters and never goes bus-off: an
#                                      interface taken down and up is the closest it gets)
#   @kill=fc|plant:AT_S:RESTART_S[:DURATION_S]
#                                      SIGKILL fc_node or plant_node at AT_S and start it again
#                                      RESTART_S later with the same command line, --out NAME/restarted
#                                      (and --duration DURATION_S if given); RESTART_S < 0: no restart
# What the actions did, with their times: OUT/NAME/actions.txt ("SECONDS_SINCE_ROW_START WHAT").
# Per row: OUT/NAME/{plant_node,fc_node,bridge,plant_summary,exit_status}.json; OUT/guest_status
# gets "NAME EXIT".
set -u
out=$1 build=$2 rows=$3
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
log() { printf 'fault_guest: %s\n' "$*" >&2; }

# Seconds (microsecond resolution) since the row's start, from bash's own clock (no fork).
# note_at EPOCHREALTIME WHAT: a line of actions.txt (printf -v: no subshell, no fork).
note_at() {
    local t=${1//[!0-9]/} s
    t=$((10#$t - row_t0))
    printf -v s '%d.%06d' $((t / 1000000)) $((t % 1000000))
    shift
    printf '%s %s\n' "$s" "$*" >>"$dir/actions.txt"
}
note() { note_at "$EPOCHREALTIME" "$@"; }
# Sleeps in bash itself: sleep(1) is one fork+exec, tens of ms in UML, a second under load.
# A pipe nobody writes to (opened read-write: no blocking open; no /dev/fd for <(:) in the guest).
quiet_fifo=$(mktemp -u /tmp/nap.XXXXXX) && mkfifo "$quiet_fifo" && exec {quiet_fd}<>"$quiet_fifo" && rm -f "$quiet_fifo"
nap() { read -r -t "$1" -u "$quiet_fd" _; return 0; }
# Sleeps until AT_S seconds after the row's start.
sleep_until() {
    local at_us left_us now whole=${1%%.*} frac=000000
    [[ $1 == *.* ]] && frac=${1#*.}000000
    at_us=$((10#${whole:-0} * 1000000 + 10#${frac:0:6}))
    now=${EPOCHREALTIME//[!0-9]/}
    left_us=$((row_t0 + at_us - 10#$now))
    local frac_s
    printf -v frac_s '%06d' $((left_us % 1000000))
    ((left_us > 0)) && nap "$((left_us / 1000000)).$frac_s"
    return 0
}
# The pid of the running process named $1 (empty if none), with builtins only (an exec per
# process costs seconds in all inside user-mode Linux under load).
pid_of() {
    local p comm
    for p in /proc/[0-9]*; do
        comm=""
        read -r comm 2>/dev/null <"$p/comm"
        [[ $comm == "$1" ]] && { printf '%s' "${p#/proc/}"; return 0; }
    done
    return 1
}
# One row's guest actions, in the background while the flight runs (see the header). Their
# times count from the moment both nodes run (starting them takes seconds under load).
run_actions() {
    local a kind spec iface at for_s who restart dur pid i
    for ((i = 0; i < 600; i++)); do
        pid_of fc_node >/dev/null && pid_of plant_node >/dev/null && break
        nap 0.05
    done
    note "both nodes running (the action times count from here)"
    row_t0=${EPOCHREALTIME//[!0-9]/}
    row_t0=$((10#$row_t0))
    for a in "$@"; do
        kind=${a%%=*} spec=${a#*=}
        case $kind in
            @link-down)
                IFS=: read -r iface at for_s <<<"$spec"
                # One ip process, started now, reads both commands from a pipe: starting ip
                # took up to a second here under load, its commands take milliseconds.
                local fifo=$dir/.ip_batch
                rm -f "$fifo"; mkfifo "$fifo"
                ip -force -batch - <"$fifo" >>"$dir/actions.ip.log" 2>&1 &
                local ip_pid=$!
                exec {ip_fd}>"$fifo"
                sleep_until "$at"
                local t_down=$EPOCHREALTIME t_up
                printf 'link set %s down\n' "$iface" >&"$ip_fd"
                nap "$for_s"
                t_up=$EPOCHREALTIME
                printf 'link set %s up\n' "$iface" >&"$ip_fd"
                exec {ip_fd}>&-
                note_at "$t_down" "down $iface"
                note_at "$t_up" "up $iface"
                wait "$ip_pid" && note "ip done" || note "ip failed: $(head -c 200 "$dir/actions.ip.log")"
                rm -f "$fifo"
                ;;
            @kill)
                IFS=: read -r who at restart dur <<<"$spec"
                local exe=fc_node
                [[ $who == plant ]] && exe=plant_node
                sleep_until "$at"
                pid=$(pid_of "$exe")
                [[ -n $pid ]] || { note "kill $who: no $exe running"; continue; }
                local -a cmd=()
                mapfile -d '' cmd <"/proc/$pid/cmdline"
                kill -KILL "$pid" && note "killed $who $pid" || note "kill $who $pid failed"
                [[ ${restart:0:1} == - ]] && continue
                for ((i = 0; i < ${#cmd[@]}; i++)); do
                    [[ ${cmd[i]} == --out ]] && cmd[i + 1]=$dir/restarted
                    [[ ${cmd[i]} == --duration && -n ${dur:-} ]] && cmd[i + 1]=$dur
                done
                mkdir -p "$dir/restarted"
                nap "$restart"
                "${cmd[@]}" >"$dir/restarted/$exe.out" 2>"$dir/restarted/$exe.err" &
                note "restarted $who $!"
                wait $!
                note "restarted $who exit $?"
                ;;
            *) note "unknown action $a" ;;
        esac
    done
}

# The flight controller's own interface (with_vcan made vcan0, the plant's).
if ! ip link show vcan1 >/dev/null 2>&1; then
    ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up || { log "cannot create vcan1"; exit 1; }
fi
# vcan0 carries the CAN FD state: both interfaces need the FD MTU.
ip link set vcan0 mtu 72 2>/dev/null || true

while read -r name mode duration format bridge_args; do
    [[ -z ${name:-} || $name == \#* ]] && continue
    dir=$out/$name
    rm -rf "$dir"; mkdir -p "$dir"
    log "row $name: $mode ${duration}s state $format bridge $bridge_args"
    read -r -a words <<<"$bridge_args"
    args=() actions=()
    for w in "${words[@]}"; do
        if [[ $w == @* ]]; then actions+=("$w"); else args+=("$w"); fi
    done
    actions_pid=""
    start_actions() {
        row_t0=${EPOCHREALTIME//[!0-9]/}
        row_t0=$((10#$row_t0))
        ((${#actions[@]})) || return 0
        run_actions "${actions[@]}" &
        actions_pid=$!
    }
    end_actions() {
        [[ -n $actions_pid ]] || return 0
        wait "$actions_pid"
        # Whatever happened, the interfaces are up for the next row.
        ip link set vcan0 up 2>/dev/null; ip link set vcan1 up 2>/dev/null
    }
    if [[ ${args[*]:-} == direct ]]; then
        # The reference: both nodes on vcan0, no bridge.
        start_actions
        FC_SIL_RECORDER=none FC_SIL_STATE_FORMAT=$format FC_SIL_PLANT_ARGS="--log-every 0" \
            "$root/sil/run_sil" --guest-flight "$dir" "$mode" "$duration" "$build"
        rc=$?
        end_actions
        echo "$name $rc 0" >>"$out/guest_status"
        continue
    fi
    "$build/sil/nodes/can_fault_bridge" --plant-interface vcan0 --fc-interface vcan1 --out "$dir/bridge.json" \
        "${args[@]}" 2>"$dir/bridge.err" &
    bridge=$!
    # Both of the bridge's sockets bound (they show in the receive lists) before the nodes start.
    ok=0
    for ((i = 0; i < 250; i++)); do
        grep -q "^ *vcan1 " /proc/net/can/rcvlist_all 2>/dev/null && grep -q "^ *vcan0 " /proc/net/can/rcvlist_all 2>/dev/null && { ok=1; break; }
        kill -0 $bridge 2>/dev/null || break
        sleep 0.02
    done
    if ((ok == 0)); then
        log "row $name: the bridge did not start: $(head -c 300 "$dir/bridge.err")"
        kill $bridge 2>/dev/null; wait $bridge 2>/dev/null
        echo "$name 125" >>"$out/guest_status"
        continue
    fi
    start_actions
    FC_SIL_RECORDER=none FC_SIL_STATE_FORMAT=$format FC_SIL_PLANT_ARGS="--log-every 0" FC_SIL_FC_ARGS="--interface vcan1" \
        "$root/sil/run_sil" --guest-flight "$dir" "$mode" "$duration" "$build"
    rc=$?
    end_actions
    kill -TERM $bridge 2>/dev/null; wait $bridge; brc=$?
    ((brc == 0)) || log "row $name: bridge exit $brc: $(head -c 300 "$dir/bridge.err")"
    echo "$name $rc $brc" >>"$out/guest_status"
done <"$rows"
exit 0
