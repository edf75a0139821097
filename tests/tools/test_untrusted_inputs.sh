#!/usr/bin/env bash
# Untrusted input to the host programs gets a defined reaction, never undefined behaviour:
#  - canlog_decode: lines with a negative, non-finite or absurd timestamp are counted as
#    unparsed (they used to reach a float-to-integer cast out of range, and "(inf)" wrote
#    "recording_wall_s": -nan, which is not JSON); the output stays valid JSON;
#  - fc_node, plant_node, helix_experiment: --duration beyond a day is refused (exit 2)
#    instead of overflowing the tick count;
#  - fc_node --flight with an unknown program, ground_station with a step it does not know or
#    a command without its argument: refused before anything is sent (exit 2).
# Usage: test_untrusted_inputs.sh BUILD_DIR
set -u -o pipefail
build=$1
work=$(mktemp -d /tmp/untrusted.XXXXXX)
fail=0
# The last two lines are good: a small time and a Unix time as candump -L writes it.
printf '%s\n' '(-1) vcan0 123#' '(inf) vcan0 123#' '(nan) vcan0 123#' '(1e300) vcan0 123#' \
  '(1.000000) vcan0 123#00' '(1781600000.123456) vcan0 123#01' >"$work/bad.log"
"$build/sil/nodes/canlog_decode" "$work/bad.log" >"$work/out.json" 2>"$work/err.txt"
rc=$?
if ! /usr/bin/python3 -c "
import json, sys
d = json.load(open('$work/out.json'))
assert d['lines'] == 6 and d['unparsed'] == 4 and d['frames'] == 2, d
" ; then
  echo "FAIL canlog_decode on untrusted timestamps (exit $rc): $(cat "$work/out.json" "$work/err.txt")"
  fail=1
else
  echo "PASS canlog_decode: 4 bad timestamps counted as unparsed, valid JSON"
fi
for prog in firmware/app/linux/fc_node sil/nodes/plant_node sil/experiment/helix_experiment; do
  "$build/$prog" --duration 5e77 --out "$work/o" >/dev/null 2>&1
  rc=$?
  if [ "$rc" -eq 2 ]; then
    echo "PASS $prog refuses --duration 5e77"
  else
    echo "FAIL $prog --duration 5e77: exit $rc (want 2)"
    fail=1
  fi
done
refused() {  # refused NAME COMMAND...: exit status 2 wanted
  local name=$1; shift
  "$@" >/dev/null 2>&1
  local rc=$?
  if [ "$rc" -eq 2 ]; then echo "PASS $name"; else echo "FAIL $name: exit $rc (want 2)"; fail=1; fi
}
refused "fc_node refuses --flight bogus" "$build/firmware/app/linux/fc_node" --flight bogus --out "$work/o"
refused "fc_node refuses --state-source bogus" "$build/firmware/app/linux/fc_node" --state-source bogus --out "$work/o"
refused "fc_node refuses --schedule bogus" "$build/firmware/app/linux/fc_node" --schedule bogus --out "$work/o"
refused "fc_node refuses --boot-faults on the self-arming paper experiment" "$build/firmware/app/linux/fc_node" --flight paper-experiment --boot-faults both --out "$work/o"
refused "helix_experiment refuses --schedule bogus" "$build/sil/experiment/helix_experiment" --schedule bogus --out "$work/o"
refused "fc_node refuses --estimator-latency-ms 33 (beyond the filter's 32 ms)" "$build/firmware/app/linux/fc_node" --estimator-latency-ms 33 --out "$work/o"
refused "fc_node refuses --precision fixed for the commanded flight (no fixed-point mode machine flown)" "$build/firmware/app/linux/fc_node" --precision fixed --out "$work/o"
refused "fc_node refuses --precision fixed on the estimator (no fixed-point estimator)" "$build/firmware/app/linux/fc_node" --precision fixed --flight paper-experiment --state-source estimator --out "$work/o"
refused "ground_station refuses a takeoff without its height" "$build/sil/nodes/ground_station" --run "arm; takeoff"
refused "ground_station refuses an unknown step" "$build/sil/nodes/ground_station" --run "arm; frobnicate"
refused "ground_station refuses an unknown result to expect" "$build/sil/nodes/ground_station" --run "arm; expect maybe"
refused "ground_station refuses a restart with an unknown argument" "$build/sil/nodes/ground_station" --run "restart now"
refused "plant_node refuses --esc-status maybe" "$build/sil/nodes/plant_node" --esc-status maybe --out "$work/o"
refused "plant_node refuses a negative --esc-status-from-s" "$build/sil/nodes/plant_node" --esc-status-from-s -1 --out "$work/o"
rm -rf "$work"
exit $fail
