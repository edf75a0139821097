#!/usr/bin/env bash
# tests/hal_linux/run_in_vcan.sh -- runs COMMAND (the SocketCAN HAL tests) inside
# sil/vcan/with_vcan, after adding a classic-only vcan, fcvcan16 (MTU 16, CAN_MTU), for
# the test that open() with fd_frames fails on such an interface, and fcvcandown, which the
# interface down/up test takes down and up (so vcan0 stays up for the others).
#
#   sil/vcan/with_vcan --timeout 120 -- tests/hal_linux/run_in_vcan.sh COMMAND [ARGS...]
#
# The interface is added only inside user-mode Linux (a private kernel, gone after the
# run); on a native host nothing is changed and those two tests skip.
set -u
if [[ ${FC_VCAN_KERNEL:-} == user-mode-linux ]]; then
    ip link add dev fcvcan16 up mtu 16 type vcan ||
        echo "run_in_vcan.sh: could not add fcvcan16 (MTU 16); its test will skip" >&2
    ip link add dev fcvcandown up type vcan ||
        echo "run_in_vcan.sh: could not add fcvcandown; the interface down/up test will skip" >&2
fi
exec "$@"
