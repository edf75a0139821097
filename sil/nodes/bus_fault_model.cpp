#include "sil/nodes/bus_fault_model.hpp"

namespace sil {

std::uint8_t truncated_length(const fc::protocol::CanAnyFrame& frame) {
  if (frame.length == 0) return 0;
  if (!frame.fd) return static_cast<std::uint8_t>(frame.length - 1U);
  std::uint8_t n = static_cast<std::uint8_t>(frame.length - 1U);
  while (n > 0 && !fc::protocol::is_valid_fd_length(n)) --n;
  return n;
}

FrameDecision BusFaultModel::decide(fc::protocol::CanAnyFrame& frame, BusFaultCounters& c) {
  // Every draw happens for every frame, in this order, so enabling one fault does not
  // shift the random sequence of another.
  const double u_drop = uniform(), u_burst = uniform(), u_dup = uniform(), u_reorder = uniform();
  const double u_payload = uniform(), u_tail = uniform(), u_truncate = uniform(), u_jitter = uniform();
  const std::uint32_t payload_bit = below(8U * (frame.length > 1 ? frame.length - 1U : 1U));
  const std::uint32_t tail_bit = below(8U);

  FrameDecision d;
  if (burst_left_ > 0) {
    --burst_left_;
    ++c.burst_dropped;
    d.fate = FrameFate::kBurstDrop;
    return d;
  }
  if (rates_.burst_length > 0 && u_burst < rates_.burst_start) {
    burst_left_ = rates_.burst_length - 1U;
    ++c.burst_dropped;
    d.fate = FrameFate::kBurstDrop;
    return d;
  }
  if (u_drop < rates_.drop) {
    ++c.dropped;
    d.fate = FrameFate::kDrop;
    return d;
  }
  if (u_truncate < rates_.truncate && frame.length > 0) {
    frame.length = truncated_length(frame);
    ++c.truncated;
  }
  if (u_payload < rates_.corrupt_payload && frame.length > 1) {
    frame.data[payload_bit / 8U] = static_cast<std::uint8_t>(frame.data[payload_bit / 8U] ^ (1U << (payload_bit % 8U)));
    ++c.corrupted_payload;
  }
  if (u_tail < rates_.corrupt_tail && frame.length > 0) {
    frame.data[frame.length - 1U] = static_cast<std::uint8_t>(frame.data[frame.length - 1U] ^ (1U << tail_bit));
    ++c.corrupted_tail;
  }
  d.duplicate = u_dup < rates_.duplicate;
  d.reorder = u_reorder < rates_.reorder;
  d.delay_us = rates_.delay_us + static_cast<std::uint32_t>(u_jitter * (static_cast<double>(rates_.jitter_us) + 1.0));
  if (d.delay_us > rates_.delay_us + rates_.jitter_us) d.delay_us = rates_.delay_us + rates_.jitter_us;
  return d;
}

}  // namespace sil
