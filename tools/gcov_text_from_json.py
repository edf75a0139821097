#!/usr/bin/python3
"""gcov for gcovr 5.2: the .gcov text files written from gcov's own JSON output.

Usage (what tools/coverage passes): gcovr --gcov-executable "tools/gcov_text_from_json.py" ...
It takes the arguments gcovr gives gcov, runs `gcov -b --json-format --stdout` on the same
counters and writes, for every source file of the JSON, the text file gcovr reads (one line
per source line with its count, the "function" records and every branch with its count and
its "(throw)" / "(fallthrough)" tag), and prints "Creating '<file>.gcov'" as gcov does.

Why not gcov's text: gcovr 5.2 parses gcov's text output, and gcov 12's text is wrong for
this code base in two ways, both shown on these counters (docs/reliability.md section 4):
  1. an exception edge in code that never ran is printed "branch 2 never executed" without
     its "(throw)" tag, so --exclude-throw-branches keeps it: every template instantiation a
     test binary compiled but did not run added an "uncovered branch" per call;
  2. a function that contains a lambda gets no branch records at all in the text
     (`FlightModeConfig::valid()` in flight_mode_arming_test.cpp: 0 "branch" lines, while
     the JSON of the same .gcda lists them, taken up to 795 times), so only the copies
     of other units that never ran were counted, all zero.
The JSON lists each line once per function (template instantiation) with that function's
branches; like gcovr with gcov's specialisation blocks, the branches of one line are merged
across functions by their index (counts added; a branch is "throw" or "fallthrough" if gcov
says so in any function). Line counts are the sum over the functions, as gcov's text prints.
"""
import json
import os
import subprocess
import sys

GCOV = os.environ.get("FC_REAL_GCOV", "gcov")


def gcov_json(args):
    json_args = [a for a in args if a not in ("--demangled-names", "--branch-counts", "--branch-probabilities")]
    result = subprocess.run([GCOV, "-b", "--json-format", "--stdout", *json_args],
                            capture_output=True, text=True, check=False)
    documents = [json.loads(d) for d in result.stdout.splitlines() if d.strip().startswith("{")]
    return result, documents


def merged_lines(source):
    """{line: [count, [[count, throw, fallthrough], ...]]} over every function of the file."""
    lines = {}
    for line in source.get("lines", []):
        entry = lines.setdefault(line["line_number"], [0, []])
        entry[0] += line["count"]
        for k, branch in enumerate(line.get("branches", [])):
            if k == len(entry[1]):
                entry[1].append([0, False, False])
            merged = entry[1][k]
            merged[0] += branch["count"]
            merged[1] = merged[1] or bool(branch.get("throw"))
            merged[2] = merged[2] or bool(branch.get("fallthrough"))
    return lines


def text_of(source, cwd_file_name):
    path = source["file"]
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            code = f.read().split("\n")
    except OSError:
        code = []
    lines = merged_lines(source)
    functions = {}
    for function in source.get("functions", []):
        functions.setdefault(function["start_line"], []).append(function)
    out = [f"        -:    0:Source:{path}"]
    last = max([len(code), *lines.keys(), *functions.keys()]) if (lines or functions or code) else 0
    for number in range(1, last + 1):
        text = code[number - 1] if number <= len(code) else ""
        for function in functions.get(number, []):
            calls = function["execution_count"]
            blocks = function.get("blocks", 0)
            executed = function.get("blocks_executed", 0)
            share = 100 * executed // blocks if blocks else 0
            name = function.get("demangled_name", function["name"])
            out.append(f"function {name} called {calls} returned {calls} blocks executed {share}%")
        if number not in lines:
            out.append(f"        -:{number:5d}:{text}")
            continue
        count, branches = lines[number]
        out.append(f"{count if count else '#####':>9}:{number:5d}:{text}")
        for k, (taken, throw, fallthrough) in enumerate(branches):
            tag = " (fallthrough)" if fallthrough else " (throw)" if throw else ""
            out.append(f"branch {k:2d} taken {taken}{tag}")
    with open(cwd_file_name, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


def main():
    args = sys.argv[1:]
    if not any(a.endswith((".gcda", ".gcno")) for a in args):
        os.execvp(GCOV, [GCOV, *args])  # gcovr's probes (--help, --version)
    result, documents = gcov_json(args)
    sys.stderr.write(result.stderr)
    if result.returncode != 0:
        sys.exit(result.returncode)
    for document in documents:
        for source in document.get("files", []):
            name = source["file"].replace("/", "#") + ".gcov"  # gcov --preserve-paths
            text_of(source, name)
            print(f"File '{source['file']}'")
            print(f"Creating '{name}'")
    sys.exit(0)


if __name__ == "__main__":
    main()
