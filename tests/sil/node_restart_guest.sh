#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot for tests/sil/test_node_restart.sh.
#   node_restart_guest.sh OUT BUILD
# The commanded flight R (fc_node --flight commanded, plant --start-on-ground, still air,
#    lockstep): arm, takeoff to 1.5 m, hover (ground_station), fc_node SIGKILLed, started
#    again 1 s later with the same command line (--out R/restarted), 4 s of its uptime. The plant's
#    resends cover 2.1 s of wall time; if the restarted node takes longer to come up, the plant
#    ticks on without commands and its ESC timeout stops the rotors.
set -u
out=$1 build=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
fc=$build/firmware/app/linux/fc_node plant=$build/sil/nodes/plant_node gs=$build/sil/nodes/ground_station
log() { printf 'node_restart_guest: %s\n' "$*" >&2; }
# A pipe nobody writes to (opened read-write: no blocking open; no /dev/fd for <(:) in the guest).
quiet_fifo=$(mktemp -u /tmp/nap.XXXXXX) && mkfifo "$quiet_fifo" && exec {quiet_fd}<>"$quiet_fifo" && rm -f "$quiet_fifo"
nap() { read -r -t "$1" -u "$quiet_fd" _; return 0; }
# Until fc_node's socket is bound (its filters listed), at most 5 s.
wait_bound() {
    local i
    for ((i = 0; i < 100; i++)); do
        (($(grep -c "^ *vcan0 " /proc/net/can/rcvlist_fil 2>/dev/null) >= 2)) && return 0
        nap 0.05
    done
    return 1
}

log "flight R: commanded hover, fc_node killed and started again"
mkdir -p "$out/R/restarted"
"$fc" --duration 600 --out "$out/R" & f=$!
wait_bound || log "fc_node did not bind"
# --link-lost-exit-s 20: the plant runs on after its ESC timeout (fc_node took seconds to start
# here under load; the default 0.5 s would end the plant's run before the restarted node is up).
"$plant" --start-on-ground --disturbance-amplitude-scale 0 --link-lost-exit-s 20 --duration 600 --log-every 5 \
    --out "$out/R" & p=$!
"$gs" --out "$out/R/gs_hover.json" --script "$root/tests/sil/node_restart_hover.gs" >"$out/R/gs_hover.log"
echo "R_gs_hover $?" >>"$out/guest_status"
kill -KILL $f; wait $f 2>/dev/null
echo "R_killed $EPOCHREALTIME" >>"$out/guest_status"
nap 1
"$fc" --duration 600 --out "$out/R/restarted" & f=$!
echo "R_restarted $EPOCHREALTIME" >>"$out/guest_status"
wait_bound || log "the restarted fc_node did not bind"
# Disarmed from its start, and so it stays: nothing but an arm command arms it.
"$gs" --out "$out/R/gs_after.json" --run "wait-mode disarmed 10; wait-node-s 4" >"$out/R/gs_after.log"
echo "R_gs_after $?" >>"$out/guest_status"
kill -TERM $p; wait $p; echo "R_plant $?" >>"$out/guest_status"
wait $f; echo "R_fc $?" >>"$out/guest_status"
exit 0
