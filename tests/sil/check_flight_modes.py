"""Checks the commanded flights of tests/sil/test_flight_modes.sh from what the processes wrote:
fc_node.json (commands, mode transitions), mode_log.csv (fc_node: mode, reference, envelope and
rotor command per tick), controller_log.csv (fc_node: the controller's limit counters), the
plant's truth (ppc-ndic-hdo_float_feasible.csv, every 5th tick, and plant_node.json) and the
ground tool's gs.json. Usage: check_flight_modes.py OUT BOOT_RC WALL_S"""
import math, sys
from vcan_check import begin, check, finish, info, load, rows, status

begin(sys.argv)

G = 9.81
MODES = ["disarmed", "armed", "takeoff", "hover", "trajectory", "land", "failsafe-hold", "failsafe-descent"]

def flight(d):
    fc, plant, gs = load(d, "fc_node.json"), load(d, "plant_node.json"), load(d, "gs.json")
    mode_log = {}
    for r in rows(d, "mode_log.csv"):  # the last row of a tick time wins (a gap judged before a tick)
        mode_log[int(r["tick_time_us"]) // 1000] = r
    truth = {int(round(float(r["t_s"]) * 1000)): r for r in rows(d, "ppc-ndic-hdo_float_feasible.csv")}
    return fc, plant, gs, mode_log, truth

def transitions(fc, to=None, cause=None):
    return [t for t in fc.get("mode_transitions", []) if (to is None or t["to"] == to) and (cause is None or t["cause"] == cause)]
def ms(t): return int(round(t["at_s"] * 1000))
def pos(r): return [float(r[k]) for k in ("x_m", "y_m", "z_m")]
def ref(r): return [float(r[k]) for k in ("ref_x_m", "ref_y_m", "ref_z_m")]
def env(r): return [float(r[k]) for k in ("env_x_m", "env_y_m", "env_z_m")]
def rotors(r, prefix): return [float(r[prefix % i]) for i in range(1, 5)]

# ================================================================== flight M
fc, plant, gs, mode_log, truth = flight("m")
before = load("m", "gs_before_state.json")
check("M: every process exited 0", all(status.get(k) == 0 for k in ("m_gs_before", "m_gs", "m_plant", "m_fc")),
      " ".join("%s=%s" % (k, status.get(k)) for k in ("m_gs_before", "m_gs", "m_plant", "m_fc")))
answers = [e for e in before.get("events", []) if e.get("event") == "answer"]
cmds = fc.get("commands", [])
check("M: arm refused before the state is fresh, reason shown on the bus",
      bool(answers) and answers[0]["result"] == "state-stale" and bool(cmds) and cmds[0]["kind"] == "arm"
      and cmds[0]["result"] == "state-stale" and fc.get("arm_refusals", {}).get("state-stale") == 1,
      "ground tool read: %s; fc_node: %s" % (answers[0]["result"] if answers else None, cmds[0] if cmds else None))
arm = [c for c in cmds if c["kind"] == "arm" and c["result"] == "accepted"]
check("M: arm accepted once the state is fresh", len(arm) == 2, "%d accepted arms, first at %.3f s" % (len(arm), arm[0]["at_s"] if arm else -1))
to_hover = transitions(fc, "hover", "takeoff-complete")
takeoffs = transitions(fc, "takeoff", "takeoff")
ok = len(to_hover) == 2 and len(takeoffs) == 2
if ok:
    t_h = ms(to_hover[0]); z = pos(truth[t_h - t_h % 5])[2] if (t_h - t_h % 5) in truth else float("nan")
    check("M: takeoff from the ground to hover at 1.5 m", abs(z + 1.5) < 0.05 and pos(truth[0])[2] == 0.0,
          "on the ground at z = %.3f m; takeoff %.3f -> hover %.3f s (%.2f s), z = %.4f m at hover entry"
          % (pos(truth[0])[2], takeoffs[0]["at_s"], to_hover[0]["at_s"], to_hover[0]["at_s"] - takeoffs[0]["at_s"], z))
else:
    check("M: takeoff to hover", False, str(fc.get("mode_transitions")))
traj = transitions(fc, "trajectory", "start-reference")
land = transitions(fc, "land", "land")
touch = transitions(fc, "disarmed", "touchdown")
def error_over(t_from, t_to, want_mode, airborne_only=False):
    worst, n = [0.0, 0.0, 0.0], 0
    inside, tilt = True, 0.0
    for k in range(t_from - t_from % 5 + 5, t_to, 5):
        r, m = truth.get(k), mode_log.get(k)
        if r is None or m is None or MODES[int(m["mode"])] != want_mode: continue
        if airborne_only and pos(r)[2] > -0.01: continue
        e = [a - b for a, b in zip(pos(r), ref(m))]
        worst = [max(w, abs(x)) for w, x in zip(worst, e)]
        inside = inside and all(abs(x) < h for x, h in zip(e, env(m)))
        tilt = max(tilt, abs(float(r["phi_rad"])), abs(float(r["theta_rad"])))
        n += 1
    return worst, n, inside, tilt
if traj and to_hover:
    t_hover, t_traj = ms(to_hover[0]), ms(traj[0])
    worst, n, _, _ = error_over(t_traj - 5000, t_traj, "hover")
    whole, _, _, _ = error_over(t_hover, t_traj, "hover")
    check("M: hover within 1 cm (every axis, the last 5 s before the helix, paper disturbances)",
          n >= 990 and max(worst) < 0.01,
          "max |e| x/y/z = %s mm over %d samples (whole %.1f s hover from its entry: %s mm)"
          % ("/".join("%.2f" % (1e3 * w) for w in worst), n, (t_traj - t_hover) / 1000, "/".join("%.2f" % (1e3 * w) for w in whole)))
    last_hover, first_traj = mode_log.get(t_traj - 1), mode_log.get(t_traj)
    d = max(abs(a - b) for a, b in zip(ref(last_hover), ref(first_traj))) if last_hover and first_traj else float("inf")
    check("M: the helix starts from the hover point", d < 1e-5, "|ref(start) - hover point| = %.2e m" % d)
if traj and land:
    t_traj, t_land = ms(traj[0]), ms(land[0])
    worst, n, inside, tilt = error_over(t_traj, t_land, "trajectory")
    logs = [r for r in rows("m", "controller_log.csv")]
    def before(t):  # the controller log's cumulative counters at its last record before sample time t
        last = {}
        for r in logs:
            if int(r["sample_time_us"]) >= t * 1000: break
            last = r
        return last
    counters = ("envelope_clamps", "tilt_limited", "thrust_limited", "mixer_saturations")
    a, b = before(t_traj), before(t_land)
    limits = {k: int(b.get(k, -1)) - int(a.get(k, 0)) for k in counters}
    check("M: the helix flown inside the PPC envelope and the tilt and lift limits (the flight configuration's bounds)",
          n > 2500 and inside and all(v == 0 for v in limits.values()) and tilt < math.radians(45),
          "%.1f s of helix, %d samples, every |e_i| < rho_i: %s; max |e| x/y/z = %s mm; max tilt %.2f deg (limit 45);"
          " limit counters during the helix %s" % ((t_land - t_traj) / 1000, n, inside,
          "/".join("%.2f" % (1e3 * w) for w in worst), math.degrees(tilt), limits))
if land and touch:
    t_land, t_touch = ms(land[0]), ms(touch[0])
    # Landing straight from the moving helix: without the smooth stop the land reference started
    # at rest at the helix's last point (measured: 3.5 m error, 65 deg tilt). The contact with
    # the ground (the reference goes on down, the vehicle cannot) is reported, not asserted.
    lw, ln, linside, ltilt = error_over(t_land, t_touch, "land", airborne_only=True)
    t_ground = next((k for k in sorted(truth) if t_land < k and pos(truth[k])[2] > -0.01), t_touch)  # within 1 cm of the ground
    a, b, c = before(t_land), before(t_ground), before(t_touch)
    land_counts = {k: int(b.get(k, -1)) - int(a.get(k, 0)) for k in counters}
    check("M: landing straight from the moving helix stops it smoothly (braking_offset.hpp): airborne inside the"
          " envelope, no limit reached", ln > 1000 and linside and all(v == 0 for v in land_counts.values()),
          "%d samples, max |e| %s mm" % (ln, "/".join("%.1f" % (1e3 * w) for w in lw)))
    info("M: landing from the moving helix, airborne (%.2f s, z < -1 cm): max |e| x/y/z = %s mm, inside the envelope %s,"
         " max tilt %.1f deg, counters %s; from 1 cm above the ground until touchdown is confirmed (%.2f s): counters %s"
         % ((t_ground - t_land) / 1000, "/".join("%.1f" % (1e3 * w) for w in lw), linside, math.degrees(ltilt),
            {k: int(b.get(k, -1)) - int(a.get(k, 0)) for k in counters}, (t_touch - t_ground) / 1000,
            {k: int(c.get(k, -1)) - int(b.get(k, 0)) for k in counters}))
    k = t_touch - t_touch % 5
    z = pos(truth[k])[2] if k in truth else float("nan")
    check("M: land, disarmed on touchdown (by the node, confirmed 0.5 s on the ground)",
          abs(z) < 0.05 and 0.5 < (t_touch - t_land) / 1000 < 60,
          "land at %.3f s, disarmed (touchdown) at %.3f s (%.2f s), truth z = %.4f m" % (land[0]["at_s"], touch[0]["at_s"],
          (t_touch - t_land) / 1000, z))
    next_arm = arm[1]["at_s"] * 1000 if len(arm) > 1 else float("inf")
    quiet = [m for k, m in mode_log.items() if t_touch <= k < next_arm]
    check("M: no re-arm after touchdown without a command", bool(quiet) and all(MODES[int(m["mode"])] == "disarmed" for m in quiet)
          and fc.get("arms") == len(arm), "%.1f s disarmed until the next arm command; arms %s = accepted arm commands %d"
          % (len(quiet) / 1000, fc.get("arms"), len(arm)))
kill = [c for c in cmds if c["kind"] == "kill"]
if kill:
    t_k = int(round(kill[0]["at_s"] * 1000))
    m_k, m_prev = mode_log.get(t_k), mode_log.get(t_k - 1)
    after = [r for k, r in truth.items() if k >= t_k]
    prev_truth = truth.get(t_k - t_k % 5 - 5 if t_k % 5 == 0 else t_k - t_k % 5)
    check("M: kill in hover: rotors at 0 rad/s on the first tick after the command (the plant applies them from that tick)",
          kill[0]["result"] == "accepted" and kill[0]["mode_before"] == "hover" and m_k is not None and m_prev is not None
          and all(w == 0.0 for w in rotors(m_k, "w%d_cmd")) and all(w > 0 for w in rotors(m_prev, "w%d_cmd"))
          and bool(after) and all(all(w == 0.0 for w in rotors(r, "w%d_rad_s")) for r in after),
          "kill judged at %.3f s: rotor command %s rad/s the tick before, %s on the kill's tick; the plant's rotors 0 on all"
          " %d logged ticks after; the vehicle fell to the ground at %.2f m/s" % (kill[0]["at_s"],
          [round(w, 1) for w in rotors(m_prev, "w%d_cmd")] if m_prev else None, rotors(m_k, "w%d_cmd") if m_k else None,
          len(after), plant.get("ground", {}).get("max_impact_speed_m_s", -1)))
    check("M: no re-arm after the kill", fc.get("final_mode") == "disarmed"
          and all(MODES[int(m["mode"])] == "disarmed" for k, m in mode_log.items() if k >= t_k), str(fc.get("final_mode")))
# NodeStatus at 1 Hz with the mode
st = gs.get("node_status", [])
ups = sorted({s[1] for s in st})
periodic = len(st) - len([e for e in gs.get("events", []) if e.get("event") == "answer"])
span = ups[-1] - ups[0] + 1 if ups else 0
check("M: NodeStatus every second of the node's clock, carrying the mode",
      bool(ups) and ups == list(range(ups[0], ups[-1] + 1)) and abs(periodic - span) <= 1
      and {s[2] for s in st} >= {"disarmed", "armed", "hover", "trajectory", "land"},
      "%d NodeStatus received over %d s of uptime (%d besides the answers), modes seen %s; fc_node sent %s"
      % (len(st), span, periodic, sorted({s[2] for s in st}), fc.get("node_status", {}).get("sent")))
ni = [e for e in gs.get("events", []) if e.get("event") == "node-info"]
check("M: GetNodeInfo answered (name, software version, commit, unique ID)",
      bool(ni) and ni[0]["name"] == "org.ppcfc.fc_node" and fc.get("get_node_info", {}).get("responses", 0) >= 1,
      str(ni[0]) if ni else "no response")
check("M: the ground tool's frames all accepted, none refused", fc.get("command_frames", {}).get("accepted", 0) > 0
      and sum(v for k, v in fc.get("command_frames", {}).items() if k != "accepted") == 0, str(fc.get("command_frames")))
info("M: %.1f s of simulated flight, plant real-time factor %s, ground arrivals %s"
     % (plant.get("flight_s", 0), plant.get("real_time_factor"), plant.get("ground", {}).get("arrivals")))

# ================================================================== flight S
fc, plant, gs, mode_log, truth = flight("s")
check("S: every process exited 0", all(status.get(k) == 0 for k in ("s_gs", "s_plant", "s_fc")),
      " ".join("%s=%s" % (k, status.get(k)) for k in ("s_gs", "s_plant", "s_fc")))
toggles = plant.get("sensor_fault_toggles_at_tick", [])
fs = transitions(fc, "failsafe-descent", "state-lost")
done = transitions(fc, "disarmed", "descent-complete")
if len(toggles) == 2 and fs and done:
    t_cut, t_back, t_fs, t_done = toggles[0], toggles[1], ms(fs[0]), ms(done[0])
    last_valid = t_cut - 1
    check("S: state loss in hover -> failsafe-descent on the first tick the newest state is older than 50 ms",
          fs[0]["from"] == "hover" and t_fs - last_valid == 51,
          "last valid sample %d ms, failsafe at %d ms: %d ms after it" % (last_valid, t_fs, t_fs - last_valid))
    desc = [mode_log[k] for k in range(t_fs, t_done) if k in mode_log]
    speeds = [rotors(m, "w%d_cmd") for m in desc]
    level = all(max(w) == min(w) for w in speeds)
    falling = all(b[0] <= a[0] for a, b in zip(speeds, speeds[1:]))
    check("S: the descent as documented: open loop, every rotor at the same speed, lift non-increasing, rotors"
          " stopped at 4 s, disarmed", level and falling and abs((t_done - t_fs) - 4000) <= 1
          and all(int(m["drive"]) == 3 for m in desc) and all(w == 0.0 for w in rotors(mode_log[t_done], "w%d_cmd")),
          "%d ticks, rotors %.1f -> %.1f rad/s, disarmed %.3f s after the failsafe" % (len(desc), speeds[0][0], speeds[-1][0],
          (t_done - t_fs) / 1000))
    z0 = pos(truth[t_fs - t_fs % 5])[2]
    ground = next((k for k in sorted(truth) if k > t_fs and pos(truth[k])[2] >= 0.0), None)
    v_impact = plant.get("ground", {}).get("max_impact_speed_m_s", float("nan"))
    tilt = max(max(abs(float(truth[k]["phi_rad"])), abs(float(truth[k]["theta_rad"]))) for k in truth if t_fs <= k < (ground or t_done))
    # Drag-free bound of flight-modes.md §3 with the plant's 5 % weaker rotors (f scaled by 0.95).
    f0, f1, tr = 0.95 * 0.95, 0.90 * 0.95, 1.0
    t = (ground - t_fs) / 1000 if ground else float("nan")
    bound = G * ((1 - f0) * t + (f0 - f1) * t * t / (2 * tr)) if t < tr else G * ((1 - (f0 + f1) / 2) * tr + (1 - f1) * (t - tr))
    check("S: the descent speed stays under the documented drag-free bound, level (still air)",
          ground is not None and v_impact <= bound and tilt < 1e-3,
          "from %.3f m: on the ground %.3f s after the failsafe at %.2f m/s (bound %.2f m/s at that time), max tilt %.2e rad"
          % (-z0, t, v_impact, bound, tilt))
    after = [m for k, m in mode_log.items() if k >= t_done]
    check("S: no re-arm without a command when the state comes back", fc.get("arms") == 1 and bool(after)
          and all(MODES[int(m["mode"])] == "disarmed" for m in after) and max(mode_log) > t_back + 3000,
          "state back at %.3f s, disarmed until the end (%.3f s), arms %s" % (t_back / 1000, max(mode_log) / 1000, fc.get("arms")))
else:
    check("S: state loss", False, "toggles %s, transitions %s" % (toggles, fc.get("mode_transitions")))

# ================================================================== flight E
def check_esc_status_and_restart():
    fc, plant, gs = load("e", "fc_node.json"), load("e", "plant_node.json"), load("e", "gs.json")
    keys = ("e_gs", "e_plant", "e_fc")
    check("E: every process exited 0", all(status.get(k) == 0 for k in keys), " ".join("%s=%s" % (k, status.get(k)) for k in keys))
    ev = gs.get("events", [])
    answers = [(e["step"], e["result"]) for e in ev if e.get("event") == "answer"]
    restarts = [e["result"] for e in ev if e.get("event") == "restart"]
    esc = fc.get("esc_status", {})
    rn = fc.get("restart_node", {})
    check("E: arm refused while the plant's ESCs send no esc.Status (reason shown on the bus), accepted once they do",
          answers[:2] == [("arm", "escs-not-reporting"), ("arm", "accepted")]
          and fc.get("arm_refusals", {}).get("escs-not-reporting") == 1, str(answers))
    sent = plant.get("esc", {}).get("status_sent", 0)
    per = esc.get("per_esc", [])
    frames = esc.get("frames", {})
    check("E: every ESC's status received, no frame refused", len(per) == 4 and all(p["statuses"] > 0 for p in per)
          and frames.get("accepted", 0) > 0 and sum(v for k, v in frames.items() if k not in ("accepted", "not_measured_values")) == 0
          and frames.get("accepted", 0) <= sent, "plant sent %s, fc_node %s" % (sent, esc))
    check("E: RestartNode refused while armed and with a wrong magic, accepted disarmed (in-process restart)",
          restarts == ["refused", "refused", "ok"] and rn.get("refused_armed") == 1 and rn.get("refused_bad_magic") == 1
          and rn.get("accepted") == 1 and rn.get("restarts") == 1
          and any(e.get("event") == "node-restarted" for e in ev)
          and len(transitions(fc, cause="restart-node")) == 1, "ground tool %s; fc_node %s" % (restarts, rn))
    apps = [a["cause"] for a in fc.get("parameters", {}).get("applications", [])]
    vals = [e for e in ev if e.get("event") == "expect-value"]
    check("E: the restart re-applied the parameters from the store as at boot (an unsaved set is gone)",
          apps == ["boot", "set", "boot"] and len(vals) == 1 and vals[0]["ok"], "applications %s, %s" % (apps, vals))
    check("E: after the restart the node arms on a command again (ESCs heard again), no ESC loss in flight",
          answers[-2:] == [("arm", "accepted"), ("disarm", "accepted")] and esc.get("losses_in_flight") == 0,
          "%s; losses %s" % (answers[-2:], esc.get("losses_in_flight")))
check_esc_status_and_restart()
finish()
