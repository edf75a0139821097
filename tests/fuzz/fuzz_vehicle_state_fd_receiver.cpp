// The single-frame CAN FD vehicle-state receiver (firmware/protocol/vehicle_state_fd.hpp),
// float and double side by side, on a stream of arbitrary frames of either format.
//
// Invariants, after every frame:
//   - every frame adds exactly one to accepted + rejected() (one verdict per frame);
//   - a rejection leaves the stored sample, its times, transfer ID and has_state() untouched;
//   - an acceptance stores a sample that is finite and inside VehicleStateFdLimits, and the
//     frame was a 64-byte FD frame; repeated_samples never exceeds accepted;
//   - latest_invalid_sample() is present only after a frame rejected for an invalid value;
//   - the float and the double receiver take the same decisions (same counters);
//   - an accepted frame carries a valid frame CRC, and a frame counted as bad_crc an
//     invalid one (judged by reseal_vehicle_state_fd, the encoder's side);
//   - inside the transfer-ID window an accepted sample time is neither behind the last
//     accepted one nor ahead of it by more than the receive time elapsed + the margin, and
//     so is a recorded latest_invalid_sample();
//   - round trip: re-encoding an accepted sample (encode_vehicle_state_fd) with its sample
//     time and transfer ID gives a frame the receiver decodes to the same values.
#include <cmath>
#include <cstring>

#include "firmware/protocol/vehicle_state_fd.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;

template <typename T>
void check_in_limits(const fc::VehicleState<T>& s) {
  using L = VehicleStateFdLimits;
  // The limits are checked on the float32 on the wire: float(limit) may exceed the double limit.
  const auto within = [](T v, double limit) {
    return std::isfinite(v) && std::fabs(double(v)) <= double(static_cast<float>(limit));
  };
  for (std::size_t i = 0; i < 3; ++i) {
    FUZZ_CHECK(within(s.position_m[i], L::kPositionM));
    FUZZ_CHECK(within(s.velocity_m_s[i], L::kVelocityMS));
    FUZZ_CHECK(within(s.body_rate_rad_s[i], L::kBodyRateRadS));
  }
  FUZZ_CHECK(within(s.euler_rad[0], L::kRollPitchRad) && within(s.euler_rad[1], L::kRollPitchRad));
  FUZZ_CHECK(within(s.euler_rad[2], L::kYawRad));
}

