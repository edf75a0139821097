"""What the checkers of the scripted vcan tests (check_flight_modes.py, check_parameters.py and
the checkers inside test_sil.sh, test_fault_bridge.sh, test_node_restart.sh) start and end
with: the arguments OUT BOOT_RC WALL_S, the PASS / FAIL lines and their count, the files the
processes wrote below OUT (JSON, CSV), the guest script's exit codes (OUT/guest_status,
"name value..." a line: one value is kept as it is, several as a list; integers as int) and the
summary line with the exit status."""
import csv, json, os, sys

out = None
status = {}  # guest_status: each process's exit code by name
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    passed += bool(ok); failed += not ok
    print(("PASS " if ok else "FAIL ") + name + (": " + detail if detail else ""))
def info(text): print("info: " + text)
def load(*p):
    try:
        with open(os.path.join(out, *p)) as f: return json.load(f)
    except (OSError, ValueError): return {}
def rows(*p):
    try:
        with open(os.path.join(out, *p)) as f: return list(csv.DictReader(f))
    except OSError: return []


def begin(argv):
    """Reads OUT BOOT_RC WALL_S from argv[1:4] and OUT/guest_status, checks the boot; returns the
    arguments after WALL_S."""
    global out
    out, boot_rc, wall = argv[1], int(argv[2]), float(argv[3])
    try:
        for line in open(os.path.join(out, "guest_status")):
            k, *v = line.split()
            v = [int(x) if x.lstrip("-").isdigit() else x for x in v]
            status[k] = v[0] if len(v) == 1 else v
    except OSError: pass
    check("boot: with_vcan ran the guest script", boot_rc == 0, "exit %d, whole test %.1f s wall" % (boot_rc, wall))
    return argv[4:]


def finish():
    """The last line, "N passed, M failed", and the exit status: non-zero on a failure."""
    print("%d passed, %d failed" % (passed, failed))
    sys.exit(1 if failed else 0)
