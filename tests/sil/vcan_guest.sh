# Sourced by the scripted vcan guests (flight_modes_guest.sh, parameters_guest.sh,
# node_restart_guest.sh) with their arguments OUT BUILD: sets out, build, ROOT_DIR and the
# nodes' paths (fc, plant, gs); log() writes to stderr under the guest's name; nap S sleeps S
# seconds in bash itself; wait_bound N waits for fc_node's socket.
# shellcheck shell=bash disable=SC2034  # the variables are for the scripts that source this file
out=$1 build=$2
ROOT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
fc=$build/firmware/app/linux/fc_node
plant=$build/sil/nodes/plant_node
gs=$build/sil/nodes/ground_station
guest_name=$(basename "$0" .sh)
log() { printf '%s: %s\n' "$guest_name" "$*" >&2; }

# sleep(1) is one fork+exec, tens of ms in user-mode Linux, a second under load: nap reads a
# pipe nobody writes to, with a timeout (opened read-write: no blocking open; no /dev/fd for
# <(:) in the guest).
quiet_fifo=$(mktemp -u /tmp/nap.XXXXXX) && mkfifo "$quiet_fifo" && exec {quiet_fd}<>"$quiet_fifo" && rm -f "$quiet_fifo"
nap() { read -r -t "$1" -u "$quiet_fd" _; return 0; }

# Waits until vcan0 lists at least N receive filters (fc_node's socket is bound once all of its
# filters are), at most 5 s.
wait_bound() {
    local i
    for ((i = 0; i < 250; i++)); do
        (($(grep -c "^ *vcan0 " /proc/net/can/rcvlist_fil 2>/dev/null) >= $1)) && return 0
        nap 0.02
    done
    return 1
}
