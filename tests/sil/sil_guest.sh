#!/usr/bin/env bash
# Runs inside ONE sil/vcan/with_vcan boot for tests/sil/test_sil.sh: every flight of the
# SIL test on the same vcan0. Usage: sil_guest.sh OUT BUILD
set -u
out=$1 build=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# fc_node flies the paper's experiment in every flight here (it arms itself, as these cases expect).
fc=("$build/firmware/app/linux/fc_node" --flight paper-experiment)
plant=$build/sil/nodes/plant_node
log() { printf 'sil_guest: %s\n' "$*" >&2; }

# (a) 30 s lockstep, recorded by can_record: what ./tools/sim flies
log "flight a: 30 s lockstep, can_record"
FC_SIL_RECORDER=can_record "$root/sil/run_sil" --guest-flight "$out/a" lockstep 30 "$build"
echo "a $?" >>"$out/guest_status"

# (f) the recording replays: canplayer sends flight (a)'s can.log back onto vcan0 (as fast
# as it can, -t), candump records it
log "f: canplayer replays the recording"
mkdir -p "$out/f"
# recorded by candump itself: can_record's format must be candump's, line for line
candump -L -r 67108864 vcan0 >"$out/f/replayed.log" 2>"$out/f/recorder.err" & rec=$!
for ((i = 0; i < 250; i++)); do grep -q "^ *vcan0 " /proc/net/can/rcvlist_all 2>/dev/null && break; sleep 0.02; done
canplayer -t -I "$out/a/can.log" vcan0=vcan0 2>"$out/f/player.err"
echo "f_player $?" >>"$out/guest_status"
last=-1
for ((i = 0; i < 300; i++)); do  # let candump drain its socket buffer
    now=$(stat -c %s "$out/f/replayed.log" 2>/dev/null || echo 0)
    [[ $now == "$last" ]] && break
    last=$now; sleep 0.2
done
kill -INT $rec; wait $rec; echo "f_record 0" >>"$out/guest_status"

# (d) the same flight recorded by candump in this kernel
log "flight d: 30 s lockstep, candump"
FC_SIL_RECORDER=candump "$root/sil/run_sil" --guest-flight "$out/d" lockstep 30 "$build"
echo "d $?" >>"$out/guest_status"

# (e) lockstep under load: two CPU hogs in the guest delay both nodes (as a busy CI host
# does), so the plant's command waits time out and it resends samples
log "flight e: 10 s lockstep with two CPU hogs"
mkdir -p "$out/e"
( while :; do :; done ) & hog1=$!
( while :; do :; done ) & hog2=$!
"$plant" --duration 10 --out "$out/e" --log-every 5 & p=$!
"${fc[@]}" --duration 10 --out "$out/e" & f=$!
# and three 60 ms stalls of the flight controller: the plant's 20 ms command wait expires
sleep 1
for _ in 1 2 3; do kill -STOP $f 2>/dev/null; sleep 0.06; kill -CONT $f 2>/dev/null; sleep 0.5; done
wait $p; echo "e_plant $?" >>"$out/guest_status"
wait $f; echo "e_fc $?" >>"$out/guest_status"
kill $hog1 $hog2; wait $hog1 $hog2 2>/dev/null

# (b1) sensor-loss failsafe, in real time (in lockstep the controller's clock is the
# plant's, which stops with it): the plant stops publishing (SIGSTOP) in mid-flight
log "flight b1: real time, plant paused"
mkdir -p "$out/b1"
"$plant" --mode realtime --duration 20 --out "$out/b1" --log-every 0 & p=$!
"${fc[@]}" --mode realtime --duration 20 --out "$out/b1" & f=$!
sleep 2.5
kill -STOP $p
wait $f; echo "b1_fc $?" >>"$out/guest_status"
kill -KILL $p; wait $p 2>/dev/null

