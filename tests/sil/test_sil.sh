#!/usr/bin/env bash
# tests/sil/test_sil.sh -- the SIL over SocketCAN, end to end, in ONE with_vcan boot.
#   (a) 30 s lockstep helix: no envelope violation, |e| < 0.01 m in 18-22 s, finite,
#       trajectory within FC_SIL_TRAJ_TOL_MM (default 1 mm) of the plain in-process float
#       run (./tools/sim --in-process), and identical to its twin through the same CAN
#       codecs (helix_experiment --through-can-codec): only the transport differs;
#       real-time factor reported (lockstep, no recorder in the loop; not asserted: timing);
#   (d) the same flight recorded by candump in the same kernel: identical metrics, and
#       the project's decoder reads every state and RawCommand transfer back, none rejected;
#   (f) canplayer replays flight (a)'s can_record log onto vcan0: candump records the same
#       lines (so can_record writes candump's format);
#   (e) lockstep with CPU hogs in the guest and flight-controller stalls (the plant resends
#       samples): identical to (a);
#   (b) failsafe when the state stops (real time, plant paused) and when it arrives
#       malformed (NaN position from 2 s: real time, and lockstep with an exact time), ESC
#       stop when commands stop (fc killed);
#   (c1) every malformed state message of both formats counted exactly as the protocol's
#       receiver counts it; (c2) a flight under a flood and junk: identical to (a), every
#       junk frame counted, the kernel filter drops the rest, bad RawCommands counted.
# Env: FC_SIL_BUILD (build dir with fc_node, plant_node, helix_experiment), FC_SIL_OUT.
# Last line: "N passed, M failed"; exit status non-zero on failure.
set -u -o pipefail
# shellcheck source=tests/sil/vcan_test.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_test.sh"  # ROOT, BUILD, OUT, vcan_test_fresh/_require/_boot
cd "$ROOT" || exit 1
vcan_test_fresh a b1 b2 b3 b4 c1 c2 d e f inproc twin
vcan_test_require firmware/app/linux/fc_node sil/nodes/plant_node
FC_VCAN_INFO=$OUT/vcan.json vcan_test_boot 400 "$ROOT/tests/sil/sil_guest.sh" "$OUT" "$BUILD"
for d in a d; do
    cp "$OUT/vcan.json" "$OUT/$d/vcan.json" 2>/dev/null
    sil/run_sil --merge "$OUT/$d" "$BUILD" || true
done
HELIX=$BUILD/sil/experiment/helix_experiment
[[ -x $HELIX ]] || HELIX=$ROOT/build/host-release/sil/experiment/helix_experiment
# The in-process run of the same build (what the bound is against), and its twin with the
# state and commands through the same CAN encoders and decoders, so only the transport differs.
"$HELIX" --controllers ppc-ndic-hdo --precisions float --envelopes feasible --log-every 5 --out "$OUT/inproc" >/dev/null
"$HELIX" --controllers ppc-ndic-hdo --precisions float --envelopes feasible --log-every 5 --through-can-codec \
  --out "$OUT/twin" >/dev/null

/usr/bin/python3 - "$OUT" "$boot_rc" "$wall_s" "${FC_SIL_TRAJ_TOL_MM:-1.0}" <<'PY'
import csv, math, os, sys
import vcan_check
from vcan_check import begin, check, load, status
tol_mm = float(begin(sys.argv)[0])
out = vcan_check.out
vcan = load("vcan.json")
print("info: kernel %s, boot %s s" % (vcan.get("kernel"), vcan.get("boot_s")))

