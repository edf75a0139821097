#!/usr/bin/python3
"""Builds out/target/report.json from the emulated flight's log, the host float run,
the linked images and the static stack analysis, and checks the target bounds.

Usage: tools/target_report.py --log EMULATED_LOG --host-csv HOST_FLOAT_CSV
           --flight-elf FLIGHT_ELF --flight-stack-json JSON --emulated-stack-json JSON
           [--out out/target/report.json]
Exit 0 when every check passes; the last line is "N passed, M failed".
"""
import argparse
import csv
import json
import re
import struct
import subprocess
import sys

import fpu_free_check  # tools/: the disassembly reader and call classifier

# Budgets of the microcontroller issue.
FLASH_LIMIT_BYTES = 64 * 1024
RAM_LIMIT_BYTES = 16 * 1024
STACK_LIMIT_BYTES = 4 * 1024
TICK_INSN_LIMIT = 8400
TRAJECTORY_MATCH_M = 1e-3
# Issue 10: fixed point on the FPU-less core should cost at most a third of soft float.
FIXED_SPEED_GOAL_RATIO = 1.0 / 3.0
WINDOW_ERROR_LIMIT_M = 0.01
CPU_HZ = 168e6
# Issue 8: estimator + both loops + the CAN work per worst 1 ms: 10 % of 1 ms at 168 MHz.
ESTIMATOR_TICK_INSN_LIMIT = 16800
# The M4F's estimate against the host's, same float inputs: rounding only (~100 float ULPs
# of a 1 m / 1 rad quantity), far below any physical error of the estimator.
ESTIMATE_MATCH = 1e-5
TICK_PERIOD_S = 1e-3
# Cycles per instruction assumed for the Cortex-M4 at 168 MHz running from flash with the
# ART accelerator (prefetch + instruction cache, 5 wait states): the core itself retires
# most instructions in 1 cycle, loads/stores in 2, FPU divide/sqrt in 14, branches in
# 2-4; flash misses the ART cannot hide add more. 1.5 is the planning figure; the
# report states both the 1-cycle and the assumed load. A board's DWT->CYCCNT must confirm it.
CPI_ASSUMED = 1.5

# Sections that occupy flash and static RAM (linker/stm32f405_sections.ld).
FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.exidx", ".data")
RAM_SECTIONS = (".data", ".bss", ".noinit", ".ccm_bss")


def f64(hex_bits):
    return struct.unpack(">d", bytes.fromhex(hex_bits))[0]


def parse_log(path):
    out = {"traj": {}, "first_violation_s": [None, None, None]}
    for line in open(path, encoding="ascii", errors="replace"):
        p = line.split()
        if not p:
            continue
        key = p[0]
        if key == "traj":
            out["traj"][int(p[1])] = [f64(x) for x in p[2:5]]
        elif key in ("max_abs_err_window_m", "rms_err_m", "max_err_over_rho", "envelope_h"):
            out[key] = [f64(x) for x in p[1:4]]
        elif key == "first_violation_s":
            out[key][int(p[1])] = None if p[2] == "null" else f64(p[2])
        elif key in ("envelope_violations", "finite", "stack_high_water_bytes", "stack_size_bytes", "done",
                     "counter_overhead"):
            out[key] = int(p[1])
        elif key in ("max_tilt_deg", "rotor_speed_min_rad_s", "rotor_speed_max_rad_s", "final_time_s"):
            out[key] = f64(p[1])
        elif key == "insn":
            out["insn_" + p[1]] = {"position": int(p[2]), "attitude": int(p[3]), "both": int(p[4])}
        elif key == "insn_protocol":
            out["insn_protocol"] = {"receive_state_transfer": int(p[1]), "encode_raw_command": int(p[2]),
                                    "transfers_accepted": int(p[3])}
        elif key == "sweep_branches":
            out["sweep_branches"] = {p[i]: int(p[i + 1]) for i in range(1, len(p) - 1, 2)}
    return out


def trajectory_difference_m(traj, host_csv):
    worst = 0.0
    compared = 0
    with open(host_csv, newline="") as f:
        for row in csv.DictReader(f):
            k = round(float(row["t_s"]) * 1000.0)
            if k not in traj:
                continue
            host = (float(row["x_m"]), float(row["y_m"]), float(row["z_m"]))
            worst = max(worst, max(abs(a - b) for a, b in zip(traj[k], host)))
            compared += 1
    return worst, compared


def section_sizes(elf):
    text = subprocess.run(["arm-none-eabi-size", "-A", elf], check=True, capture_output=True, text=True).stdout
    sizes = {}
    for line in text.splitlines():
        p = line.split()
        if len(p) >= 2 and p[0].startswith(".") and p[1].isdigit():
            sizes[p[0]] = int(p[1])
    return sizes


DOUBLE_LIBM = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "cbrt", "exp", "log", "pow",
               "floor", "ceil", "fabs", "fmod", "hypot"}


def double_precision_calls(elf, float_instantiations_only=False):
    """Calls from the project's float code (namespace fc, not the emulated test harness)
    to soft-float double helpers or double libm: a silent promotion shows up here. In the
    emulated image the plant's side of the protocol works in double by design (it encodes
    the plant's state), so there only the float instantiations are checked."""
    text = subprocess.run(["arm-none-eabi-objdump", "-d", "-C", "--no-show-raw-insn", elf], check=True,
                          capture_output=True, text=True).stdout
    current, found = None, set()
    for line in text.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            current = m.group(1)
            continue
        m = re.search(r"\bb(?:l|\.w)?\s+[0-9a-f]+ <([^>+]*)", line)
        if not m or current is None or not current.startswith("fc::") or current.startswith(("fc::target", "fc::hal::image_main")):
            continue
        if float_instantiations_only and "<float>" not in current:
            continue
        callee = m.group(1)
        if callee.startswith(("__aeabi_d", "__aeabi_f2d", "__aeabi_i2d", "__aeabi_ui2d", "__aeabi_l2d", "__aeabi_ul2d")) \
                or callee in DOUBLE_LIBM:
            found.add(f"{current} -> {callee}")
    return sorted(found)


def parse_m3_flight(path):
    """The FPU-less flight's log (tests/target/emulated_m3_flight.cpp): per profile."""
    out = {"profiles": {}}
    for line in open(path, encoding="ascii", errors="replace"):
        p = line.split()
        if len(p) < 2:
            continue
        if p[0] in ("stack_high_water_bytes", "done", "counter_overhead"):
            out[p[0]] = int(p[1])
            continue
        if p[0] == "precision":
            out["precision"] = p[1]
            continue
        prof = out["profiles"].setdefault(p[0], {"traj": {}})
        key = p[1]
        if key == "traj":
            prof["traj"][int(p[2])] = [f64(x) for x in p[3:6]]
        elif key == "insn_tick":
            prof["insn_tick"] = {p[i]: int(p[i + 1]) for i in range(2, len(p) - 1, 2)}
        elif key in ("max_abs_err_window_m", "rms_err_m"):
            prof[key] = [f64(x) for x in p[2:5]]
        elif key in ("envelope_violations", "finite", "fixed_overflow_count"):
            prof[key] = int(p[2])
        elif key in ("max_tilt_deg", "final_time_s"):
            prof[key] = f64(p[2])
    return out


