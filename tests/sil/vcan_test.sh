# Sourced (after `set -u -o pipefail`) by the vcan tests that boot one user-mode Linux guest
# for their flights (test_sil.sh, test_fault_bridge.sh, test_node_restart.sh): sets ROOT,
# BUILD (FC_SIL_BUILD, else the first of build/host-release and build/sil-local with fc_node and
# plant_node), OUT (FC_SIL_OUT, else a new /tmp/<script>.XXXXXX) and PYTHONPATH (so their
# checkers import vcan_check.py), and defines
#   vcan_test_fresh NAME...        removes OUT/NAME... and OUT/guest_status of an earlier run
#   vcan_test_require EXE...       each EXE (a path below BUILD) is built, or the summary line, exit 1
#   vcan_test_boot TIMEOUT_S GUEST ARG...
#                                  one sil/vcan/with_vcan boot running GUEST ARG...; sets boot_rc
#                                  (with_vcan's exit status) and wall_s (the boot's wall seconds)
# The guests themselves source vcan_guest.sh; the checkers import vcan_check.py.
# shellcheck shell=bash disable=SC2034  # the variables are for the scripts that source this file
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
vcan_test_name=$(basename "$0" .sh)
BUILD=${FC_SIL_BUILD:-}
if [[ -z $BUILD ]]; then
    BUILD=$ROOT/build/host-release
    for b in build/host-release build/sil-local; do
        [[ -x $ROOT/$b/firmware/app/linux/fc_node && -x $ROOT/$b/sil/nodes/plant_node ]] && { BUILD=$ROOT/$b; break; }
    done
fi
OUT=${FC_SIL_OUT:-$(mktemp -d "/tmp/$vcan_test_name.XXXXXX")}
mkdir -p "$OUT"
export PYTHONPATH=$ROOT/tests/sil${PYTHONPATH:+:$PYTHONPATH}

vcan_test_fresh() {
    local d
    for d in "$@"; do rm -rf "${OUT:?}/$d"; done
    rm -f "$OUT/guest_status"
}

vcan_test_require() {
    local exe
    for exe in "$@"; do
        [[ -x $BUILD/$exe ]] || { echo "$vcan_test_name: $BUILD/$exe is not built"; echo "0 passed, 1 failed"; exit 1; }
    done
}

vcan_test_boot() {
    local timeout_s=$1 t0=${EPOCHREALTIME/[.,]/} dt_us
    shift
    "$ROOT/sil/vcan/with_vcan" --timeout "$timeout_s" -- "$@"
    boot_rc=$?
    dt_us=$((${EPOCHREALTIME/[.,]/} - t0))
    printf -v wall_s '%d.%d' $((dt_us / 1000000)) $((dt_us % 1000000 / 100000))
}
