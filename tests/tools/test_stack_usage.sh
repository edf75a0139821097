#!/bin/bash
# Tests tools/stack_usage.py on small Cortex-M4F programs built from stack_cases/.
# Runs from any working directory; builds in a temporary directory; last line is
# "N passed, M failed"; exits non-zero if any check failed.
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
TOOL="$HERE/../../tools/stack_usage.py"
CASES="$HERE/stack_cases"
WORK="$(mktemp -d)"
[[ -n "${KEEP_WORK:-}" ]] || trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1

CXXFLAGS=(-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -O2 -fno-exceptions
          -fno-rtti -fstack-usage -fcallgraph-info=su -ffunction-sections)
# shellcheck disable=SC2054  # the commas belong to -Wl,--gc-sections
LDFLAGS=(-nostartfiles -specs=nano.specs -specs=nosys.specs -Wl,--gc-sections -T "$CASES/link.ld")
EXC=108  # the tool's documented exception frame per nesting level
passed=0
failed=0

check() {  # check DESCRIPTION COMMAND...
  local what="$1"
  shift
  if "$@"; then
    passed=$((passed + 1))
    echo "PASS: $what"
  else
    failed=$((failed + 1))
    echo "FAIL: $what"
  fi
}

build() {  # build NAME [-DDEFINE] SOURCES...: objects, .su and .ci in NAME/, image NAME/fw.elf
  local name="$1" defs=() objs=() src
  shift
  mkdir -p "$name"
  while [[ "${1:-}" == -D* ]]; do defs+=("$1"); shift; done
  for src in startup.cpp "$@"; do
    local obj="$name/${src%.*}.o"
    arm-none-eabi-g++ "${CXXFLAGS[@]}" "${defs[@]}" -c "$CASES/$src" -o "$obj" || return 1
    objs+=("$obj")
  done
  arm-none-eabi-g++ "${CXXFLAGS[@]}" "${objs[@]}" "${LDFLAGS[@]}" -o "$name/fw.elf"
}

analyse() {  # analyse NAME ARGS...: runs the tool; NAME.out, NAME.err, NAME.json, $rc
  local name="$1"
  shift
  "$TOOL" "$name" "$name/fw.elf" --json "$name.json" "$@" >"$name.out" 2>"$name.err"
  rc=$?
}

json() {  # json FILE PYTHON-EXPRESSION-ON-d: true if the expression holds
  /usr/bin/python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); sys.exit(0 if eval(sys.argv[2]) else 1)' "$1" "$2"
}

has() { grep -q -- "$2" "$1"; }  # has FILE TEXT
rc_is() { [[ "$rc" == "$1" ]]; }

if ! command -v arm-none-eabi-g++ >/dev/null; then
  echo "arm-none-eabi-g++ not found (Debian: gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib)"
  echo "0 passed, 1 failed"
  exit 1
fi