def flight_configuration_section(log_path, stack_json, protocol_max):
    """The float core on the M4F through tick(), the paper's and the flight configuration
    (tests/target/emulated_m3_flight.cpp built as emulated_profiles_flight): per profile the
    30 s helix's metrics and its tick counts, and the checks of the robust-flight issue."""
    d = parse_m3_flight(log_path)
    static_bound = json.load(open(stack_json))["total_with_nesting_bytes"]
    section = {"precision": d.get("precision"), "scenario": "the paper's perturbed plant and disturbance, "
               "true state, no rotor lag (the in-image plant)", "controller": "ppc-ndic-hdo",
               "envelope": "feasible", "stack_high_water_bytes": d.get("stack_high_water_bytes"),
               "stack_static_bound_bytes": static_bound, "profiles": {}}
    checks = [("M4F profiles flight ran to the end", d.get("done") == 1 and d.get("precision") == "float"),
              (f"M4F profiles image: static stack bound {static_bound} B >= measured high-water "
               f"{d.get('stack_high_water_bytes')} B", static_bound >= d.get("stack_high_water_bytes", 1 << 30))]
    for name in ("paper", "flight"):
        prof = d["profiles"].get(name)
        if prof is None or "insn_tick" not in prof:
            checks.append((f"M4F {name} configuration flown", False))
            continue
        both = prof["insn_tick"]["both_max"]
        section["profiles"][name] = {
            "max_abs_err_window_m": prof["max_abs_err_window_m"], "rms_err_m": prof["rms_err_m"],
            "envelope_violations": prof["envelope_violations"], "finite": bool(prof["finite"]),
            "max_tilt_deg": prof["max_tilt_deg"], "insn_tick": prof["insn_tick"],
            "with_can_work_insn": both + protocol_max,
        }
        checks += [
            (f"M4F {name} configuration: 30 s, finite, no envelope violation",
             abs(prof.get("final_time_s", 0.0) - 30.0) < 1e-9 and bool(prof["finite"])
             and prof["envelope_violations"] == 0),
            (f"M4F {name} configuration: every axis < {WINDOW_ERROR_LIMIT_M} m in 18-22 s "
             f"({', '.join(f'{e * 1e3:.2f}' for e in prof['max_abs_err_window_m'])} mm)",
             all(e < WINDOW_ERROR_LIMIT_M for e in prof["max_abs_err_window_m"])),
            (f"M4F {name} configuration: worst tick {both} + CAN work {protocol_max} = {both + protocol_max} "
             f"<= {TICK_INSN_LIMIT}", both + protocol_max <= TICK_INSN_LIMIT),
        ]
    return section, checks


def parse_replay(path, marker):
    """'<profile> <marker> ticks N hash H mismatches M ...' lines: per profile."""
    out = {}
    for line in open(path, encoding="ascii", errors="replace"):
        p = line.split()
        if len(p) > 2 and p[1] == marker:
            fields = {p[i]: p[i + 1] for i in range(2, len(p) - 1, 2)}
            out[p[0]] = {k: (v if k in ("hash", "first_diff") else int(v)) for k, v in fields.items()}
    return out


def fixed_point_section(d, fixed_elf, softfloat_elf):
    """out/target/report.json's fixed_point section and its checks (issue 10)."""
    fixed = parse_m3_flight(f"{d}/m3_fixed.log")
    soft = parse_m3_flight(f"{d}/m3_softfloat.log")
    host_replay = parse_replay(f"{d}/host_replay.log", "host_replay")
    target_replay = parse_replay(f"{d}/m3_replay.log", "replay")
    fpu = {img: json.load(open(f"{d}/fpu_check_{img}.json")) for img in ("emulated_fixed_flight", "emulated_fixed_replay")}
    ops = {}
    for line in open(f"{d}/m3_fixed_ops.log", encoding="ascii", errors="replace"):
        p = line.split()
        if len(p) == 3 and p[0] == "op":
            ops[p[1]] = int(p[2])
    stack = {img: {"tick_static_bytes": json.load(open(f"{d}/stack_{img}_tick.json"))["total_with_nesting_bytes"],
                   "image_static_bytes": json.load(open(f"{d}/stack_{img}.json"))["total_with_nesting_bytes"]}
             for img in ("emulated_fixed_flight", "emulated_softfloat_flight")}
    stack["emulated_fixed_flight"]["image_high_water_bytes"] = fixed.get("stack_high_water_bytes")
    stack["emulated_softfloat_flight"]["image_high_water_bytes"] = soft.get("stack_high_water_bytes")

    def tick_code_and_controller(elf, check_json):
        """Flash of every function reachable from the tick entry points (the floating-point
        check's call graph, library routines included) and the controller object's static RAM."""
        reachable = set(json.load(open(check_json))["reachable"])
        text = subprocess.run(["arm-none-eabi-nm", "-S", "-C", elf], check=True, capture_output=True, text=True).stdout
        flash = ram = 0
        for line in text.splitlines():
            m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) (\w) (.*)$", line)
            if not m:
                continue
            size, kind, name = int(m.group(1), 16), m.group(2), m.group(3)
            if kind in "tTwW" and name in reachable:
                flash += size
            if kind in "bBdD" and name.endswith("g_controller"):
                ram += size
        return flash, ram

    fixed_flash, fixed_ram = tick_code_and_controller(fixed_elf, f"{d}/fpu_check_emulated_fixed_flight.json")
    soft_flash, soft_ram = tick_code_and_controller(softfloat_elf, f"{d}/fpu_check_softfloat.json")
    image_sizes = {}
    for name, elf in (("emulated_fixed_flight", fixed_elf), ("emulated_softfloat_flight", softfloat_elf)):
        sz = section_sizes(elf)
        image_sizes[name] = {"flash_bytes": sum(sz.get(x, 0) for x in FLASH_SECTIONS),
                             "ram_static_bytes": sum(sz.get(x, 0) for x in RAM_SECTIONS)}

    profiles = {}
    checks = []
    for prof in ("paper", "flight"):
        f, s = fixed["profiles"].get(prof, {}), soft["profiles"].get(prof, {})
        host_csv = f"{d}/host_double_{prof}/ppc-ndic-hdo_double_feasible.csv"
        diff_m, compared = trajectory_difference_m(f.get("traj", {}), host_csv)
        f_worst = max(f["insn_tick"]["both_max"], f["insn_tick"]["attitude_only_max"])
        s_worst = max(s["insn_tick"]["both_max"], s["insn_tick"]["attitude_only_max"])
        hr, tr = host_replay.get(prof, {}), target_replay.get(prof, {})
        profiles[prof] = {
            "fixed": {k: v for k, v in f.items() if k != "traj"},
            "float_soft": {k: v for k, v in s.items() if k != "traj"},
            "worst_tick_insn_fixed": f_worst, "worst_tick_insn_float_soft": s_worst,
            "fixed_over_float_soft": f_worst / s_worst,
            "max_position_difference_to_host_double_m": diff_m, "samples_compared": compared,
            "bit_exact": {"host": hr, "target": tr,
                          "identical": bool(hr and tr and hr["hash"] == tr["hash"] and tr["mismatches"] == 0
                                            and hr["mismatches"] == 0 and tr["ticks"] == hr["ticks"] == 30000)},
        }
        checks += [
            (f"fixed point, {prof}: the emulated M3 flight ran 30 s, finite",
             fixed.get("done") == 1 and f.get("finite") == 1 and abs(f.get("final_time_s", 0) - 30.0) < 1e-9),
            (f"fixed point, {prof}: no envelope violation", f.get("envelope_violations") == 0),
            (f"fixed point, {prof}: every axis < {WINDOW_ERROR_LIMIT_M} m in 18-22 s "
             f"({', '.join(f'{1e3 * e:.2f}' for e in f.get('max_abs_err_window_m', []))} mm)",
             all(e < WINDOW_ERROR_LIMIT_M for e in f.get("max_abs_err_window_m", [1.0]))),
            (f"fixed point, {prof}: overflow counter {f.get('fixed_overflow_count')} (must be 0)", f.get("fixed_overflow_count") == 0),
            (f"fixed point, {prof}: emulated M3 vs host double {diff_m * 1e3:.3f} mm < {TRAJECTORY_MATCH_M * 1e3:g} mm "
             f"over {compared} samples", compared >= 3000 and diff_m < TRAJECTORY_MATCH_M),
            (f"soft float, {prof}: the emulated M3 flight ran 30 s, finite, no envelope violation",
             soft.get("done") == 1 and s.get("finite") == 1 and s.get("envelope_violations") == 0),
            (f"bit-exact, {prof}: host hash {hr.get('hash')} == M3 hash {tr.get('hash')}, "
             f"{tr.get('mismatches')} differing ticks of {tr.get('ticks')} (first: {tr.get('first_diff')})",
             profiles[prof]["bit_exact"]["identical"]),
        ]
    worst_fixed = max(p["worst_tick_insn_fixed"] for p in profiles.values())
    worst_soft = max(p["worst_tick_insn_float_soft"] for p in profiles.values())
    section = {
        "cpu": "cortex-m3 (-mcpu=cortex-m3 -mthumb -mfloat-abi=soft), emulated on qemu-system-arm -M netduinoplus2 -icount shift=0",
        "controller": "ppc-ndic-hdo", "envelope": "feasible",
        "profiles": profiles,
        "worst_tick_insn_fixed": worst_fixed, "worst_tick_insn_float_soft": worst_soft,
        "fixed_over_float_soft": worst_fixed / worst_soft,
        "speed_goal_ratio": FIXED_SPEED_GOAL_RATIO, "speed_goal_met": worst_fixed <= FIXED_SPEED_GOAL_RATIO * worst_soft,
        "insn_per_operation_fixed": ops,
        "tick_code_flash_bytes": {"fixed": fixed_flash, "float_soft": soft_flash},
        "controller_static_ram_bytes": {"fixed": fixed_ram, "float_soft": soft_ram},
        "image_sizes": image_sizes,
        "stack": stack,
        "fpu_free_check": {img: {"roots": v["roots"], "reachable_functions": v["reachable_functions"],
                                 "violations": len(v["violations"])} for img, v in fpu.items()},
    }
    for img, v in fpu.items():
        checks.append((f"no FPU instruction or soft-float routine reachable from the Q31.32 tick ({img}: "
                       f"{v['reachable_functions']} functions)", v["clean"] and v["reachable_functions"] > 10))
    for img, st in stack.items():
        checks.append((f"{img}: static stack bound {st['image_static_bytes']} B >= measured high-water "
                       f"{st['image_high_water_bytes']} B", st["image_high_water_bytes"] is not None
                       and st["image_static_bytes"] >= st["image_high_water_bytes"]))
    checks.append((f"fixed-point tick stack {stack['emulated_fixed_flight']['tick_static_bytes']} B <= {STACK_LIMIT_BYTES}",
                   stack["emulated_fixed_flight"]["tick_static_bytes"] <= STACK_LIMIT_BYTES))
    checks.append((f"fixed-point tick code (every function reachable from it) {fixed_flash} B <= {FLASH_LIMIT_BYTES}, "
                   f"controller object {fixed_ram} B <= "
                   f"{RAM_LIMIT_BYTES}", 0 < fixed_flash <= FLASH_LIMIT_BYTES and 0 < fixed_ram <= RAM_LIMIT_BYTES))
    return section, checks