bool same_counters(const VehicleStateFdReceiverCounters& a, const VehicleStateFdReceiverCounters& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template <typename T>
struct Snapshot {
  fc::VehicleState<T> state;
  std::uint64_t receive_us, sample_us;
  std::uint8_t transfer_id;
  bool has_state;
  explicit Snapshot(const BasicVehicleStateFdReceiver<T>& rx)
      : state(rx.latest_state()), receive_us(rx.latest_timestamp_us()), sample_us(rx.latest_sample_time_us()),
        transfer_id(rx.latest_transfer_id()), has_state(rx.has_state()) {}
  bool operator==(const Snapshot& o) const {
    return std::memcmp(&state, &o.state, sizeof state) == 0 && receive_us == o.receive_us && sample_us == o.sample_us &&
           transfer_id == o.transfer_id && has_state == o.has_state;
  }
};

bool crc_valid(const CanAnyFrame& frame) {
  CanAnyFrame sealed = frame;
  reseal_vehicle_state_fd(sealed);
  return sealed.data == frame.data;
}

/// The sample-time rules, for a sample time the receiver took (or recorded as invalid).
template <typename T>
bool sample_time_plausible(const Snapshot<T>& before, std::uint32_t window_us, std::uint64_t sample_us,
                           std::uint64_t t_us) {
  if (!before.has_state || t_us - before.receive_us >= window_us) return true;
  return sample_us >= before.sample_us &&
         sample_us - before.sample_us <= (t_us - before.receive_us) + kVehicleStateFdSampleTimeAheadMarginUs;
}

template <typename T>
bool feed(BasicVehicleStateFdReceiver<T>& rx, const CanAnyFrame& frame, std::uint64_t t_us, std::uint32_t window_us) {
  const Snapshot<T> before(rx);
  const VehicleStateFdReceiverCounters cb = rx.counters();
  const bool accepted = rx.accept(frame, t_us);
  const VehicleStateFdReceiverCounters& c = rx.counters();
  if (c.bad_crc != cb.bad_crc) FUZZ_CHECK(frame.length == kVehicleStateFdLength && !crc_valid(frame));
  if (rx.latest_invalid_sample().present) {
    FUZZ_CHECK(sample_time_plausible(before, window_us, rx.latest_invalid_sample().sample_time_us, t_us));
  }
  FUZZ_CHECK(c.accepted + c.rejected() == cb.accepted + cb.rejected() + 1U);
  FUZZ_CHECK(c.repeated_samples <= c.accepted);
  FUZZ_CHECK(!rx.latest_invalid_sample().present || c.invalid_value == cb.invalid_value + 1U);
  if (accepted) {
    FUZZ_CHECK(c.accepted == cb.accepted + 1U);
    FUZZ_CHECK(frame.fd && frame.extended && frame.length == kVehicleStateFdLength);
    FUZZ_CHECK(crc_valid(frame));
    FUZZ_CHECK(sample_time_plausible(before, window_us, rx.latest_sample_time_us(), t_us));
    FUZZ_CHECK(rx.has_state() && rx.latest_timestamp_us() == t_us);
    check_in_limits(rx.latest_state());
  } else {
    FUZZ_CHECK(c.accepted == cb.accepted);
    FUZZ_CHECK(Snapshot<T>(rx) == before);
  }
  return accepted;
}

void check_round_trip(const BasicVehicleStateFdReceiver<double>& rx) {
  const fc::VehicleState<double> s = rx.latest_state();
  CanAnyFrame again;
  VehicleStateFdEncodeReport report;
  FUZZ_CHECK(encode_vehicle_state_fd(s, rx.latest_sample_time_us(), rx.latest_transfer_id(), kPlantNodeId, again, &report));
  FUZZ_CHECK(!report.sample_time_clamped);
  // The sender checks in double: a float32 just past a double limit (float(pi/2) > pi/2)
  // is sent as invalid, and only such a value.
  using L = VehicleStateFdLimits;
  const double limits[12] = {L::kPositionM,    L::kPositionM,    L::kPositionM,  L::kVelocityMS,
                             L::kVelocityMS,   L::kVelocityMS,   L::kRollPitchRad, L::kRollPitchRad,
                             L::kYawRad,       L::kBodyRateRadS, L::kBodyRateRadS, L::kBodyRateRadS};
  const double values[12] = {s.position_m[0],   s.position_m[1],   s.position_m[2],   s.velocity_m_s[0],
                             s.velocity_m_s[1], s.velocity_m_s[2], s.euler_rad[0],    s.euler_rad[1],
                             s.euler_rad[2],    s.body_rate_rad_s[0], s.body_rate_rad_s[1], s.body_rate_rad_s[2]};
  for (unsigned i = 0; i < 12; ++i) {
    const bool flagged = (report.invalid_field_mask >> i & 1U) != 0;
    if (i == 8) continue;  // yaw is re-wrapped first
    FUZZ_CHECK(flagged == (std::fabs(values[i]) > limits[i]));
  }
  if (report.invalid_field_mask != 0) return;
  BasicVehicleStateFdReceiver<double> fresh;
  FUZZ_CHECK(fresh.accept(again, 0));
  FUZZ_CHECK(fresh.latest_sample_time_us() == rx.latest_sample_time_us());
  const fc::VehicleState<double> t = fresh.latest_state();
  // Angles are re-wrapped by the encoder: equal up to the wrap of +-pi.
  for (std::size_t i = 0; i < 3; ++i) {
    FUZZ_CHECK(t.position_m[i] == s.position_m[i] && t.velocity_m_s[i] == s.velocity_m_s[i]);
    FUZZ_CHECK(t.body_rate_rad_s[i] == s.body_rate_rad_s[i]);
    FUZZ_CHECK(t.euler_rad[i] == s.euler_rad[i] || std::fabs(std::fabs(t.euler_rad[i]) - 3.14159265358979) < 1e-6);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  VehicleStateFdReceiverConfig config;
  if (in.take_bool()) config.transfer_id_timeout_us = in.take<std::uint16_t>();
  // With a random frame CRC almost nothing gets past bad_crc: in this mode every 64-byte
  // frame gets its CRC rewritten first, so the fuzzer reaches the value and sample-time
  // checks behind it (the other mode keeps the CRC check itself under test).
  const bool reseal = in.take_bool();
  BasicVehicleStateFdReceiver<float> rx_float(config);
  BasicVehicleStateFdReceiver<double> rx_double(config);
  fc::fuzz::FrameStream stream(in, fc::fuzz::kFdData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    if (reseal) reseal_vehicle_state_fd(sf.frame);
    const bool a = feed(rx_float, sf.frame, sf.time_us, config.transfer_id_timeout_us);
    const bool b = feed(rx_double, sf.frame, sf.time_us, config.transfer_id_timeout_us);
    FUZZ_CHECK(a == b);
    FUZZ_CHECK(same_counters(rx_float.counters(), rx_double.counters()));
    if (b) check_round_trip(rx_double);
  }
  return 0;
}
