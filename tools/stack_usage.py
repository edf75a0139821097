#!/usr/bin/python3
"""Worst-case stack usage of a Cortex-M4F firmware image.

Reads the `.ci` (-fcallgraph-info=su) and `.su` (-fstack-usage) files under BUILD_DIR and
the linked ELF. A function's own frame comes from GCC where GCC compiled it; newlib,
libgcc and assembly are bounded from the ELF's disassembly. Calls are the union of GCC's
call graph and the `bl`/`b` targets in the disassembly. Exit 1 on recursion, indirect
calls, dynamic frames or anything else it cannot bound; exit 3 if --limit is exceeded.

  tools/stack_usage.py BUILD_DIR FIRMWARE.elf [--isr NAME=PRIO]... [--root NAME]...
      [--bound NAME=BYTES]... [--indirect CALLER=T1,T2]... [--limit BYTES] [--json OUT]
"""
import argparse, bisect, json, os, re, subprocess, sys

# ---- Assumptions: each is a named constant with its reason; all go to the JSON ----
# Exception entry with the FPU context active (CONTROL.FPCA=1): 8 basic words (r0-r3, r12,
# lr, pc, xPSR) + 18 FP words (s0-s15, FPSCR, reserved). Lazy stacking still reserves the
# FP space, so every nesting level pays it whether or not that ISR uses the FPU.
EXC_FRAME_WORDS = 8 + 18
# CCR.STKALIGN=1 (reset default): the core aligns SP to 8 bytes on entry and may insert a
# padding word; SP can be 4 mod 8 at any instruction (mid-prologue, assembly): charge it.
EXC_ALIGN_PAD_BYTES = 4
EXCEPTION_FRAME_BYTES = 4 * EXC_FRAME_WORDS + EXC_ALIGN_PAD_BYTES  # 108
# Thread-mode entry points; the base of the nesting total is the worst of them.
THREAD_ROOTS = ("main", "Reset_Handler")
# System handlers that are roots by default (with every *_IRQHandler) when in the ELF.
SYSTEM_HANDLERS = ("NMI_Handler", "HardFault_Handler", "MemManage_Handler", "BusFault_Handler",
                   "UsageFault_Handler", "SVC_Handler", "DebugMon_Handler", "PendSV_Handler",
                   "SysTick_Handler")
# Architecturally fixed priorities, used unless --isr says otherwise.
FIXED_PRIORITY = {"NMI_Handler": -2, "HardFault_Handler": -1}
# A handler without a priority may preempt anything. Weak aliases of one address (the
# startup file's Default_Handler) are one piece of code and share one level.
UNPRIORITISED = "a handler without --isr priority is its own nesting level (aliases of one address share it)"
# Only handlers of different priorities preempt each other (priority grouping: give the
# preemption priority).
SAME_PRIORITY = "handlers at the same --isr priority never nest: one level per priority"
# No GCC data: the frame is the SUM of every SP decrement in the function (push, vpush,
# stmdb/vstmdb sp!, sub sp #N, str/strd [sp, #-N]!), a bound for every path whatever the
# prologue shape or shrink-wrapping. Any other write to SP fails the analysis.
DISASM_FRAME = "a function without .su/.ci data has the sum of all SP decrements in its disassembly as frame"
# Tail calls (b/b.w to another function), jumps into another function and fall-through
# into the next symbol are calls on top of the caller's whole frame (conservative: real
# code pops its frame before a tail call).
TAIL_CALLS = "tail calls, jumps into other functions and fall-through count as calls on top of the full frame"
# A `bl` that ends a function is a noreturn call. GCC code never falls through, so only
# functions without .ci data get fall-through edges.
NORETURN_BL = "a `bl` ending a function is a noreturn call; only non-GCC code falls through"
# `ldr sp, [pc, #N]` (SP from a literal: startup code) resets the stack and adds nothing.
STACK_RESET = ("`ldr sp, [pc, #N]` (startup stack reset) and `movw rN; movt rN; mov sp, rN` (a switch to a "
               "stack at a link-time address: the fault handlers' own stack) add nothing")
