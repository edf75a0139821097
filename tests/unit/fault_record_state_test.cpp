// The fault record's guard words (hal/stm32f405/fault_record_state.hpp): every state the
// recorder, the boot and the acknowledge write, and the one an acknowledge interrupted
// between its two stores leaves.
#include "hal/stm32f405/fault_record_state.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace fc::hal::stm32f405 {
namespace {

TEST(FaultRecordState, WhatTheWritersLeave) {
  EXPECT_EQ(fault_record_state(kFaultPending, ~kFaultPending), FaultRecordState::kPending);  // the recorder
  EXPECT_EQ(fault_record_state(kFaultTaken, ~kFaultTaken), FaultRecordState::kTaken);        // boot, acknowledge
}

TEST(FaultRecordState, AnAcknowledgeInterruptedBetweenItsStoresKeepsTheCounter) {
  // Magic first: the fault recorder (or the next boot) then finds a taken record, so its
  // counter goes on instead of starting again, and nothing is pending twice.
  EXPECT_EQ(fault_record_state(kFaultTaken, ~kFaultPending), FaultRecordState::kTaken);
}

TEST(FaultRecordState, AnythingElseIsGarbage) {
  EXPECT_EQ(fault_record_state(0U, 0U), FaultRecordState::kGarbage);
  EXPECT_EQ(fault_record_state(0xFFFF'FFFFU, 0xFFFF'FFFFU), FaultRecordState::kGarbage);
  // Only a reset inside the recorder, between its two stores, could leave this one.
  EXPECT_EQ(fault_record_state(kFaultPending, ~kFaultTaken), FaultRecordState::kGarbage);
  EXPECT_EQ(fault_record_state(kFaultPending, kFaultPending), FaultRecordState::kGarbage);
  EXPECT_EQ(fault_record_state(kFaultTaken, kFaultTaken), FaultRecordState::kGarbage);
  EXPECT_EQ(fault_record_state(kFaultTaken ^ 0x100U, ~kFaultTaken), FaultRecordState::kGarbage);  // one bit flipped
}

}  // namespace
}  // namespace fc::hal::stm32f405
