"""Checks tests/sil/test_parameters.sh from what the processes wrote: the ground tool's answers
(gs_*.json: every param step's result and the values the node returned), fc_node.json (the
parameter counters per refusal, the store's load, each application and the configuration the
flight application holds), fc_node's mode_log.csv (the rotor command per tick) and the plant's
truth (the rotors' speed). The parameter list is compared with the table of docs/parameters.md
(generated from the registry; the ctest parameter_table_doc keeps it so).
Usage: check_parameters.py OUT BOOT_RC WALL_S PARAMETERS_MD"""
import math, re, sys
from vcan_check import begin, check, finish, load, rows, status

doc = begin(sys.argv)[0]
keys = ("r1_gs_disarmed", "r1_gs_armed", "r1_plant", "r1_fc", "r2_gs", "r2_plant", "r2_fc")
check("every process exited 0 (every expect-param / expect-value of the scripts held)",
      all(status.get(k) == 0 for k in keys), " ".join("%s=%s" % (k, status.get(k)) for k in keys))

def events(*p): return load(*p).get("events", [])
def params(evs, op=None, name=None):
    return [e for e in evs if e.get("event") == "param" and (op is None or e.get("op") == op)
            and (name is None or e.get("name") == name)]
def close(a, b):
    if a is None or b is None: return a is None and b is None
    if isinstance(a, bool) or isinstance(b, bool): return a == b
    return math.isclose(float(a), float(b), rel_tol=2e-6, abs_tol=1e-12)

# ------------------------------------------------------------------ the list against the table
table = []
for line in open(doc):
    m = re.match(r"^\| (\d+) \| `([^`]+)` \| (\w+) \| [^|]* \| ([^|]*) \| ([^|]*) \| ([^|]*) \|", line)
    if m:
        def num(t):
            t = t.strip()
            return None if t == "" else (t == "true" if t in ("true", "false") else float(t))
        table.append((int(m.group(1)), m.group(2), m.group(3), num(m.group(4)), num(m.group(5)), num(m.group(6))))
d1 = events("r1", "gs_disarmed.json")
listed = params(d1, "list")
count = [e["count"] for e in d1 if e.get("event") == "param-list"]
mismatch = []
for i, (idx, name, typ, default, lo, hi) in enumerate(table):
    e = listed[i] if i < len(listed) else {}
    if not (e.get("index") == idx and e.get("name") == name and e.get("type") == typ and close(e.get("default"), default)
            and close(e.get("min"), lo) and close(e.get("max"), hi) and close(e.get("value"), default)):
        mismatch.append((idx, name, e))
check("param list: all %d parameters of docs/parameters.md, by index until the empty name, each with its"
      " type, default, min and max; every value at its default (no store yet)" % len(table),
      len(table) == 73 and count == [73] and len(listed) == 73 and not mismatch,
      "%d listed, table %d rows, mismatches %s" % (len(listed), len(table), mismatch[:2]))

def results(evs, name, op):
    return [(e.get("result"), e.get("value")) for e in params(evs, op, name)]
kpz = "ctl.pos.k_p_z_1_s2"
gets = results(d1, kpz, "get")
sets = results(d1, kpz, "set")
check("param get / set while disarmed: %s read 4 (default), set 5.5 accepted, read back 5.5" % kpz,
      gets[:2] == [("found", 4), ("found", 5.5)] and sets[:1] == [("accepted", 5.5)], "gets %s, sets %s" % (gets, sets))

# ------------------------------------------------------------------ each bad input, its refusal, its counter
fc1 = load("r1", "fc_node.json").get("parameters", {})
sr, sv, tr = fc1.get("set_results", {}), fc1.get("service", {}), fc1.get("transport", {})
def gs_results(evs):
    return [(e.get("op"), e.get("name"), e.get("result")) for e in evs if e.get("event") == "param"]
