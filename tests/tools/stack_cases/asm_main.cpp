// Drives the assembly cases: main -> asm_leaf (asm_ok program), or main -> asm_bad_sp and
// TIM2_IRQHandler -> asm_recursive (asm_bad program, -DASM_BAD).
extern "C" void asm_leaf(int);
extern "C" void asm_bad_sp(int);
extern "C" void asm_recursive(int);
volatile int g_sink;

#ifndef ASM_BAD
extern "C" void asm_switch_stack();
int main() {
  for (;;) {
    asm_leaf(g_sink);
    if (g_sink == 42) asm_switch_stack();
  }
}
#else
int main() {
  for (;;) asm_bad_sp(g_sink);
}
extern "C" void TIM2_IRQHandler() { asm_recursive(g_sink); }
#endif