# `ldr pc, [rT, rI, lsl #2]` after `cmp rI, #N` whose N+1 inline table words all point into
# the function is a switch; any other computed write to PC is an indirect call.
JUMP_TABLES = "`ldr pc, [rT, rI, lsl #2]` switch tables whose targets are all in the function are not calls"
# One symbol in several objects (COMDAT, same-named statics) takes the largest frame and
# all their calls; `foo.cold` runs in foo's frame and is part of foo. A GCC edge to a
# symbol the ELF lacks comes from another copy of the caller: the linked one cannot call it.
DUPLICATES = ("a symbol in several objects takes the largest frame and all their calls; "
              "foo.cold is part of foo")
ASSUMPTIONS = [UNPRIORITISED, SAME_PRIORITY, DISASM_FRAME, TAIL_CALLS, NORETURN_BL, STACK_RESET,
               JUMP_TABLES, DUPLICATES, f"fixed priorities unless --isr says otherwise: {FIXED_PRIORITY}"]

COND = r"(?:eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?"
BRANCH = re.compile(r"(b|bl|bx|blx|cbz|cbnz)(" + COND + r")(?:\.[nw])?")
DATA_OR_PAD = (".word", ".short", ".byte", ".hword", "nop", "nop.w")
COLD = re.compile(r"(.*)\.cold(\.\d+)?")


class Unbounded(Exception):
    """No sound bound exists or can be derived; the message names the function."""


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"stack_usage: cannot run {' '.join(cmd)}: {e}")


def worse_qual(a, b):
    order = ["static", "dynamic,bounded", "dynamic"]
    return max(a, b, key=lambda q: order.index(q) if q in order else len(order))