# ---- (a)
s = load("a", "summary.json"); run = (s.get("runs") or [{}])[0]
check("a: flight completed", status.get("a") == 0 and bool(run), "status %s" % status.get("a"))
if run:
    e = run["max_abs_err_window_m"]
    check("a: no envelope violation", run["envelope_violations"] == 0, str(run["envelope_violations"]))
    check("a: every axis < 0.01 m in 18-22 s", all(x < 0.01 for x in e), "max |e| mm = " + "/".join("%.3f" % (1e3 * x) for x in e))
    check("a: finite", run["finite"] is True)
    rtf = run.get("real_time_factor") or 0
    # Wall-clock speed is reported, not asserted: a timed assertion flakes on a loaded
    # machine (measured 1.5-4 here depending on load). The figure is in summary.json.
    print("info: a: real-time factor (lockstep, %s, recorded by can_record, kernel and process start excluded): %.2f"
          " (target >= 2)" % (run.get("kernel"), rtf))
    def rows(p):
        with open(p) as f: return {round(float(r["t_s"]), 4): r for r in csv.DictReader(f)}
    def compare(other):
        sil, ref = rows(os.path.join(out, "a", run["csv"])), rows(os.path.join(out, other, "ppc-ndic-hdo_float_feasible.csv"))
        common = sorted(set(sil) & set(ref))
        dmax, tmax, dwin = 0.0, 0.0, 0.0
        for t in common:
            d = max(abs(float(sil[t][k]) - float(ref[t][k])) for k in ("x_m", "y_m", "z_m"))
            if d > dmax: dmax, tmax = d, t
            if 18 <= t <= 22: dwin = max(dwin, d)
        return len(common) == len(ref), dmax, tmax, dwin, len(common), len(ref)
    try:
        full, dmax, tmax, dwin, nc, nr = compare("inproc")
        check("a: trajectory within %.3g mm of the in-process float run for the whole flight" % tol_mm,
              full and dmax * 1e3 <= tol_mm,
              "max |dp| %.3f mm at t = %.3f s (18-22 s: %.3f mm), %d of %d rows" % (dmax * 1e3, tmax, dwin * 1e3, nc, nr))
        full, dmax, tmax, dwin, nc, nr = compare("twin")
        # The CSV carries 6 decimals: identical runs differ by at most its rounding.
        check("a: identical to the in-process twin through the same CAN codecs", full and dmax <= 1e-6,
              "max |dp| %.4f mm at t = %.3f s, %d of %d rows" % (dmax * 1e3, tmax, nc, nr))
    except (OSError, KeyError) as exc:
        check("a: trajectory vs in-process", False, str(exc))
    fa, pa, la = load("a", "fc_node.json"), load("a", "plant_node.json"), load("a", "canlog.json")
    check("a: can_record recorded every frame, the decoder accepts every transfer",
          la.get("frames") == pa.get("frames_tx", -1) + fa.get("frames_tx", -2) and la.get("state_rejected") == 0
          and la.get("state_transfers_accepted") == pa.get("states_sent") and la.get("commands_rejected") == 0,
          "log %s of %s frames, states %s of %s, rejected %s/%s" % (la.get("frames"), pa.get("frames_tx", 0) + fa.get("frames_tx", 0),
          la.get("state_transfers_accepted"), pa.get("states_sent"), la.get("state_rejected"), la.get("commands_rejected")))
    print("info: a: rtf %.2f, flight wall %.1f s, syscalls/tick fc %.3f plant %.3f, frames/tick tx plant %.2f, boot %s s"
          % (rtf, pa.get("flight_wall_s", 0), fa.get("syscalls_per_tick", 0), pa.get("syscalls_per_tick", 0),
             pa.get("frames_per_tick_tx", 0), run.get("boot_s")))

# ---- (d)
sd = load("d", "summary.json"); rd = (sd.get("runs") or [{}])[0]; log = load("d", "canlog.json"); pd = load("d", "plant_node.json")
check("d: recorded flight completed", status.get("d") == 0 and bool(rd))
if rd and run:
    same = all(abs(a - b) < 1e-12 for a, b in zip(rd["max_abs_err_window_m"] + rd["rms_err_m"], run["max_abs_err_window_m"] + run["rms_err_m"]))
    check("d: recorded flight identical to the unrecorded one (lockstep is deterministic)", same)
check("d: candump recorded every frame", log.get("frames") == pd.get("frames_tx", -1) + load("d", "fc_node.json").get("frames_tx", -2),
      "log %s, sent %s" % (log.get("frames"), pd.get("frames_tx", 0) + load("d", "fc_node.json").get("frames_tx", 0)))
check("d: decoder accepts every state transfer, none rejected",
      log.get("state_rejected") == 0 and log.get("state_transfers_accepted") == pd.get("states_sent"),
      "accepted %s of %s, rejected %s %s" % (log.get("state_transfers_accepted"), pd.get("states_sent"), log.get("state_rejected"),
                                          log.get("fd_state_rejected_by_reason") if log.get("state_rejected") else ""))
