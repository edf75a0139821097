# Flight E of tests/sil/test_flight_modes.sh: the boot's faults (fc_node --boot-faults both:
# a fault record and a watchdog reset, as on a board whose earlier run faulted) and their
# acknowledge, the ESCs' uavcan.equipment.esc.Status in the pre-arm check, and
# uavcan.protocol.RestartNode (plant_node --esc-status-from-s 2: the ESCs are silent for the
# first 2 s of plant time).
wait-node-s 1          # the state is fresh, the ESCs not heard yet
arm
expect fault-record-unread  # the pre-arm order: the boot's health before the ESCs
acknowledge-faults
expect accepted
arm
expect escs-not-reporting
wait-node-s 2          # the ESCs report from plant time 2 s on (10 Hz each)
arm
expect accepted
restart                # armed: refused (ok = false), nothing restarts
expect-param refused
restart bad-magic      # a wrong magic number: refused
expect-param refused
disarm
expect accepted
param set fm.link_hold_s 20  # set, not saved: the restart reloads the store (default 10)
expect-param accepted
restart                # disarmed: accepted, the node restarts (its uptime begins again)
expect-param ok
param get fm.link_hold_s
expect-value 10
wait-node-s 1          # the restarted node hears the ESCs again (0.5 s timeout)
arm
expect accepted
disarm
expect accepted
