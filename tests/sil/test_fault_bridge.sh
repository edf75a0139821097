#!/usr/bin/env bash
# tests/sil/test_fault_bridge.sh -- three rows of the fault table over vcan, in ONE with_vcan
# boot (plant_node on vcan0, fc_node on vcan1, sil/nodes/can_fault_bridge between them):
#   (1) lockstep, 1 % of the frames lost each way (seeded): the plant resends the lost
#       samples, the flight controller answers the resent ones without ticking twice, and the
#       flight is the in-process twin's through the same CAN codecs (so: inside its bounds);
#   (2) lockstep, classic three-frame state, 1 % of the state frames with one bit flipped:
#       the transfer CRC catches each (bad_crc, at most one per corrupted frame, no other
#       reason), the plant resends, the controller never fails safe. (Not compared with the
#       twin: the classic transfer has no sample time, so a sample the plant resends after a
#       host stall, not a loss, is one more tick for the controller, fc_node_main.cpp; how
#       many depends on the host's load.)
#   (3) real time, the bus silent for 300 ms: the flight controller fails safe at its first
#       check past the 50 ms state timeout (stop command: 0 rad/s on every rotor) and the
#       plant's ESCs stop after 50 ms without a command and resume on the stop commands when
#       the bus is back; the stopped vehicle falls, so the rule (re-arm only after 1 s of valid,
#       level and still state, firmware/app/stm32f405/arming.hpp) keeps it in failsafe.
# About 2 min (two 23 s / 8 s lockstep flights at a real-time factor near 0.6, one 8 s real-time one).
# Env: FC_SIL_BUILD, FC_SIL_OUT. Last line "N passed, M failed".
set -u -o pipefail
# shellcheck source=tests/sil/vcan_test.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_test.sh"  # ROOT, BUILD, OUT, vcan_test_fresh/_require/_boot
vcan_test_fresh drop crc silence twin_fd twin_classic
vcan_test_require firmware/app/linux/fc_node sil/nodes/plant_node sil/nodes/can_fault_bridge sil/experiment/helix_experiment
cat >"$OUT/rows.txt" <<'ROWS'
drop    lockstep 23 fd      --seed 1 --drop 0.01
crc     lockstep 8  classic --seed 1 --direction to-fc --corrupt-payload 0.01
silence realtime 8  fd      --seed 1 --silence-at-s 3 --silence-s 0.3
ROWS
vcan_test_boot 600 "$ROOT/sil/faults/fault_guest.sh" "$OUT" "$BUILD" "$OUT/rows.txt"
H=$BUILD/sil/experiment/helix_experiment
"$H" --controllers ppc-ndic-hdo --precisions float --envelopes feasible --log-every 0 --duration 23 \
    --through-can-codec --out "$OUT/twin_fd" >/dev/null
/usr/bin/python3 - "$OUT" "$boot_rc" "$wall_s" <<'PY'
import sys
from vcan_check import begin, check, finish, load, status
begin(sys.argv)
check("boot: the guest ran the three rows", len(status) == 3, "rows %s" % status)

def same_flight(row, twin, tol_m=1e-12):
    a = (load(row, "plant_summary.json").get("runs") or [{}])[0]
    b = (load(twin, "summary.json").get("runs") or [{}])[0]
    keys = ("max_abs_err_window_m", "rms_err_m", "max_err_over_rho")
    va = [x for k in keys for x in (a.get(k) or [])]
    vb = [x for k in keys for x in (b.get(k) or [])]
    return bool(va) and len(va) == len(vb) and all(abs(x - y) <= tol_m for x, y in zip(va, vb)) \
        and a.get("envelope_violations") == 0 == b.get("envelope_violations"), a, b

# ---- (1) loss in lockstep
b, p, f = load("drop", "bridge.json"), load("drop", "plant_node.json"), load("drop", "fc_node.json")
dropped_fc, dropped_plant = b.get("to_fc", {}).get("dropped", 0), b.get("to_plant", {}).get("dropped", 0)
check("drop: both nodes and the bridge ran to the end", status.get("drop") == [0, 0] and f.get("ended_by") == "duration"
      and p.get("ended_by") == "duration", "%s, fc %s, plant %s" % (status.get("drop"), f.get("ended_by"), p.get("ended_by")))
