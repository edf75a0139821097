// can_inject: hostile and malformed traffic for the SIL's bad-input tests (tests/sil, case c).
// Prints, as JSON, what it sent.
//
//   can_inject --scenario accounting [--interface vcan0] [--count N]
//   can_inject --scenario flight     [--interface vcan0] [--junk N]
//
// accounting: the injector is the ONLY source of vehicle state on the bus (no plant). Each
//   of N rounds sends, in one sendmmsg per format, a sequence of valid and invalid state
//   messages of both formats, built relative to the transfer IDs and sample times it sent
//   itself, so every reason of both receivers is exercised (an FD flight controller hears
//   only the FD ones, a classic one only the classic ones: kernel filters):
//     FD:      valid, duplicate transfer ID, stale transfer ID, a classic frame with the FD
//              ID, a 48-byte frame, a frame whose tail byte is not a single frame, NaN,
//              out of range, sample time backwards, a repeated sample (valid, same time)
//     classic: valid, wrong DLC, bad CRC, missing middle frame, wrong toggle, NaN, out of
//              range, duplicate and stale transfer IDs, an FD frame with the classic ID
//              (which the kernel does not deliver to a classic-only socket), valid
//   The same frames are fed to a local copy of each receiver (the protocol layer's, with
//   the flight controller's configuration, all at one receive time: the frames of a round
//   leave in one call), whose counters are printed as "expected": what the flight
//   controller must count when SocketCAN delivers every frame, in order, and nothing else.
// flight: during a SIL flight (the plant is the state source): --junk CAN FD frames with
//   the FD state's ID and random payload (never a single-frame tail byte), classic frames
//   with the FD state's ID, and frames the kernel filter must drop (11-bit, other data
//   types, the state from another node).
#include <time.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "hal/linux/command_line.hpp"
#include "hal/linux/socketcan_bus.hpp"

namespace {
using fc::protocol::CanAnyFrame;
using fc::protocol::CanFrame;

constexpr std::uint8_t kPlant = fc::protocol::kPlantNodeId;
// The lockstep flight controller's classic transfer timeout (fc_node: the state timeout).
constexpr std::uint32_t kClassicTransferTimeoutUs = 50'000;

void sleep_ms(int ms) {
  timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1'000'000L};
  ::nanosleep(&ts, nullptr);
}

fc::VehicleState<double> hover_state(int round) {
  fc::VehicleState<double> s;
  s.position_m = {0.5 + 0.01 * round, -0.25, -1.0};
  s.velocity_m_s = {0.1, 0.0, -0.05};
  s.euler_rad = {0.02, -0.01, 0.3};
  s.body_rate_rad_s = {0.1, -0.2, 0.05};
  return s;
}

// A batch of frames of one round, and what a receiver makes of them.
struct Batch {
  std::array<CanAnyFrame, 32> frames{};
  std::size_t count = 0;
  void add(const CanAnyFrame& f) {
    if (count < frames.size()) frames[count++] = f;
  }
  void add(const CanFrame& f) { add(fc::protocol::to_any(f)); }
};

CanAnyFrame fd_state(const fc::VehicleState<double>& s, std::uint64_t sample_us, std::uint8_t tid) {
  CanAnyFrame f;
  fc::protocol::encode_vehicle_state_fd(s, sample_us, tid, kPlant, f);
  return f;
}