r = gs_results(d1)
def saw(op, name, result): return (op, name, result) in r
bad = [
    ("unknown parameter (set and get of no.such.parameter): empty name back", saw("set", "", "unknown") and saw("get", "", "unknown"),
     sr.get("unknown-parameter") == 1 and sv.get("getset_unknown") == 3,
     "set_results.unknown-parameter %s (the set), getset_unknown %s (the set, the get and the list's end)"
     % (sr.get("unknown-parameter"), sv.get("getset_unknown"))),
    ("wrong type (an integer and a string for a real and an integer parameter): the unchanged value back",
     sets[1:2] == [("refused", 5.5)] and saw("set", "ctl.law", "refused"), sr.get("wrong-type") == 2,
     "set_results.wrong-type %s" % sr.get("wrong-type")),
    ("out of range (1000 for a gain of max 100, a boolean byte of 2, NaN, 5e9 for an int32 of max 1000):"
     " the unchanged value back",
     sets[2:4] == [("refused", 5.5), ("refused", 5.5)] and saw("set", "ctl.hdo.constant_mode", "refused")
     and saw("set", "ctl.gate.accept_after", "refused"), sr.get("out-of-range") == 4,
     "set_results.out-of-range %s" % sr.get("out-of-range")),
    ("malformed requests (GetSet union tag 7, ExecuteOpcode of 3 bytes): not answered",
     saw("param malformed getset", None, "no-answer") and saw("param malformed opcode", None, "no-answer"),
     sv.get("malformed_requests") == 2, "service.malformed_requests %s" % sv.get("malformed_requests")),
    ("a multi-frame GetSet with a wrong transfer CRC: not answered", saw("param malformed crc", None, "no-answer"),
     tr.get("bad_crc") == 1, "transport.bad_crc %s" % tr.get("bad_crc")),
    ("an unknown opcode (7): ok = false", saw("opcode", None, "refused"), sv.get("opcode_unknown") == 1,
     "service.opcode_unknown %s" % sv.get("opcode_unknown")),
    ("requests from an unknown node (42: get, set, save): not answered, nothing changed",
     [e.get("result") for e in d1 if e.get("event") == "param" and e.get("source") == 42] == ["no-answer"] * 3
     and gets[-1:] == [("found", 5.5)],
     tr.get("unknown_source_requests") == 3, "transport.unknown_source_requests %s, unknown_source_frames %s"
     % (tr.get("unknown_source_requests"), tr.get("unknown_source_frames"))),
]
for what, gs_ok, counter_ok, detail in bad:
    check("bad input, " + what + "; counted", gs_ok and counter_ok, detail)

a1 = events("r1", "gs_armed.json")
armed_set = results(a1, "ctl.pos.k_p_x_1_s2", "set")
opcodes = [e.get("result") for e in a1 if e.get("event") == "param" and e.get("op") == "opcode"]
check("armed: a set refused (the unchanged value 4 back), counted as armed",
      armed_set == [("refused", 4)] and sr.get("armed") == 1, "gs %s, set_results.armed %s" % (armed_set, sr.get("armed")))
check("armed: save refused (ok = false), counted; disarmed: save ok, written once",
      opcodes == ["refused", "ok"] and sv.get("opcode_refused_armed") == 1 and fc1.get("storage", {}).get("saves") == 1
      and fc1.get("storage", {}).get("save_failures") == 0,
      "gs %s, opcode_refused_armed %s, storage %s" % (opcodes, sv.get("opcode_refused_armed"), fc1.get("storage")))
check("accepted sets: exactly the two valid ones", sr.get("ok") == 2, "set_results.ok %s" % sr.get("ok"))
check("no response frame lost, none failed to encode",
      sv.get("response_frames_not_sent") == 0 and sv.get("response_encode_failures") == 0 and sv.get("response_frames_sent", 0) > 0,
      "sent %s" % sv.get("response_frames_sent"))

# ------------------------------------------------------------------ applied: when, and what the controller holds
cmds1 = load("r1", "fc_node.json").get("commands", [])
arm1 = [c["at_s"] for c in cmds1 if c["kind"] == "arm" and c["result"] == "accepted"]
apps1 = fc1.get("applications", [])
check("run 1: applied at boot and after each accepted set, all before the arm, all valid",
      [a["cause"] for a in apps1] == ["boot", "set", "set"] and all(a["valid"] and a["configured"] for a in apps1)
      and bool(arm1) and all(a["at_s"] <= arm1[0] for a in apps1), "applications %s, arm at %s" % (apps1, arm1))
