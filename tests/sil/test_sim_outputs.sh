#!/usr/bin/env bash
# tests/sil/test_sim_outputs.sh -- ./tools/sim's SIL path, as a new user runs it, says only
# what is true: from a build in which can_record has not been built, a short flight
# (--duration 3, so the 18-22 s window is not flown) must leave every file it announces,
# not empty: summary.json, the CSV, can.log (decodable by canlog_decode, every frame of
# both nodes), the controller log (one record per position-loop tick) and the figures.
# The CSV's HDO estimate is the controller's (from its log over vcan), equal within float
# rounding to the in-process twin's over the whole flight; the window metrics are absent.
#
# Environment: FC_SIM_BUILD_DIR (the build to use; its can_record is deleted first),
# FC_SIM (the tools/sim to test, default this tree's; to show the test fails on an older
# one), FC_SIM_OUT (where the run writes; default a fresh temporary directory).
set -u -o pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${FC_SIM_BUILD_DIR:-$ROOT/build/host-release}
SIM=${FC_SIM:-$ROOT/tools/sim}
OUT=${FC_SIM_OUT:-$(mktemp -d /tmp/test_sim_outputs.XXXXXX)}
DURATION=3

rm -f "$BUILD/sil/nodes/can_record"  # the state of a fresh clone: tools/sim must build it
rm -rf "${OUT:?}"/*
t0=$EPOCHREALTIME
FC_SIM_BUILD_DIR=$BUILD FC_SIM_OUT=$OUT "$SIM" --duration "$DURATION" >"$OUT.stdout" 2>"$OUT.stderr"
rc=$?
t1=$EPOCHREALTIME
echo "info: $SIM --duration $DURATION: exit $rc in $(/usr/bin/python3 -c "print(round($t1 - $t0, 1))") s (output in $OUT)"
sed 's/^/  | /' "$OUT.stdout" "$OUT.stderr" | tail -n 30

ROOT=$ROOT /usr/bin/python3 - "$OUT" "$rc" "$BUILD" "$DURATION" "$OUT.stdout" <<'PY'
import csv, json, os, re, subprocess, sys
out, rc, build, duration, stdout = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), sys.argv[5]
passed = failed = 0
def check(name, ok, detail=""):
    global passed, failed
    passed, failed = passed + bool(ok), failed + (not ok)
    print(("PASS " if ok else "FAIL ") + name + (": " + detail if detail else ""))
def nonempty(p):
    return os.path.isfile(p) and os.path.getsize(p) > 0

check("tools/sim exits 0", rc == 0, "exit %d" % rc)
check("can_record was built by tools/sim", os.access(os.path.join(build, "sil/nodes/can_record"), os.X_OK))

# Every path the last lines announce ("label: /abs/path" or "figures: a, b") exists, not empty.
announced = []
for line in open(stdout):
    m = re.match(r"^([A-Za-z][^:|]*): (/.*)$", line.strip())
    if m:
        announced += [p.strip() for p in m.group(2).split(",")]
missing = [p for p in announced if not nonempty(p)]
check("every announced output exists and is not empty", announced and not missing,
      "%d announced, missing or empty: %s" % (len(announced), missing))
names = {os.path.basename(p) for p in announced}
for required in ("summary.json", "ppc-ndic-hdo_float_feasible.csv", "can.log", "controller_log.csv",
                 "disturbance_estimates_feasible.png", "errors_feasible.png"):
    check("announced and written: " + required, required in names and nonempty(os.path.join(out, required)))

def load(name):
    try:
        return json.load(open(os.path.join(out, name)))
    except (OSError, ValueError):
        return {}
s = load("summary.json"); run = (s.get("runs") or [{}])[0]; fcn = load("fc_node.json"); plant = load("plant_node.json")
check("summary.json lists its outputs, each written", bool(s.get("outputs")) and
      all(nonempty(os.path.join(out, v)) for v in s["outputs"].values()), str(s.get("outputs")))

# can.log through the project's decoder: every frame both nodes sent, no transfer rejected.
decode = subprocess.run([os.path.join(build, "sil/nodes/canlog_decode"), os.path.join(out, "can.log"),
                         "--ticks", str(plant.get("ticks", 0))], capture_output=True, text=True)
try:
    log = json.loads(decode.stdout)
except ValueError:
    log = {}
sent = plant.get("frames_tx", -1) + fcn.get("frames_tx", -1)
check("can.log decodes with canlog_decode: every frame, nothing rejected",
      decode.returncode == 0 and log.get("frames") == sent and log.get("state_rejected") == 0
      and log.get("commands_rejected") == 0 and log.get("state_transfers_accepted") == plant.get("states_sent"),
      "exit %d, %s of %s frames, states %s of %s, rejected %s/%s" % (decode.returncode, log.get("frames"), sent,
      log.get("state_transfers_accepted"), plant.get("states_sent"), log.get("state_rejected"), log.get("commands_rejected")))
# can-utils' own parser (log2asc reads the log as canplayer does): one frame per line.
import shutil
if shutil.which("log2asc"):
    asc = subprocess.run(["log2asc", "-I", os.path.join(out, "can.log"), "vcan0"], capture_output=True, text=True)
    frames = sum(1 for line in asc.stdout.splitlines() if " Rx " in line)
    check("can.log parses with can-utils (log2asc, canplayer's format): every frame", asc.returncode == 0 and frames == sent,
          "exit %d, %d of %d frames" % (asc.returncode, frames, sent))
else:
    print("info: log2asc (can-utils) not installed: can-utils parse not checked")
check("bus load from the recording, not the fallback", run.get("bus_load_source") == "can.log", str(run.get("bus_load_source")))

# The controller log: one record per position-loop tick (200 Hz) of the whole flight, none
# dropped, stamped with the plant's sample time (hold ticks + flight tick) x 1 ms.
import importlib.util
spec = importlib.util.spec_from_file_location("controller_log", os.path.join(os.environ["ROOT"], "tools/controller_log.py"))
cl = importlib.util.module_from_spec(spec); spec.loader.exec_module(cl)
try:
    columns, rows = cl.read(os.path.join(out, "controller_log.csv"))
except (OSError, ValueError) as exc:
    columns, rows = [], []
    print("info: controller log: %s" % exc)
expected = int(round(duration * 200)) + 1
cinfo = fcn.get("controller_log") or {}
check("controller log: one record per position tick, none dropped",
      len(rows) == expected and cinfo.get("records") == expected and cinfo.get("dropped") == 0 and cinfo.get("write_errors") == 0,
      "%d rows (expected %d), fc_node.json %s" % (len(rows), expected, cinfo))
hold = plant.get("hold_ticks", -1)
check("controller log: sample time = (plant hold ticks + flight tick) x 1 ms on every record",
      bool(rows) and all(int(r[0]) == (hold + int(r[1])) * 1000 for r in rows), "hold_ticks %s" % hold)

# The CSV: the estimate is the controller's (present, not zeros), equal to the in-process
# twin's (same codecs, same float build) within float rounding over the whole flight.
def table(directory):
    with open(os.path.join(directory, "ppc-ndic-hdo_float_feasible.csv")) as f:
        r = csv.DictReader(f)
        return r.fieldnames, {round(float(x["t_s"]), 4): x for x in r}
try:
    fields, sil = table(out)
except OSError as exc:
    fields, sil = [], {}
    print("info: CSV: %s" % exc)
est = ("fdx_est_N", "fdy_est_N", "fdz_est_N")
check("CSV: the HDO estimate columns are present and not zero",
      all(c in fields for c in est) and any(abs(float(r["fdx_est_N"] or 0)) > 1e-3 for r in sil.values()))
try:
    _, twin = table(os.path.join(out, "inprocess_twin"))
    common = sorted(set(sil) & set(twin))
    worst = max(abs(float(sil[t][c]) - float(twin[t][c])) for t in common for c in est)
    scale = max(abs(float(twin[t][c])) for t in common for c in est)
    # float rounding: %.9g in both files, one float ulp (6e-8 relative) of the largest value
    check("CSV: HDO estimate equals the in-process twin's over the whole flight (float rounding)",
          len(common) == len(twin) == expected and worst <= 1.2e-7 * scale,
          "max |diff| %.3g N over %d rows (largest estimate %.3g N)" % (worst, len(common), scale))
except (OSError, KeyError, ValueError) as exc:
    check("CSV: HDO estimate vs the in-process twin", False, str(exc))

check("window metrics of a %g s flight are absent (null), not 0" % duration,
      "max_abs_err_window_m" in run and run["max_abs_err_window_m"] is None and run.get("window_flown") is False,
      str(run.get("max_abs_err_window_m")))
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
PY
