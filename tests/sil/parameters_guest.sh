#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot for tests/sil/test_parameters.sh: fc_node --flight
# commanded --param-store (lockstep) and ground_station's param steps, then a restart of
# fc_node with the same store. Usage: parameters_guest.sh OUT BUILD
set -u
# shellcheck source=tests/sil/vcan_guest.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_guest.sh" "$@"  # out, build, ROOT_DIR, fc, plant, gs, log, wait_bound
store=$out/params.bin
# fc_node --param-store is bound once its 5 filters are listed (state, commands, GetNodeInfo,
# GetSet, ExecuteOpcode).
rm -f "$store"

log "run 1: list, get, set, bad inputs (no state, disarmed); then with the plant: armed refusals, save"
mkdir -p "$out/r1"
"$fc" --param-store "$store" --duration 600 --out "$out/r1" & f=$!
wait_bound 5 || log "fc_node did not bind"
grep "^ *vcan0 " /proc/net/can/rcvlist_fil >"$out/r1/rcvlist_fil.txt" 2>/dev/null
timeout 120 "$gs" --out "$out/r1/gs_disarmed.json" --script "$ROOT_DIR/tests/sil/parameters_disarmed.gs" >"$out/r1/gs_disarmed.log"
echo "r1_gs_disarmed $?" >>"$out/guest_status"
"$plant" --start-on-ground --duration 600 --log-every 5 --out "$out/r1" & p=$!
timeout 120 "$gs" --out "$out/r1/gs_armed.json" --script "$ROOT_DIR/tests/sil/parameters_armed.gs" >"$out/r1/gs_armed.log"
echo "r1_gs_armed $?" >>"$out/guest_status"
kill -TERM $p; wait $p; echo "r1_plant $?" >>"$out/guest_status"
wait $f; echo "r1_fc $?" >>"$out/guest_status"
cp "$store" "$out/r1/params_after_run1.bin" 2>/dev/null

log "run 2: fc_node restarted with the same store: the saved values read back and flown"
mkdir -p "$out/r2"
"$fc" --param-store "$store" --duration 600 --out "$out/r2" & f=$!
wait_bound 5 || log "fc_node did not bind"
"$plant" --start-on-ground --duration 600 --log-every 5 --out "$out/r2" & p=$!
timeout 120 "$gs" --out "$out/r2/gs.json" --script "$ROOT_DIR/tests/sil/parameters_restart.gs" >"$out/r2/gs.log"
echo "r2_gs $?" >>"$out/guest_status"
kill -TERM $p; wait $p; echo "r2_plant $?" >>"$out/guest_status"
wait $f; echo "r2_fc $?" >>"$out/guest_status"
exit 0