// One round of FD cases after the last accepted (tid, sample time).
void fd_round(Batch& b, int round, std::uint8_t& tid, std::uint64_t& sample_us) {
  const fc::VehicleState<double> s = hover_state(round);
  tid = fc::protocol::next_transfer_id(tid);
  sample_us += 1000;
  b.add(fd_state(s, sample_us, tid));                                              // valid
  b.add(fd_state(s, sample_us + 1000, tid));                                       // duplicate transfer ID
  b.add(fd_state(s, sample_us + 1000, static_cast<std::uint8_t>((tid + 27U) & 31U)));  // stale (5 behind)
  CanFrame classic;                                                                // a classic frame with the FD ID
  const CanAnyFrame valid_next = fd_state(s, sample_us + 1000, fc::protocol::next_transfer_id(tid));
  classic.id = valid_next.id;
  classic.dlc = 8;
  for (std::size_t i = 0; i < 8; ++i) classic.data[i] = valid_next.data[i];
  b.add(classic);
  CanAnyFrame short_frame = valid_next;                                            // 48 bytes
  short_frame.length = 48;
  b.add(short_frame);
  CanAnyFrame toggled = valid_next;                                                // tail byte: toggle 1
  toggled.data[63] = static_cast<std::uint8_t>(toggled.data[63] | 0x20U);
  b.add(toggled);
  const std::uint8_t next = fc::protocol::next_transfer_id(tid);
  fc::VehicleState<double> bad = s;
  bad.position_m[0] = std::numeric_limits<double>::quiet_NaN();
  b.add(fd_state(bad, sample_us + 1000, next));                                    // NaN
  // Out of range but finite on the wire (the encoder would send NaN): x = 2000 m.
  CanAnyFrame far = fd_state(s, sample_us + 1000, next);
  const auto x_bits = std::bit_cast<std::uint32_t>(static_cast<float>(2.0 * fc::protocol::VehicleStateFdLimits::kPositionM));
  for (std::size_t k = 0; k < 4; ++k) far.data[7 + k] = static_cast<std::uint8_t>(x_bits >> (8U * k));
  fc::protocol::reseal_vehicle_state_fd(far);  // a valid CRC: judged on its value
  b.add(far);                                                                      // out of range
  CanAnyFrame flipped = fd_state(s, sample_us + 1000, next);
  flipped.data[6] ^= 0x80U;                                                        // sample time + 2^55 us:
  b.add(flipped);                                                                  // bad CRC
  b.add(fd_state(s, sample_us + 1'000'000, next));                                 // sample time 1 s ahead
  b.add(fd_state(s, sample_us - 500, next));                                       // sample time backwards
  tid = next;
  b.add(fd_state(s, sample_us, tid));                                              // repeated sample (valid)
}

std::array<CanFrame, 3> classic_transfer(const fc::VehicleState<double>& s, std::uint8_t tid) {
  std::array<CanFrame, 3> t{};
  fc::protocol::encode_vehicle_state(s, tid, kPlant, t.data(), t.size());
  return t;
}

// One round of classic cases after the last accepted transfer ID T, each broken transfer
// with a transfer ID of its own (T+1 .. T+5) so that the reasons stay apart: per round
// wrong_dlc 1, bad_crc 1, wrong_toggle 3 (the missing-middle transfer's last frame; the
// toggled transfer's middle and last), missing_frame 2 (each of those two dropped by the
// next start), invalid_value 2, duplicate 1, stale 1, accepted 2.
void classic_round(Batch& b, int round, std::uint8_t& tid) {
  const fc::VehicleState<double> s = hover_state(round);
  const std::uint8_t last = tid;
  auto ahead = [last](unsigned k) { return static_cast<std::uint8_t>((last + k) & 31U); };
  for (const CanFrame& f : classic_transfer(s, ahead(1))) b.add(f);  // valid, T = last + 1
  const std::uint8_t t_ok = ahead(1);
  auto t = classic_transfer(s, ahead(2));
  CanFrame short_frame = t[0];  // wrong DLC
  short_frame.dlc = 5;
  b.add(short_frame);
  t[0].data[0] ^= 0x5AU;  // bad CRC
  for (const CanFrame& f : t) b.add(f);
  t = classic_transfer(s, ahead(3));  // middle frame missing
  b.add(t[0]);
  b.add(t[2]);
  t = classic_transfer(s, ahead(4));  // middle frame with toggle 0
  t[1].data[7] = static_cast<std::uint8_t>(t[1].data[7] & ~0x20U);
  for (const CanFrame& f : t) b.add(f);
  fc::VehicleState<double> bad = s;
  bad.position_m[0] = std::numeric_limits<double>::quiet_NaN();
  for (const CanFrame& f : classic_transfer(bad, ahead(5))) b.add(f);  // NaN
  bad = s;
  bad.position_m[0] = 100.0;
  for (const CanFrame& f : classic_transfer(bad, ahead(6))) b.add(f);  // out of range
  for (const CanFrame& f : classic_transfer(s, t_ok)) b.add(f);        // duplicate transfer ID
  t = classic_transfer(s, static_cast<std::uint8_t>((t_ok + 27U) & 31U));  // stale
  for (const CanFrame& f : t) b.add(f);
  CanAnyFrame fd = fc::protocol::to_any(t[0]);  // an FD frame with the classic ID
  fd.fd = true;
  fd.length = 12;
  b.add(fd);
  tid = ahead(7);
  for (const CanFrame& f : classic_transfer(s, tid)) b.add(f);  // valid: closes the round
}

