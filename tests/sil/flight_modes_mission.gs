# The mission of tests/sil/test_flight_modes.sh (ground_station script; node seconds are the
# plant's simulated seconds in lockstep).
wait-node-s 1          # the plant publishes: the state is fresh
info                   # uavcan.protocol.GetNodeInfo answered
arm
expect accepted
takeoff 1.5
expect accepted
wait-mode hover 120
wait-node-s 10         # hover: the last 5 s of it are measured
start helix
expect accepted
wait-node-s 17         # the helix from the hover point: its 4 s start ramp and a period (12.6 s)
land
expect accepted
wait-mode disarmed 180 # touchdown confirmed: disarmed by the node
wait-node-s 3          # no re-arm without a command
arm
expect accepted
takeoff 1.5
expect accepted
wait-mode hover 120
wait-node-s 3
kill
expect accepted
wait-node-s 3          # on the ground, disarmed, not re-armed