# (b3) malformed state, in real time: from 2 s of flight the plant's sensors report a NaN
# position; the receiver drops every such sample, so the newest valid one ages out
log "flight b3: real time, invalid state from 2 s"
mkdir -p "$out/b3"
"$plant" --mode realtime --duration 6 --out "$out/b3" --log-every 0 --invalid-state-after-s 2 & p=$!
"${fc[@]}" --mode realtime --duration 6 --out "$out/b3" & f=$!
wait $f; echo "b3_fc $?" >>"$out/guest_status"
wait $p 2>/dev/null

# (b4) malformed state in lockstep: the same sensor fault on the plant's clock (the flight
# controller ticks on every sample, valid or not), so the failsafe time is exact
log "flight b4: lockstep, invalid state from 2 s"
mkdir -p "$out/b4"
"$plant" --duration 4 --out "$out/b4" --log-every 0 --invalid-state-after-s 2 & p=$!
"${fc[@]}" --duration 4 --out "$out/b4" & f=$!
wait $p; echo "b4_plant $?" >>"$out/guest_status"
wait $f; echo "b4_fc $?" >>"$out/guest_status"

# (b2) ESC timeout: the flight controller dies in mid-flight (lockstep: the ESC timeout
# runs on the plant's simulated clock)
log "flight b2: fc killed"
mkdir -p "$out/b2"
"$plant" --duration 20 --out "$out/b2" --log-every 0 & p=$!
"${fc[@]}" --duration 20 --out "$out/b2" & f=$!
sleep 2.5
kill -KILL $f; wait $f 2>/dev/null
wait $p; echo "b2_plant $?" >>"$out/guest_status"

# (c1) exact accounting: no plant; the injector is the only state source. One flight
# controller per state format (the kernel filter gives each only its own), with a
# transfer-ID window longer than the run so that order is always judged.
log "c1: bad-input accounting"
mkdir -p "$out/c1/fd" "$out/c1/classic"
"${fc[@]}" --state-format fd --transfer-id-timeout-ms 3600000 --out "$out/c1/fd" & f1=$!
"${fc[@]}" --state-format classic --transfer-id-timeout-ms 3600000 --out "$out/c1/classic" & f2=$!
bound=0
for ((i = 0; i < 250; i++)); do  # both sockets bound (their filters listed), at most 5 s
    (($(grep -c "^ *vcan0 " /proc/net/can/rcvlist_fil 2>/dev/null) >= 2)) && { bound=1; break; }
    sleep 0.02
done
echo "c1_bound $bound" >>"$out/guest_status"
"$build/sil/nodes/can_inject" --scenario accounting --count 5 >"$out/c1/inject.json"
echo "c1_inject $?" >>"$out/guest_status"
wait $f1; wait $f2   # each exits 3 s after its last sample (no flight: status 1)

# (c2) a flight under attack: a flood of unrelated frames at full bus rate, junk with the
# state's ID, frames the kernel filter drops, and bad RawCommands to the plant
log "flight c2: bad input during a flight"
mkdir -p "$out/c2"
"$plant" --duration 30 --out "$out/c2" --log-every 0 & p=$!
"${fc[@]}" --duration 30 --out "$out/c2" & f=$!
sleep 1.5
( cangen vcan0 -g 0 -n 20000 -p 10; echo "c2_cangen $?" >>"$out/guest_status" ) &
flood=$!
"$build/sil/nodes/can_inject" --scenario flight --junk 500 >"$out/c2/inject.json"
echo "c2_inject $?" >>"$out/guest_status"
# to the plant: RawCommand with a wrong DLC, one that is not a single frame, one from
# another node (kernel filter), and one as a CAN FD frame (ESCs are classic CAN)
cansend vcan0 0804060A#0102 && cansend vcan0 0804060A#0000000000000000 && cansend vcan0 0804060B#00000000000000C0 \
  && cansend vcan0 0804060A##10000000000000000000000C0
echo "c2_cansend $?" >>"$out/guest_status"
wait $flood
wait $f; echo "c2_fc $?" >>"$out/guest_status"
wait $p; echo "c2_plant $?" >>"$out/guest_status"
exit 0
