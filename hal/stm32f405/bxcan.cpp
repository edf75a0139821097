#include "hal/stm32f405/bxcan.hpp"

#include <bit>
#include <cstring>

#include "hal/stm32f405/can_arrival.hpp"
#include "hal/stm32f405/clock.hpp"
#include "hal/stm32f405/interrupt_priorities.hpp"
#include "hal/stm32f405/nvic.hpp"
#include "hal/stm32f405/registers/bxcan.hpp"
#include "hal/stm32f405/registers/gpio.hpp"
#include "hal/stm32f405/registers/mmio.hpp"
#include "hal/stm32f405/registers/rcc.hpp"
#include "hal/stm32f405/tick_timer.hpp"

namespace fc::hal::stm32f405 {

static_assert(fc::hal::CanBus<Bxcan1>);

namespace {

Bxcan1 g_can1;

constexpr std::uint32_t kRxPin = 8;  // PB8
constexpr std::uint32_t kTxPin = 9;  // PB9
constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;
// A released FIFO output mailbox is refilled within a few APB cycles.
constexpr std::uint32_t kReleasePolls = 64;

bool timing_valid(const CanBitTiming& t) {
  return t.prescaler >= 1 && t.prescaler <= 1024 && t.bs1_tq >= 1 && t.bs1_tq <= 16 && t.bs2_tq >= 1 &&
         t.bs2_tq <= 8 && t.sjw_tq >= 1 && t.sjw_tq <= 4 && t.sjw_tq <= t.bs2_tq;
}

bool filters_valid(std::span<const CanAcceptanceFilter> filters) {
  if (filters.empty() || filters.size() > bxcan::kCan1FilterBanks) return false;
  for (const auto& f : filters) {
    if (f.id > kExtendedIdMask || f.mask > kExtendedIdMask) return false;
  }
  return true;
}

void configure_pins() {
  set_bits(rcc::kAhb1enr, rcc::kAhb1enrGpioB);
  read_back(rcc::kAhb1enr);  // ES0182 "delay after an RCC peripheral clock enabling"
  const std::uint32_t b = gpio::kPortB;
  // Alternate function first, then the mode: the pins never drive another function.
  modify_bits(b + gpio::kAfrh, field_mask(4 * (kRxPin - 8), 4) | field_mask(4 * (kTxPin - 8), 4),
              field(gpio::kAfCan1, 4 * (kRxPin - 8), 4) | field(gpio::kAfCan1, 4 * (kTxPin - 8), 4));
  clear_bits(b + gpio::kOtyper, (1U << kRxPin) | (1U << kTxPin));
  modify_bits(b + gpio::kOspeedr, field_mask(2 * kRxPin, 2) | field_mask(2 * kTxPin, 2),
              field(gpio::kSpeedFast, 2 * kRxPin, 2) | field(gpio::kSpeedFast, 2 * kTxPin, 2));
  // Pull-up on RX: a missing transceiver reads recessive instead of a floating bus.
  modify_bits(b + gpio::kPupdr, field_mask(2 * kRxPin, 2) | field_mask(2 * kTxPin, 2),
              field(gpio::kPullUp, 2 * kRxPin, 2) | field(gpio::kPullNone, 2 * kTxPin, 2));
  modify_bits(b + gpio::kModer, field_mask(2 * kRxPin, 2) | field_mask(2 * kTxPin, 2),
              field(gpio::kModeAlternate, 2 * kRxPin, 2) | field(gpio::kModeAlternate, 2 * kTxPin, 2));
}

void configure_filters(std::span<const CanAcceptanceFilter> filters) {
  // RM0090 32.7.4: banks are written with FINIT set; each used bank is 32-bit scale,
  // mask mode, assigned to FIFO0. Both words also require IDE = 1 and RTR = 0, so
  // standard and remote frames never reach software.
  const std::uint32_t all_banks = (1U << bxcan::kCan1FilterBanks) - 1U;
  std::uint32_t used = 0;
  for (std::size_t i = 0; i < filters.size(); ++i) used |= 1U << i;
  set_bits(bxcan::kFmr, bxcan::kFmrInit);
  clear_bits(bxcan::kFa1r, all_banks);
  clear_bits(bxcan::kFm1r, used);
  set_bits(bxcan::kFs1r, used);
  clear_bits(bxcan::kFfa1r, used);
  for (std::size_t i = 0; i < filters.size(); ++i) {
    const std::uint32_t bank = bxcan::kFilterBank0 + 8U * static_cast<std::uint32_t>(i);
    reg32(bank) = (filters[i].id << bxcan::kIdExtendedShift) | bxcan::kIdExtended;
    reg32(bank + 4U) = (filters[i].mask << bxcan::kIdExtendedShift) | bxcan::kIdExtended | bxcan::kIdRemote;
  }
  set_bits(bxcan::kFa1r, used);
  clear_bits(bxcan::kFmr, bxcan::kFmrInit);
}

std::uint32_t pack(const std::array<std::uint8_t, 8>& d, std::size_t first) {
  return static_cast<std::uint32_t>(d[first]) | (static_cast<std::uint32_t>(d[first + 1]) << 8) |
         (static_cast<std::uint32_t>(d[first + 2]) << 16) | (static_cast<std::uint32_t>(d[first + 3]) << 24);
}

// RDLR/RDHR hold DATA0 (DATA4) in bits 7:0: the word's little-endian bytes in order. One
// (unaligned: CanFrame::data sits at offset 6) store instead of four byte extractions.
static_assert(std::endian::native == std::endian::little);
void unpack(std::uint32_t word, std::array<std::uint8_t, 8>& d, std::size_t first) {
  std::memcpy(&d[first], &word, sizeof word);
}

}  // namespace

Bxcan1& can1() { return g_can1; }

CanStartResult Bxcan1::start(const CanConfig& config) {
  if (!timing_valid(config.timing)) return CanStartResult::kBadTiming;
  if (!filters_valid(config.filters)) return CanStartResult::kBadFilters;

  set_bits(rcc::kApb1enr, rcc::kApb1enrCan1);
  read_back(rcc::kApb1enr);
  configure_pins();

  // RM0090 32.4.1: leave sleep, request initialisation, wait for INAK (and SLAK clear).
  modify_bits(bxcan::kMcr, bxcan::kMcrSleep, bxcan::kMcrInitRequest);
  if (!wait_until([] { return (reg32(bxcan::kMsr) & (bxcan::kMsrInitAck | bxcan::kMsrSleepAck)) == bxcan::kMsrInitAck; },
                  kMaxPolls)) {
    return CanStartResult::kEnterInitTimeout;
  }
  // ABOM: recover from bus-off by itself (after 128 x 11 recessive bits). TXFP: send in
  // request order, so the newest command never overtakes an older one. RFLM = 0: a full
  // FIFO keeps the newest frame (the freshest state matters most). Retransmission on.
  modify_bits(bxcan::kMcr,
              bxcan::kMcrTimeTriggered | bxcan::kMcrAutoWakeUp | bxcan::kMcrNoAutoRetransmit | bxcan::kMcrRxFifoLocked,
              bxcan::kMcrAutoBusOff | bxcan::kMcrTxFifoPriority);
  const CanBitTiming& t = config.timing;
  reg32(bxcan::kBtr) = field(t.prescaler - 1U, bxcan::kBtrBrpShift, bxcan::kBtrBrpWidth) |
                       field(t.bs1_tq - 1U, bxcan::kBtrTs1Shift, bxcan::kBtrTs1Width) |
                       field(t.bs2_tq - 1U, bxcan::kBtrTs2Shift, bxcan::kBtrTs2Width) |
                       field(t.sjw_tq - 1U, bxcan::kBtrSjwShift, bxcan::kBtrSjwWidth);  // normal mode
  configure_filters(config.filters);

  reg32(bxcan::kIer) = bxcan::kIerFifo0Pending | bxcan::kIerFifo0Overrun;
  nvic_set_priority(nvic::kIrqCan1Rx0, kPriorityCanReceive);
  nvic_enable(nvic::kIrqCan1Rx0);

  clear_bits(bxcan::kMcr, bxcan::kMcrInitRequest);
  const bool joined = wait_until([] { return (reg32(bxcan::kMsr) & bxcan::kMsrInitAck) == 0U; }, kMaxPolls);
  started_.store(true, std::memory_order_release);
  return joined ? CanStartResult::kOk : CanStartResult::kLeaveInitTimeout;
}

bool Bxcan1::try_send(const fc::protocol::CanFrame& frame) {
  const std::uint32_t tsr = started() ? reg32(bxcan::kTsr) : 0U;
  std::uint32_t box = bxcan::kTxMailboxCount;
  if ((tsr & bxcan::kTsrTme0) != 0U) {
    box = 0;
  } else if ((tsr & bxcan::kTsrTme1) != 0U) {
    box = 1;
  } else if ((tsr & bxcan::kTsrTme2) != 0U) {
    box = 2;
  }
  if (box == bxcan::kTxMailboxCount) {
    send_rejections_.store(send_rejections_.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
    return false;
  }
  auto& mailbox = block_at<bxcan::Mailbox>(bxcan::kTxMailbox0 + 0x10U * box);
  mailbox.data_low = pack(frame.data, 0);
  mailbox.data_high = pack(frame.data, 4);
  mailbox.length_time = frame.dlc > 8U ? 8U : frame.dlc;
  // The identifier word goes last: its TXRQ bit hands the mailbox to the hardware.
  mailbox.identifier = frame.extended
                           ? ((frame.id & kExtendedIdMask) << bxcan::kIdExtendedShift) | bxcan::kIdExtended | bxcan::kIdTxRequest
                           : ((frame.id & 0x7FFU) << bxcan::kIdStandardShift) | bxcan::kIdTxRequest;
  return true;
}

bool Bxcan1::try_receive(fc::protocol::CanFrame& frame, std::uint64_t& timestamp_us) {
  std::uint32_t arrival_tick = 0;
  if (!try_receive_stamped(frame, arrival_tick)) return false;
  timestamp_us = ArrivalClock(tick_timer().tick_count(), TickTimer::kPeriodUs).period_start_us(arrival_tick);
  return true;
}

fc::hal::CanBusState Bxcan1::state() const {
  const std::uint32_t esr = reg32(bxcan::kEsr);
  if ((esr & bxcan::kEsrBusOff) != 0U) return fc::hal::CanBusState::kBusOff;
  if ((esr & bxcan::kEsrPassive) != 0U) return fc::hal::CanBusState::kPassive;
  if ((esr & bxcan::kEsrWarning) != 0U) return fc::hal::CanBusState::kWarning;
  return fc::hal::CanBusState::kActive;
}

fc::hal::CanErrorCounters Bxcan1::error_counters() const {
  const std::uint32_t esr = reg32(bxcan::kEsr);
  fc::hal::CanErrorCounters c;
  c.transmit_errors = static_cast<std::uint8_t>(esr >> bxcan::kEsrTecShift);
  c.receive_errors = static_cast<std::uint8_t>(esr >> bxcan::kEsrRecShift);
  c.last_error_code = static_cast<std::uint8_t>((esr >> bxcan::kEsrLecShift) & 0x7U);
  c.receive_overruns = fifo_overruns_.load(std::memory_order_relaxed) + received_.dropped();
  c.transmit_rejections = send_rejections_.load(std::memory_order_relaxed);
  return c;
}

void Bxcan1::on_fifo0_interrupt() {
  if ((reg32(bxcan::kRf0r) & bxcan::kRfrOverrun) != 0U) {
    fifo_overruns_.store(fifo_overruns_.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
    reg32(bxcan::kRf0r) = bxcan::kRfrOverrun;  // rc_w1; the other bits ignore a 0
  }
  const std::uint32_t arrival_tick = tick_timer().tick_count_low();
  const auto& mailbox = block_at<const bxcan::Mailbox>(bxcan::kRxFifo0Mailbox);
  // At most the FIFO's depth per entry; anything newer keeps the interrupt pending.
  for (int i = 0; i < 3 && (reg32(bxcan::kRf0r) & bxcan::kRfrPendingMask) != 0U; ++i) {
    // Straight into the ring's slot (every field); a full ring counts the frame in dropped().
    (void)received_.push_with([&mailbox, arrival_tick](Received& r) {
      const std::uint32_t identifier = mailbox.identifier;
      r.frame.extended = (identifier & bxcan::kIdExtended) != 0U;
      r.frame.id = r.frame.extended ? identifier >> bxcan::kIdExtendedShift : identifier >> bxcan::kIdStandardShift;
      const std::uint32_t dlc = mailbox.length_time & bxcan::kDlcMask;
      r.frame.dlc = static_cast<std::uint8_t>(dlc > 8U ? 8U : dlc);
      unpack(mailbox.data_low, r.frame.data, 0);
      unpack(mailbox.data_high, r.frame.data, 4);
      r.arrival_tick = arrival_tick;
    });
    // Released after the copy (or the refusal): the next frame is in the output mailbox only
    // once RFOM0 has cleared again.
    reg32(bxcan::kRf0r) = bxcan::kRfrRelease;
    (void)wait_until([] { return (reg32(bxcan::kRf0r) & bxcan::kRfrRelease) == 0U; }, kReleasePolls);
  }
}

}  // namespace fc::hal::stm32f405

extern "C" void CAN1_RX0_IRQHandler() { fc::hal::stm32f405::can1().on_fifo0_interrupt(); }
