# State loss in hover (tests/sil/test_flight_modes.sh): the plant's sensors fail on SIGUSR1.
wait-node-s 1
arm
expect accepted
takeoff 1.5
expect accepted
wait-mode hover 120
wait-node-s 5
shell kill -USR1 $PLANT_PID       # every state from now on has a NaN position
wait-mode failsafe-descent 30
wait-mode disarmed 60             # the rotors stop at 4 s
wait-node-s 1
shell kill -USR1 $PLANT_PID       # the state is back
wait-node-s 4                     # no re-arm without a command