def estimator_section(d, elf, flight_flash, flight_ram, flight_stack_worst):
    """out/target/report.json's estimator section and its checks (issue 8): the replay image
    emulated_estimator_replay on a host-recorded estimator-fed flight (docs/target.md)."""
    parts, fields = {}, {}
    for line in open(f"{d}/estimator.log", encoding="ascii", errors="replace"):
        p = line.split()
        if len(p) >= 4 and p[0] == "est_insn":
            parts[p[1]] = {"insn_max": int(p[2]), "at_tick": int(p[3])}
        elif p and p[0] in ("est_ticks", "est_filter", "est_command", "est_command_rms_diff_rad_s", "est_estimate"):
            if p[0] == "est_command_rms_diff_rad_s":
                fields["command_rms_diff_rad_s"] = f64(p[1])
                fields[p[2]] = None if p[3] == "none" else int(p[3])
                continue
            for i in range(len(p) % 2, len(p) - 1, 2):  # "est_ticks N k v" or "est_x k v k v"
                key, value = p[i], p[i + 1]
                fields[key] = f64(value) if key.startswith("max_") and "diff" in key else int(value)
        elif len(p) == 2 and p[0] in ("stack_high_water_bytes", "done"):
            fields[p[0]] = int(p[1])
    record = open(f"{d}/estimator_record.log", encoding="ascii").read().split()
    host_window_m = [float(x) for x in record[record.index("max_abs_err_window_m") + 1:][:3]] if "max_abs_err_window_m" in record else None
    nm = subprocess.run(["arm-none-eabi-nm", "-S", "-C", elf], check=True, capture_output=True, text=True).stdout
    estimator_flash = receiver_flash = estimator_ram = receiver_ram = 0
    for line in nm.splitlines():
        m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) (\w) (.*)$", line)
        if not m:
            continue
        size, kind, name = int(m.group(1), 16), m.group(2), m.group(3)
        if kind in "tTwW":
            if "InertialNavigationFilter<float>" in name:
                estimator_flash += size
            elif "RawImu" in name or "MocapPose" in name:
                receiver_flash += size
        if kind in "bBdD":
            if name.endswith("g_filter"):
                estimator_ram += size
            elif name.endswith(("g_imu_rx", "g_pose_rx")):
                receiver_ram += size
    stack_parts = json.load(open(f"{d}/stack_estimator_parts.json"))["roots"]
    stack_image = json.load(open(f"{d}/stack_estimator.json"))["total_with_nesting_bytes"]
    def root_bytes(prefix):
        return next((v["bytes"] for k, v in stack_parts.items() if k.startswith(prefix)), None)
    update_stack = root_bytes("_ZN2fc24InertialNavigationFilterIfE6update")
    attitude_stack = root_bytes("_ZN2fc16FlightControllerIfE13attitude_tick")
    # The flight image does not run the estimator yet. Called from the 1 kHz interrupt beside
    # attitude_tick (a sibling call, not nested in it), it deepens that level only by what
    # its own bound exceeds attitude_tick's; the sum is the bound if it were nested.
    projected_stack = None if None in (update_stack, attitude_stack) else \
        flight_stack_worst + max(0, update_stack - attitude_stack)
    sz = section_sizes(elf)
    total = parts.get("total", {}).get("insn_max")
    added_flash, added_ram = estimator_flash + receiver_flash, estimator_ram + receiver_ram
    section = {
        "image": "emulated_estimator_replay (cortex-m4f, -mfpu=fpv4-sp-d16 -mfloat-abi=hard), qemu-system-arm -M netduinoplus2 -icount shift=0",
        "input": "CAN frames (RawIMU every tick, MocapPose at 100 Hz, 5 ms latency) and rotor commands of a host float flight on the estimate (estimator_replay_record)",
        "configuration": "FlightControllerConfig<float>::flight(), ppc-ndic-hdo, feasible envelope",
        "ticks": fields.get("est_ticks"), "pose_latency_ticks": fields.get("pose_latency_ticks"),
        "insn_per_part": parts, "worst_1ms_insn": total, "budget_insn": ESTIMATOR_TICK_INSN_LIMIT,
        "cpu_pct_at_168mhz": None if total is None else 100.0 * total / (CPU_HZ * TICK_PERIOD_S),
        "filter_counters": {k: fields.get(k) for k in ("fixes_used", "position_gated", "attitude_gated", "imu_rejected")},
        "host_flight_max_abs_err_window_m": host_window_m,
        "command_vs_host": {"max_abs_diff_rad_s": fields.get("max_abs_diff_rad_s"), "at_tick": fields.get("at_tick"),
                            "rms_diff_rad_s": fields.get("command_rms_diff_rad_s"),
                            "bit_exact_ticks": fields.get("exact_ticks"),
                            "first_tick_over_0p1_rad_s": fields.get("first_tick_over_0p1_rad_s")},
        "estimate_vs_host": {"max_position_diff_m": fields.get("max_position_diff_m"),
                             "max_euler_diff_rad": fields.get("max_euler_diff_rad"),
                             "nan_mismatches": fields.get("nan_mismatches")},
        "estimator_code_flash_bytes": estimator_flash, "sensor_receivers_code_flash_bytes": receiver_flash,
        "estimator_static_ram_bytes": estimator_ram, "sensor_receivers_static_ram_bytes": receiver_ram,
        "flight_image_plus_estimator_flash_bytes": flight_flash + added_flash,
        "flight_image_plus_estimator_ram_static_bytes": flight_ram + added_ram,
        "image_sizes": {"flash_bytes": sum(sz.get(x, 0) for x in FLASH_SECTIONS),
                        "ram_static_bytes": sum(sz.get(x, 0) for x in RAM_SECTIONS)},
        "stack_static_bytes_per_entry": {k: v["bytes"] for k, v in stack_parts.items()},
        "stack_image_static_bytes": stack_image, "stack_image_high_water_bytes": fields.get("stack_high_water_bytes"),
        "flight_stack_worst_with_estimator_beside_attitude_tick_bytes": projected_stack,
        "flight_stack_worst_plus_estimator_update_nested_bytes": None if update_stack is None else flight_stack_worst + update_stack,
    }
    hw = fields.get("stack_high_water_bytes")
    checks = [
        (f"estimator: the replay ran {fields.get('est_ticks')} ticks, commands finite, estimates NaN exactly where the host's are",
         fields.get("done") == 1 and fields.get("est_ticks") == 30000 and fields.get("finite") == 1),
        ("estimator: the recorded host flight on the estimate, every axis < 0.01 m in 18-22 s (" +
         (", ".join(f"{1e3 * e:.2f}" for e in host_window_m) if host_window_m else "absent") + " mm)",
         host_window_m is not None and all(e < WINDOW_ERROR_LIMIT_M for e in host_window_m)),
        (f"estimator + both loops + CAN work, worst 1 ms: {total} instructions <= {ESTIMATOR_TICK_INSN_LIMIT} "
         f"(" + ", ".join(f"{k} {v['insn_max']}" for k, v in parts.items() if k != "total") + ")",
         total is not None and 0 < total <= ESTIMATOR_TICK_INSN_LIMIT),
        (f"estimator: M4F estimate vs host {fields.get('max_position_diff_m')} m, {fields.get('max_euler_diff_rad')} rad "
         f"< {ESTIMATE_MATCH:g}", fields.get("max_position_diff_m") is not None
         and fields["max_position_diff_m"] < ESTIMATE_MATCH and fields["max_euler_diff_rad"] < ESTIMATE_MATCH),
        (f"estimator: flight image + estimator and sensor receivers: flash {flight_flash + added_flash} B <= "
         f"{FLASH_LIMIT_BYTES}, static RAM {flight_ram + added_ram} B <= {RAM_LIMIT_BYTES}",
         estimator_flash > 0 and estimator_ram > 0 and flight_flash + added_flash <= FLASH_LIMIT_BYTES
         and flight_ram + added_ram <= RAM_LIMIT_BYTES),
        (f"estimator: flight image's worst stack {flight_stack_worst} B with the estimator update ({update_stack} B) "
         f"called beside attitude_tick ({attitude_stack} B) in the 1 kHz interrupt: {projected_stack} B <= "
         f"{STACK_LIMIT_BYTES}", projected_stack is not None and projected_stack <= STACK_LIMIT_BYTES),
        (f"estimator image: static stack bound {stack_image} B >= measured high-water {hw} B",
         hw is not None and stack_image >= hw),
    ]
    return section, checks


