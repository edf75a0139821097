#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot for tests/sil/test_node_restart.sh.
#   node_restart_guest.sh OUT BUILD
# The commanded flight R (fc_node --flight commanded, plant --start-on-ground, still air,
#    lockstep): arm, takeoff to 1.5 m, hover (ground_station), fc_node SIGKILLed, started
#    again 1 s later with the same command line (--out R/restarted), 4 s of its uptime. The plant's
#    resends cover 2.1 s of wall time; if the restarted node takes longer to come up, the plant
#    ticks on without commands and its ESC timeout stops the rotors.
set -u
# shellcheck source=tests/sil/vcan_guest.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_guest.sh" "$@"  # out, build, ROOT_DIR, fc, plant, gs, log, nap, wait_bound
# fc_node (commanded, no --param-store) is bound once its two filters are listed.

log "flight R: commanded hover, fc_node killed and started again"
mkdir -p "$out/R/restarted"
"$fc" --duration 600 --out "$out/R" & f=$!
wait_bound 2 || log "fc_node did not bind"
# --link-lost-exit-s 20: the plant runs on after its ESC timeout (fc_node took seconds to start
# here under load; the default 0.5 s would end the plant's run before the restarted node is up).
"$plant" --start-on-ground --disturbance-amplitude-scale 0 --link-lost-exit-s 20 --duration 600 --log-every 5 \
    --out "$out/R" & p=$!
"$gs" --out "$out/R/gs_hover.json" --script "$ROOT_DIR/tests/sil/node_restart_hover.gs" >"$out/R/gs_hover.log"
echo "R_gs_hover $?" >>"$out/guest_status"
kill -KILL $f; wait $f 2>/dev/null
echo "R_killed $EPOCHREALTIME" >>"$out/guest_status"
nap 1
"$fc" --duration 600 --out "$out/R/restarted" & f=$!
echo "R_restarted $EPOCHREALTIME" >>"$out/guest_status"
wait_bound 2 || log "the restarted fc_node did not bind"
# Disarmed from its start, and so it stays: nothing but an arm command arms it.
"$gs" --out "$out/R/gs_after.json" --run "wait-mode disarmed 10; wait-node-s 4" >"$out/R/gs_after.log"
echo "R_gs_after $?" >>"$out/guest_status"
kill -TERM $p; wait $p; echo "R_plant $?" >>"$out/guest_status"
wait $f; echo "R_fc $?" >>"$out/guest_status"
exit 0
