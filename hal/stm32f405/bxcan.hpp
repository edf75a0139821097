// bxCAN1 driver: 1 Mbit/s, hardware acceptance filters, three transmit mailboxes, receive
// FIFO0 drained by its interrupt into a lock-free ring (the 1 kHz loop takes frames from
// there), automatic bus-off recovery.
//
// Pins: PB8 = CAN1_RX, PB9 = CAN1_TX (AF9). Chosen over PA11/PA12 because those are the
// USB OTG FS D-/D+ pins, which flight controllers route to their USB socket (and which the
// ROM DFU bootloader that tools/flash --dfu uses talks over); PB8/PB9 is the common CAN
// pin pair on STM32F405 flight controllers for that reason.
//
// Contexts: start() from thread mode once; try_send()/try_receive()/state()/
// error_counters() from ONE context (the 1 kHz interrupt); the receive interrupt is the
// ring's only producer.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/protocol/can_frame.hpp"
#include "hal/interfaces/can_bus.hpp"
#include "firmware/app/spsc_ring.hpp"

namespace fc::hal::stm32f405 {

/// Bit timing in time quanta; one bit = 1 (sync) + bs1 + bs2 quanta of `prescaler` PCLK1
/// cycles; the sample point is after sync + bs1.
struct CanBitTiming {
  std::uint32_t prescaler;  ///< 1..1024
  std::uint32_t bs1_tq;     ///< 1..16
  std::uint32_t bs2_tq;     ///< 1..8
  std::uint32_t sjw_tq;     ///< 1..4, <= bs2
};

constexpr std::uint32_t can_quanta_per_bit(const CanBitTiming& t) { return 1U + t.bs1_tq + t.bs2_tq; }
constexpr bool can_timing_gives(const CanBitTiming& t, std::uint32_t pclk1_hz, std::uint32_t bit_rate) {
  return pclk1_hz % (t.prescaler * can_quanta_per_bit(t)) == 0U && pclk1_hz / (t.prescaler * can_quanta_per_bit(t)) == bit_rate;
}
constexpr std::uint32_t can_sample_point_permille(const CanBitTiming& t) {
  return 1000U * (1U + t.bs1_tq) / can_quanta_per_bit(t);
}

inline constexpr std::uint32_t kCanBitRate = 1'000'000;
/// APB1 42 MHz: 42 MHz / 3 = 14 MHz quanta, 14 per bit, sample point 12/14 = 85.7 %.
inline constexpr CanBitTiming kCan1Mbit42MHz{3, 11, 2, 1};
static_assert(can_timing_gives(kCan1Mbit42MHz, 42'000'000, kCanBitRate));
static_assert(can_sample_point_permille(kCan1Mbit42MHz) == 857);
/// APB1 16 MHz (HSI fallback): 16 quanta per bit, sample point 14/16 = 87.5 %. The HSI's
/// +-1 % (DS8626) exceeds the ~0.35 % oscillator tolerance 1 Mbit/s with SJW 1 allows,
/// so on the fallback the node may stay off the bus; it then never arms.
inline constexpr CanBitTiming kCan1Mbit16MHz{1, 13, 2, 1};
static_assert(can_timing_gives(kCan1Mbit16MHz, 16'000'000, kCanBitRate));
static_assert(can_sample_point_permille(kCan1Mbit16MHz) == 875);

/// 1 Mbit/s timing for the clock trees of clock.hpp; nullptr for any other PCLK1.
constexpr const CanBitTiming* can_timing_1mbit(std::uint32_t pclk1_hz) {
  if (pclk1_hz == 42'000'000) return &kCan1Mbit42MHz;
  if (pclk1_hz == 16'000'000) return &kCan1Mbit16MHz;
  return nullptr;
}

/// One 32-bit mask-mode filter bank for extended data frames: a frame passes when
/// (frame_id & mask) == (id & mask). 29-bit values.
struct CanAcceptanceFilter {
  std::uint32_t id;
  std::uint32_t mask;
};

struct CanConfig {
  CanBitTiming timing = kCan1Mbit42MHz;
  std::span<const CanAcceptanceFilter> filters;  ///< 1..14 banks (CAN1's share)
};

enum class CanStartResult : std::uint8_t {
  kOk,
  kBadTiming,
  kBadFilters,
  kEnterInitTimeout,  ///< INAK never set: not started (no CAN on QEMU's netduinoplus2)
  kLeaveInitTimeout,  ///< started, but no 11 recessive bits seen yet: joins when the bus idles
};

class Bxcan1 {
 public:
  static constexpr std::size_t kReceiveCapacity = 16;  ///< 2 ms of back-to-back frames at 1 Mbit/s

  CanStartResult start(const CanConfig& config);
  bool started() const { return started_.load(std::memory_order_acquire); }

  // CanBus (hal/interfaces/can_bus.hpp).
  bool try_send(const fc::protocol::CanFrame& frame);
  bool try_receive(fc::protocol::CanFrame& frame, std::uint64_t& timestamp_us);
  /// try_receive() with the interrupt's stamp instead of the time, for a caller that takes
  /// several frames against one ArrivalClock (can_arrival.hpp); same context. Inline: the
  /// drain's loop is the ring's pop (the timing image's stand-in drain pops the same way).
  bool try_receive_stamped(fc::protocol::CanFrame& frame, std::uint32_t& arrival_tick) {
    Received r;
    if (!received_.pop(r)) return false;
    frame = r.frame;
    arrival_tick = r.arrival_tick;
    return true;
  }
  fc::hal::CanBusState state() const;
  fc::hal::CanErrorCounters error_counters() const;

  // Called by CAN1_RX0_IRQHandler only.
  void on_fifo0_interrupt();

 private:
  struct Received {
    fc::protocol::CanFrame frame;
    std::uint32_t arrival_tick = 0;  ///< TickTimer::tick_count_low() at the interrupt (can_arrival.hpp)
  };
  fc::SpscRing<Received, kReceiveCapacity> received_{};  // producer: the receive interrupt
  std::atomic<bool> started_{false};
  std::atomic<std::uint32_t> fifo_overruns_{0};     // hardware FIFO0 overran (FOVR0)
  std::atomic<std::uint32_t> send_rejections_{0};
};

/// The one bxCAN1.
Bxcan1& can1();

}  // namespace fc::hal::stm32f405