# The timing image's stand-ins for the HAL and vehicle_link.cpp (tests/target/emulated_flight_timing.cpp):
# the only functions it shares by name with the flight image that may differ from the flight image's.
TIMING_STAND_INS = (
    "fc::app::acknowledge_boot_faults()", "fc::app::board_health_facts()", "fc::app::drain_vehicle_link()",
    "fc::app::send_arming_status(", "fc::app::send_node_status(", "fc::app::send_rotor_command(", "fc::hal::image_main()",
    "fc::app::trace_modes_decided()",
    "fc::hal::stm32f405::TickTimer::", "fc::hal::stm32f405::tick_timer()", "fc::hal::stm32f405::kick_watchdog()",
    # The vector table's handlers: the timing image links start-up's weak defaults (no HAL).
    "BusFault_Handler", "CAN1_RX0_IRQHandler", "HardFault_Handler", "MemManage_Handler", "TIM2_IRQHandler",
    "UsageFault_Handler", "EXTI0_IRQHandler",
)
# The parts of one 1 ms in the order the image runs them (emulated_flight_timing.cpp).
TIMING_PARTS = ("can_rx_isr", "drain", "inputs", "modes", "attitude", "raw_command", "node_status", "rest", "position")


# Exception entry and exit per 1 ms (cycles): 8 receive interrupts in and out, TIM2 in, EXTI0
# tail-chained after it and out (flight_timing_section's "exception_entry_exit_cycles_bound").
EXCEPTION_CYCLES_PER_MS_BOUND = 8 * (12 + 12) + 12 + 6 + 12


def code_sizes(elf):
    """Function name -> size of every code symbol (the first of a name)."""
    text = subprocess.run(["arm-none-eabi-nm", "-S", "-C", elf], check=True, capture_output=True, text=True).stdout
    out = {}
    for line in text.splitlines():
        m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) [tTwW] (.*)$", line)
        if m:
            out.setdefault(m.group(2), int(m.group(1), 16))
    return out


