"""Checks the commanded flights of tests/sil/test_flight_modes.sh from what the processes wrote:
fc_node.json (commands, mode transitions), mode_log.csv (fc_node: mode, reference, envelope and
rotor command per tick), controller_log.csv (fc_node: the controller's limit counters), the
plant's truth (ppc-ndic-hdo_float_feasible.csv, every 5th tick; flight P every tick; plant_node.json) and the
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
# ArmingStatus (firmware/app/arming_status_schedule.hpp): FULLY_ARMED (255) in every mode but
# disarmed, DISARMED (0) there; at 2 Hz of the node's clock and at once on each change.
arm_st = gs.get("arming_status", [])  # [wall_s, status, transfer_id] as the ground tool heard them
runs = [a[1] for i, a in enumerate(arm_st) if i == 0 or a[1] != arm_st[i - 1][1]]
armed_runs = [0]  # fc_node boots disarmed; each transition between disarmed and any other mode
for t in fc.get("mode_transitions", []):
    v = 0 if t["to"] == "disarmed" else 255
    if v != armed_runs[-1]: armed_runs.append(v)
ev = gs.get("events", [])
def first_heard(value, after_s):  # the first ArmingStatus of that value the tool heard from after_s on
    return next((a[0] for a in arm_st if a[1] == value and a[0] >= after_s), None)
def at_once(value, events):  # heard with the event's NodeStatus: the same tick, never a period later
    lags = [None if first_heard(value, e["wall_s"] - 0.05) is None else first_heard(value, e["wall_s"] - 0.05) - e["wall_s"]
            for e in events]
    return lags, bool(lags) and all(l is not None and abs(l) <= 0.1 for l in lags)
arm_lags, arm_ok = at_once(255, [e for e in ev if e.get("event") == "answer" and e["step"] == "arm" and e["result"] == "accepted"])
kill_lags, kill_ok = at_once(0, [e for e in ev if e.get("event") == "answer" and e["step"] == "kill" and e["result"] == "accepted"])
# Touchdown is no answer: NodeStatus shows it within its 1 s, ArmingStatus at once, so the first
# DISARMED after the last FULLY_ARMED before it is heard no later than that NodeStatus.
mode_ev = [e for e in ev if e.get("event") == "mode"]
touch = [e for p_, e in zip(mode_ev, mode_ev[1:]) if e["mode"] == "disarmed" and p_["mode"] != "disarmed"]
def disarmed_heard(e):
    last_armed = max((a[0] for a in arm_st if a[1] == 255 and a[0] <= e["wall_s"]), default=None)
    return None if last_armed is None else first_heard(0, last_armed)
touch_ok = len(touch) == 2 and all(disarmed_heard(e) is not None and disarmed_heard(e) <= e["wall_s"] + 0.05 for e in touch)
check("M: ArmingStatus DISARMED before the arm, FULLY_ARMED at once with each accepted arm, DISARMED at once at touchdown and kill",
      bool(arm_st) and arm_st[0][1] == 0 and runs == armed_runs and arm_ok and kill_ok and touch_ok,
      "runs heard %s, expected from the transitions %s; FULLY_ARMED %s s after the arm answers, DISARMED %s s after the kill; "
      "touchdown and kill seen by NodeStatus at %s s, DISARMED heard at %s s" % (runs, armed_runs,
      ["%.3f" % l if l is not None else None for l in arm_lags], ["%.3f" % l if l is not None else None for l in kill_lags],
      [e["wall_s"] for e in touch], [disarmed_heard(e) for e in touch]))
ac, ns = fc.get("arming_status", {}), fc.get("node_status", {})
changes = len(armed_runs) - 1
ns_periodic = ns.get("sent", 0) - len(cmds)  # NodeStatus: 1 Hz plus one per command answered
tids_ok = all((b[2] - a[2]) % 32 == 1 for a, b in zip(arm_st, arm_st[1:]))
# A change on a tick the period was due anyway is one periodic send: on_change may be one short per change.
check("M: ArmingStatus at 2 Hz (twice NodeStatus's periodic count) plus one per armed-state change, its own transfer IDs, none lost",
      ac.get("not_sent") == 0 and ac.get("sent") == ac.get("periodic", -1) + ac.get("on_change", -1)
      and 0 <= changes - ac.get("on_change", -1) <= 1 and abs(ac.get("periodic", 0) - 2 * ns_periodic) <= 2
      and tids_ok and 0 < len(arm_st) <= ac.get("sent", 0)
      and gs.get("arming_status_refused") is not None and sum(gs["arming_status_refused"].values()) == 0,
      "fc_node %s; NodeStatus periodic %d; %d changes; heard %d, transfer IDs consecutive %s, refused %s"
      % (ac, ns_periodic, changes, len(arm_st), tids_ok, gs.get("arming_status_refused")))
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

# ================================================================== flight L
def check_link_loss():
    global mode_log, truth  # error_over() reads this flight's logs
    fc, plant, gs, mode_log, truth = flight("l")
    keys = ("l_gs", "l_plant", "l_fc")
    check("L: every process exited 0", all(status.get(k) == 0 for k in keys), " ".join("%s=%s" % (k, status.get(k)) for k in keys))
    hold_s = fc.get("parameters", {}).get("in_use", {}).get("fm.link_hold_s")
    sets = [e for e in gs.get("events", []) if e.get("event") == "param" and e.get("op") == "set"]
    check("L: fm.link_hold_s set to 3 s on the ground through the parameter path, in use at the arm",
          hold_s == 3 and bool(sets) and sets[0]["result"] == "accepted", "in use %s, set %s" % (hold_s, sets[:1]))
    lost = transitions(fc, "failsafe-hold", "link-lost")
    back = transitions(fc, "hover", "link-regained")
    land = transitions(fc, "land", "hold-timeout")
    touch = transitions(fc, "disarmed", "touchdown")
    hover = transitions(fc, "hover", "takeoff-complete")
    if not (len(lost) == 2 and len(back) == 1 and len(land) == 1 and len(touch) == 1 and len(hover) == 1):
        check("L: link loss", False, str(fc.get("mode_transitions")))
        return
    # link_timeout_s = 1 s (flight_mode_config.hpp), ages compared inclusively in whole us on the
    # 1 ms tick clock, and a message refreshes the link at the tick it is taken: the first tick
    # with the newest message older than 1 s is 1.001 s after it. Tolerance: none beyond the tick
    # (a heartbeat period, 50 ms of wall time, decides only which message was the last one).
    ages = [ms(t) - int(round(t["link_message_at_s"] * 1000)) if t.get("link_message_at_s") is not None else None for t in lost]
    check("L: link lost in hover -> failsafe-hold on the first tick the newest ground-station message is older than"
          " link_timeout_s (1 s), both losses", all(t["from"] == "hover" for t in lost) and ages == [1001, 1001],
          "last message taken at %s s, failsafe-hold at %s s: %s ms after it" % ([t.get("link_message_at_s") for t in lost],
          [t["at_s"] for t in lost], ages))
    t_lost1, t_back, t_lost2, t_land, t_touch = ms(lost[0]), ms(back[0]), ms(lost[1]), ms(land[0]), ms(touch[0])
    back_msg = int(round(back[0]["link_message_at_s"] * 1000)) if back[0].get("link_message_at_s") is not None else None
    check("L: the link back during the hold -> hover on the tick its first message is taken (link-regained),"
          " no landing", back_msg == t_back and t_lost1 < t_back < t_lost2 and (t_back - t_lost1) / 1000 < hold_s
          and not [t for t in fc["mode_transitions"] if t_lost1 < ms(t) < t_back and t["to"] != "hover"],
          "hold %.3f -> %.3f s (%.3f s, link_hold_s %s s), message at %s s" % (t_lost1 / 1000, t_back / 1000,
          (t_back - t_lost1) / 1000, hold_s, back[0].get("link_message_at_s")))
    # The hold point: from hover the reference does not move (no stop to brake).
    def refs(a, b):
        return [ref(mode_log[k]) for k in range(a, b) if k in mode_log]
    hover_ref = ref(mode_log[t_lost1 - 1]) if (t_lost1 - 1) in mode_log else [float("nan")] * 3
    moved = max((max(abs(x - y) for x, y in zip(r, hover_ref)) for r in refs(t_lost1, t_land)), default=float("inf"))
    check("L: failsafe-hold (both) and the hover between hold the hover point (the reference unchanged)", moved == 0.0,
          "max |ref - hover point| = %.2e m over %.3f s" % (moved, (t_land - t_lost1) / 1000))
    # The hold flies the hover's law on the same constant reference: its error is the hover's.
    # Bound: 1 cm on every axis and inside the envelope, the bound of flight M's hover check
    # (the envelope's rho_inf); the hover of this flight is printed beside it.
    hw, hn, hin, _ = error_over(ms(hover[0]) + 1000, t_lost1, "hover")
    w, n, inside, tilt = error_over(t_lost2, t_land, "failsafe-hold")
    check("L: the vehicle holds position over the 3 s hold (paper disturbances): every |e_i| < rho_i and under 1 cm",
          n >= 590 and inside and max(w) < 0.01,
          "max |e| x/y/z = %s mm over %d samples, max tilt %.2f deg; the hover before the first loss (from 1 s after its"
          " entry, %.1f s): %s mm" % ("/".join("%.2f" % (1e3 * x) for x in w), n, math.degrees(tilt),
          (t_lost1 - ms(hover[0]) - 1000) / 1000, "/".join("%.2f" % (1e3 * x) for x in hw)))
    check("L: land link_hold_s after the hold began (the first tick with the hold >= 3 s; one tick of rounding)",
          3000 <= t_land - t_lost2 <= 3001, "hold %.3f s, land at %.3f s" % ((t_land - t_lost2) / 1000, t_land / 1000))
    k = t_touch - t_touch % 5
    z = pos(truth[k])[2] if k in truth else float("nan")
    still_lost = touch[0].get("link_message_at_s") == lost[1].get("link_message_at_s")
    check("L: the landing goes on without the link; disarmed on touchdown", still_lost and abs(z) < 0.05
          and 0.5 < (t_touch - t_land) / 1000 < 60,
          "land %.3f s -> touchdown %.3f s (%.2f s), truth z = %.4f m, no message taken since %s s" % (t_land / 1000,
          t_touch / 1000, (t_touch - t_land) / 1000, z, touch[0].get("link_message_at_s")))
    after = [m for k, m in mode_log.items() if k >= t_touch]
    beats = [e for e in gs.get("events", []) if e.get("event") == "mode"]
    check("L: no re-arm on the ground when the link comes back", fc.get("arms") == 1 and fc.get("final_mode") == "disarmed"
          and bool(after) and all(MODES[int(m["mode"])] == "disarmed" for m in after) and max(mode_log) > t_touch + 1000,
          "disarmed from %.3f s to the end (%.3f s), arms %s, modes the ground tool saw %s" % (t_touch / 1000,
          max(mode_log) / 1000, fc.get("arms"), [e["mode"] for e in beats]))
    info("L: %.1f s of simulated flight, plant real-time factor %s, plant wall %s s" % (plant.get("flight_s", 0),
         plant.get("real_time_factor"), plant.get("wall_s")))
check_link_loss()

# ================================================================== flight P
def check_pose_loss():
    global mode_log, truth
    fc, plant, gs, mode_log, truth = flight("p")  # the truth of every tick here (--log-every 1)
    keys = ("p_gs", "p_plant", "p_fc")
    check("P: every process exited 0", all(status.get(k) == 0 for k in keys), " ".join("%s=%s" % (k, status.get(k)) for k in keys))
    est = fc.get("estimator", {})
    check("P: fc_node flew the flight configuration on its estimate, no IMU or pose frame rejected",
          fc.get("config") == "flight" and fc.get("state_source") == "estimator" and plant.get("state_source") == "estimator"
          and fc.get("frames_rejected") == 0
          and est.get("fixes_fused", 0) > 0, "config %s, fixes fused %s, filter %s" % (fc.get("config"), est.get("fixes_fused"),
          est.get("filter")))
    pf = plant.get("pose_fault", {})
    fs = transitions(fc, "failsafe-descent", "pose-lost")
    done = transitions(fc, "disarmed", "touchdown")
    toggles, last_sent = pf.get("toggles_at_tick", []), pf.get("last_pose_sent_before_toggle_at_tick", [])
    if not (len(toggles) == 2 and fs and done):
        check("P: pose loss", False, "pose fault %s, transitions %s" % (pf, fc.get("mode_transitions")))
        return
    t_cut, t_back, t_last, t_fs, t_done = toggles[0], toggles[1], last_sent[0], ms(fs[0]), ms(done[0])
    # pose_loss_timeout_s = 0.6 s (flight_mode_config.hpp): a pose sent on tick k is fused with
    # that tick's IMU sample (the plant sends it first), so the first tick dead-reckoned longer
    # than 0.6 s is k + 601 (the in-process runs: timeout + 1 tick, asserted +-1.5 ms there).
    desc = [mode_log[k] for k in range(t_fs, t_done) if k in mode_log]
    check("P: pose lost in hover -> the attitude-held descent on the first tick dead-reckoned longer than 0.6 s",
          fs[0]["from"] == "hover" and t_fs - t_last == 601 and bool(desc) and all(int(m["drive"]) == 4 for m in desc),
          "last pose sent at %.3f s, none from %.3f s (%d withheld), pose-lost at %.3f s: %d ms after the last pose"
          % (t_last / 1000, t_cut / 1000, pf.get("poses_withheld", -1), t_fs / 1000, t_fs - t_last))
    ks = sorted(k for k in truth if k >= t_fs)
    contact = next((k for k in ks if pos(truth[k])[2] >= 0.0), None)
    if contact is None:
        check("P: contact with the ground", False, "never")
        return
    z0, x0, y0 = pos(truth[t_fs])[2], pos(truth[t_fs])[0], pos(truth[t_fs])[1]
    def tilt(r): return max(abs(float(r["phi_rad"])), abs(float(r["theta_rad"])))
    tilted = [k for k in ks if k < contact and tilt(truth[k]) > math.radians(2)]
    level_s = (tilted[-1] + 1 - t_fs) / 1000 if tilted else 0.0
    vz = [(pos(truth[k + 1])[2] - pos(truth[k])[2]) / 1e-3 for k in ks if t_fs + 2000 <= k and k + 1 < contact and (k + 1) in truth]
    v_entry = [(pos(truth[t_fs + 1])[i] - pos(truth[t_fs])[i]) / 1e-3 for i in range(2)]
    v_impact = plant.get("ground", {}).get("max_impact_speed_m_s", float("nan"))
    # The bounds of docs/flight-modes.md 3b's in-process runs (still air, asserted there).
    check("P: level within 3 s, true descent rate 0.5 +- 0.1 m/s from 2 s after entry to contact, contact under 0.6 m/s",
          level_s < 3.0 and bool(vz) and 0.4 < min(vz) and max(vz) < 0.6 and v_impact < 0.6 and plant.get("ground", {}).get("arrivals") == 1,
          "from %.3f m: true tilt < 2 deg for good %.3f s after entry; vz %.3f..%.3f m/s; contact %.3f s after entry at %.3f m/s"
          % (-z0, level_s, min(vz) if vz else float("nan"), max(vz) if vz else float("nan"), (contact - t_fs) / 1000, v_impact))
    stopped = mode_log.get(t_done)
    check("P: rotors stopped by the touchdown rule 0.5-0.55 s after contact, disarmed",
          500 <= t_done - contact <= 550 and stopped is not None and all(w == 0.0 for w in rotors(stopped, "w%d_cmd")),
          "contact %.3f s, touchdown (rotors 0) %.3f s: %.3f s after" % (contact / 1000, t_done / 1000, (t_done - contact) / 1000))
    # Horizontal: the loop's excursion from the entry speed (v0 / (e sqrt(k_hi)) = 0.18 v0 s, 3b)
    # plus the dead reckoning's velocity error over the descent, at most 0.09 m/s on average in
    # the in-process runs (3b's table; not measurable here: the estimate is not logged in the
    # descent), plus 1 cm for the attitude loop's lag.
    travel = math.hypot(pos(truth[contact])[0] - x0, pos(truth[contact])[1] - y0)
    bound = 0.18 * math.hypot(*v_entry) + 0.09 * (contact - t_fs) / 1000 + 0.01
    check("P: true horizontal travel, entry to contact, within the loop's excursion + the in-process dead-reckoning"
          " error + 1 cm", travel <= bound, "%.3f m (bound %.3f m: entry speed %.3f m/s, %.2f s)" % (travel, bound,
          math.hypot(*v_entry), (contact - t_fs) / 1000))
    after = [m for k, m in mode_log.items() if k >= t_done]
    check("P: no re-arm without a command when the pose comes back on the ground", fc.get("arms") == 1
          and fc.get("final_mode") == "disarmed" and bool(after) and all(MODES[int(m["mode"])] == "disarmed" for m in after)
          and t_back > t_done and max(mode_log) > t_back + 500,
          "pose back at %.3f s, disarmed until the end (%.3f s), arms %s" % (t_back / 1000, max(mode_log) / 1000, fc.get("arms")))
    info("P: %.1f s of simulated flight, plant real-time factor %s, plant wall %s s" % (plant.get("flight_s", 0),
         plant.get("real_time_factor"), plant.get("wall_s")))
check_pose_loss()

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
    health = fc.get("health_assumed", {})
    check("E: arm refused for the boot's fault record (--boot-faults both), acknowledge-faults accepted disarmed, "
          "cleared through the restart",
          answers[:2] == [("arm", "fault-record-unread"), ("acknowledge-faults", "accepted")]
          and fc.get("arm_refusals", {}).get("fault-record-unread") == 1
          and fc.get("arm_refusals", {}).get("watchdog-reset-unacknowledged", 0) == 0
          and health.get("fault_record_unread") is False and health.get("watchdog_reset_unacknowledged") is False
          and health.get("boot_fault_acknowledges") == 1, "%s; %s" % (answers[:2], health))
    check("E: arm refused while the plant's ESCs send no esc.Status (reason shown on the bus), accepted once they do",
          answers[2:4] == [("arm", "escs-not-reporting"), ("arm", "accepted")]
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