int accounting(fc::hal::linux_host::SocketCanBus& bus, int count) {
  // The flight controller's receivers, with its lockstep configuration (fc_node: transfer
  // timeout = state timeout; the test starts it with a transfer-ID window longer than the run).
  fc::protocol::VehicleStateReceiverConfig classic_config;
  classic_config.transfer_timeout_us = kClassicTransferTimeoutUs;
  classic_config.transfer_id_timeout_us = 0xFFFFFFFFU;
  fc::protocol::VehicleStateFdReceiverConfig fd_config;
  fd_config.transfer_id_timeout_us = 0xFFFFFFFFU;
  auto classic_model = std::make_unique<fc::protocol::VehicleStateReceiver>(classic_config);
  auto fd_model = std::make_unique<fc::protocol::VehicleStateFdReceiver>(fd_config);
  std::uint64_t fd_frames_kernel_dropped = 0;
  std::uint8_t fd_tid = 0, classic_tid = 0;
  std::uint64_t sample_us = 1'000'000;
  std::uint64_t model_time_us = 1'000'000;
  unsigned sent = 0, refused = 0;
  for (int round = 0; round < count; ++round) {
    Batch fd, classic;
    fd_round(fd, round, fd_tid, sample_us);
    classic_round(classic, round, classic_tid);
    for (const Batch* b : {&fd, &classic}) {
      const std::size_t n = bus.send_batch(b->frames.data(), b->count);
      sent += static_cast<unsigned>(n);
      refused += static_cast<unsigned>(b->count - n);
      for (std::size_t i = 0; i < b->count; ++i) {
        const CanAnyFrame& f = b->frames[i];
        const auto fields = fc::protocol::decode_can_id(f.id);
        if (fields.data_type_id == fc::protocol::kVehicleStateFdDataTypeId) {
          fd_model->accept(f, model_time_us);
        } else {
          // A classic-only socket (the classic flight controller's) never receives an FD
          // frame: the kernel drops it.
          CanFrame c;
          if (fc::protocol::to_classic(f, c)) {
            classic_model->accept(c, model_time_us);
          } else {
            ++fd_frames_kernel_dropped;
          }
        }
      }
    }
    model_time_us += 5000;
    sleep_ms(5);
  }
  const auto& f = fd_model->counters();
  const auto& c = classic_model->counters();
  std::printf("{\"scenario\": \"accounting\", \"rounds\": %d, \"frames_sent\": %u, \"frames_refused\": %u,\n", count, sent,
              refused);
  std::printf(" \"fd\": {\"accepted\": %u, \"repeated_samples\": %u, \"rejected\": %u, \"expected\": {\"not_extended\": %u,"
              " \"unknown_id\": %u, \"wrong_source_node\": %u, \"not_fd\": %u, \"wrong_length\": %u, \"not_single_frame\": %u,"
              " \"bad_crc\": %u, \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u,"
              " \"sample_time_backwards\": %u, \"invalid_value\": %u, \"sample_time_ahead\": %u}},\n",
              f.accepted, f.repeated_samples, f.rejected(), f.not_extended, f.unknown_id, f.wrong_source_node, f.not_fd,
              f.wrong_length, f.not_single_frame, f.bad_crc, f.duplicate_transfer_id, f.stale_transfer_id,
              f.sample_time_backwards, f.invalid_value, f.sample_time_ahead);
  std::printf(" \"classic\": {\"accepted\": %u, \"rejected\": %u, \"expected\": {\"not_extended\": %u, \"unknown_id\": %u,"
              " \"wrong_source_node\": %u, \"wrong_dlc\": %u, \"missing_start\": %u, \"wrong_toggle\": %u,"
              " \"missing_frame\": %u, \"malformed_transfer\": %u, \"transfer_timeout\": %u, \"bad_crc\": %u,"
              " \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u, \"invalid_value\": %u, \"fd_frame\": 0},"
              " \"fd_frames_the_kernel_drops\": %llu}}\n",
              c.accepted, c.rejected(), c.not_extended,
              c.unknown_id, c.wrong_source_node, c.wrong_dlc, c.missing_start, c.wrong_toggle, c.missing_frame,
              c.malformed_transfer, c.transfer_timeout, c.bad_crc, c.duplicate_transfer_id, c.stale_transfer_id,
              c.invalid_value, static_cast<unsigned long long>(fd_frames_kernel_dropped));
  return refused == 0 ? 0 : 1;
}