check("d: decoder accepts every RawCommand, none rejected", log.get("commands_rejected") == 0 and log.get("commands_ok", 0) > 0,
      "ok %s rejected %s" % (log.get("commands_ok"), log.get("commands_rejected")))
print("info: d: rtf with candump in the loop %.2f, bus load %.1f %% (worst case at 1 kHz), frames/tick %.3f"
      % (rd.get("real_time_factor") or 0, log.get("bus_load_pct") or 0, log.get("frames_per_tick") or 0))

# ---- (f)
def frame_lines(*p):
    try:
        with open(os.path.join(out, *p)) as f: return [line.split(" ", 1)[1] for line in f if " " in line]
    except OSError: return []
orig, replayed = frame_lines("a", "can.log"), frame_lines("f", "replayed.log")
check("f: canplayer replays the can_record log; candump records the same lines (IDs, FD flags, data)",
      status.get("f_player") == 0 and status.get("f_record") == 0 and len(orig) > 0 and orig == replayed,
      "%d frames recorded, %d replayed" % (len(orig), len(replayed)))

# ---- (e)
pe, fe = load("e", "plant_node.json"), load("e", "fc_node.json")
check("e: flight under CPU load completed", status.get("e_plant") == 0 and status.get("e_fc") == 0 and pe.get("ended_by") == "duration",
      "plant %s fc %s ended_by %s" % (status.get("e_plant"), status.get("e_fc"), pe.get("ended_by")))
try:
    with open(os.path.join(out, "a", run["csv"])) as fa_csv, open(os.path.join(out, "e", run["csv"])) as fe_csv:
        ra = {r["t_s"]: r for r in csv.DictReader(fa_csv)}
        re_ = list(csv.DictReader(fe_csv))
    dmax = max(abs(float(r[k]) - float(ra[r["t_s"]][k])) for r in re_ for k in ("x_m", "y_m", "z_m"))
    check("e: identical to the unloaded flight (lockstep is deterministic under load)",
          len(re_) > 1900 and dmax == 0.0, "%d rows, max |dp| %.6f mm" % (len(re_), dmax * 1e3))
except (OSError, KeyError, ValueError) as exc:
    check("e: identical to the unloaded flight", False, repr(exc))
check("e: the plant resent samples and the flight controller answered them without ticking",
      pe.get("state_retransmissions", 0) > 0 and fe.get("repeated_samples_answered", 0) > 0,
      "resent %s, answered %s, rtf %s" % (pe.get("state_retransmissions"), fe.get("repeated_samples_answered"),
                                        pe.get("real_time_factor")))

# ---- (b)
f1 = load("b1", "fc_node.json"); ar = f1.get("arming", {})
timeout_ms = ar.get("state_timeout_s", 0.05) * 1e3
# A host that stalls the guest longer than the timeout also trips the failsafe (and the
# vehicle re-arms once the state is back): that is the rule working, reported below.
check("b: fc failsafe when the state stops (real time)", status.get("b1_fc") == 0 and ar.get("failsafes", 0) >= 1
      and ar.get("final_state") == "failsafe" and f1.get("mode") == "realtime",
      "failsafes %s, final %s, mode %s" % (ar.get("failsafes"), ar.get("final_state"), f1.get("mode")))
lat = ar.get("failsafe_latency_ms", -1)
prev = ar.get("failsafe_previous_check_age_ms", -1)
# The firmware's rule: failsafe at the first check after the state is older than the
# timeout (the check before still saw a valid state). How late the host then woke the
# process is reported, not asserted: inside user-mode Linux it has no bound.
check("b: failsafe at the first check past the %.0f ms state timeout" % timeout_ms,
      0 <= prev <= timeout_ms < lat, "previous check at age %.1f ms, failsafe at %.1f ms" % (prev, lat))
print("info: b: failsafe %.1f ms after the last state (timeout %.0f ms + 1 ms tick + host wake-up); failsafes before the stop: %d;"
      " real-time jitter p50/p99/max %s us" % (lat, timeout_ms, max(ar.get("failsafes", 1) - 1, 0),
      "/".join(str(f1.get("jitter_us", {}).get(k)) for k in ("p50", "p99", "max"))))
