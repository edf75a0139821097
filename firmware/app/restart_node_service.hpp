// The node's answer to uavcan.protocol.RestartNode (firmware/protocol/restart_node.hpp):
// platform-free judging, frames in, one response frame out; the caller restarts.
//
//   not one single frame of 5 bytes, or anonymous
//     (the decoder's kMalformed):                   not answered, counted (malformed)
//   from a node that is not an allowed client (parameter_service.hpp's rule: the ground
//     station, node 100):                           not answered, counted (unknown_source)
//   magic number other than 0xACCE551B1E:           ok = false, counted (refused_bad_magic)
//   armed (any mode but disarmed):                  ok = false, counted (refused_armed): a
//                                                   restart in the air stops the rotors
//   otherwise:                                      ok = true (accepted); the caller sends the
//                                                   response, then restarts.
// Checked in that order (as tests/fuzz/fuzz_esc_status_receiver.cpp asserts): a malformed
// frame from an unknown node counts as malformed, a wrong magic while armed as bad magic.
#pragma once

#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/restart_node.hpp"
#include "firmware/protocol/service_transfer.hpp"

namespace fc::app {

struct RestartNodeCounters {
  std::uint32_t accepted = 0;
  std::uint32_t refused_armed = 0;
  std::uint32_t refused_bad_magic = 0;
  std::uint32_t unknown_source = 0;
  std::uint32_t malformed = 0;
};

enum class RestartDecision : std::uint8_t {
  kNotMine,  ///< not a RestartNode request to this node
  kIgnored,  ///< unknown source or malformed: nothing to send
  kRefused,  ///< send `response` (ok = false)
  kAccepted, ///< send `response` (ok = true), then restart
};

class RestartNodeService {
 public:
  RestartNodeService(std::uint8_t own_node_id, const protocol::AllowedClients& clients)
      : own_node_id_(own_node_id), clients_(clients) {}

  RestartDecision handle(const protocol::CanFrame& frame, bool armed, protocol::CanFrame& response) {
    protocol::RestartNodeRequest r;
    switch (protocol::decode_restart_node_request(frame, own_node_id_, r)) {
      case protocol::RestartRequestDecode::kNotRestartRequest: return RestartDecision::kNotMine;
      case protocol::RestartRequestDecode::kMalformed: ++counters_.malformed; return RestartDecision::kIgnored;
      case protocol::RestartRequestDecode::kOk: break;
    }
    if (!clients_.contains(r.id.source_node_id)) {
      ++counters_.unknown_source;
      return RestartDecision::kIgnored;
    }
    bool ok = false;
    if (r.magic != protocol::kRestartNodeMagic) {
      ++counters_.refused_bad_magic;
    } else if (armed) {
      ++counters_.refused_armed;
    } else {
      ++counters_.accepted;
      ok = true;
    }
    response = protocol::encode_restart_node_response(r, own_node_id_, ok);
    return ok ? RestartDecision::kAccepted : RestartDecision::kRefused;
  }

  const RestartNodeCounters& counters() const { return counters_; }

 private:
  std::uint8_t own_node_id_;
  protocol::AllowedClients clients_;
  RestartNodeCounters counters_{};
};

}  // namespace fc::app
