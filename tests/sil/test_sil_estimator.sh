#!/usr/bin/env bash
# tests/sil/test_sil_estimator.sh -- the SIL flies on the firmware's own estimate: the plant
# process publishes its IMU model as uavcan.equipment.ahrs.RawIMU at 1 kHz and the
# motion-capture model as ppcfc.MocapPose at 100 Hz (5 ms latency), fc_node
# (--state-source estimator, flight configuration of PPC+NDIC+HDO, float) feeds the
# InertialNavigationFilter from them and flies on its output. Checks:
#  a) over vcan, the flight is its in-process twin through the same encoders and receivers
#     with the same seed, sample for sample (max |p_SIL - p_twin| = 0 over the whole flight);
#     no envelope violation, no tumble; every IMU sample and pose fix the plant sent in
#     flight reached the filter, none rejected; the estimator restarted once, at take-off;
#     the distance to the in-process run without the codecs is printed (the RawCommand's
#     int14 speeds, docs/estimation.md);
#  b) the IMU sends NaN from 2 s of flight: every such sample is refused as invalid_value,
#     and the failsafe stops the rotors at the first plant tick whose newest valid IMU
#     sample is older than the 50 ms state timeout (51 ms), as with the state (tests/sil b4).
# Environment: FC_SIL_BUILD (the build to use, default build/host-release).
set -u -o pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${FC_SIL_BUILD:-$ROOT/build/host-release}
OUT=$(mktemp -d /tmp/test_sil_estimator.XXXXXX)
DURATION=${FC_SIL_ESTIMATOR_DURATION:-12}
SCENARIO="--state-source estimator --seed 1"
FC_ARGS="--config flight --state-source estimator"

FC_SIL_PLANT_ARGS="$SCENARIO" FC_SIL_FC_ARGS="$FC_ARGS" \
  "$ROOT/sil/run_sil" --out "$OUT/a" --build "$BUILD" --duration "$DURATION" >"$OUT/a.log" 2>&1
rc_a=$?
tail -n 1 "$OUT/a.log"
FC_SIL_PLANT_ARGS="$SCENARIO --invalid-state-after-s 2" FC_SIL_FC_ARGS="$FC_ARGS" FC_SIL_RECORDER=none \
  "$ROOT/sil/run_sil" --out "$OUT/b" --build "$BUILD" --duration 3 >"$OUT/b.log" 2>&1
rc_b=$?
common=(--controllers ppc-ndic-hdo --precisions float --envelopes feasible --duration "$DURATION" --log-every 5
        --config flight)
# shellcheck disable=SC2086
"$BUILD/sil/experiment/helix_experiment" --out "$OUT/twin" "${common[@]}" --through-can-codec $SCENARIO >/dev/null
# shellcheck disable=SC2086
"$BUILD/sil/experiment/helix_experiment" --out "$OUT/inproc" "${common[@]}" $SCENARIO >/dev/null
/usr/bin/python3 - "$OUT" "$rc_a" "$rc_b" <<'PY'
import csv, json, sys
out, rc_a, rc_b = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
failed = 0
def check(name, ok, detail=""):
    global failed
    failed += not ok
    print(("PASS " if ok else "FAIL ") + name + (": " + detail if detail else ""))
def load(p):
    return [[float(r[k]) for k in ("x_m", "y_m", "z_m")] for r in csv.DictReader(open(p))]
