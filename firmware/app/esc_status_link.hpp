// The ESCs' uavcan.equipment.esc.Status as the pre-arm check sees it, shared by fc_node
// (linux/commanded_program.hpp) and the STM32F405 image: frames of esc.Status's data type
// -> the reassembling receiver (firmware/protocol/esc_status_receiver.hpp, refusals counted
// per reason) -> the health monitor (esc_health_monitor.hpp) at the tick's clock.
// Platform-free, fixed size, no heap; one context (the caller's receive and tick path).
#pragma once

#include <cstdint>

#include "firmware/app/esc_health_monitor.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/esc_status_receiver.hpp"

namespace fc::app {

class EscStatusLink {
 public:
  /// A frame with esc.Status's data type: reassembled (the receiver's clock is the frame's
  /// receive time); a complete status updates the monitor at now_us (the tick clock, on which
  /// evaluate() judges ages). False for a frame of another type.
  bool offer_frame(const protocol::CanFrame& frame, std::uint64_t received_us, std::uint64_t now_us) {
    const protocol::CanIdFields id = protocol::decode_can_id(frame.id);
    if (!frame.extended || !id.fits_29_bits || id.service_not_message || id.data_type_id != protocol::kEscStatusDataTypeId) {
      return false;
    }
    protocol::EscStatusMessage m;
    if (receiver_.accept(frame, received_us, m)) monitor_.on_status(m, now_us);
    return true;
  }

  EscHealth evaluate(std::uint64_t now_us) const { return monitor_.evaluate(now_us); }

  /// A node restart: the ESC knowledge (per-ESC freshness and error counts) starts again; the
  /// receiver's frame counters stay (they count the whole process).
  void restart_monitor() { monitor_ = EscHealthMonitor{}; }

  const protocol::EscStatusReceiver& receiver() const { return receiver_; }
  const EscHealthMonitor& monitor() const { return monitor_; }

 private:
  protocol::EscStatusReceiver receiver_{};
  EscHealthMonitor monitor_{};
};

}  // namespace fc::app
