#!/usr/bin/python3
"""gcov for gcovr 5.2 that keeps the "(throw)" tag on branches never executed.

Usage (what tools/coverage passes): gcovr --gcov-executable "tools/gcov_throw_tags.py" ...
It takes gcov's arguments, runs gcov as gcovr would, then corrects the .gcov text files.

Why: gcov 12's text output tags an exception edge "(throw)" only when its block ran
("branch 2 taken 0 (throw)"); in code that never ran it prints "branch 2 never executed"
with no tag. gcovr 5.2 reads the text, so --exclude-throw-branches keeps those edges. A
template line then counts its throw edge from every instantiation a test binary compiled
but did not run (fixed-point or float in a double test, say): after gcovr merges the
instantiations by branch index, the normal edge is covered and the throw edge is counted as
an uncovered branch, although the firmware is built without exceptions and its code has no
such branch. gcov's JSON output (`--json-format`) marks every edge's "throw" from the
control-flow graph, executed or not; this wrapper reads it and adds the tag to the text.

Only "never executed" branch lines change, and only where gcov's own JSON says the edge is an
exception edge: they become "taken 0 (throw)" (gcovr 5.2 reads no tag after "never
executed"; the count of a block that never ran is 0). Every other line stays as gcov wrote it.
"""
import json
import os
import re
import subprocess
import sys

GCOV = os.environ.get("FC_REAL_GCOV", "gcov")
SOURCE_RE = re.compile(r"^\s*-:\s*0:Source:(.*)$")
LINE_RE = re.compile(r"^\s*[^:]+:\s*(\d+):")
BRANCH_NEVER_RE = re.compile(r"^branch\s+\d+ never executed$")
SEPARATOR = "------------------"


def throw_flags_from_json(args):
    """{(source, line, function or None): [throw flag of each branch, in gcov's order]}."""
    json_args = [a for a in args if a != "--demangled-names"]
    result = subprocess.run([GCOV, "--json-format", "--stdout", *json_args],
                            capture_output=True, text=True, check=False)
    flags = {}
    for document in result.stdout.splitlines():
        document = document.strip()
        if not document.startswith("{"):
            continue
        data = json.loads(document)
        for source in data.get("files", []):
            path = source["file"]
            demangled = {f["name"]: f.get("demangled_name", f["name"]) for f in source.get("functions", [])}
            for line in source.get("lines", []):
                branches = [bool(b.get("throw")) for b in line.get("branches", [])]
                if not branches:
                    continue
                function = line.get("function_name")
                flags[(path, line["line_number"], demangled.get(function, function))] = branches
                # A line outside any specialisation block: one function's branches, or (several
                # functions on one line) their edges in turn.
                flags.setdefault((path, line["line_number"], None), [])
                flags[(path, line["line_number"], None)] += branches
    return flags


def tag_file(path, flags):
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        lines = f.read().split("\n")
    source = None
    line_number = None
    function = None
    ordinal = 0
    expect_name = False
    changed = False
    for i, text in enumerate(lines):
        m = SOURCE_RE.match(text)
        if m:
            source = m.group(1)
            continue
        if text == SEPARATOR:
            expect_name = True
            function = None
            continue
        if expect_name:
            expect_name = False
            if text.endswith(":") and not LINE_RE.match(text):
                function = text[:-1]
                continue
        m = LINE_RE.match(text)
        if m and not text.startswith(("branch", "call", "unconditional", "function")):
            line_number = int(m.group(1))
            ordinal = 0
            continue
        if text.startswith("branch"):
            key = (source, line_number, function)
            edges = flags.get(key) or flags.get((source, line_number, None)) or []
            if BRANCH_NEVER_RE.match(text.strip()) and ordinal < len(edges) and edges[ordinal]:
                lines[i] = text.replace("never executed", "taken 0 (throw)")
                changed = True
            ordinal += 1
    if changed:
        with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write("\n".join(lines))


def main():
    args = sys.argv[1:]
    if not any(a.endswith((".gcda", ".gcno")) for a in args):
        # gcovr's probes (--help, --version): answer as gcov would.
        os.execvp(GCOV, [GCOV, *args])
    before = {e.name: e.stat().st_mtime_ns for e in os.scandir(".") if e.name.endswith(".gcov")}
    result = subprocess.run([GCOV, *args], capture_output=True, text=True, check=False)
    sys.stdout.write(result.stdout)
    sys.stderr.write(result.stderr)
    if result.returncode == 0:
        written = [e.name for e in os.scandir(".")
                   if e.name.endswith(".gcov") and before.get(e.name) != e.stat().st_mtime_ns]
        if written:
            flags = throw_flags_from_json(args)
            for name in written:
                tag_file(name, flags)
    sys.exit(result.returncode)


if __name__ == "__main__":
    main()