# The flight image's code the timing image stands in for (its stand-ins return a variable or
# push a frame): counted here from the flight image's disassembly (fpu_free_check's reader and
# call classifier), each function's instructions once, literal pools left out. RX: the receive
# interrupt per entry (one frame per entry is the worst case: at 1 Mbit/s a frame takes at
# least 47 us, the handler well under 1 us, so no two frames share an entry). Mangled names,
# as objdump prints them without -C.
RX_ISR_FUNCTIONS = ("CAN1_RX0_IRQHandler", "_ZN2fc3hal9stm32f4056Bxcan118on_fifo0_interruptEv",
                    "_ZN2fc3hal9stm32f40510tick_timerEv")
SEND_FUNCTION = "_ZN2fc3hal9stm32f4056Bxcan18try_sendERKNS_8protocol8CanFrameE"
NOW_FUNCTION = "_ZNK2fc3hal9stm32f4059TickTimer6now_usEv"
TICK_COUNT_FUNCTION = "_ZNK2fc3hal9stm32f4059TickTimer10tick_countEv"


def uncounted_static(flight_elf):
    """The static counts of what the timing image does not run (see RX_ISR_FUNCTIONS), and
    what would void them: a call out of the receive handler, a computed branch in any."""
    functions = fpu_free_check.read_functions(flight_elf, "arm-none-eabi-")
    counts, callees, computed = {}, set(), []
    for name in RX_ISR_FUNCTIONS + (SEND_FUNCTION, NOW_FUNCTION, TICK_COUNT_FUNCTION):
        if name not in functions:
            continue
        insns = functions[name]
        counts[name] = sum(1 for _, mnemonic, _ in insns if mnemonic not in fpu_free_check.DATA)
        calls, _, branches = fpu_free_check.classify(name, insns)
        if name in RX_ISR_FUNCTIONS:
            callees |= calls
        computed += branches
    return {
        "rx_isr_insn_per_frame_at_most": sum(counts.get(n, 0) for n in RX_ISR_FUNCTIONS),
        "rx_isr_calls_outside": sorted(callees - set(RX_ISR_FUNCTIONS)),
        "computed_branches": computed,
        "try_send_insn_at_most": counts.get(SEND_FUNCTION, 0),
        "now_us_insn_at_most": counts.get(NOW_FUNCTION, 0),
        "tick_count_insn_at_most": counts.get(TICK_COUNT_FUNCTION, 0),
        "found": sorted(counts),
    }


