// What the fault record's two guard words say (fault.cpp): a pending record, a taken one, or
// RAM that never held a record (power-up). Apart from fault.cpp so that the rule, including
// the half-written acknowledge below, is tested on the host (tests/unit/fault_record_state_test.cpp).
//
// acknowledge_fault_record() turns (kFaultPending, ~kFaultPending) into (kFaultTaken,
// ~kFaultTaken) with two stores, magic first. A fault (or a reset) between them leaves
// (kFaultTaken, ~kFaultPending): read as "taken", so the recorder keeps counting from the
// counter instead of starting again at 1, and the record is not shown twice.
#pragma once

#include <cstdint>

namespace fc::hal::stm32f405 {

inline constexpr std::uint32_t kFaultPending = 0xFA017EC0U;
inline constexpr std::uint32_t kFaultTaken = 0xFA017EC1U;

enum class FaultRecordState : std::uint8_t {
  kGarbage,  ///< neither guard pair: the counter means nothing
  kPending,  ///< a fault recorded and not acknowledged
  kTaken,    ///< acknowledged (or none since the area was set up); the counter holds
};

constexpr FaultRecordState fault_record_state(std::uint32_t magic, std::uint32_t magic_complement) {
  if (magic == kFaultPending && magic_complement == ~kFaultPending) return FaultRecordState::kPending;
  if (magic == kFaultTaken && (magic_complement == ~kFaultTaken || magic_complement == ~kFaultPending)) {
    return FaultRecordState::kTaken;
  }
  return FaultRecordState::kGarbage;
}

}  // namespace fc::hal::stm32f405
