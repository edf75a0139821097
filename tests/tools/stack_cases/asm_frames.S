@ Hand-written functions without .su data: bounded from the disassembly.
@ asm_leaf pushes 20 + 16 + 40 + 8 = 84 bytes, then tail-calls asm_tail (8 bytes).
    .syntax unified
    .thumb
    .text

    .global asm_leaf
    .type asm_leaf, %function
    .thumb_func
asm_leaf:
    push    {r4-r7, lr}
    vpush   {d8-d9}
    sub     sp, #40
    strd    r0, r1, [sp, #-8]!
    ldrd    r0, r1, [sp], #8
    add     sp, #40
    vpop    {d8-d9}
    pop     {r4-r7, lr}
    b.w     asm_tail
    .size asm_leaf, . - asm_leaf

    .global asm_tail
    .type asm_tail, %function
    .thumb_func
asm_tail:
    push    {r4, lr}
    pop     {r4, pc}
    .size asm_tail, . - asm_tail

@ A switch to a stack at a link-time address (the fault handlers' pattern): no frame here.
    .global asm_switch_stack
    .type asm_switch_stack, %function
    .thumb_func
asm_switch_stack:
    movw    r3, #:lower16:g_sink
    movt    r3, #:upper16:g_sink
    mov     sp, r3
    b.w     asm_tail
    .size asm_switch_stack, . - asm_switch_stack