def flight_timing_section(log_path, timing_elf, flight_elf, lemniscate_s, helix_s=30, same_code=True):
    """The flight image's per-tick work on the emulated M4F (emulated_flight_timing*: the flight
    image's -Os objects driven tick by tick through a scripted mission, docs/target.md "The flight
    application's 1 ms"): the per-part table of the worst 1 ms, each part's worst, and the checks.
    The 8 400-instruction budget is reported (budget_met), not a check: measured beyond it, it is
    the issue's open finding, not a broken build. same_code=False: a comparison build of other
    code (the -O3 one), whose functions are not the flight image's; the identity check is left out."""
    parts, by_command, fields, worst_ms, run, worst_without_command = {}, {}, {}, {}, {}, {}
    worst_loops_reference_can = {}
    for line in open(log_path, encoding="ascii", errors="replace"):
        p = line.split()
        if not p:
            continue
        if p[0] == "ft_part" and len(p) == 4:
            parts[p[1]] = {"insn_max": int(p[2]), "at_tick": int(p[3])}
        elif p[0] == "ft_modes_command" and len(p) == 4:
            by_command[p[1]] = {"insn_max": int(p[2]), "at_tick": int(p[3])}
        elif p[0] == "ft_worst_without_command_ms":
            worst_without_command = {p[i]: int(p[i + 1]) for i in range(1, len(p) - 1, 2)}
        elif p[0] == "ft_worst_loops_reference_can_ms":
            worst_loops_reference_can = {p[i]: int(p[i + 1]) for i in range(1, len(p) - 1, 2)}
        elif p[0] == "ft_ticks_without_decision" and len(p) == 2:
            run["ticks_without_decision"] = int(p[1])
        elif p[0] in ("ft_worst_ms", "ft_worst_ms_tail"):
            for i in range(1, len(p) - 1, 2):
                worst_ms[p[i]] = int(p[i + 1])
        elif p[0] in ("ft_helix_s", "ft_ticks", "ft_status", "ft_link", "ft_instructions_total"):
            if p[0] in ("ft_helix_s", "ft_ticks", "ft_instructions_total"):  # "ft_KEY N [k v]..."
                run[p[0][3:]] = int(p[1])
                rest = p[2:]
            else:  # "ft_KEY k v [k v]..."
                rest = p[1:]
            for i in range(0, len(rest) - 1, 2):
                run[rest[i]] = int(rest[i + 1])
        elif p[0] == "ft_mission":
            run["mission_done"] = int(p[2])
            run["mission_failed_step"] = p[4]
            run["commands_retried"] = int(p[6])
        elif p[0] == "ft_mode_entries":
            run["mode_entries"] = [int(x) for x in p[1:]]
        elif len(p) == 2 and p[0] in ("done", "stack_high_water_bytes"):
            fields[p[0]] = int(p[1])
    ticks = run.get("ticks", 0)
    total = worst_ms.get("total")
    flight_sizes, timing_sizes = code_sizes(flight_elf), code_sizes(timing_elf)
    common = sorted(set(flight_sizes) & set(timing_sizes))
    differing = [n for n in common if flight_sizes[n] != timing_sizes[n] and not n.startswith(TIMING_STAND_INS)]
    loops_can = None if total is None else total - worst_ms.get("modes", 0) - worst_ms.get("node_status", 0)
    # Ticks that judge no command: loops + reference + CAN work, with the mode machine's per-tick
    # logic and the health evaluations in (they are not separable from the reference sample).
    without_command = parts.get("total_without_command", {}).get("insn_max")
    without_modes = parts.get("total_without_modes", {}).get("insn_max")
    # Measured on every tick since the trace point between the machine's decision and its output
    # (trace_modes_decided()): the whole 1 ms less NodeStatus and the decision.
    loops_reference_can = parts.get("loops_reference_can", {}).get("insn_max")
    # With what the timing image does not run, from the flight image's disassembly: the receive
    # interrupt for each of the 8 frames in place of the counted ring pushes, the mailbox write
    # of RawCommand and ArmingStatus (NodeStatus is outside the sum), the tick's now_us() and
    # the drain's tick_count() (the stand-ins return a variable).
    static = uncounted_static(flight_elf)
    frames_per_tick = 8
    counted_rx = worst_loops_reference_can.get("can_rx_isr")
    with_uncounted = None
    if loops_reference_can is not None and counted_rx is not None and static["rx_isr_insn_per_frame_at_most"] > 0:
        with_uncounted = (loops_reference_can - counted_rx + frames_per_tick * static["rx_isr_insn_per_frame_at_most"]
                          + 2 * static["try_send_insn_at_most"] + static["now_us_insn_at_most"]
                          + static["tick_count_insn_at_most"])
    section = {
        "image": "emulated_flight_timing (the flight image's flight_loops_stm32f405 objects, -Os), "
                 "qemu-system-arm -M netduinoplus2 -icount shift=0",
        "statement": f"measured maximum over {ticks} ticks ({ticks / 1000.0:.1f} s of simulated time, "
                     f"{run.get('lemniscate_s')} s of it on the lemniscate, {run.get('helix_s')} s on the helix) of one "
                     "scripted mission; not a bound",
        "mission": "arm, takeoff 1 m, hover, goto, start-reference lemniscate, hold, start-reference waypoints, "
                   "start-reference helix, hold, land, disarmed on touchdown; vehicle: a kinematic follower of the "
                   "reference",
        "simulated_s": ticks / 1000.0,
        "drain_frames_per_tick": "8 (its maximum, kMaxFramesDrainedPerTick): 1 FlightCommand, 3 state, 4 esc.Status "
                                 "(the four ESCs' transfers one after the other)",
        "run": run,
        "worst_1ms": {"at_tick": worst_ms.get("tick"), "split": bool(worst_ms.get("split")),
                      "insn_per_part": {k: worst_ms.get(k) for k in TIMING_PARTS}, "tim2_insn": worst_ms.get("tim2"),
                      "total_insn": total,
                      "cpu_pct_at_168mhz": None if total is None else 100.0 * total / (CPU_HZ * TICK_PERIOD_S),
                      "cpu_pct_at_168mhz_with_cpi_assumed": None if total is None
                      else 100.0 * total * CPI_ASSUMED / (CPU_HZ * TICK_PERIOD_S),
                      "without_mode_machine_and_node_status_insn": loops_can},
        "insn_max_per_part": parts,
        "modes_insn_max_by_command": by_command,
        "budget_insn": TICK_INSN_LIMIT,
        "budget_met": total is not None and total <= TICK_INSN_LIMIT,
        "worst_1ms_without_command_insn": without_command,
        "worst_1ms_without_command": worst_without_command,
        "loops_reference_can_insn": {
            "measured_max": loops_reference_can,
            "at_tick": parts.get("loops_reference_can", {}).get("at_tick"),
            "worst_1ms": worst_loops_reference_can,
            "measured_how": "every tick: the whole 1 ms (the receive interrupt's pushes, TIM2, EXTI0's position run) "
                            "less NodeStatus and less the mode machine's decision (ESC and board health, the "
                            "transitions, any admission: from board_health_facts() to the trace point "
                            "trace_modes_decided()); the reference's sample, the answer's bookkeeping, the stamps' "
                            "own cost and everything else stay in; maximum observed, not a bound",
            "at_least": without_modes, "at_most_on_ticks_judging_no_command": without_command,
            "how": "the bracket before the trace point, kept: at least: the worst 1 ms less NodeStatus and the whole "
                   "mode machine (its reference sample with it), over the ticks where the machine is measured apart; "
                   "at most: the worst 1 ms less NodeStatus of the ticks that judge no command (the mode machine's "
                   "per-tick logic and the health evaluations in)"},
        # The timing image's part alone: not the budget's verdict (budget_met_loops_reference_can is).
        "within_budget_timing_image_part_only": loops_reference_can is not None
        and loops_reference_can <= TICK_INSN_LIMIT,
        "loops_reference_can_with_uncounted_insn": {
            "at_most": with_uncounted,
            "measured_part": loops_reference_can, "counted_rx_pushes_replaced": counted_rx,
            "static_counts": {k: v for k, v in static.items() if k != "found"},
            "argument": "the worst tick's measured loops + reference + CAN work, its counted ring pushes replaced "
                        "by 8 receive interrupts (one frame each) of the flight image's handler, plus 2 try_send "
                        "(RawCommand, ArmingStatus), 1 now_us() and 1 tick_count(); each function's instructions "
                        "counted once from the flight image's disassembly. That bounds each: try_send, now_us and "
                        "tick_count have no loop; the handler's frame loop re-runs its 3-instruction head on the "
                        "way out, fewer than the overrun and ring-full branches a good frame skips, and the poll "
                        "for the released output mailbox is taken as succeeding at once (RM0090 gives no time; "
                        "each further poll is 5 instructions). Exception entry and exit are cycles, apart "
                        "(exception_entry_exit_cycles_bound). Maximum observed plus a static count: not a bound "
                        "on other missions"},
        # The budget: loops + reference + CAN work as the board runs them.
        "budget_met_loops_reference_can": with_uncounted is not None and with_uncounted <= TICK_INSN_LIMIT,
        "budget_met_without_command": without_command is not None and without_command <= TICK_INSN_LIMIT,
        "code_identity": {"functions_in_both_images": len(common), "differing_beyond_the_stand_ins": differing},
        "exception_entry_exit_cycles_bound": {
            "cycles": EXCEPTION_CYCLES_PER_MS_BOUND,
            "argument": "per 1 ms at the drain's maximum: at most 8 CAN1_RX0 entries (one per frame at worst) of 12 "
                        "cycles in and 12 out, TIM2 in (12), EXTI0 tail-chained after it (6) and out (12); no lazy FP "
                        "stacking: the receive path has no FP instruction (checked in the disassembly) and TIM2 "
                        "preempts only the integer idle loop; Cortex-M4, zero wait states (ARM: 12-cycle latency, "
                        "6-cycle tail-chaining; the return taken as long as the entry); cycles, not instructions"},
        "not_counted": ["exception entry and exit: bounded analytically (exception_entry_exit_cycles_bound), not "
                        "measured",
                        "the CAN receive interrupt's FIFO register reads (netduinoplus2 has no bxCAN): its ring "
                        "pushes are counted; the handler is counted statically instead "
                        "(loops_reference_can_with_uncounted_insn)", "the transmit mailbox writes of try_send() "
                        "(counted statically, as above)",
                        "TickTimer::now_us()'s and tick_count()'s masked reads (the stand-ins return a variable; "
                        "counted statically, as above)"],
    }
    frames = run.get("frames", 0)
    entries = run.get("mode_entries", [])
    checks = [
        (f"flight timing: the mission ran to the end ({ticks} ticks, {run.get('lemniscate_ticks')} on the lemniscate, "
         f"{run.get('helix_ticks')} on the helix, {run.get('position_runs')} position runs, no position overrun, "
         f"no failsafe, the watchdog kicked every tick)",
         fields.get("done") == 1 and run.get("mission_done") == 1 and run.get("helix_ticks") == helix_s * 1000
         and run.get("lemniscate_ticks") == lemniscate_s * 1000 and len(entries) == 8 and entries[6] == 0
         and entries[7] == 0 and run.get("position_overruns") == 0 and run.get("watchdog_kicks") == ticks
         and ticks > 0),
        (f"flight timing: the drain at its maximum, 8 frames on each of the {ticks} ticks ({frames} frames, "
         f"{run.get('states')} state transfers, {run.get('esc_status_frames')} esc.Status frames, "
         f"{run.get('receiver_rejections')} rejections, {run.get('drains_at_limit')} drains at the cap, "
         f"{run.get('ring_dropped')} frames dropped by the ring)",
         frames == 8 * ticks and run.get("states") == ticks and run.get("esc_status_frames") == 4 * ticks
         and run.get("receiver_rejections") == 0 and run.get("drains_at_limit") == ticks
         and run.get("ring_dropped") == 0),
        (f"flight timing: the mode machine's decision measured apart on every tick "
         f"({run.get('ticks_without_decision')} ticks without the trace point), loops + reference + CAN work "
         f"{loops_reference_can} at most, between the bracket's {without_modes} and the whole 1 ms less NodeStatus",
         run.get("ticks_without_decision") == 0 and loops_reference_can is not None and without_modes is not None
         and without_modes <= loops_reference_can <= parts.get("total_without_node_status", {}).get("insn_max", 0)),
        (f"flight timing: the code the timing image stands in for counted in the flight image: receive interrupt "
         f"{static['rx_isr_insn_per_frame_at_most']} per frame (calls outside it: {static['rx_isr_calls_outside']}; "
         f"computed branches: {static['computed_branches']}), "
         f"try_send {static['try_send_insn_at_most']}, now_us {static['now_us_insn_at_most']}, tick_count "
         f"{static['tick_count_insn_at_most']}",
         len(static["found"]) == len(RX_ISR_FUNCTIONS) + 3 and not static["rx_isr_calls_outside"]
         and not static["computed_branches"]
         and with_uncounted is not None),
    ]
    if same_code:
        # The entries of both interrupts and the two loops must be among the compared functions
        # (a count alone was the check before the loops were compiled -O2, which inlines more:
        # 164 functions in both then, against more than 200 at -Os).
        entries = ("fc::hal::on_tick(", "fc::hal::on_deferred_tick(", "fc::FlightController<float>::attitude_tick(",
                   "fc::FlightController<float>::position_tick(")
        missing = [e for e in entries if not any(n.startswith(e) for n in common)]
        checks.append((f"flight timing: the code counted is the flight image's: {len(common)} functions in both, the "
                       f"same size apart from the stand-ins, the interrupts' and the loops' entries among them"
                       + (f"; differing: {differing}" if differing else "") + (f"; missing: {missing}" if missing else ""),
                       len(common) > 100 and not differing and not missing))
    checks += [
        ("flight timing: every part measured, the worst 1 ms split into its parts, each admitting command "
         "(takeoff, goto, start-reference) judged on a split tick",
         all(parts.get(k, {}).get("insn_max", 0) > 0 for k in TIMING_PARTS) and bool(worst_ms.get("split"))
         and all(k in by_command for k in ("takeoff", "goto", "start-reference"))),
    ]
    return section, checks


