#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot for tests/sil/test_flight_modes.sh: the commanded
# flights of fc_node (--flight commanded, the default), scripted with ground_station, against
# plant_node standing on the ground (--start-on-ground), lockstep. Usage: flight_modes_guest.sh OUT BUILD
set -u
# shellcheck source=tests/sil/vcan_guest.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_guest.sh" "$@"  # out, build, ROOT_DIR, fc, plant, gs, log, wait_bound

# start_fc ARGS...: fc_node with ARGS in the background ($f), bound before the flight goes on.
# fc_node (commanded, no --param-store) is bound once its two filters are listed.
start_fc() {
    "$fc" "$@" & f=$!
    wait_bound 2 || log "fc_node did not bind"
}

# fly NAME SCRIPT: the ground station flies tests/sil/SCRIPT.gs against fc_node $f and
# plant_node $p (PLANT_PID: for the scripts that signal the plant), then the plant is stopped
# and fc_node's own end awaited; the exit statuses go to guest_status as NAME_gs, NAME_plant
# and NAME_fc.
fly() {
    PLANT_PID=$p "$gs" --out "$out/$1/gs.json" --script "$ROOT_DIR/tests/sil/$2.gs" >"$out/$1/gs.log"
    echo "${1}_gs $?" >>"$out/guest_status"
    kill -TERM $p; wait $p; echo "${1}_plant $?" >>"$out/guest_status"
    wait $f; echo "${1}_fc $?" >>"$out/guest_status"
}

# --- Flight M: the mission under the paper's disturbances (the plant's default scenario).
log "flight M: arm refused, arm, takeoff, hover, helix, land, touchdown; arm, takeoff, kill"
mkdir -p "$out/m"
start_fc --duration 600 --out "$out/m"
# Before any state: the arm must be refused with the reason.
"$gs" --out "$out/m/gs_before_state.json" --run "arm; expect state-stale" >"$out/m/gs_before_state.log"
echo "m_gs_before $?" >>"$out/guest_status"
"$plant" --start-on-ground --duration 600 --log-every 5 --out "$out/m" & p=$!
fly m flight_modes_mission

# --- Flight S: state loss in hover, in still air (the paper's disturbances off: the open-loop
# descent is bounded only without disturbance torques, docs/flight-modes.md §3).
log "flight S: state loss in hover (still air), failsafe descent, no re-arm"
mkdir -p "$out/s"
start_fc --duration 600 --out "$out/s"
"$plant" --start-on-ground --sensor-fault-on-signal --disturbance-amplitude-scale 0 --duration 600 --log-every 5 \
    --out "$out/s" & p=$!
fly s flight_modes_state_loss

# --- Flight L: the ground station's link lost in hover (the paper's disturbances), back during
# the hold, lost again: hold, land, touchdown. --param-store (a fresh file: the parameters'
# defaults, the flight configuration): fm.link_hold_s set to 3 s on the ground.
log "flight L: link lost in hover -> failsafe-hold, back -> hover, lost -> hold 3 s, land, touchdown"
mkdir -p "$out/l"
start_fc --duration 600 --param-store "$out/l/params.bin" --out "$out/l"
"$plant" --start-on-ground --duration 600 --log-every 5 --out "$out/l" & p=$!
fly l flight_modes_link_loss

# --- Flight P: fc_node on its estimator (the plant's RawIMU and MocapPose), the pose lost in
# hover (SIGUSR1: plant_node --pose-fault-on-signal), still air as in docs/flight-modes.md 3b's
# asserted runs: the attitude-held descent, touchdown from the accelerometer, no re-arm.
log "flight P: estimator, pose lost in hover (still air), attitude-held descent, touchdown, no re-arm"
mkdir -p "$out/p"
start_fc --duration 600 --config flight --state-source estimator --out "$out/p"
"$plant" --start-on-ground --state-source estimator --seed 1 --disturbance-amplitude-scale 0 --pose-fault-on-signal \
    --duration 600 --log-every 1 --out "$out/p" & p=$!
fly p flight_modes_pose_loss

# --- Flight E: the boot's faults and their acknowledge, the ESCs' esc.Status (silent for the
# first 2 s) and RestartNode.
log "flight E: arm refused for the boot's faults, acknowledged; refused without esc.Status; RestartNode"
mkdir -p "$out/e"
start_fc --duration 600 --boot-faults both --param-store "$out/e/params.bin" --out "$out/e"
"$plant" --start-on-ground --esc-status-from-s 2 --duration 600 --log-every 0 --out "$out/e" & p=$!
fly e flight_modes_esc_restart
exit 0