# (a) known chain, (d) newlib bounds, (e) nesting total
if build chain chain.cpp; then
  analyse chain --isr TIM2_IRQHandler=1 --isr EXTI0_IRQHandler=2 --isr SysTick_Handler=2
  check "chain: analysis succeeds" rc_is 0
  su_sum=$(awk -F'\t' '/int main\(\)|chain_outer|chain_inner/ {s += $2} END {print s + 0}' chain/*.su)
  check "chain: main -> chain_outer -> chain_inner is the worst path" json chain.json \
    '[f["demangled"] for f in d["roots"]["main"]["frames"]][:3] == ["main", "chain_outer(int)", "chain_inner(int)"]'
  check "chain: main >= sum of its .su frames ($su_sum) and >= 256" json chain.json \
    "d['roots']['main']['bytes'] >= max($su_sum, 256) and $su_sum >= 256"
  check "chain: report names the path" has chain.out "chain_inner(int)"
  check "chain: Reset_Handler = its frame + main" json chain.json \
    'd["roots"]["Reset_Handler"]["bytes"] == d["roots"]["Reset_Handler"]["frames"][0]["bytes"] + d["roots"]["main"]["bytes"]'
  for f in sinf sqrtf atan2f; do
    check "newlib: $f bounded from the disassembly (> 0)" json chain.json \
      "d['functions']['$f']['from'] == 'disasm' and d['functions']['$f']['worst_bytes'] > 0"
  done
  check "newlib: sinf's own frame parsed (> 0)" json chain.json 'd["functions"]["sinf"]["frame_bytes"] > 0'
  check "nesting: exception frame is $EXC bytes" json chain.json "d['exception_frame_bytes'] == $EXC"
  check "nesting: total = max(main, Reset) + TIM2 + max(EXTI0, SysTick) + 2 frames" json chain.json \
    "(lambda r: d['total_with_nesting_bytes'] == max(r['main']['bytes'], r['Reset_Handler']['bytes'])
       + r['TIM2_IRQHandler']['bytes'] + max(r['EXTI0_IRQHandler']['bytes'], r['SysTick_Handler']['bytes'])
       + 2 * $EXC)(d['roots'])"
  check "nesting: the report prints the total" has chain.out "total with nesting"
  total=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["total_with_nesting_bytes"])' chain.json)

  analyse chain --isr TIM2_IRQHandler=1 --isr EXTI0_IRQHandler=2 --isr SysTick_Handler=2 --exception-frame-bytes 104
  check "nesting: --exception-frame-bytes 104 lowers the total by 2 x 4" json chain.json \
    "d['total_with_nesting_bytes'] == $total - 8"
  analyse chain
  check "nesting: without --isr every handler is its own level (3 levels)" json chain.json \
    "len(d['levels']) == 3 and d['total_with_nesting_bytes'] == d['thread_mode_bytes'] + sum(l['bytes'] for l in d['levels']) + 3 * $EXC"
  analyse chain --isr TIM2_IRQHandler=1 --isr EXTI0_IRQHandler=2 --isr SysTick_Handler=2 --limit "$total"
  check "limit: total == --limit passes" rc_is 0
  analyse chain --isr TIM2_IRQHandler=1 --isr EXTI0_IRQHandler=2 --isr SysTick_Handler=2 --limit $((total - 1))
  check "limit: total > --limit fails (exit 3)" rc_is 3
  check "limit: message names the limit" has chain.err "exceeds --limit"
else
  check "chain: builds" false
fi

# (b) recursion
if build recursion recursion.cpp; then
  analyse recursion
  check "recursion: analysis fails" rc_is 1
  check "recursion: message names walk_tree" grep -q "recursion: walk_tree(Node const\*) is recursive" recursion.err
else
  check "recursion: builds" false
fi

# (c) indirect call
if build indirect indirect.cpp; then
  analyse indirect
  check "indirect: analysis fails" rc_is 1
  check "indirect: 'cannot bound indirect call in main'" has indirect.err "cannot bound indirect call in main"
  analyse indirect --indirect main=_Z11hook_targetv
  check "indirect: --indirect main=hook_target bounds it" rc_is 0
  check "indirect: hook_target is on main's path" json indirect.json \
    '"_Z11hook_targetv" in d["roots"]["main"]["path"]'
else
  check "indirect: builds" false
fi

# dynamic stack usage (VLA)
if build dynamic dynamic.cpp; then
  analyse dynamic
  check "dynamic: analysis fails naming vla_user" has dynamic.err "cannot bound vla_user(int): stack usage is 'dynamic'"
  analyse dynamic --bound _Z8vla_useri=300
  check "dynamic: --bound vla_user=300 is used" json dynamic.json \
    '{"name": "_Z8vla_useri", "demangled": "vla_user(int)", "bytes": 300, "from": "--bound"} in d["roots"]["main"]["frames"]'
else
  check "dynamic: builds" false
fi

# assembly without .su: frames, tail call, weak aliases
if build asm_ok asm_main.cpp asm_frames.S; then
  analyse asm_ok
  check "asm: asm_leaf frame = 20 + 16 + 40 + 8 from the disassembly" json asm_ok.json \
    'd["functions"]["asm_leaf"]["frame_bytes"] == 84 and d["functions"]["asm_leaf"]["from"] == "disasm"'
  check "asm: the tail call to asm_tail is added (84 + 8)" json asm_ok.json \
    'd["functions"]["asm_leaf"]["worst_bytes"] == 92'
  check "asm: handlers aliased to Default_Handler share one level" json asm_ok.json 'len(d["levels"]) == 1'
  check "asm: movw/movt/mov sp (a switch to a fixed stack) adds no frame" json asm_ok.json \
    'd["functions"]["asm_switch_stack"]["frame_bytes"] == 0'
else
  check "asm_ok: builds" false
fi
if build asm_bad -DASM_BAD asm_main.cpp asm_bad.S; then
  analyse asm_bad
  check "asm: analysis fails" rc_is 1
  check "asm: SP moved by a register is refused, naming asm_bad_sp" has asm_bad.err "cannot bound asm_bad_sp: unparsable stack adjustment"
  check "asm: recursion in the disassembly names asm_recursive" has asm_bad.err "recursion: asm_recursive is recursive"
else
  check "asm_bad: builds" false
fi

echo "$passed passed, $failed failed"
[[ "$failed" == 0 ]]