f3, p3 = load("b3", "fc_node.json"), load("b3", "plant_node.json"); a3 = f3.get("arming", {})
check("b: fc failsafe when the state arrives malformed (real time)",
      status.get("b3_fc") == 0 and a3.get("failsafes", 0) >= 1 and a3.get("final_state") == "failsafe"
      and f3.get("rejected", {}).get("invalid_value", 0) > 0 and p3.get("invalid_states_injected", 0) > 0
      and 0 <= a3.get("failsafe_previous_check_age_ms", -1) <= timeout_ms < a3.get("failsafe_latency_ms", -1),
      "failsafes %s, final %s, invalid samples sent %s, rejected as invalid_value %s, previous check %.1f ms, failsafe %.1f ms"
      % (a3.get("failsafes"), a3.get("final_state"), p3.get("invalid_states_injected"),
         f3.get("rejected", {}).get("invalid_value"), a3.get("failsafe_previous_check_age_ms", -1), a3.get("failsafe_latency_ms", -1)))
f4, p4 = load("b4", "fc_node.json"), load("b4", "plant_node.json"); a4 = f4.get("arming", {})
# Lockstep: the failsafe is at the first tick whose newest valid sample is older than the
# timeout, on the plant's clock: exactly one tick past it.
check("b: lockstep, malformed state: failsafe at the first plant tick past the timeout",
      status.get("b4_fc") == 0 and status.get("b4_plant") == 0 and a4.get("failsafes") == 1
      and a4.get("final_state") == "failsafe" and f4.get("lockstep_invalid_sample_ticks", 0) > 0
      and abs(a4.get("failsafe_latency_ms", -1) - (timeout_ms + 1)) < 1e-6
      and abs(a4.get("failsafe_previous_check_age_ms", -1) - timeout_ms) < 1e-6,
      "failsafes %s, final %s, ticks on invalid samples %s, failsafe at sample age %s ms (check before: %s ms)"
      % (a4.get("failsafes"), a4.get("final_state"), f4.get("lockstep_invalid_sample_ticks"),
         a4.get("failsafe_latency_ms"), a4.get("failsafe_previous_check_age_ms")))
p2 = load("b2", "plant_node.json"); esc = p2.get("esc", {})
check("b: plant ESCs stop the rotors when commands stop", status.get("b2_plant") == 0 and esc.get("timeout_stops") == 1
      and esc.get("stopped_at_end") is True and p2.get("ended_by") == "command-timeout",
      "stops %s, %.0f ms after the last command (timeout %s ms)" % (esc.get("timeout_stops"), esc.get("stop_after_last_command_ms", -1), esc.get("command_timeout_ms")))

# ---- (c1) exact accounting of every malformed state message, both formats
inj = load("c1", "inject.json")
check("c1: both flight controllers bound before the injection", status.get("c1_bound") == 1)
rounds = inj.get("rounds", 0)
# What each round sends by design (can_inject_main.cpp, fd_round / classic_round).
designed = {"fd": {"accepted": 2, "not_fd": 1, "wrong_length": 1, "not_single_frame": 1, "duplicate_transfer_id": 1,
                   "stale_transfer_id": 1, "sample_time_backwards": 1, "invalid_value": 2, "bad_crc": 1,
                   "sample_time_ahead": 1},
            "classic": {"accepted": 2, "wrong_dlc": 1, "bad_crc": 1, "wrong_toggle": 3, "missing_frame": 2,
                        "duplicate_transfer_id": 1, "stale_transfer_id": 1, "invalid_value": 2}}
check("c1: injector sent every frame", status.get("c1_inject") == 0 and inj.get("frames_refused") == 0 and inj.get("frames_sent", 0) > 0,
      "sent %s refused %s" % (inj.get("frames_sent"), inj.get("frames_refused")))
