#!/usr/bin/env bash
# A small campaign end to end: the same seed writes the same summary.json and CSV byte for
# byte whatever the job count; three shards merged write exactly the unsharded summary, and
# a shard of the other schedule (--schedule) is refused;
# the summary has the documented schema and no non-finite run (check_campaign_summary.py,
# which also holds the rate bars). Usage: test_campaign.sh CAMPAIGN_BINARY WORK_DIR
set -euo pipefail
campaign=$1
work=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$work"
mkdir -p "$work"
small=(--runs 8 --seed 20261216 --controllers ndic-hdo,ppc-ndic-hdo --configs flight --duration 10)

"$campaign" "${small[@]}" --jobs 1 --out "$work/a" >/dev/null 2>"$work/a.log"
"$campaign" "${small[@]}" --jobs 2 --out "$work/b" >/dev/null 2>"$work/b.log"
cmp "$work/a/summary.json" "$work/b/summary.json"
cmp "$work/a/flights.csv" "$work/b/flights.csv"
echo "determinism: identical summary.json and flights.csv with 1 and 2 jobs"

for k in 1 2 3; do
  "$campaign" "${small[@]}" --jobs 2 --shard "$k/3" --out "$work/shard$k" >/dev/null 2>>"$work/shards.log"
done
"$campaign" --merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged" >/dev/null
cmp "$work/a/summary.json" "$work/merged/summary.json"
cmp "$work/a/flights.csv" "$work/merged/flights.csv"
echo "shard/merge: 3 shards merged == unsharded, byte for byte"

# Two of three shards are not the campaign: the merge must refuse.
if "$campaign" --merge "$work/shard1" "$work/shard2" --out "$work/partial" >/dev/null 2>&1; then
  echo "merge of an incomplete set of shards succeeded" >&2
  exit 1
fi
# A shard flown in the image's order of a position tick (--schedule position-deferred) is part
# of another campaign: its file says so, and a merge with tick()'s shards is refused.
"$campaign" "${small[@]}" --jobs 2 --shard 3/3 --schedule position-deferred --out "$work/shard3d" >/dev/null 2>>"$work/shards.log"
grep -qx "schedule position-deferred" "$work/shard3d/shard_3_of_3.txt"
grep -qx "schedule position-first" "$work/shard3/shard_3_of_3.txt"
if "$campaign" --merge "$work/shard1" "$work/shard2" "$work/shard3d" --out "$work/mixed" >/dev/null 2>&1; then
  echo "merge of shards of two schedules succeeded" >&2
  exit 1
fi
echo "shard/merge: a shard of the other schedule is refused"
# Bad options are refused (status 2), not read as defaults.
for bad in "--runs 0" "--shard 4/3" "--profile windy" "--controllers pid" "--sweep nothing" "--schedule sideways"; do
  # shellcheck disable=SC2086
  if "$campaign" $bad --out "$work/bad" >/dev/null 2>&1; then
    echo "campaign accepted $bad" >&2
    exit 1
  fi
done
/usr/bin/python3 "$here/check_campaign_summary.py" "$work/a/summary.json"
