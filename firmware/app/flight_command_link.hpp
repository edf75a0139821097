// The ground station's command link of the flight application, shared by fc_node
// (linux/commanded_program.hpp) and the STM32F405 image (stm32f405/flight_loops.cpp):
// ppcfc.FlightCommand frames -> the receiver's checks (firmware/protocol/flight_command.hpp,
// refusals counted per reason) -> a queue of accepted commands -> at most one command per
// 1 kHz tick for the mode machine, and the link's age (FlightModeInputs::has_link, link_time_us).
//
// The rules (firmware/app/README.md "Commands on the bus"):
//  - a kill clears the queue and goes first, so it is judged on the first tick after its
//    frame arrived (nothing queued before a kill is still wanted);
//  - a full queue keeps the oldest (commands are judged in the order sent) and counts the
//    overflow;
//  - every message taken (a heartbeat, kind none, included) refreshes the link at the tick's
//    clock when it is taken, not at its receive time: in lockstep the tick's clock is the
//    plant's sample clock, like the state's; heartbeats before a command only refresh it.
// Platform-free, fixed size, no heap. One context: offer_frame() and take() from the same
// thread or interrupt (fc_node's loop; the image's 1 kHz drain and tick).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/flight_command_from_bus.hpp"
#include "firmware/app/flight_mode.hpp"
#include "firmware/protocol/flight_command.hpp"

namespace fc::app {

template <typename T>
class FlightCommandLink {
 public:
  static constexpr std::size_t kQueueCapacity = 8;

  /// A command the mode machine is to judge this tick (kind none: nothing to judge).
  struct Taken {
    FlightCommand<T> command{};
    std::uint64_t received_us = 0;  ///< the frame's receive time (the caller's receive clock)
  };

  /// A message frame of FlightCommand's data type (the frames this link judges).
  static bool is_flight_command_frame(const protocol::CanFrame& frame) {
    const protocol::CanIdFields id = protocol::decode_can_id(frame.id);
    return frame.extended && id.fits_29_bits && !id.service_not_message &&
           id.data_type_id == protocol::kFlightCommandDataTypeId;
  }

  /// A frame with the FlightCommand's data type: decoded (refusals counted per reason) and,
  /// if accepted, queued. False for a frame of another type (not ours to judge).
  bool offer_frame(const protocol::CanFrame& frame, std::uint64_t received_us) {
    if (!is_flight_command_frame(frame)) return false;
    protocol::FlightCommandMessage m;
    if (!receiver_.accept(frame, received_us, m)) return true;
    Taken p;
    p.command = to_flight_command<T>(m);
    p.received_us = received_us;
    if (p.command.kind == CommandKind::kKill) {
      count_ = 0;
      head_ = 0;
    }
    if (count_ == queue_.size()) {
      ++queue_overflows_;
      return true;
    }
    queue_[(head_ + count_) % queue_.size()] = p;
    ++count_;
    return true;
  }

  /// This tick's command (kind none if the queue holds none); every message taken refreshes
  /// the link at now_us.
  Taken take(std::uint64_t now_us) {
    while (count_ > 0) {
      Taken p = queue_[head_];
      head_ = (head_ + 1) % queue_.size();
      --count_;
      has_link_ = true;
      link_time_us_ = now_us;
      if (p.command.kind == CommandKind::kNone) {
        ++heartbeats_;
        continue;
      }
      return p;
    }
    return Taken{};
  }

  bool has_link() const { return has_link_; }
  std::uint64_t link_time_us() const { return link_time_us_; }
  bool has_pending_command() const { return count_ > 0; }
  std::uint32_t heartbeats() const { return heartbeats_; }
  std::uint32_t queue_overflows() const { return queue_overflows_; }
  const protocol::FlightCommandReceiver& receiver() const { return receiver_; }

 private:
  protocol::FlightCommandReceiver receiver_{protocol::kFlightControllerNodeId, protocol::kGroundStationNodeId};
  std::array<Taken, kQueueCapacity> queue_{};
  std::size_t head_ = 0, count_ = 0;
  std::uint32_t queue_overflows_ = 0, heartbeats_ = 0;
  bool has_link_ = false;
  std::uint64_t link_time_us_ = 0;
};

}  // namespace fc::app