n = b.get("to_fc", {}).get("received", 0) + b.get("to_plant", {}).get("received", 0)
check("drop: about 1 % of the frames lost each way (seeded)", n > 40000 and 0.007 < (dropped_fc + dropped_plant) / n < 0.013,
      "%d of %d to the fc, %d of %d to the plant" % (dropped_fc, b.get("to_fc", {}).get("received", 0), dropped_plant,
                                                      b.get("to_plant", {}).get("received", 0)))
# Every lost state and every lost command costs the plant one resend (host stalls past the
# 20 ms command wait add some); every lost command is answered from the command already
# computed (a repeated sample), never by a second tick.
check("drop: the plant resent at least one sample per lost frame", p.get("state_retransmissions", 0) >= dropped_fc + dropped_plant,
      "%s resends for %d lost frames" % (p.get("state_retransmissions"), dropped_fc + dropped_plant))
check("drop: the flight controller answered every resent sample of a lost command without ticking",
      dropped_plant > 0 and f.get("repeated_samples_answered", 0) >= dropped_plant,
      "repeated samples answered %s, commands lost %d" % (f.get("repeated_samples_answered"), dropped_plant))
ok, a, tw = same_flight("drop", "twin_fd")
check("drop: the flight is the in-process twin's through the same codecs (bounds held)", ok,
      "max |e| 18-22 s mm SIL %s, twin %s" % (a.get("max_abs_err_window_m"), tw.get("max_abs_err_window_m")))

# ---- (2) corruption caught by the transfer CRC
b, p, f = load("crc", "bridge.json"), load("crc", "plant_node.json"), load("crc", "fc_node.json")
corrupted = b.get("to_fc", {}).get("corrupted_payload", 0)
bad_crc = f.get("rejected", {}).get("bad_crc", -1)
check("crc: bit flips injected in the classic state frames", status.get("crc") == [0, 0] and corrupted > 50,
      "%d of %d frames" % (corrupted, b.get("to_fc", {}).get("received", 0)))
others = {k: v for k, v in f.get("rejected", {}).items() if v and k != "bad_crc"}
check("crc: the transfer CRC caught them (bad_crc, at most one per corrupted frame, no other reason)",
      0 < bad_crc <= corrupted and bad_crc >= 0.9 * corrupted and not others,
      "bad_crc %s for %d corrupted frames; other reasons %s" % (bad_crc, corrupted, others or "none"))
run = (load("crc", "plant_summary.json").get("runs") or [{}])[0]
check("crc: no failsafe, the flight finite", f.get("arming", {}).get("failsafes") == 0 and run.get("finite") is True
      and f.get("ended_by") == "duration", "failsafes %s, finite %s, fc ended by %s" % (
      f.get("arming", {}).get("failsafes"), run.get("finite"), f.get("ended_by")))

# ---- (3) silent bus in real time
b, p, f = load("silence", "bridge.json"), load("silence", "plant_node.json"), load("silence", "fc_node.json")
ar = f.get("arming", {})
timeout_ms = ar.get("state_timeout_s", 0.05) * 1e3
silenced = b.get("to_fc", {}).get("silenced", 0) + b.get("to_plant", {}).get("silenced", 0)
check("silence: the bridge kept the bus silent for 300 ms (up to 300 frames each way; fewer when the host is late)", 200 < silenced <= 660,
      "%d frames" % silenced)
check("silence: the flight controller failed safe", ar.get("failsafes", 0) >= 1, "failsafes %s" % ar.get("failsafes"))
lat, prev = ar.get("failsafe_latency_ms", -1), ar.get("failsafe_previous_check_age_ms", -1)
check("silence: at its first check past the %.0f ms state timeout" % timeout_ms, 0 <= prev <= timeout_ms < lat,
      "previous check at state age %.1f ms, failsafe at %.1f ms" % (prev, lat))
check("silence: stopped for good: the falling vehicle is never level and still with a valid state, no re-arm",
      ar.get("final_state") == "failsafe" and ar.get("rearms") == 0 and f.get("stop_commands", 0) > 0,
      "final %s, rearms %s, stop commands %s, states rejected as invalid %s" % (ar.get("final_state"), ar.get("rearms"),
      f.get("stop_commands"), f.get("rejected", {}).get("invalid_value")))
esc = p.get("esc", {})
check("silence: the plant's ESCs stopped without commands and resumed", esc.get("timeout_stops", 0) >= 1 and esc.get("resumes", 0) >= 1,
      "stops %s resumes %s" % (esc.get("timeout_stops"), esc.get("resumes")))
finish()
PY
