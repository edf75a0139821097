#!/usr/bin/env bash
# tests/sil/test_node_restart.sh -- the flight controller killed mid-flight and restarted, in
# ONE with_vcan boot (tests/sil/node_restart_guest.sh). (The ESCs' stop after the controller is
# killed: sil_socketcan, case b2.)
#   R (the commanded flight, lockstep, still air): armed and hovering at 1.5 m when fc_node is
#     SIGKILLed; started again 1 s later with the same command line, fc_node comes up disarmed
#     and stays disarmed (no silent re-arm: only an arm command arms), the rotors stop (by its
#     stop commands, or by the ESC timeout when it took longer than the plant's 2.1 s of resends
#     to come up) and the vehicle comes down to the ground and stays there.
# Env: FC_SIL_BUILD, FC_SIL_OUT. Last line "N passed, M failed".
set -u -o pipefail
# shellcheck source=tests/sil/vcan_test.sh
. "$(dirname "${BASH_SOURCE[0]}")/vcan_test.sh"  # ROOT, BUILD, OUT, vcan_test_fresh/_require/_boot
vcan_test_fresh R
vcan_test_require firmware/app/linux/fc_node sil/nodes/plant_node sil/nodes/ground_station
vcan_test_boot 300 "$ROOT/tests/sil/node_restart_guest.sh" "$OUT" "$BUILD"
/usr/bin/python3 - "$OUT" "$boot_rc" "$wall_s" <<'PY'
import sys
from vcan_check import begin, check, finish, info, load, status
begin(sys.argv)
check("boot: the guest ran the flight to its end", "R_fc" in status, "guest status %s" % status)

# ---- R: the commanded flight's controller killed in hover and restarted
first, again = load("R", "fc_node.json"), load("R", "restarted", "fc_node.json")
pr, gs_hover, gs_after = load("R", "plant_node.json"), load("R", "gs_hover.json"), load("R", "gs_after.json")
check("R: armed and hovering before the kill (ground_station)", status.get("R_gs_hover") == 0 and not first,
      "gs exit %s; killed node's report %s (SIGKILL writes none)" % (status.get("R_gs_hover"), "absent" if not first else "present"))
check("R: the restarted fc_node came up disarmed and stayed disarmed (no silent re-arm)",
      status.get("R_gs_after") == 0 and again.get("final_mode") == "disarmed" and again.get("flights_started") == 0
      and again.get("closed_loop_ticks") == 0 and again.get("arms") == 0,
      "gs exit %s, final mode %s, flights started %s, closed-loop ticks %s, arms %s, ticks %s" % (
          status.get("R_gs_after"), again.get("final_mode"), again.get("flights_started"), again.get("closed_loop_ticks"),
          again.get("arms"), again.get("ticks")))
g, er = pr.get("ground", {}), pr.get("esc", {})
# Who stopped the rotors depends on the host: the plant's resends cover 2.1 s of wall time, so a
# restarted node up within them stops them with its first command, a later one finds them
# stopped by the ESC timeout (K asserts that timeout).
info("R: rotors stopped by %s" % ("the ESC timeout (%s ms after the last command)" % er.get("stop_after_last_command_ms")
                                 if er.get("timeout_stops") else "the restarted node's stop commands (within the resends)"))
check("R: the vehicle came down to the ground and stays there (the restarted node commands 0 rad/s)",
      g.get("on_ground_at_end") is True and g.get("arrivals", 0) >= 1 and pr.get("plant", {}).get("final_z_m", -1) >= -0.001,
      "on the ground at end %s, arrivals %s, max impact %.2f m/s, final z %.3f m" % (
          g.get("on_ground_at_end"), g.get("arrivals"), g.get("max_impact_speed_m_s", -1), pr.get("plant", {}).get("final_z_m", -1)))
finish()
PY