check("a: run_sil exits 0", rc_a == 0, "exit %d" % rc_a)
sil = load(out + "/a/ppc-ndic-hdo_float_feasible.csv")
twin = load(out + "/twin/ppc-ndic-hdo_float_feasible.csv")
inproc = load(out + "/inproc/ppc-ndic-hdo_float_feasible.csv")
check("a: same number of samples", len(sil) == len(twin) == len(inproc), "%d %d %d" % (len(sil), len(twin), len(inproc)))
diff = max(abs(a - b) for s, t in zip(sil, twin) for a, b in zip(s, t)) if sil else float("inf")
check("a: SIL == in-process twin through the same codecs, whole flight", diff == 0.0, "max |dp| = %.3g m" % diff)
d_in = max(abs(a - b) for s, t in zip(sil, inproc) for a, b in zip(s, t)) if sil else float("inf")
print("INFO a: max |p_SIL - p_in-process| without the codecs over the whole flight = %.3f mm" % (1000 * d_in))
plant = json.load(open(out + "/a/plant_summary.json"))["runs"][0]
check("a: no envelope violation, no tumble", plant["envelope_violations"] == 0 and not plant.get("tumbled"),
      "%s violations" % plant["envelope_violations"])
pn = json.load(open(out + "/a/plant_node.json"))
fc = json.load(open(out + "/a/fc_node.json"))
est = fc.get("estimator", {})
rej = fc.get("rejected", {})
check("a: fc_node flew the flight configuration on the estimate",
      fc.get("config") == "flight" and fc.get("state_source") == "estimator" and pn.get("state_source") == "estimator")
check("a: no frame rejected by either receiver", fc.get("frames_rejected") == 0
      and all(v == 0 for part in ("imu", "pose") for v in rej.get(part, {"x": 1}).values()), json.dumps(rej))
sm = pn.get("sensor_messages", {})
# The plant's last samples (and its retransmissions of them) may leave after fc_node ended
# its flight; a retransmission that arrives is not fused again (imu_repeats_ignored).
check("a: every IMU sample and pose fix sent reached the filter",
      0 <= sm.get("raw_imu_sent", 0) - pn.get("state_retransmissions", 0) - est.get("filter_updates", -99) <= 2
      and est.get("imu_repeats_ignored", -1) <= pn.get("state_retransmissions", 0)
      and 0 <= sm.get("mocap_pose_sent", 0) - est.get("fixes_fused", -99) <= 1
      and est.get("pose_from_future") == 0 and est.get("pose_too_old") == 0 and est.get("pose_superseded") == 0,
      "imu sent %s (%s again) / filter updates %s, poses sent %s / fused %s" % (
          sm.get("raw_imu_sent"), pn.get("state_retransmissions"), est.get("filter_updates"),
                                                                      sm.get("mocap_pose_sent"), est.get("fixes_fused")))
check("a: the estimator restarted once, at take-off; IMU never invalid or saturated",
      est.get("flight_restarts") == 1 and est.get("filter", {}).get("imu_invalid") == 0
      and est.get("filter", {}).get("imu_saturated") == 0, json.dumps(est.get("filter")))
check("b: run_sil exits 0", rc_b == 0, "exit %d" % rc_b)
fb = json.load(open(out + "/b/fc_node.json"))
ab = fb.get("arming", {})
eb = fb.get("estimator", {})
check("b: NaN IMU samples refused as invalid_value, the filter told they are invalid",
      fb.get("rejected", {}).get("imu", {}).get("invalid_value", 0) > 0
      and eb.get("invalid_imu_updates") == fb["rejected"]["imu"]["invalid_value"],
      "invalid_value %s, invalid updates %s" % (fb.get("rejected", {}).get("imu", {}).get("invalid_value"),
                                               eb.get("invalid_imu_updates")))
check("b: failsafe at the first plant tick past the 50 ms timeout",
      ab.get("failsafes") == 1 and ab.get("final_state") == "failsafe"
      and abs(ab.get("failsafe_latency_ms", -1) - 51.0) < 1e-6
      and abs(ab.get("failsafe_previous_check_age_ms", -1) - 50.0) < 1e-6,
      "failsafe at sample age %s ms (check before: %s ms)" % (ab.get("failsafe_latency_ms"),
                                                              ab.get("failsafe_previous_check_age_ms")))
sys.exit(1 if failed else 0)
PY
rc=$?
((rc == 0)) && rm -rf "$OUT"
exit $rc
