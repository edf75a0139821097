#!/usr/bin/python3
"""The fault table from the rows sil/faults/fault_guest.sh flew (tools/fault-table).

    fault_table.py OUT ROWS_FILE   -> OUT/fault_table.json, OUT/fault_table.md (and stdout)

Per row: what the bridge did to the frames (bridge.json), what the firmware did (fc_node.json:
rejections by reason, repeated samples answered, arming; plant_node.json: state
retransmissions, late commands, ESC timeout stops), and the outcome on the plant's true
state (plant_summary.json): max |e| in 18-22 s, envelope violations, finite; the failsafe
latency when the arming machine failed safe. "bounds held": every axis below 10 mm in
18-22 s, no envelope violation, finite. Lockstep rows are also compared with the row named
"direct" (no bridge): "identical" when every window and RMS error is equal to 1e-12 m.

Rows with guest actions (an interface taken down and up, a node killed and restarted: '@' words
of fault_guest.sh) go into a second table: what the action did and when (actions.txt), what
each node counted on its socket (ENETDOWN refusals and reports), the failsafe and the ESC
timeout, and what the restarted node did (NAME/restarted/).
"""
import json
import os
import sys

WINDOW_BOUND_M = 0.01


def load(*p):
    try:
        with open(os.path.join(*p)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def rows_of(path):
    out = []
    for line in open(path):
        parts = line.split()
        if not parts or parts[0].startswith("#"):
            continue
        out.append({"name": parts[0], "mode": parts[1], "duration_s": float(parts[2]), "state_format": parts[3],
                    "bridge_args": " ".join(w for w in parts[4:] if not w.startswith("@")),
                    "actions": [w for w in parts[4:] if w.startswith("@")]})
    return out


def nonzero(d, skip=()):
    return {k: v for k, v in (d or {}).items() if v and k not in skip}


def measure(out, row):
    d = os.path.join(out, row["name"])
    plant, fc, bridge = load(d, "plant_node.json"), load(d, "fc_node.json"), load(d, "bridge.json")
    run = (load(d, "plant_summary.json").get("runs") or [{}])[0]
    arming = fc.get("arming", {})
    r = dict(row)
    r["flew"] = bool(run) and bool(fc)
    if not r["flew"]:
        return r
    window = run.get("max_abs_err_window_m")
    r.update({
        "bridge": {k: nonzero(bridge.get(k), ("received", "forwarded", "max_delay_us", "mean_delay_us"))
                   for k in ("to_fc", "to_plant")} if bridge else None,
        "bridge_frames": {k: {"received": bridge[k]["received"], "forwarded": bridge[k]["forwarded"],
                              "mean_delay_us": bridge[k]["mean_delay_us"], "max_delay_us": bridge[k]["max_delay_us"]}
                          for k in ("to_fc", "to_plant")} if bridge else None,
        "babble_sent": bridge.get("babble", {}).get("sent") if bridge else None,
        "fc_rejected": nonzero(fc.get("rejected")),
        "fc_state_accepted": fc.get("state_transfers_accepted"),
        "fc_repeated_samples_answered": fc.get("repeated_samples_answered"),
        "fc_lockstep_invalid_sample_ticks": fc.get("lockstep_invalid_sample_ticks"),
        "fc_gap_ticks": fc.get("lockstep_gap_ticks_without_sample"),
        "fc_ended_by": fc.get("ended_by"),
        "arms": arming.get("arms"), "failsafes": arming.get("failsafes"), "rearms": arming.get("rearms"),
        "failsafe_latency_ms": arming.get("failsafe_latency_ms") if arming.get("failsafes") else None,
        "failsafe_previous_check_age_ms": arming.get("failsafe_previous_check_age_ms") if arming.get("failsafes") else None,
        "plant_state_retransmissions": plant.get("state_retransmissions"),
        "plant_commands": nonzero(plant.get("commands"), ("ok",)),
        "plant_commands_ok": plant.get("commands", {}).get("ok"),
        "esc_timeout_stops": plant.get("esc", {}).get("timeout_stops"),
        "plant_ended_by": plant.get("ended_by"),
        # Plant flight ticks the controller never answered (its commands lost past every
        # resend): the plant's ticks the controller did not tick on, plus those it ticked
        # through afterwards on its ageing state (lockstep_gap_ticks_without_sample, whose
        # commands reached no one). The first term is 0 since fc_node ticks through gaps.
        # (The plant's last flight tick, flight_ticks, is answered too: flight_ticks + 1 ticks.)
        "plant_ticks_without_controller": (plant.get("flight_ticks", 0) + 1 - fc.get("flight_ticks", 0)
                                           + fc.get("lockstep_gap_ticks_without_sample", 0))
                                          if plant.get("flight_ticks") is not None and fc.get("flight_ticks") is not None else None,
        "wall_s": plant.get("wall_s"),
        "real_time_factor": plant.get("real_time_factor"),
        "max_abs_err_window_m": window,
        "rms_err_m": run.get("rms_err_m"),
        "envelope_violations": run.get("envelope_violations"),
        "first_violation_s": run.get("first_violation_s"),
        "finite": run.get("finite"),
        "jitter_us": fc.get("jitter_us"),
        # fc_node's wall clock since its start; the plant's run ends about 1 s before it does.
        "failsafe_at_s": [t["at_s"] for t in fc.get("arming_transitions", []) if t.get("to") == "failsafe"],
        "fc_wall_s": fc.get("wall_s"),
    })
    r["bounds_held"] = (window is not None and all(e < WINDOW_BOUND_M for e in window)
                        and run.get("envelope_violations") == 0 and run.get("finite") is True)
    return r


LIFE_HEADER = ["| fault | mode | what was done (wall s after both nodes ran) | flight controller did | plant did |"
               " failsafe | ESC timeout | after the up / the restart | max \\|e\\| 18-22 s (mm) x/y/z, violations | wall s |",
               "|---|---|---|---|---|---|---|---|---|---|"]


def actions_of(d):
    out = []
    try:
        for line in open(os.path.join(d, "actions.txt")):
            t, what = line.split(None, 1)
            out.append((float(t), what.strip()))
    except (OSError, ValueError):
        pass
    return out


def bus_counts(bus):
    keys = ("tx_network_down", "network_down_reports", "tx_errors", "rx_errors", "tx_would_block")
    return {k: bus.get(k) for k in keys if bus.get(k)}


def lifecycle(out, row):
    """One row of the second table (see the module's doc)."""
    d = os.path.join(out, row["name"])
    fc, plant = load(d, "fc_node.json"), load(d, "plant_node.json")
    fc2, plant2 = load(d, "restarted", "fc_node.json"), load(d, "restarted", "plant_node.json")
    bridge = load(d, "bridge.json")
    run = (load(d, "plant_summary.json").get("runs") or [{}])[0]
    acts = "; ".join("%s at %.2f" % (w, t) for t, w in actions_of(d)
                     if not w.startswith("ip ") and not w.startswith("both nodes")) or "no action recorded"
    if bridge:
        b = {k: v.get("send_failures") for k, v in bridge.items() if k in ("to_fc", "to_plant") and v.get("send_failures")}
        acts += "; bridge send failures %s" % fmt_counts(b) if b else ""
        ifs = {k: bus_counts(v) for k, v in bridge.get("interfaces", {}).items() if bus_counts(v)}
        if ifs:
            acts += "; bridge sockets: " + "; ".join("%s %s" % (k, fmt_counts(v)) for k, v in ifs.items())

    def fc_text(f):
        if not f:
            return "killed (SIGKILL: no report)"
        a = f.get("arming", {})
        items = {"ended by": f.get("ended_by"), "arms": a.get("arms"), "failsafes": a.get("failsafes"),
                 "rearms": a.get("rearms"), "final": a.get("final_state")}
        items.update(bus_counts(f.get("bus", {})))
        items.update(nonzero(f.get("rejected")))
        if f.get("bus", {}).get("commands_not_sent"):
            items["commands not sent"] = f["bus"]["commands_not_sent"]
        return fmt_counts({k: v for k, v in items.items() if v is not None})

    def plant_text(p):
        if not p:
            return "killed (SIGKILL: no report)"
        items = {"ended by": p.get("ended_by"), "state retransmissions": p.get("state_retransmissions"),
                 "state send failures": p.get("state_send_failures"), "late": p.get("commands", {}).get("late"),
                 "wait timeouts": p.get("commands", {}).get("wait_timeouts"), "flight s": p.get("flight_s"),
                 "final z m": p.get("plant", {}).get("final_z_m")}
        items.update(bus_counts(p.get("bus", {})))
        return fmt_counts({k: v for k, v in items.items() if v not in (None, 0)})

    def failsafe_text(f):
        a = f.get("arming", {}) if f else {}
        if not a.get("failsafes"):
            return "-"
        at = [t["at_s"] for t in f.get("arming_transitions", []) if t.get("to") == "failsafe"]
        return "at %s s (fc clock); %.1f ms after the last valid state (check before: %.1f ms)" % (
            ", ".join("%.2f" % t for t in at), a.get("failsafe_latency_ms"), a.get("failsafe_previous_check_age_ms"))

    def esc_text(p):
        e = p.get("esc", {}) if p else {}
        if not e.get("timeout_stops"):
            return "-"
        return "%d stop(s), %.0f ms after the last command (flight time %.3f s), resumes %d" % (
            e["timeout_stops"], e.get("stop_after_last_command_ms", -1), e.get("stop_flight_time_s", -1), e.get("resumes", 0))

    after = []
    if fc2:
        a = fc2.get("arming", {})
        after.append("restarted fc_node: %s; %s" % (fc_text(fc2), "armed %.2f s after its start, flights started %s" % (
            a["first_arm_after_start_s"], fc2.get("flights_started")) if a.get("arms") else "never armed"))
    if plant2:
        after.append("restarted plant: %s, %s; %s" % (plant_text(plant2), "held on the stand %d ticks" % plant2.get("hold_ticks", 0),
                                                     esc_text(plant2)))
    run2 = (load(d, "restarted", "plant_summary.json").get("runs") or [{}])[0]
    use = run if run else run2
    w = use.get("max_abs_err_window_m")
    err = ("/".join("%.3f" % (1e3 * e) for e in w) if w else "not reached") + ", %s" % use.get("envelope_violations") \
        if use else "no plant summary"
    if not run and run2:
        err += " (restarted plant's flight)"
    wall = (plant or plant2).get("wall_s") or 0
    return "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %.0f |" % (
        row["name"], row["mode"], acts, fc_text(fc), plant_text(plant),
        failsafe_text(fc) if fc else ("restarted fc_node: " + failsafe_text(fc2) if fc2 else "-"),
        esc_text(plant or plant2), "; ".join(after) or "-", err, wall)


def fmt_counts(d):
    return ", ".join("%s %s" % (k, v) for k, v in d.items()) if d else "-"


def main():
    out, rows_file = sys.argv[1], sys.argv[2]
    rows = [measure(out, row) for row in rows_of(rows_file)]
    ref = {r["mode"]: r for r in rows if r["name"] in ("direct", "rt-direct") and r.get("flew")}
    for r in rows:
        base = ref.get(r["mode"])
        if r.get("flew") and base and r["mode"] == "lockstep" and r["max_abs_err_window_m"] and base["max_abs_err_window_m"]:
            a = r["max_abs_err_window_m"] + r["rms_err_m"]
            b = base["max_abs_err_window_m"] + base["rms_err_m"]
            r["identical_to_direct"] = all(abs(x - y) <= 1e-12 for x, y in zip(a, b))
    with open(os.path.join(out, "fault_table.json"), "w") as f:
        json.dump({"window_bound_m": WINDOW_BOUND_M, "rows": rows}, f, indent=1)
    lines = ["| fault | mode | bridge did | flight controller did | plant did | max \\|e\\| 18-22 s (mm) x/y/z | envelope violations | bounds held | failsafe | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["actions"]:
            continue
        if not r.get("flew"):
            lines.append("| %s | %s | did not fly | | | | | | | |" % (r["name"], r["mode"]))
            continue
        bridge = "none (no bridge)" if r["bridge"] is None else "; ".join(
            "%s: %s" % (k.replace("_", " "), fmt_counts({x: y for x, y in v.items() if x != "delayed"}))
            for k, v in r["bridge"].items() if {x: y for x, y in v.items() if x != "delayed"}) or "forwarded all"
        for k, v in (r["bridge_frames"] or {}).items():
            if (r["bridge"].get(k) or {}).get("delayed") or r["bridge_args"].find("--delay-us") >= 0:
                bridge += "; %s: mean delay %.0f us" % (k.replace("_", " "), v["mean_delay_us"])
        if r.get("babble_sent"):
            bridge += "; babble frames sent %d" % r["babble_sent"]
        fcd = fmt_counts(dict(r["fc_rejected"], **({"repeated samples answered": r["fc_repeated_samples_answered"]}
                                                   if r["fc_repeated_samples_answered"] else {}),
                                **({"ticks on invalid samples": r["fc_lockstep_invalid_sample_ticks"]}
                                   if r["fc_lockstep_invalid_sample_ticks"] else {}),
                                **({"ticks through sample gaps": r["fc_gap_ticks"]} if r.get("fc_gap_ticks") else {})))
        pd = fmt_counts(dict(({"state retransmissions": r["plant_state_retransmissions"]}
                              if r["plant_state_retransmissions"] else {}), **r["plant_commands"],
                             **({"ESC timeout stops": r["esc_timeout_stops"]} if r["esc_timeout_stops"] else {}),
                             **({"flight ticks without the controller": r["plant_ticks_without_controller"]}
                                if r["mode"] == "lockstep" and r["plant_ticks_without_controller"] else {})))
        w = r["max_abs_err_window_m"]
        err = "/".join("%.3f" % (1e3 * e) for e in w) if w else "not reached (%s)" % ("finite" if r["finite"] else "NaN")
        held = ("yes" if r["bounds_held"] else "no") + (" (identical to direct)" if r.get("identical_to_direct") else "")
        if r["mode"] == "realtime":
            held = "not judged (real time inside user-mode Linux)"
        fs = "-" if not r["failsafes"] else "%d failsafe(s) at %s s, %d rearm(s); %.1f ms after the last valid state (check before: %.1f ms)" % (
            r["failsafes"], ", ".join("%.2f" % t for t in r["failsafe_at_s"]), r["rearms"] or 0, r["failsafe_latency_ms"],
            r["failsafe_previous_check_age_ms"])
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %.0f |" % (
            r["name"], r["mode"], bridge, fcd, pd, err, r["envelope_violations"], held, fs, r["wall_s"] or 0))
    text = "\n".join(lines) + "\n"
    life = [lifecycle(out, r) for r in rows if r["actions"]]
    if life:
        text += "\n" + "\n".join(LIFE_HEADER + life) + "\n"
    with open(os.path.join(out, "fault_table.md"), "w") as f:
        f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
