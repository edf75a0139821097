// What the pre-arm check knows about the ESCs, from their uavcan.equipment.esc.Status
// (firmware/protocol/esc_status_receiver.hpp): per ESC, when its last status arrived and
// whether its error count rose lately. Platform-free, fixed size, no heap; the caller gives
// every time on one clock (fc_node: the tick clock, so lockstep judges ages in plant time).
//
// The rules (firmware/app/README.md "Pre-arm checks", docs/can-protocol.md "esc.Status"):
//  - reporting: every ESC's newest status at most status_timeout_us old (inclusive). The
//    SIL's ESCs report at 10 Hz each; 0.5 s is 5 periods, so 4 statuses in a row may be lost
//    before the check refuses (DroneCAN's own liveness rule for NodeStatus allows 3 periods).
//  - errors steady: no ESC's error_count rose within error_window_us (1 s = 10 reports)
//    before now. A count that goes DOWN means the ESC restarted (the DSDL's error_count
//    resets with it): taken as a rise, since its errors before the restart are unknown. The
//    first status of an ESC sets its baseline (a count from before the flight controller
//    started is history, not a rising count).
//  - in flight, loss_of_reporting(): counted by the caller per transition (reporting -> not)
//    while armed. Deliberately not a failsafe: esc.Status is telemetry; the rotors obey
//    RawCommand, whose own timeout the ESC enforces, and the state shows whether they lift.
//    An ESC that stops reporting but still spins is not a dead rotor: landing on telemetry
//    loss would turn a telemetry fault into a forced landing. It refuses the next arm.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/esc_status.hpp"

namespace fc::app {

struct EscHealthConfig {
  std::uint64_t status_timeout_us = 500'000;
  std::uint64_t error_window_us = 1'000'000;
};

struct EscHealth {
  bool reporting = false;     ///< every ESC within status_timeout_us
  bool errors_steady = false; ///< no rise of any ESC's error count within error_window_us
  std::uint8_t stale_mask = 0;   ///< bit i: ESC i not reporting (never, or too old)
  std::uint8_t rising_mask = 0;  ///< bit i: ESC i's error count rose within the window
};

class EscHealthMonitor {
 public:
  static constexpr std::size_t kEscs = protocol::kEscCount;

  EscHealthMonitor() = default;
  explicit EscHealthMonitor(const EscHealthConfig& config) : config_(config) {}

  /// One accepted status (its esc_index already checked by the receiver) at now_us.
  void on_status(const protocol::EscStatusMessage& m, std::uint64_t now_us) {
    if (m.esc_index >= kEscs) return;  // the receiver refuses these; defined anyway
    Esc& e = escs_[m.esc_index];
    if (e.has_status && m.error_count != e.error_count) {
      e.has_rise = true;
      e.last_rise_us = now_us;
      ++error_rises_;
      if (m.error_count < e.error_count) ++error_count_resets_;
    }
    e.has_status = true;
    e.last_status_us = now_us;
    e.error_count = m.error_count;
    e.rpm = m.rpm;
    ++statuses_[m.esc_index];
  }

  /// The judgement at now_us. A time before an ESC's last status counts as age 0.
  EscHealth evaluate(std::uint64_t now_us) const {
    EscHealth h;
    for (std::size_t i = 0; i < kEscs; ++i) {
      const Esc& e = escs_[i];
      const std::uint64_t age = now_us > e.last_status_us ? now_us - e.last_status_us : 0U;
      if (!e.has_status || age > config_.status_timeout_us) h.stale_mask = static_cast<std::uint8_t>(h.stale_mask | (1U << i));
      const std::uint64_t since_rise = now_us > e.last_rise_us ? now_us - e.last_rise_us : 0U;
      if (e.has_rise && since_rise <= config_.error_window_us) {
        h.rising_mask = static_cast<std::uint8_t>(h.rising_mask | (1U << i));
      }
    }
    h.reporting = h.stale_mask == 0U;
    h.errors_steady = h.rising_mask == 0U;
    return h;
  }

  const EscHealthConfig& config() const { return config_; }
  std::uint32_t statuses(std::size_t esc) const { return esc < kEscs ? statuses_[esc] : 0U; }
  std::uint32_t error_count(std::size_t esc) const { return esc < kEscs ? escs_[esc].error_count : 0U; }
  std::int32_t rpm(std::size_t esc) const { return esc < kEscs ? escs_[esc].rpm : 0; }
  bool has_status(std::size_t esc) const { return esc < kEscs && escs_[esc].has_status; }
  std::uint32_t error_rises() const { return error_rises_; }
  std::uint32_t error_count_resets() const { return error_count_resets_; }

 private:
  struct Esc {
    bool has_status = false;
    std::uint64_t last_status_us = 0;
    std::uint32_t error_count = 0;
    std::int32_t rpm = 0;
    bool has_rise = false;
    std::uint64_t last_rise_us = 0;
  };
  EscHealthConfig config_{};
  std::array<Esc, kEscs> escs_{};
  std::array<std::uint32_t, kEscs> statuses_{};
  std::uint32_t error_rises_ = 0, error_count_resets_ = 0;
};

}  // namespace fc::app
