// Fault capture: HardFault, MemManage, BusFault and UsageFault write a record into
// .noinit (not cleared by start-up, so it survives the reset) and reset the part through
// AIRCR.SYSRESETREQ. Each later boot reads the record with read_fault_record() until a person
// acknowledges it (acknowledge_fault_record()): a pin or software reset in between does not
// make a faulted vehicle look clean.
//
// The handlers are strong definitions of the vector-table names (they replace
// startup.cpp's weak Default_Handler aliases). Each is a naked entry that picks the
// stack the exception frame was pushed to (EXC_RETURN bit 2: MSP or PSP), moves SP to a
// private fault stack (the main stack may be what overflowed: a MemManage on the MPU
// guard), and branches to the C++ recorder.
#pragma once

#include <cstdint>

#include "hal/stm32f405/fault_record_state.hpp"

namespace fc::hal::stm32f405 {

enum class FaultKind : std::uint32_t { kHardFault = 3, kMemManage = 4, kBusFault = 5, kUsageFault = 6 };  ///< exception numbers

struct FaultRecord {
  std::uint32_t magic;             ///< kFaultPending (not acknowledged), kFaultTaken, or garbage after power-up
  std::uint32_t magic_complement;  ///< ~magic: tells a record from random RAM
  FaultKind kind;
  std::uint32_t frame_valid;  ///< 1: r0..xpsr were read from a frame inside the main stack
  std::uint32_t r0, r1, r2, r3, r12, lr, pc, xpsr;  ///< the stacked exception frame
  std::uint32_t exc_return;   ///< LR on handler entry
  std::uint32_t cfsr, hfsr, mmfar, bfar;  ///< PM0214 4.4.10-4.4.13
  std::uint32_t fault_resets;  ///< faults recorded since the record was last garbage (power-up)
};


/// UsageFault and BusFault as their own exceptions (not escalated to HardFault), and
/// integer division by zero trapped (CCR.DIV_0_TRP) instead of silently giving 0.
/// (MemManage is enabled by start-up, with the MPU.)
void enable_fault_exceptions();

/// True when a recorded fault is pending (recorded by this reset or an earlier one and not
/// acknowledged since); copies the record and leaves it pending. Starts a garbage record area
/// as "none pending". Thread mode, before interrupts.
bool read_fault_record(FaultRecord& out);

/// The operator read the record: marks it taken (the counter survives), so the next boot
/// finds none pending until the next fault. From the 1 kHz interrupt on an accepted
/// acknowledge-faults command; the recorder is the only other writer, and it does not return.
void acknowledge_fault_record();

/// Faults recorded since power-up (0 when none, or the record area was garbage).
std::uint32_t fault_reset_count();

}  // namespace fc::hal::stm32f405
