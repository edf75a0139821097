#!/usr/bin/python3
"""Proves from a linked ARM image that no floating point is reachable from given entry
points: no FPU instruction and no call to a soft-float routine, in any function their
call graph reaches (docs/fixed-point.md, "On the Cortex-M3").

  tools/fpu_free_check.py ELF --root REGEX [--root REGEX]... [--json OUT]

The call graph is read from the image's disassembly (arm-none-eabi-objdump -d), as
tools/stack_usage.py reads it: every bl/b/b.w/cbz/cbnz to another function is an edge
(tail calls and jumps into other functions included). A computed branch (blx rN, bx rN
other than bx lr, a load or move into pc other than a pop) cannot be followed and fails
the check: nothing reachable may escape it. Roots are regular expressions matched
against demangled function names; each must match at least one function.

Forbidden in a reachable function:
  - an FPU instruction: any VFP/NEON mnemonic (v...), or a coprocessor access to p10/p11;
  - a call to a soft-float routine: the run-time ABI's __aeabi_f*/__aeabi_d* family
    (arithmetic, comparisons, conversions to and from integers and between the two), GCC's
    generic ones (__addsf3, __muldf3, __fixdfsi, __floatsisf, __extendsfdf2, ...), and the
    float/double libm (sin, sqrtf, ...).
Exit 0: clean; 1: a violation or an unfollowable branch (each printed with the call path
from its root); 2: usage error or a root that matches nothing.
"""
import argparse
import collections
import json
import re
import subprocess
import sys

SOFT_FLOAT = re.compile(
    r"^__aeabi_(?:c?d|c?f|cdr|cfr|u?[il]2[fd]|[fd]2)"  # RTABI float/double helpers
    r"|^__(?:[a-z]+)(?:sf|df|tf|xf)[0-9]?$"             # libgcc generic (__addsf3, __fixdfsi)
)
LIBM = {n + s for n in ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "cbrt", "exp", "log",
                        "log10", "pow", "floor", "ceil", "fabs", "fmod", "hypot", "fma", "round", "lround",
                        "llround", "trunc", "ldexp", "frexp", "modf", "sinh", "cosh", "tanh", "atanh", "expm1",
                        "log1p", "copysign", "nan", "scalbn")
        for s in ("", "f", "l")}
FPU_MNEMONIC = re.compile(r"^v[a-z]")
FPU_COPROCESSOR = re.compile(r"^(?:mcr|mrc|mcrr|mrrc|ldc|stc|cdp)2?l?\b.*\bp1[01]\b")
FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
DIRECT = re.compile(r"^(?:bl|blx|b|cbz|cbnz)(?:eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(?:\.[nw])?$")
TARGET = re.compile(r"<([^>+]+)(?:\+0x[0-9a-f]+)?>")
DATA = (".word", ".short", ".byte", ".hword")


def run(cmd, stdin=None):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True, input=stdin).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"fpu_free_check: cannot run {' '.join(cmd)}: {e}")


def read_functions(elf, prefix):
    """{mangled name: [(address, mnemonic, operands)]} from the disassembly."""
    text = run([prefix + "objdump", "-d", "--no-show-raw-insn", elf])
    functions, current = collections.OrderedDict(), None
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            current = m.group(2)
            functions.setdefault(current, [])
            continue
        m = INSN.match(line)
        if m and current is not None:
            functions[current].append((m.group(1), m.group(2), m.group(3)))
    return functions


def classify(name, insns):
    """(callees, fpu instructions, computed branches) of one function."""
    callees, fpu, computed = set(), [], []
    for addr, mnem, ops in insns:
        if mnem in DATA:
            continue
        full = f"{mnem} {ops}".strip()
        if FPU_MNEMONIC.match(mnem) or FPU_COPROCESSOR.match(full):
            fpu.append(f"{addr}: {full}")
            continue
        if DIRECT.match(mnem):
            t = TARGET.search(ops)
            if t and t.group(1) != name:
                callees.add(t.group(1))
            elif not t and mnem.startswith("blx"):
                computed.append(f"{addr}: {full}")
            continue
        if mnem.startswith("bx") and not ops.startswith("lr"):
            computed.append(f"{addr}: {full}")
        elif mnem.startswith("blx"):
            computed.append(f"{addr}: {full}")
        elif re.match(r"^(?:ldr|mov|add|sub)", mnem) and re.match(r"^pc\b", ops):
            computed.append(f"{addr}: {full}")
        elif mnem.startswith("ldm") and "pc" in ops and not ops.startswith("sp!"):
            computed.append(f"{addr}: {full}")
    return callees, fpu, computed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("elf")
    ap.add_argument("--root", action="append", required=True, help="regex on demangled function names")
    ap.add_argument("--json")
    ap.add_argument("--toolchain-prefix", default="arm-none-eabi-")
    a = ap.parse_args()

    functions = read_functions(a.elf, a.toolchain_prefix)
    names = list(functions)
    demangled = dict(zip(names, run([a.toolchain_prefix + "c++filt"], "\n".join(names) + "\n").splitlines()))
    graph = {n: classify(n, insns) for n, insns in functions.items()}

    roots = []
    for pattern in a.root:
        hits = [n for n in names if re.search(pattern, demangled[n])]
        if not hits:
            print(f"fpu_free_check: no function in {a.elf} matches --root {pattern!r}", file=sys.stderr)
            return 2
        roots += hits

    parent = {r: None for r in roots}
    queue = collections.deque(roots)
    while queue:
        n = queue.popleft()
        for c in sorted(graph.get(n, (set(), [], []))[0]):
            if c not in parent:
                parent[c] = n
                queue.append(c)

    def path(n):
        chain = []
        while n is not None:
            chain.append(demangled.get(n, n))
            n = parent[n]
        return list(reversed(chain))

    violations = []
    for n in parent:
        if n not in graph:
            violations.append({"kind": "unknown_function", "function": n, "path": path(n)})
            continue
        _, fpu, computed = graph[n]
        if SOFT_FLOAT.search(n) or n in LIBM:
            violations.append({"kind": "soft_float_routine", "function": n, "path": path(n)})
        for i in fpu:
            violations.append({"kind": "fpu_instruction", "function": demangled[n], "instruction": i, "path": path(n)})
        for i in computed:
            violations.append({"kind": "computed_branch", "function": demangled[n], "instruction": i, "path": path(n)})

    result = {"elf": a.elf, "roots": [demangled[r] for r in roots], "reachable_functions": len(parent),
              "reachable": sorted(demangled.get(n, n) for n in parent), "violations": violations, "clean": not violations}
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    for v in violations:
        what = v.get("instruction", "")
        print(f"VIOLATION {v['kind']}: {v['function']} {what}\n  via " + " -> ".join(v["path"]))
    print(f"fpu_free_check: {len(roots)} roots, {len(parent)} reachable functions, {len(violations)} violations")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