for fmt, needed in (("fd", ("not_fd", "wrong_length", "not_single_frame", "bad_crc", "duplicate_transfer_id",
                            "stale_transfer_id", "sample_time_backwards", "invalid_value", "sample_time_ahead")),
                    ("classic", ("wrong_dlc", "bad_crc", "wrong_toggle", "missing_frame", "duplicate_transfer_id",
                                 "stale_transfer_id", "invalid_value"))):
    fj, model = load("c1", fmt, "fc_node.json"), inj.get(fmt, {})
    exp = model.get("expected", {})
    check("c1 %s: every reason exercised" % fmt, all(exp.get(k, 0) > 0 for k in needed),
          ", ".join("%s %s" % (k, exp.get(k)) for k in needed))
    want = {k: v * rounds for k, v in designed[fmt].items()}
    counted = dict(fj.get("rejected", {}), accepted=fj.get("state_transfers_accepted"))
    off = {k: (counted.get(k), v) for k, v in want.items() if counted.get(k) != v}
    others = {k: v for k, v in fj.get("rejected", {}).items() if k not in want and v}
    check("c1 %s: the counts the cases were designed to produce, %d rounds" % (fmt, rounds),
          rounds > 0 and not off and not others, "off (fc, designed): %s; other reasons: %s" % (off or "none", others or "none"))
    got = fj.get("rejected", {})
    diff = {k: (got.get(k), v) for k, v in exp.items() if got.get(k) != v}
    check("c1 %s: the flight controller counts exactly what the protocol's receiver counts" % fmt,
          bool(got) and not diff and fj.get("state_transfers_accepted") == model.get("accepted"),
          "accepted %s of %s; mismatches (fc, expected): %s" % (fj.get("state_transfers_accepted"), model.get("accepted"), diff or "none"))
    check("c1 %s: nothing crashed, no frame lost" % fmt, fj.get("ended_by") == "state-timeout"
          and fj.get("bus", {}).get("rx_kernel_drops") == 0, "ended_by %s" % fj.get("ended_by"))

# ---- (c2) a flight under attack
fc_c, p_c, inj = load("c2", "fc_node.json"), load("c2", "plant_node.json"), load("c2", "inject.json")
sc = load("c2", "plant_summary.json"); rc = (sc.get("runs") or [{}])[0]
check("c2: no crash (fc, plant, injector exit 0)", status.get("c2_fc") == 0 and status.get("c2_plant") == 0 and status.get("c2_inject") == 0,
      "fc %s plant %s inject %s" % (status.get("c2_fc"), status.get("c2_plant"), status.get("c2_inject")))
check("c2: fc flew the whole flight", fc_c.get("ended_by") == "duration", str(fc_c.get("ended_by")))
if rc and run:
    same = all(abs(a - b) < 1e-12 for a, b in zip(rc["max_abs_err_window_m"] + rc["rms_err_m"], run["max_abs_err_window_m"] + run["rms_err_m"]))
    check("c2: the flight under attack is identical to the undisturbed one", same and rc["envelope_violations"] == 0)
junk = inj.get("fd_junk", 0) + inj.get("classic_junk", 0)
check("c2: every junk frame with the state's ID counted as rejected, nothing else",
      junk > 0 and fc_c.get("frames_rejected") == junk,
      "rejected %s, junk sent %s (%s FD + %s classic), reasons %s" % (fc_c.get("frames_rejected"), junk, inj.get("fd_junk"),
                                                                  inj.get("classic_junk"), fc_c.get("rejected")))
kf = fc_c.get("bus", {}).get("kernel_filtered_frames_estimate", -1)
check("c2: flood and foreign frames dropped by the kernel filter (counted from /proc/net/can/stats)",
      kf >= 20000 + inj.get("kernel_filtered", 0), "%s frames (flood 20000 + %s)" % (kf, inj.get("kernel_filtered")))
cmd = p_c.get("commands", {})
check("c2: plant counts bad RawCommands", cmd.get("wrong_dlc", 0) >= 1 and cmd.get("not_single_frame", 0) >= 1
      and p_c.get("bus", {}).get("rx_fd_dropped", 0) >= 1,
      "wrong_dlc %s not_single_frame %s fd %s" % (cmd.get("wrong_dlc"), cmd.get("not_single_frame"), p_c.get("bus", {}).get("rx_fd_dropped")))
print("info: c2: plant retransmitted %s states, fc answered %s repeated samples, %s late commands"
      % (p_c.get("state_retransmissions"), fc_c.get("repeated_samples_answered"), cmd.get("late")))
vcan_check.finish()
PY