def report_budget(section, label):
    """The issue's 8 400-instruction budget against the measured worst 1 ms: printed, not a check."""
    w = section["worst_1ms"]
    parts = ", ".join(f"{k} {v}" for k, v in w["insn_per_part"].items())
    verdict = "within" if section["budget_met"] else "EXCEEDS"
    print(f"BUDGET {label}: worst 1 ms {w['total_insn']} instructions {verdict} the budget of {section['budget_insn']} "
          f"({section['statement']}; {parts}; without the mode machine and NodeStatus "
          f"{w['without_mode_machine_and_node_status_insn']})")
    verdict = "within" if section["budget_met_without_command"] else "EXCEEDS"
    print(f"BUDGET {label}: worst 1 ms judging no command (loops + reference + CAN work, the mode machine's per-tick "
          f"logic in) {section['worst_1ms_without_command_insn']} instructions {verdict} the budget of "
          f"{section['budget_insn']}; loops + reference + CAN work at least "
          f"{section['loops_reference_can_insn']['at_least']} (less the whole mode machine)")
    l = section["loops_reference_can_insn"]
    print(f"BUDGET {label}: loops + reference + CAN work as the timing image runs them (every tick, less NodeStatus "
          f"and the mode machine's decision) at most {l['measured_max']} instructions (tick {l['at_tick']}, max "
          f"observed); not the verdict: the board runs more, next line")
    u = section["loops_reference_can_with_uncounted_insn"]
    verdict = "within" if section["budget_met_loops_reference_can"] else "EXCEEDS"
    print(f"BUDGET {label}: the same with the receive interrupt, the mailbox writes and the clock reads the timing "
          f"image stands in for (counted in the flight image's disassembly) {u['at_most']} instructions {verdict} "
          f"the budget of {section['budget_insn']}; exception entry and exit at most "
          f"{section['exception_entry_exit_cycles_bound']['cycles']} cycles on top")