in1 = fc1.get("in_use", {})
check("run 1: the controller holds the changed gain (k_p z 5.5, x and y at 4)",
      in1.get("ctl.pos.k_p_1_s2") == [4, 4, 5.5], "controller config k_p %s" % in1.get("ctl.pos.k_p_1_s2"))

def armed_rotors(d, cmds):
    """fc_node's commanded and the plant's rotor speeds over the armed interval (after 0.1 s)."""
    arm = [c["at_s"] for c in cmds if c["kind"] == "arm" and c["result"] == "accepted"]
    dis = [c["at_s"] for c in cmds if c["kind"] == "disarm" and c["result"] == "accepted"]
    if not arm or not dis: return [], []
    t0_ms, t1_ms = round(arm[0] * 1000) + 100, round(dis[0] * 1000)  # the disarm's tick stops the rotors
    cmd = [float(r["w%d_cmd" % i]) for r in rows(d, "mode_log.csv") if t0_ms <= int(r["tick_time_us"]) // 1000 < t1_ms
           for i in range(1, 5)]
    # The plant's row at t holds the rotors after the command of tick t: the disarm's row is 0.
    truth = [float(r["w%d_rad_s" % i]) for r in rows(d, "ppc-ndic-hdo_float_feasible.csv")
             if t0_ms <= round(float(r["t_s"]) * 1000) < t1_ms for i in range(1, 5)]
    return cmd, truth
for d, label in (("r1", "run 1 (set before the arm)"), ("r2", "run 2 (loaded from the store)")):
    cmds = load(d, "fc_node.json").get("commands", [])
    cmd, truth = armed_rotors(d, cmds)
    check("%s: armed on the ground, the rotors at the changed idle speed 80 rad/s (default 60)" % label,
          len(cmd) > 100 and all(c == 80.0 for c in cmd) and len(truth) > 20 and all(abs(w - 80.0) < 0.5 for w in truth),
          "commanded %s..%s over %d values, plant's rotors %s..%s over %d"
          % (min(cmd, default=None), max(cmd, default=None), len(cmd), min(truth, default=None), max(truth, default=None), len(truth)))

# ------------------------------------------------------------------ the node as a tool sees it
info = [e for e in d1 if e.get("event") == "node-info"]
check("GetNodeInfo answered (next to the parameter services)", len(info) == 1 and info[0].get("name") == "org.ppcfc.fc_node",
      str(info[0] if info else None))
ns = load("r1", "gs_armed.json").get("node_status", [])
ups = sorted({u for _, u, _, _ in ns})
check("NodeStatus every second of node uptime with the mode (run 1, with the plant)",
      len(ups) >= 3 and ups == list(range(ups[0], ups[-1] + 1)) and {"disarmed", "armed"} <= {m for _, _, m, _ in ns},
      "uptimes %s, modes %s" % (ups, sorted({m for _, _, m, _ in ns})))

# ------------------------------------------------------------------ restart
fc2 = load("r2", "fc_node.json").get("parameters", {})
g2 = events("r2", "gs.json")
reads = [(e.get("name"), e.get("result"), e.get("value")) for e in params(g2, "get")]
check("restart: the store loaded from its file (a valid record)",
      fc2.get("load", {}).get("from_file") is True and fc2.get("load", {}).get("record_status", {}).get("valid") == 1,
      "load %s" % fc2.get("load"))
check("restart: the saved values read back (k_p z 5.5, idle 80), the set refused while armed never stored (k_p x 4)",
      reads == [(kpz, "found", 5.5), ("fm.idle_rotor_speed_rad_s", "found", 80), ("ctl.pos.k_p_x_1_s2", "found", 4)],
      "reads %s" % reads)
apps2, in2 = fc2.get("applications", []), fc2.get("in_use", {})
check("restart: applied once at boot; the controller holds the saved gain",
      [a["cause"] for a in apps2] == ["boot"] and in2.get("ctl.pos.k_p_1_s2") == [4, 4, 5.5],
      "applications %s, k_p %s" % (apps2, in2.get("ctl.pos.k_p_1_s2")))
finish()
