# tests/sil/test_node_restart.sh, flight R: armed and hovering when fc_node is killed.
wait-node-s 1
arm
expect accepted
takeoff 1.5
expect accepted
wait-mode hover 120
wait-node-s 2
