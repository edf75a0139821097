// Instruction counting on the emulated STM32F405 (qemu-system-arm -M netduinoplus2).
//
// The DWT cycle counter is not emulated (it reads 0). Under `-icount shift=0` QEMU
// advances virtual time by 1 ns per executed instruction, and TIM2 with prescaler 0 then
// counts exactly one tick per instruction (measured: a 4-instruction loop run 100 times
// reads 407 counts, the 7 being the two reads). The counts are therefore instructions,
// not cycles; docs/target.md states the cycles-per-instruction assumption.
#pragma once

#include <cstdint>

namespace fc::target {

class InstructionCounter {
 public:
  /// Free-running TIM2: prescaler 0, 32-bit auto-reload at maximum, counter enabled.
  static void start();
  static std::uint32_t now() { return *reinterpret_cast<volatile std::uint32_t*>(kTim2Cnt); }
  /// What a back-to-back now(); now(); pair reads, subtracted from every measurement.
  static std::uint32_t overhead();

 private:
  // RM0090 section 18.4: TIM2 at 0x4000 0000; CNT at offset 0x24.
  static constexpr std::uint32_t kTim2Base = 0x40000000;
  static constexpr std::uint32_t kTim2Cnt = kTim2Base + 0x24;
};

/// The largest count of a measured part and the tick it came from (the first, on a tie).
struct InstructionMaximum {
  std::uint32_t value = 0;
  std::uint64_t tick = 0;
  void add(std::uint32_t v, std::uint64_t k) {
    if (v > value) {
      value = v;
      tick = k;
    }
  }
};

}  // namespace fc::target
