// A CAN controller as the flight application sees it: non-blocking send and receive of
// classic frames, the bus's error state and counters. Implemented by the STM32F405 bxCAN
// driver (hal/stm32f405/bxcan.hpp) and, later, by SocketCAN in the SIL.
//
// A concept rather than an abstract class: the 1 kHz interrupt calls the bus directly
// (no vtable, no indirect call), so every call is inlinable and visible in GCC's call
// graph, which tools/stack_usage.py needs to bound the interrupt's stack (it rejects
// indirect calls it cannot resolve). An implementation states its conformance with
// `static_assert(fc::hal::CanBus<MyBus>)`.
#pragma once

#include <concepts>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"

namespace fc::hal {

/// ISO 11898-1 fault confinement, from the error counters.
enum class CanBusState : std::uint8_t {
  kActive,   ///< both counters < 96
  kWarning,  ///< a counter >= 96 (still error-active)
  kPassive,  ///< a counter > 127: sends passive error flags only
  kBusOff,   ///< TEC > 255: off the bus until recovery (128 x 11 recessive bits)
};

struct CanErrorCounters {
  std::uint8_t transmit_errors = 0;  ///< TEC
  std::uint8_t receive_errors = 0;   ///< REC
  std::uint8_t last_error_code = 0;  ///< controller-specific code of the last bus error (0: none)
  std::uint32_t receive_overruns = 0;  ///< frames lost because software did not drain in time
  std::uint32_t transmit_rejections = 0;  ///< try_send calls refused (no free mailbox / not started)
};

template <typename Bus>
concept CanBus = requires(Bus& bus, const Bus& const_bus, const fc::protocol::CanFrame& out,
                          fc::protocol::CanFrame& in, std::uint64_t& timestamp_us) {
  /// Queues `out` for transmission; false (and nothing queued) when no slot is free.
  { bus.try_send(out) } -> std::same_as<bool>;
  /// Takes the oldest received frame and its receive time [us, MonotonicClock]; false
  /// when none is waiting. The time may be early by up to one tick period (the bxCAN
  /// driver gives the start of the period the frame arrived in, can_arrival.hpp), never late.
  { bus.try_receive(in, timestamp_us) } -> std::same_as<bool>;
  { const_bus.state() } -> std::same_as<CanBusState>;
  { const_bus.error_counters() } -> std::same_as<CanErrorCounters>;
};

}  // namespace fc::hal
