// The fault model of can_fault_bridge: what happens to one frame on its way between the
// flight controller's and the plant's interfaces (docs/reliability.md, "Faults on the bus").
//
// Decisions come from a seeded 64-bit Mersenne twister per direction, drawn in a fixed
// order for every frame (whether or not a fault is enabled), so the same seed and the
// same frame sequence give the same faults. Time enters only through the windows (silent
// bus, babbling node) and the delay, given by the caller.
#pragma once

#include <cstdint>
#include <random>

#include "firmware/protocol/can_frame.hpp"

namespace sil {

/// Fault rates and windows of one direction (probabilities per frame, 0..1).
struct BusFaultRates {
  double drop = 0.0;             ///< independent loss
  double burst_start = 0.0;      ///< probability that a burst of burst_length lost frames starts
  std::uint32_t burst_length = 0;
  double duplicate = 0.0;        ///< delivered twice
  double reorder = 0.0;          ///< held back and delivered after the next frame
  double corrupt_payload = 0.0;  ///< one random bit flipped in the data bytes before the tail byte
  double corrupt_tail = 0.0;     ///< one random bit flipped in the tail byte (the last data byte)
  double truncate = 0.0;         ///< last data byte removed (CAN FD: down to the next valid length)
  std::uint32_t delay_us = 0;    ///< every frame delayed by this much
  std::uint32_t jitter_us = 0;   ///< plus uniform [0, jitter_us]; order kept (one FIFO)
};

/// The bus-wide windows (both directions), in microseconds since the first frame.
struct BusFaultWindows {
  std::uint64_t silence_start_us = 0, silence_length_us = 0;  ///< every frame lost
  std::uint64_t babble_start_us = 0, babble_length_us = 0;    ///< a node floods babble_id
  std::uint32_t babble_id = 0;                                ///< 29-bit
  std::uint32_t babble_period_us = 0;                         ///< one babble frame each period
  bool silent_at(std::uint64_t t_us) const {
    return silence_length_us > 0 && t_us >= silence_start_us && t_us < silence_start_us + silence_length_us;
  }
  bool babbling_at(std::uint64_t t_us) const {
    return babble_length_us > 0 && babble_period_us > 0 && t_us >= babble_start_us &&
           t_us < babble_start_us + babble_length_us;
  }
};

/// What happened to the frames of one direction (every frame received counts once in
/// `received`; `forwarded` counts the frames sent on, duplicates included).
struct BusFaultCounters {
  std::uint64_t received = 0, forwarded = 0;
  std::uint64_t dropped = 0, burst_dropped = 0, silenced = 0, starved = 0;
  std::uint64_t duplicated = 0, reordered = 0, corrupted_payload = 0, corrupted_tail = 0, truncated = 0;
  std::uint64_t delayed = 0, queue_full = 0, send_failures = 0;
  std::uint64_t max_delay_us = 0, total_delay_us = 0;
};

enum class FrameFate : std::uint8_t { kForward, kDrop, kBurstDrop };

/// One frame's decision. `frame` is modified in place (corruption, truncation).
struct FrameDecision {
  FrameFate fate = FrameFate::kForward;
  bool duplicate = false;
  bool reorder = false;
  std::uint32_t delay_us = 0;
};

class BusFaultModel {
 public:
  BusFaultModel(const BusFaultRates& rates, std::uint64_t seed) : rates_(rates), rng_(seed) {}

  FrameDecision decide(fc::protocol::CanAnyFrame& frame, BusFaultCounters& c);

  const BusFaultRates& rates() const { return rates_; }

 private:
  /// Uniform in [0, 1) from the top 53 bits (std::uniform_real_distribution is not the same
  /// on every standard library; this is).
  double uniform() { return static_cast<double>(rng_() >> 11U) * 0x1.0p-53; }
  std::uint32_t below(std::uint32_t n) { return n == 0 ? 0U : static_cast<std::uint32_t>(rng_() % n); }

  BusFaultRates rates_;
  std::mt19937_64 rng_;
  std::uint32_t burst_left_ = 0;
};

/// The largest valid CAN FD data length below `length` (classic: length - 1).
std::uint8_t truncated_length(const fc::protocol::CanAnyFrame& frame);

}  // namespace sil