int flight(fc::hal::linux_host::SocketCanBus& bus, int junk) {
  const std::uint32_t fd_id =
      fc::protocol::make_message_id(fc::protocol::kVehicleStatePriority, fc::protocol::kVehicleStateFdDataTypeId, kPlant);
  std::uint32_t lcg = 12345;
  auto random_byte = [&lcg]() {
    lcg = lcg * 1103515245U + 12345U;
    return static_cast<std::uint8_t>(lcg >> 24);
  };
  unsigned sent_fd_junk = 0, sent_classic_junk = 0, sent_filtered = 0;
  std::array<CanAnyFrame, 50> batch{};
  for (int done = 0; done < junk;) {
    const int n = std::min(junk - done, 50);
    std::size_t k = 0;
    for (int i = 0; i < n; ++i) {
      CanAnyFrame& j = batch[k++];
      j = CanAnyFrame{};
      j.id = fd_id;
      // Every 10th a classic frame with the FD ID, the rest 64-byte FD frames.
      j.fd = i % 10 != 0;
      j.bit_rate_switch = j.fd;
      j.length = j.fd ? 64 : 8;
      for (std::size_t b = 0; b < j.length; ++b) j.data[b] = random_byte();
      // Never a start-and-end tail byte: a random payload must not pass as a sample.
      if (j.fd) j.data[63] = static_cast<std::uint8_t>(j.data[63] & 0x7FU);
    }
    const std::size_t s = bus.send_batch(batch.data(), k);
    for (std::size_t i = 0; i < s; ++i) (batch[i].fd ? sent_fd_junk : sent_classic_junk) += 1;
    done += n;
    // Frames the flight controller's kernel filter drops.
    CanAnyFrame std11;
    std11.extended = false;
    std11.id = 0x123;
    std11.length = 8;
    CanAnyFrame other = batch[1];
    other.id = fc::protocol::make_message_id(16, 341, kPlant);  // NodeStatus from the plant's node
    CanAnyFrame wrong_node = batch[1];
    wrong_node.id = fc::protocol::make_message_id(16, fc::protocol::kVehicleStateFdDataTypeId, 21);
    const std::array<CanAnyFrame, 3> filtered{std11, other, wrong_node};
    sent_filtered += static_cast<unsigned>(bus.send_batch(filtered.data(), filtered.size()));
    sleep_ms(2);
  }
  std::printf("{\"scenario\": \"flight\", \"fd_junk\": %u, \"classic_junk\": %u, \"kernel_filtered\": %u}\n", sent_fd_junk,
              sent_classic_junk, sent_filtered);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  std::string iface = "vcan0";
  std::string scenario;
  long count = 5;
  long junk = 500;
  const fc::hal::linux_host::CommandLine command_line(argc, argv);
  const bool ok = command_line.parse({}, [&](std::string_view name, std::string_view v) {
    if (name == "--interface") {
      iface = v;
    } else if (name == "--scenario") {
      scenario = v;
    } else if (name == "--count") {
      return fc::hal::linux_host::to_long(v, 1, 1000, count);
    } else if (name == "--junk") {
      return fc::hal::linux_host::to_long(v, 0, 1'000'000, junk);
    } else {
      return false;
    }
    return true;
  });
  if (!ok || command_line.wants_help() || (scenario != "accounting" && scenario != "flight")) {
    std::fprintf(stderr, "usage: can_inject --scenario accounting|flight [--interface vcan0] [--count N] [--junk N]\n");
    return 2;
  }
  fc::hal::linux_host::SocketCanBus bus;
  fc::hal::linux_host::SocketCanOptions so;
  so.interface_name = iface.c_str();
  so.fd_frames = true;
  // Receives nothing: a filter that matches no frame the SIL sends (a service frame ID).
  const fc::protocol::AcceptanceFilter none{0x1FFFFFFFU, 0x1FFFFFFFU};
  so.filters = &none;
  so.filter_count = 1;
  so.error_frames = false;
  if (!bus.open(so)) {
    std::fprintf(stderr, "can_inject: %s\n", bus.last_error());
    return 1;
  }
  return scenario == "accounting" ? accounting(bus, static_cast<int>(count)) : flight(bus, static_cast<int>(junk));
}
