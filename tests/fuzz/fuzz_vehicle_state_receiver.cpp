// The classic three-frame vehicle-state receiver (firmware/protocol/vehicle_state_receiver.hpp),
// float and double side by side, on a stream of arbitrary frames (frame_stream.hpp).
//
// Invariants, after every frame:
//   - a rejection (accept() false) leaves the stored sample, its time stamp, transfer ID
//     and has_state() untouched, and does not count as accepted;
//   - an acceptance counts exactly one more accepted transfer, and the sample is finite
//     and inside the layout's ranges (vehicle_state_layout.hpp);
//   - the float and the double receiver take the same decisions (same counters);
//   - no counter decreases; one frame adds 0, 1 or 2 to accepted + rejected() (its own
//     verdict, and the open transfer it ends);
//   - frame accounting (check_frame_accounting, frame_stream.hpp): every frame fed is
//     counted on its own, or belongs to a transfer that was counted (3 frames for accepted /
//     bad CRC / transfer-ID / invalid-value, 1-2 for a missing frame or timeout, 1-3 for a
//     malformed one), or to the open transfer (0-2 frames).
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include "firmware/protocol/vehicle_state_message.hpp"
#include "firmware/protocol/vehicle_state_receiver.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;

template <typename T>
void check_in_layout_ranges(const fc::VehicleState<T>& s) {
  const double pi = std::numbers::pi;
  for (std::size_t i = 0; i < 3; ++i) {
    FUZZ_CHECK(std::isfinite(s.position_m[i]) && std::fabs(double(s.position_m[i])) <= 16.0);
    FUZZ_CHECK(std::isfinite(s.velocity_m_s[i]) && std::fabs(double(s.velocity_m_s[i])) <= 8.0);
    FUZZ_CHECK(std::isfinite(s.body_rate_rad_s[i]) && std::fabs(double(s.body_rate_rad_s[i])) <= 16.0);
    FUZZ_CHECK(std::isfinite(s.euler_rad[i]));
  }
  FUZZ_CHECK(std::fabs(double(s.euler_rad[0])) <= pi / 2 + 1e-6 && std::fabs(double(s.euler_rad[1])) <= pi / 2 + 1e-6);
  FUZZ_CHECK(std::fabs(double(s.euler_rad[2])) <= pi + 1e-6);
}

template <typename T>
bool same_state(const fc::VehicleState<T>& a, const fc::VehicleState<T>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_counters(const ReceiverCounters& a, const ReceiverCounters& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool none_decreased(const ReceiverCounters& before, const ReceiverCounters& after) {
  constexpr std::size_t n = sizeof(ReceiverCounters) / sizeof(std::uint32_t);
  std::array<std::uint32_t, n> b{}, a{};
  std::memcpy(b.data(), &before, sizeof before);
  std::memcpy(a.data(), &after, sizeof after);
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] < b[i]) return false;
  }
  return true;
}

template <typename T>
struct Snapshot {
  fc::VehicleState<T> state;
  std::uint64_t timestamp_us;
  std::uint8_t transfer_id;
  bool has_state;
  explicit Snapshot(const BasicVehicleStateReceiver<T>& rx)
      : state(rx.latest_state()), timestamp_us(rx.latest_timestamp_us()), transfer_id(rx.latest_transfer_id()),
        has_state(rx.has_state()) {}
  bool operator==(const Snapshot& o) const {
    return same_state(state, o.state) && timestamp_us == o.timestamp_us && transfer_id == o.transfer_id &&
           has_state == o.has_state;
  }
};

template <typename T>
bool feed(BasicVehicleStateReceiver<T>& rx, const CanFrame& frame, std::uint64_t t_us) {
  const Snapshot<T> before(rx);
  const ReceiverCounters counters_before = rx.counters();
  const bool accepted = rx.accept(frame, t_us);
  const ReceiverCounters& c = rx.counters();
  FUZZ_CHECK(none_decreased(counters_before, c));
  const std::uint32_t verdicts_before = counters_before.accepted + counters_before.rejected();
  const std::uint32_t verdicts = c.accepted + c.rejected();
  FUZZ_CHECK(verdicts - verdicts_before <= 2U);
  if (accepted) {
    FUZZ_CHECK(c.accepted == counters_before.accepted + 1U);
    FUZZ_CHECK(rx.has_state() && rx.latest_timestamp_us() == t_us);
    check_in_layout_ranges(rx.latest_state());
  } else {
    FUZZ_CHECK(c.accepted == counters_before.accepted);
    FUZZ_CHECK(Snapshot<T>(rx) == before);
  }
  return accepted;
}

fc::fuzz::TransferVerdicts verdicts(const ReceiverCounters& c) {
  fc::fuzz::TransferVerdicts v;
  v.own = std::uint64_t{c.not_extended} + c.unknown_id + c.wrong_source_node + c.wrong_dlc + c.missing_start +
          c.wrong_toggle;
  v.whole = std::uint64_t{c.accepted} + c.bad_crc + c.duplicate_transfer_id + c.stale_transfer_id + c.invalid_value;
  v.dropped_short = std::uint64_t{c.missing_frame} + c.transfer_timeout;
  v.malformed = c.malformed_transfer;
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  // A short transfer timeout sometimes, the default otherwise.
  VehicleStateReceiverConfig config;
  const auto config_byte = in.take<std::uint8_t>();
  if ((config_byte & 1U) != 0) config.transfer_timeout_us = 100U * (config_byte >> 1U);
  if ((config_byte & 0x80U) != 0) config.transfer_id_timeout_us = 0;
  BasicVehicleStateReceiver<float> rx_float(config);
  BasicVehicleStateReceiver<double> rx_double(config);
  fc::fuzz::FrameStream stream(in, fc::fuzz::kClassicData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    const CanFrame frame = fc::fuzz::classic_frame(sf);
    const bool a = feed(rx_float, frame, sf.time_us);
    const bool b = feed(rx_double, frame, sf.time_us);
    FUZZ_CHECK(a == b);
    FUZZ_CHECK(same_counters(rx_float.counters(), rx_double.counters()));
    fc::fuzz::check_frame_accounting(stream.frames(), verdicts(rx_double.counters()), kVehicleStateFrameCount);
  }
  return 0;
}
