#include "hal/stm32f405/fault.hpp"

#include "hal/stm32f405/registers/mmio.hpp"
#include "hal/stm32f405/registers/nvic.hpp"
#include "hal/stm32f405/system_reset_request.hpp"

extern "C" {
// The linker script's symbols: the GNU toolchain's names, not ours to choose (startup.cpp).
extern std::uint32_t __stack_limit, __stack_top;  // NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp)

// 256 bytes are ample for the recorder: 8 bytes of frame (-fstack-usage), one call to the frameless
// counter_valid(), then it copies words and writes AIRCR (request_system_reset(), inlined).
// Referenced from the naked entry by name, hence C linkage.
__attribute__((used, aligned(8))) std::uint32_t fc_fault_stack[64];

[[noreturn]] __attribute__((used)) void fc_fault_record_and_reset(const std::uint32_t* frame, std::uint32_t exc_return,
                                                                  std::uint32_t kind);
}

namespace fc::hal::stm32f405 {
namespace {

__attribute__((section(".noinit"))) FaultRecord g_record;

FaultRecordState record_state() { return fault_record_state(g_record.magic, g_record.magic_complement); }
bool counter_valid() { return record_state() != FaultRecordState::kGarbage; }

/// The eight stacked words must lie inside the main stack (the only stack: no PSP is
/// set up), and the hardware must not have failed to stack them.
bool frame_readable(const std::uint32_t* frame, std::uint32_t cfsr) {
  if ((cfsr & (scb::kCfsrMStkErr | scb::kCfsrStkErr)) != 0U) return false;
  const auto address = reinterpret_cast<std::uintptr_t>(frame);
  return address % 4U == 0U && address >= reinterpret_cast<std::uintptr_t>(&__stack_limit) &&
         address + 8U * sizeof(std::uint32_t) <= reinterpret_cast<std::uintptr_t>(&__stack_top);
}

}  // namespace

void enable_fault_exceptions() {
  set_bits(scb::kShcsr, scb::kShcsrBusFaultEnable | scb::kShcsrUsageFaultEnable);
  set_bits(scb::kCcr, scb::kCcrDivByZeroTrap);
  asm volatile("dsb\n isb" ::: "memory");
}

bool read_fault_record(FaultRecord& out) {
  if (!counter_valid()) {
    g_record = FaultRecord{};
    g_record.magic = kFaultTaken;
    g_record.magic_complement = ~kFaultTaken;
    return false;
  }
  if (record_state() != FaultRecordState::kPending) {
    g_record.magic_complement = ~kFaultTaken;  // completes an acknowledge a reset interrupted
    return false;
  }
  out = g_record;
  return true;
}

void acknowledge_fault_record() {
  if (!counter_valid()) return;  // read_fault_record() made it valid at boot: not reached
  g_record.magic = kFaultTaken;
  g_record.magic_complement = ~kFaultTaken;
}

std::uint32_t fault_reset_count() { return counter_valid() ? g_record.fault_resets : 0U; }

}  // namespace fc::hal::stm32f405

extern "C" void fc_fault_record_and_reset(const std::uint32_t* frame, std::uint32_t exc_return, std::uint32_t kind) {
  using namespace fc::hal::stm32f405;
  FaultRecord& r = g_record;
  const std::uint32_t previous = counter_valid() ? r.fault_resets : 0U;
  r.kind = static_cast<FaultKind>(kind);
  r.exc_return = exc_return;
  r.cfsr = reg32(scb::kCfsr);
  r.hfsr = reg32(scb::kHfsr);
  r.mmfar = reg32(scb::kMmfar);
  r.bfar = reg32(scb::kBfar);
  r.frame_valid = frame_readable(frame, r.cfsr) ? 1U : 0U;
  if (r.frame_valid != 0U) {
    r.r0 = frame[0];
    r.r1 = frame[1];
    r.r2 = frame[2];
    r.r3 = frame[3];
    r.r12 = frame[4];
    r.lr = frame[5];
    r.pc = frame[6];
    r.xpsr = frame[7];
  } else {
    r.r0 = r.r1 = r.r2 = r.r3 = r.r12 = r.lr = r.pc = r.xpsr = 0;
  }
  r.fault_resets = previous + 1U;
  r.magic = kFaultPending;
  r.magic_complement = ~kFaultPending;
  request_system_reset();  // every store above reaches SRAM before the reset request
}

// The naked entries: r0 = frame, r1 = EXC_RETURN, r2 = kind; SP onto the fault stack
// (movw/movt: no literal pool next to naked code); then the recorder, never returning.
#define FC_FAULT_ENTRY(name, number)                      \
  extern "C" __attribute__((naked, noreturn)) void name() { \
    asm volatile(                                         \
        "tst lr, #4\n"                                    \
        "ite eq\n"                                        \
        "mrseq r0, msp\n"                                 \
        "mrsne r0, psp\n"                                 \
        "mov r1, lr\n"                                    \
        "movs r2, #" #number "\n"                         \
        "movw r3, #:lower16:fc_fault_stack+256\n"         \
        "movt r3, #:upper16:fc_fault_stack+256\n"         \
        "mov sp, r3\n"                                    \
        "b fc_fault_record_and_reset\n");                 \
  }

FC_FAULT_ENTRY(HardFault_Handler, 3)
FC_FAULT_ENTRY(MemManage_Handler, 4)
FC_FAULT_ENTRY(BusFault_Handler, 5)
FC_FAULT_ENTRY(UsageFault_Handler, 6)
#undef FC_FAULT_ENTRY
