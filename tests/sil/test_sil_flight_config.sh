#!/usr/bin/env bash
# tests/sil/test_sil_flight_config.sh -- the SIL flies the flight configuration off the
# paper's design point: the plant process applies mocap-grade sensing (noise, wandering
# bias, 5 ms latency) and 20 ms of rotor lag, fc_node flies FlightControllerConfig::flight()
# in the STM32F405 image's order of a position tick (--schedule position-deferred: the
# attitude loop first, the new setpoint from the next tick), and the flight over vcan must be
# the in-process twin through the same CAN codecs with the same seed and schedule, sample for
# sample (max |p_SIL - p_twin| = 0 over the whole flight), with no envelope violation and no
# tumble; the twin in tick()'s order must differ from it (the option took effect).
# Environment: FC_SIL_BUILD (the build to use, default build/host-release).
set -u -o pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${FC_SIL_BUILD:-$ROOT/build/host-release}
OUT=$(mktemp -d /tmp/test_sil_flight.XXXXXX)
DURATION=12
SCENARIO="--sensor-profile mocap --motor-lag-ms 20 --seed 5"

FC_SIL_PLANT_ARGS="$SCENARIO" FC_SIL_FC_ARGS="--config flight --schedule position-deferred" \
  "$ROOT/sil/run_sil" --out "$OUT/sil" --build "$BUILD" --duration "$DURATION" >"$OUT/sil.log" 2>&1
rc=$?
tail -n 3 "$OUT/sil.log"
# shellcheck disable=SC2086
"$BUILD/sil/experiment/helix_experiment" --out "$OUT/twin" --controllers ppc-ndic-hdo --precisions float \
  --envelopes feasible --duration "$DURATION" --log-every 5 --through-can-codec --config flight \
  --schedule position-deferred $SCENARIO >/dev/null
# shellcheck disable=SC2086
"$BUILD/sil/experiment/helix_experiment" --out "$OUT/twin_first" --controllers ppc-ndic-hdo --precisions float \
  --envelopes feasible --duration "$DURATION" --log-every 5 --through-can-codec --config flight $SCENARIO >/dev/null
/usr/bin/python3 - "$OUT" "$rc" <<'PY'
import csv, json, sys
out, rc = sys.argv[1], int(sys.argv[2])
failed = 0
def check(name, ok, detail=""):
    global failed
    failed += not ok
    print(("PASS " if ok else "FAIL ") + name + (": " + detail if detail else ""))
check("run_sil exits 0", rc == 0, "exit %d" % rc)
def load(p):
    return [[float(r[k]) for k in ("x_m", "y_m", "z_m")] for r in csv.DictReader(open(p))]
sil = load(out + "/sil/ppc-ndic-hdo_float_feasible.csv")
twin = load(out + "/twin/ppc-ndic-hdo_float_feasible.csv")
check("same number of samples", len(sil) == len(twin), "%d vs %d" % (len(sil), len(twin)))
diff = max(abs(a - b) for s, t in zip(sil, twin) for a, b in zip(s, t)) if sil else float("inf")
check("SIL == in-process twin over the whole flight", diff == 0.0, "max |dp| = %.3g m" % diff)
first = load(out + "/twin_first/ppc-ndic-hdo_float_feasible.csv")
d_first = max(abs(a - b) for s, t in zip(twin, first) for a, b in zip(s, t)) if first else 0.0
# Only "differs" is asserted: in the first 3 s the vehicle slews metres to the paper's helix at
# the tilt limit, and the two orders' paths part by up to ~0.2 m there (seed 5: 182 mm at 3 s,
# 1-3 mm from 8 s on); the campaign compares what each order costs (docs/target.md).
check("the image's schedule flies differently from tick()'s (the option took effect)", d_first > 0.0,
      "max |p_deferred - p_first| = %.3f mm" % (1000 * d_first))
plant = json.load(open(out + "/sil/plant_summary.json"))["runs"][0]
check("no envelope violation", plant["envelope_violations"] == 0, str(plant["envelope_violations"]))
check("scenario recorded", plant["scenario"]["sensors"]["latency_s"] == 0.005 and plant["scenario"]["motor_lag_s"] == 0.02)
fc = json.load(open(out + "/sil/fc_node.json"))
check("fc_node flew the flight configuration in the image's schedule",
      fc.get("config") == "flight" and fc.get("schedule") == "position-deferred", "%s, %s" % (fc.get("config"), fc.get("schedule")))
sys.exit(1 if failed else 0)
PY