def flight_timing_only(args):
    section, checks = flight_timing_section(args.flight_timing_log, args.flight_timing_elf, args.flight_elf,
                                            args.flight_timing_lemniscate_s,
                                            same_code=not args.flight_timing_other_code)
    with open(args.out, "w") as f:
        json.dump({"flight_application_timing": section}, f, indent=1)
    failed = 0
    for name, ok in checks:
        print(("PASS " if ok else "FAIL ") + name)
        failed += 0 if ok else 1
    report_budget(section, f"flight application ({section['simulated_s']:.0f} s simulated, "
                           f"{args.flight_timing_lemniscate_s} s of lemniscate)")
    print(f"wrote {args.out}: {len(checks) - failed} passed, {failed} failed")
    return 0 if failed == 0 else 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--log")
    ap.add_argument("--host-csv")
    ap.add_argument("--flight-elf", required=True)
    ap.add_argument("--emulated-elf")
    ap.add_argument("--flight-stack-json")
    ap.add_argument("--emulated-stack-json")
    ap.add_argument("--m3-dir", help="the FPU-less Cortex-M3 outputs of tools/target (fixed_point section)")
    ap.add_argument("--m3-fixed-elf")
    ap.add_argument("--m3-softfloat-elf")
    ap.add_argument("--estimator-dir", help="the estimator replay's outputs of tools/target (estimator section)")
    ap.add_argument("--estimator-elf")
    ap.add_argument("--profiles-log", help="emulated_profiles_flight's log (flight_configuration section)")
    ap.add_argument("--profiles-stack-json")
    ap.add_argument("--flight-timing-log", help="emulated_flight_timing's log (flight_application_timing section)")
    ap.add_argument("--flight-timing-elf")
    ap.add_argument("--flight-timing-lemniscate-s", type=int, default=10)
    ap.add_argument("--flight-timing-other-code", action="store_true",
                    help="the timing log is of a comparison build, not of the flight image's code (no identity check)")
    ap.add_argument("--flight-timing-only", action="store_true",
                    help="only the flight_application_timing section (tools/target --long), written to --out")
    ap.add_argument("--out", default="out/target/report.json")
    args = ap.parse_args()
    if args.flight_timing_only:
        return flight_timing_only(args)
    missing = [a for a in ("log", "host_csv", "flight_elf", "emulated_elf", "flight_stack_json", "emulated_stack_json")
               if getattr(args, a) is None]
    if missing:
        ap.error("required: " + ", ".join("--" + a.replace("_", "-") for a in missing))

    log = parse_log(args.log)
    sizes = section_sizes(args.flight_elf)
    flash = sum(sizes.get(s, 0) for s in FLASH_SECTIONS)
    ram = sum(sizes.get(s, 0) for s in RAM_SECTIONS)
    flight_stack = json.load(open(args.flight_stack_json))
    emulated_stack = json.load(open(args.emulated_stack_json))
    stack_worst = flight_stack["total_with_nesting_bytes"]
    emulated_static = emulated_stack["total_with_nesting_bytes"]

    flight, sweep = log["insn_flight"], log["insn_sweep"]
    attitude_max = max(flight["attitude"], sweep["attitude"])
    position_max = max(flight["position"], sweep["position"])
    tick_max = max(flight["both"], sweep["both"])
    protocol = log["insn_protocol"]
    protocol_max = protocol["receive_state_transfer"] + protocol["encode_raw_command"]
    cpu_pct_1cpi = 100.0 * (tick_max + protocol_max) / (CPU_HZ * TICK_PERIOD_S)
    # CPU load of the worst 1 ms: both loops plus the interrupt's CAN work.
    difference_m, compared = trajectory_difference_m(log["traj"], args.host_csv)
    helpers = double_precision_calls(args.flight_elf) + double_precision_calls(args.emulated_elf, True)

    emulated_flight = {
        "controller": "ppc-ndic-hdo", "precision": "float", "envelope": "feasible",
        "envelope_h": log["envelope_h"], "tilt_limit_deg": 45.0,
        "max_abs_err_window_m": log["max_abs_err_window_m"], "rms_err_m": log["rms_err_m"],
        "envelope_violations": log["envelope_violations"], "first_violation_s": log["first_violation_s"],
        "max_err_over_rho": log["max_err_over_rho"], "finite": bool(log["finite"]),
        "max_tilt_deg": log["max_tilt_deg"], "rotor_speed_min_rad_s": log["rotor_speed_min_rad_s"],
        "rotor_speed_max_rad_s": log["rotor_speed_max_rad_s"],
        "max_position_difference_to_host_float_m": difference_m, "samples_compared": compared,
    }
    report = {
        "flash_bytes": flash,
        "ram_static_bytes": ram,
        "sections_bytes": sizes,
        "stack_worst_bytes": stack_worst,
        "stack_analysis": flight_stack,
        "stack_emulated_static_bytes": emulated_static,
        "stack_emulated_high_water_bytes": log["stack_high_water_bytes"],
        "attitude_tick_insn_max": attitude_max,
        "position_tick_insn_max": position_max,
        "tick_insn_max": tick_max,
        "insn_flight": flight,
        "insn_sweep": sweep,
        "insn_protocol": protocol,
        "isr_tick_insn_max": tick_max + protocol_max,
        "sweep_branches": log.get("sweep_branches", {}),
        "cpu_pct_at_168mhz": cpu_pct_1cpi,
        "cpi_assumed": CPI_ASSUMED,
        "cpu_pct_at_168mhz_with_cpi_assumed": cpu_pct_1cpi * CPI_ASSUMED,
        "double_precision_calls_from_float_core": helpers,
        "emulated_flight": emulated_flight,
    }
    fixed_checks = []
    if args.m3_dir:
        report["fixed_point"], fixed_checks = fixed_point_section(args.m3_dir, args.m3_fixed_elf, args.m3_softfloat_elf)
    estimator_checks = []
    if args.estimator_dir:
        report["estimator"], estimator_checks = estimator_section(args.estimator_dir, args.estimator_elf, flash, ram,
                                                                  stack_worst)
    profile_checks = []
    if args.profiles_log:
        report["flight_configuration"], profile_checks = flight_configuration_section(
            args.profiles_log, args.profiles_stack_json, protocol_max)
    timing_checks = []
    if args.flight_timing_log:
        report["flight_application_timing"], timing_checks = flight_timing_section(
            args.flight_timing_log, args.flight_timing_elf, args.flight_elf, args.flight_timing_lemniscate_s)
    with open(args.out, "w") as f:
        json.dump(report, f, indent=1)

    checks = [
        (f"flash {flash} B <= {FLASH_LIMIT_BYTES}", flash <= FLASH_LIMIT_BYTES),
        (f"static RAM {ram} B <= {RAM_LIMIT_BYTES}", ram <= RAM_LIMIT_BYTES),
        (f"worst-case stack {stack_worst} B (nested interrupts) <= {STACK_LIMIT_BYTES}", stack_worst <= STACK_LIMIT_BYTES),
        (f"tick_insn_max {tick_max} <= {TICK_INSN_LIMIT}", tick_max <= TICK_INSN_LIMIT),
        (f"with the interrupt's CAN work ({protocol_max} instructions for 3 frames in, 1 out): "
         f"{tick_max + protocol_max} <= {TICK_INSN_LIMIT}", tick_max + protocol_max <= TICK_INSN_LIMIT),
        (f"protocol measured on {protocol['transfers_accepted']} accepted state transfers",
         protocol["transfers_accepted"] == 2000),
        ("emulated flight ran to the end", log.get("done") == 1 and abs(log["final_time_s"] - 30.0) < 1e-9),
        ("emulated flight finite", bool(log["finite"])),
        ("emulated flight: no envelope violation", log["envelope_violations"] == 0),
        ("emulated flight: every axis < 0.01 m in 18-22 s", all(e < 0.01 for e in log["max_abs_err_window_m"])),
        (f"emulated vs host float: {difference_m:.3g} m < {TRAJECTORY_MATCH_M} m over {compared} samples",
         compared >= 3000 and difference_m < TRAJECTORY_MATCH_M),
        (f"static stack bound {emulated_static} B >= measured high-water {log['stack_high_water_bytes']} B "
         "(emulated image)", emulated_static >= log["stack_high_water_bytes"]),
        ("no double-precision call from the float core (whole flight image; float instantiations of the emulated image)" + (f": {helpers}" if helpers else ""), not helpers),
    ] + profile_checks + fixed_checks + estimator_checks + timing_checks
    failed = 0
    for name, ok in checks:
        print(("PASS " if ok else "FAIL ") + name)
        failed += 0 if ok else 1
    print(f"wrote {args.out}: tick_insn_max {tick_max}, with CAN work {tick_max + protocol_max} "
          f"({cpu_pct_1cpi:.2f} % of 1 ms at 168 MHz, 1 CPI; "
          f"{cpu_pct_1cpi * CPI_ASSUMED:.2f} % at CPI {CPI_ASSUMED})")
    if "flight_configuration" in report:
        fc_prof = report["flight_configuration"]["profiles"].get("flight")
        if fc_prof:
            print(f"flight configuration on the M4F: worst tick {fc_prof['insn_tick']['both_max']}, with CAN work "
                  f"{fc_prof['with_can_work_insn']}; window error "
                  + " / ".join(f"{e * 1e3:.2f}" for e in fc_prof["max_abs_err_window_m"]) + " mm")
    if "fixed_point" in report:
        fp = report["fixed_point"]
        print(f"fixed point on the FPU-less M3: worst tick {fp['worst_tick_insn_fixed']} instructions, soft float "
              f"{fp['worst_tick_insn_float_soft']} (ratio {fp['fixed_over_float_soft']:.2f}; goal <= "
              f"{FIXED_SPEED_GOAL_RATIO:.2f}: {'met' if fp['speed_goal_met'] else 'NOT MET'})")
    if "estimator" in report:
        e = report["estimator"]
        print(f"estimator on the M4F: worst 1 ms {e['worst_1ms_insn']} instructions with both loops and the CAN work "
              f"({e['cpu_pct_at_168mhz']:.2f} % of 1 ms at 168 MHz, 1 CPI); budget {e['budget_insn']}")
    if "flight_application_timing" in report:
        report_budget(report["flight_application_timing"], "flight application (tools/target's mission)")
    print(f"{len(checks) - failed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