# ---------------- GCC data ----------------
def load_gcc(build_dir):
    """symbol -> {"frame", "qual", "where", "edges": [(target, source location)]}."""
    su, cis = {}, []  # su: "file:line:col:pretty name" -> (bytes, qualifier), None if ambiguous
    for dirpath, _, files in os.walk(build_dir):
        for f in files:
            p = os.path.join(dirpath, f)
            if f.endswith(".su"):
                for parts in (line.rstrip("\n").split("\t") for line in open(p, errors="replace")):
                    if len(parts) == 3 and parts[1].isdigit():  # clones (.part.0) share keys
                        su[parts[0]] = None if parts[0] in su else (int(parts[1]), parts[2])
            elif f.endswith(".ci"):
                cis.append(p)
    # GCC titles weak/COMDAT/static functions "source.cpp:symbol"; symbols have no ':'.
    strip_tu = lambda title: title.rsplit(":", 1)[-1]
    funcs = {}
    for p in cis:
        text = open(p, errors="replace").read()
        for title, label in re.findall(r'node: \{ title: "([^"]*)" label: "([^"]*)"', text):
            fields = label.split("\\n")  # name, file:line:col, "N bytes (qualifier)"
            m = next(filter(None, (re.fullmatch(r"(\d+) bytes \(([a-z,]+)\)", x) for x in fields)), None)
            if not m:
                continue  # declaration only (ellipse node) or the indirect-call placeholder
            frame, qual, where = int(m.group(1)), m.group(2), fields[1]
            frame2, qual2 = su.get(f"{where}:{fields[0]}") or (0, "static")  # same function's .su
            f = funcs.setdefault(strip_tu(title), {"frame": 0, "qual": "static", "where": where, "edges": []})
            f["frame"] = max(f["frame"], frame, frame2)
            f["qual"] = worse_qual(worse_qual(f["qual"], qual), qual2)
        for src, dst, loc in re.findall(
                r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"(?: label: "([^"]*)")?', text):
            if strip_tu(src) in funcs:
                funcs[strip_tu(src)]["edges"].append((strip_tu(dst), loc or "?"))
    return funcs


# ---------------- ELF / disassembly ----------------
def load_elf(elf, prefix):
    """(sorted function starts, addr -> [names], addr -> [(addr, mnemonic, operands)])."""
    syms = {}
    for c in (line.split() for line in run([prefix + "readelf", "-sW", elf]).splitlines()):
        if len(c) >= 8 and c[3] == "FUNC" and c[6] != "UND":
            names = syms.setdefault(int(c[1], 16) & ~1, [])
            names += [c[7]] if c[7] not in names else []
    starts = sorted(syms)
    insns = {a: [] for a in starts}
    for line in run([prefix + "objdump", "-d", "--no-show-raw-insn", elf]).splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        i = bisect.bisect_right(starts, int(m.group(1), 16)) - 1 if m else -1
        if i >= 0:  # a function runs up to the next one; "@ ..." is objdump's comment
            ops = re.sub(r"\s*@.*$", "", m.group(3)).strip()
            insns[starts[i]].append((int(m.group(1), 16), m.group(2), ops))
    return starts, syms, insns


def reglist_bytes(ops):
    total = 0
    for item in (x.strip() for x in re.search(r"\{([^}]*)\}", ops).group(1).split(",")):
        r = re.fullmatch(r"([sd])(\d+)(?:-[sd](\d+))?", item)
        if r:
            total += (int(r.group(3) or r.group(2)) - int(r.group(2)) + 1) * (8 if r.group(1) == "d" else 4)
        else:
            r = re.fullmatch(r"r(\d+)-r(\d+)", item)
            total += 4 * (int(r.group(2)) - int(r.group(1)) + 1 if r else 1)
    return total


def sp_decrement(mn, ops):
    """Bytes this instruction lowers SP by (0 if it does not); ValueError if it is unknown."""
    base = re.sub(r"\.[nw]$", "", mn)
    if re.fullmatch(r"v?push" + COND, base):
        return reglist_bytes(ops)
    if re.fullmatch(r"v?pop" + COND, base):
        return 0
    if base.startswith("msr") and re.match(r"(?i)[mp]sp", ops):
        raise ValueError(f"{mn} {ops}")
    if ops.startswith("sp!"):
        if re.fullmatch(r"v?stm(db|fd)" + COND, base):
            return reglist_bytes(ops)
        if re.fullmatch(r"v?ldm(ia|fd)?" + COND, base):
            return 0
        raise ValueError(f"{mn} {ops}")
    m = re.search(r"\[sp, #(-?\d+)\]!|\[sp\], #(-?\d+)", ops)  # pre/post-indexed writeback
    if m:
        return max(-int(m.group(1) or m.group(2)), 0)
    if ops.split(",")[0].strip() != "sp" or re.match(r"(cmp|cmn|tst|teq|st|vst|v?ldm)", base):
        return 0
    m = re.fullmatch(r"sp, (?:sp, )?#(-?\d+)", ops)
    if m and re.fullmatch(r"(add|sub)w?s?" + COND, base):
        return max(int(m.group(1)) * (1 if base.startswith("sub") else -1), 0)
    if base.startswith("ldr") and re.fullmatch(r"sp, \[pc, #\d+\]", ops):
        return 0  # STACK_RESET
    raise ValueError(f"{mn} {ops}")


def jump_table_ok(insns, i, start, end):
    """JUMP_TABLES: `cmp rI, #N; adr rT, table; ldr pc, [rT, rI, lsl #2]`, N+1 inline words."""
    m = re.fullmatch(r"pc, \[(\w+), (\w+), lsl #2\]", insns[i][2])
    before = insns[max(i - 4, 0):i]
    cmps = [re.fullmatch(rf"{m.group(2)}, #(\d+)", ops) for _, mn, ops in before
            if mn.startswith("cmp")] if m else []
    if not cmps or not cmps[-1] or not any(
            re.fullmatch(rf"{m.group(1)}, pc, #\d+", ops) for _, mn, ops in before if mn.startswith("add")):
        return False
    count = int(cmps[-1].group(1)) + 1
    words = [int(ops, 16) & ~1 for _, mn, ops in insns[i + 1:] if mn == ".word"][:count]
    return len(words) == count and all(start <= w and (end is None or w < end) for w in words)


def switches_to_fixed_stack(insns, i):
    """STACK_RESET: `mov sp, rN` right after `movw rN, #..; movt rN, #..` (a link-time address)."""
    m = re.fullmatch(r"sp, (r\d+)", insns[i][2])
    if not m or not re.fullmatch(r"mov(\.w)?", insns[i][1]) or i < 2:
        return False
    reg = m.group(1) + ","
    return (re.sub(r"\.[nw]$", "", insns[i - 2][1]) == "movw" and insns[i - 2][2].startswith(reg)
            and re.sub(r"\.[nw]$", "", insns[i - 1][1]) == "movt" and insns[i - 1][2].startswith(reg))


def analyse_disasm(start, end, insns, fid):
    """{"frame", "sp_error", "calls": set of node ids, "indirect": [text], "falls"}."""
    out = {"frame": 0, "sp_error": None, "calls": set(), "indirect": [], "falls": False}
    for i, (addr, mn, ops) in enumerate(insns):
        try:
            out["frame"] += 0 if switches_to_fixed_stack(insns, i) else sp_decrement(mn, ops)
        except ValueError as e:
            out["sp_error"] = out["sp_error"] or f"unparsable stack adjustment at {addr:#x}: {e}"
        b, target = BRANCH.fullmatch(mn), re.search(r"([0-9a-f]+) <", ops)
        if b and b.group(1) not in ("bx", "blx") and target:
            t = int(target.group(1), 16)
            inside = start <= t and (end is None or t < end)
            if (b.group(1) == "bl" and (t == start or not inside)) or (not inside and fid(t) != fid(start)):
                out["calls"].add(fid(t))  # call, self-recursion, TAIL_CALLS
        elif b and not (b.group(1) == "bx" and ops == "lr") or re.match(r"pc\b", ops) and not (
                re.match(r"(cmp|cmn|tst|teq|str)", mn) or ops == "pc, lr"
                or mn.startswith("ldr") and ops.startswith("pc, [sp]")
                or jump_table_ok(insns, i, start, end)):
            out["indirect"].append(f"{mn} {ops} at {addr:#x}")
    real = [(mn, ops) for _, mn, ops in insns if mn not in DATA_OR_PAD]
    if real and end is not None:
        mn, ops = real[-1]
        b = BRANCH.fullmatch(mn)
        out["falls"] = not ((b and b.group(1) in ("b", "bx", "bl") and not b.group(2))  # NORETURN_BL
                            or re.fullmatch(r"(pop|ldm|ldmia)(\.w)?", mn) and "pc" in ops
                            or re.match(r"pc\b", ops) or mn.startswith("udf"))
    return out


# ---------------- Call graph ----------------
class Analysis:
    def __init__(self, gcc, starts, names_at, insns, dm):
        self.gcc, self.dm, self.starts, self.bounds, self.indirect_ok, self.memo = gcc, dm, starts, {}, {}, {}
        self.addr_of = {}
        for a in starts:
            for n in names_at[a]:
                self.addr_of.setdefault(n, a)
        self.id_at = {}  # one node per address, named after its GCC-known or handler alias
        for a in starts:
            names = names_at[a]
            self.id_at[a] = next((n for n in names if n in gcc), None) or next(
                (n for n in names if n in THREAD_ROOTS or n.endswith("_Handler")), names[0])
        for a in starts:  # DUPLICATES: foo.cold is part of foo
            cold = COLD.fullmatch(self.id_at[a])
            if cold and cold.group(1) in self.addr_of:
                self.id_at[a] = self.id_at[self.addr_of[cold.group(1)]]
        self.node_addrs = {}
        for a in starts:
            self.node_addrs.setdefault(self.id_at[a], []).append(a)
        self.dis = {a: analyse_disasm(a, starts[i + 1] if i + 1 < len(starts) else None, insns[a], self.fid)
                    for i, a in enumerate(starts)}

    def fid(self, addr):
        i = bisect.bisect_right(self.starts, addr) - 1
        return self.id_at[self.starts[i]] if i >= 0 else f"<{addr:#x}>"

    def resolve(self, name):
        return self.id_at[self.addr_of[name]] if name in self.addr_of else name

    def node(self, n):
        """(own frame, origin, callees) of node n; raises Unbounded."""
        g, addrs, p = self.gcc.get(n), self.node_addrs.get(n, []), self.dm.get(n, n)
        callees, indirect = set(), []
        for target, loc in g["edges"] if g else ():
            if target.startswith("__indirect_call"):
                indirect.append(f"call through a pointer at {loc}")
            elif target in self.addr_of or not addrs:  # DUPLICATES: else another copy's call
                callees.add(self.resolve(target))
        for a in addrs:
            callees |= self.dis[a]["calls"]
            indirect += self.dis[a]["indirect"]
            if self.dis[a]["falls"] and not g:  # TAIL_CALLS: fall-through into the next symbol
                callees.add(self.fid(self.starts[bisect.bisect_right(self.starts, a)]))
        if indirect:
            if n not in self.indirect_ok:
                raise Unbounded(f"cannot bound indirect call in {p}: {indirect[0]} "
                                f"(name its targets with --indirect {n}=T1,T2)")
            callees |= {self.resolve(t) for t in self.indirect_ok[n]}
        if n in self.bounds:
            return self.bounds[n], "--bound", callees
        if g:
            if g["qual"] != "static":
                raise Unbounded(f"cannot bound {p}: stack usage is '{g['qual']}' ({g['where']}); "
                                f"give --bound {n}=BYTES")
            return g["frame"], ".su", callees
        if not addrs:
            raise Unbounded(f"cannot bound {p}: no stack information (.su/.ci) and not in the ELF")
        errors = [self.dis[a]["sp_error"] for a in addrs if self.dis[a]["sp_error"]]
        if errors:
            raise Unbounded(f"cannot bound {p}: {errors[0]}; give --bound {n}=BYTES")
        return sum(self.dis[a]["frame"] for a in addrs), "disasm", callees

    def worst(self, n, stack=()):
        """(bytes, path) of the deepest call chain from n; path = [(name, frame, origin)]."""
        if n in stack:
            cycle = [self.dm.get(c, c) for c in stack[stack.index(n):] + (n,)]
            raise Unbounded(f"recursion: {cycle[0]} is recursive ({' -> '.join(cycle)})")
        if isinstance(self.memo.get(n), Unbounded):
            raise self.memo[n]
        if n in self.memo:
            return self.memo[n]
        try:
            try:
                frame, origin, callees = self.node(n)
            except Unbounded as e:
                via = " -> ".join(self.dm.get(c, c) for c in stack + (n,))
                raise Unbounded(f"{e}; reached via {via}") from None
            best, best_path = 0, []
            for c in sorted(callees):
                b, path = self.worst(c, stack + (n,))
                if b > best or not best_path:
                    best, best_path = b, path
            self.memo[n] = (frame + best, [(n, frame, origin)] + best_path)
        except Unbounded as e:
            self.memo[n] = e
            raise
        return self.memo[n]


def demangle(names, prefix):
    try:
        out = subprocess.run([prefix + "c++filt"], input="\n".join(names), capture_output=True,
                             text=True, check=True).stdout.splitlines()
        return dict(zip(names, out)) if len(out) == len(names) else {}
    except (OSError, subprocess.CalledProcessError):
        return {}


def key_value(conv):
    def parse(text):
        name, sep, value = text.partition("=")
        if not sep or not name:
            raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
        return name, conv(value)
    return parse


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build_dir", help="searched recursively for .ci and .su files")
    ap.add_argument("elf", help="the linked firmware ELF")
    ap.add_argument("--root", action="append", default=[], help="entry point (default: main, "
                    "Reset_Handler, *_IRQHandler and the Cortex-M system handlers in the ELF)")
    ap.add_argument("--isr", action="append", default=[], type=key_value(int), metavar="NAME=PRIO",
                    help="preemption priority of a handler (lower = more urgent); makes it a root")
    ap.add_argument("--bound", action="append", default=[], type=key_value(int),
                    metavar="NAME=BYTES", help="trusted own-frame size for a function")
    ap.add_argument("--indirect", action="append", default=[], metavar="CALLER=T1,T2",
                    type=key_value(lambda v: [t for t in v.split(",") if t]),
                    help="the only targets of CALLER's indirect calls (may be empty)")
    ap.add_argument("--limit", type=int, help="fail (exit 3) if the total exceeds BYTES")
    ap.add_argument("--json", help="write the result as JSON to this file")
    ap.add_argument("--exception-frame-bytes", type=int, default=EXCEPTION_FRAME_BYTES)
    ap.add_argument("--toolchain-prefix", default="arm-none-eabi-")
    a = ap.parse_args()

    gcc = load_gcc(a.build_dir)
    if not gcc:
        sys.exit(f"stack_usage: no .ci call-graph data under {a.build_dir} "
                 "(compile with -fstack-usage -fcallgraph-info=su)")
    starts, names_at, insns = load_elf(a.elf, a.toolchain_prefix)
    dm = demangle(sorted({n for ns in names_at.values() for n in ns} | set(gcc)), a.toolchain_prefix)
    an = Analysis(gcc, starts, names_at, insns, dm)
    an.bounds = {an.resolve(n): b for n, b in a.bound}
    an.indirect_ok = {an.resolve(n): t for n, t in a.indirect}
    prio = dict(FIXED_PRIORITY, **dict(a.isr))

    def is_isr(r):
        return r in prio or r.endswith(("_Handler", "_IRQHandler")) and r not in THREAD_ROOTS
    roots = a.root or [n for n in an.addr_of if n in THREAD_ROOTS or n in SYSTEM_HANDLERS
                       or n.endswith("_IRQHandler")]
    roots = sorted(set(roots) | {n for n, _ in a.isr}, key=lambda r: (
        is_isr(r), prio.get(r, 1 << 30), THREAD_ROOTS.index(r) if r in THREAD_ROOTS else 9, r))
    results, errors = {}, {}  # errors: message -> roots that hit it
    for r in roots:
        try:
            if r not in an.addr_of and r not in gcc:
                raise Unbounded(f"root {r} not found in {a.elf}")
            results[r] = an.worst(an.resolve(r))
        except Unbounded as e:
            errors.setdefault(str(e), []).append(r)
    for e, rs in errors.items():
        print(f"stack_usage: FAIL ({', '.join(rs)}): {e}", file=sys.stderr)
    if errors:
        sys.exit(1)

    exc = a.exception_frame_bytes
    assumptions = [f"exception frame per nesting level = {exc} bytes" + (
        f" ({EXC_FRAME_WORDS} words: 8 basic + 18 FP, FPU context active, lazy-stacking space reserved,"
        f" + {EXC_ALIGN_PAD_BYTES} bytes of 8-byte alignment padding)" if exc == EXCEPTION_FRAME_BYTES
        else " (--exception-frame-bytes)"), "thread-mode base = the worst of the roots that are not "
        "handlers (main, Reset_Handler, --root without --isr)"] + ASSUMPTIONS
    thread = [r for r in results if not is_isr(r)]
    levels = {}  # priority -> (bytes, root)
    for r in (r for r in results if is_isr(r)):
        if r not in prio:
            assumptions.append(f"{r}: no --isr priority given: {UNPRIORITISED}")
        key = prio.get(r, f"unprioritised:{an.resolve(r)}")
        if key not in levels or results[r][0] > levels[key][0]:
            levels[key] = (results[r][0], r)
    levels = sorted(levels.items(), key=lambda kv: (isinstance(kv[0], str), kv[0]))
    base = max((results[r][0] for r in thread), default=0)
    total = base + sum(b + exc for _, (b, _) in levels)

    for r, (b, path) in results.items():
        print(f"{r}: {b} bytes" + (f" (priority {prio[r]})" if r in prio else ""))
        for depth, (n, frame, origin) in enumerate(path):
            print(f"  {'  ' * min(depth, 20)}{dm.get(n, n)}  {frame} B [{origin}]")
    print(f"\nthread mode: {base} bytes (worst of {', '.join(thread) or 'none'})")
    for key, (b, r) in levels:
        print(f"level {key}: {r} {b} + {exc} exception frame = {b + exc} bytes")
    print(f"total with nesting: {total} bytes ({len(levels)} levels x {exc} B exception frame)")
    if a.json:
        frames = lambda p: [{"name": n, "demangled": dm.get(n, n), "bytes": f, "from": o} for n, f, o in p]
        out = {"roots": {r: {"bytes": b, "path": [n for n, _, _ in p], "frames": frames(p),
                             "priority": prio.get(r), "mode": "isr" if is_isr(r) else "thread"}
                         for r, (b, p) in results.items()},
               "thread_mode_bytes": base,
               "levels": [{"priority": k, "root": r, "bytes": b} for k, (b, r) in levels],
               "functions": {n: {"demangled": dm.get(n, n), "frame_bytes": v[1][0][1],
                                 "worst_bytes": v[0], "from": v[1][0][2]}
                             for n, v in sorted(an.memo.items()) if isinstance(v, tuple)},
               "total_with_nesting_bytes": total, "exception_frame_bytes": exc,
               "assumptions": assumptions}
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)
    if a.limit is not None and total > a.limit:
        print(f"stack_usage: FAIL: total {total} bytes exceeds --limit {a.limit}", file=sys.stderr)
        sys.exit(3)


if __name__ == "__main__":
    sys.setrecursionlimit(10000)
    main()
