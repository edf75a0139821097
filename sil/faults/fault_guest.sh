#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot (tools/fault-table, tests/sil/test_fault_bridge.sh):
# every row of a fault table, each a SIL flight with plant_node on vcan0, fc_node on vcan1
# and sil/nodes/can_fault_bridge the only path between them.
#   fault_guest.sh OUT BUILD ROWS_FILE
# ROWS_FILE: one row a line, "NAME MODE DURATION_S STATE_FORMAT BRIDGE_ARGS..." ('#' lines skipped;
# BRIDGE_ARGS "direct": no bridge, both nodes on vcan0).
# Per row: OUT/NAME/{plant_node,fc_node,bridge,plant_summary,exit_status}.json; OUT/guest_status
# gets "NAME EXIT".
set -u
out=$1 build=$2 rows=$3
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
log() { printf 'fault_guest: %s\n' "$*" >&2; }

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
    if [[ ${bridge_args:-} == direct ]]; then
        # The reference: both nodes on vcan0, no bridge.
        FC_SIL_RECORDER=none FC_SIL_STATE_FORMAT=$format FC_SIL_PLANT_ARGS="--log-every 0" \
            "$root/sil/run_sil" --guest-flight "$dir" "$mode" "$duration" "$build"
        echo "$name $? 0" >>"$out/guest_status"
        continue
    fi
    read -r -a args <<<"$bridge_args"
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
    FC_SIL_RECORDER=none FC_SIL_STATE_FORMAT=$format FC_SIL_PLANT_ARGS="--log-every 0" FC_SIL_FC_ARGS="--interface vcan1" \
        "$root/sil/run_sil" --guest-flight "$dir" "$mode" "$duration" "$build"
    rc=$?
    kill -TERM $bridge 2>/dev/null; wait $bridge; brc=$?
    ((brc == 0)) || log "row $name: bridge exit $brc: $(head -c 300 "$dir/bridge.err")"
    echo "$name $rc $brc" >>"$out/guest_status"
done <"$rows"
exit 0
