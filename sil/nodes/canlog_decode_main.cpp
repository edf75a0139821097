// canlog_decode: reads a candump log (`candump -l` / `candump -L` format:
// "(sec.usec) IFACE ID#DATA", CAN FD "ID##FDATA") and decodes it with the project's
// protocol layer: every VehicleState transfer (classic or FD) through the flight
// controller's receivers (double), every RawCommand through the plant's decoder. Prints one JSON object on stdout:
// frame counts, accepted transfers, rejections per reason, frames per tick and the bus
// load the recording implies at 1 kHz (worst-case stuffing, bus_load.hpp).
//
//   canlog_decode FILE.log [--ticks N]   (N: ticks the plant ran, for frames per tick)
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "firmware/protocol/bus_load.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_receiver.hpp"
#include "sil/nodes/candump_line.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: canlog_decode FILE.log [--ticks N]\n");
    return 2;
  }
  unsigned long long ticks = 0;
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--ticks") == 0) ticks = std::strtoull(argv[i + 1], nullptr, 10);
  }
  std::FILE* f = std::fopen(argv[1], "r");
  if (f == nullptr) {
    std::fprintf(stderr, "canlog_decode: cannot read %s\n", argv[1]);
    return 1;
  }
  // The recording's stamps are wall time; the receiver's timeouts are for the live bus,
  // so decode with the order checks on but no transfer timeout.
  fc::protocol::VehicleStateReceiverConfig cfg;
  cfg.transfer_timeout_us = 0xFFFFFFFFU;
  auto receiver = std::make_unique<fc::protocol::VehicleStateReceiverDouble>(cfg);
  auto fd_receiver = std::make_unique<fc::protocol::VehicleStateFdReceiverDouble>();
  const fc::protocol::RawCommandScaling scaling{};
  unsigned long long lines = 0, unparsed = 0, frames = 0, fd_frames = 0, state_frames = 0, command_frames = 0,
                     other_frames = 0, classic_state_fd_frames = 0;
  unsigned long long commands_ok = 0, commands_rejected = 0;
  double bus_us = 0;
  double t_first = -1, t_last = 0;
  char line[512];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    ++lines;
    double t = 0;
    fc::protocol::CanAnyFrame fr;
    bool remote = false;
    if (!sil::parse_candump_line(line, t, fr, remote)) {
      ++unparsed;
      continue;
    }
    if (remote) {  // remote frame: not ours
      ++other_frames;
      continue;
    }
    ++frames;
    if (fr.fd) ++fd_frames;
    bus_us += fr.fd ? fc::protocol::fd_extended_frame_worst_case_us(fr.length, fc::protocol::kSilNominalBitRateBps, fc::protocol::kSilFdDataBitRateBps)
                    : static_cast<double>(fc::protocol::extended_frame_worst_case_bits(fr.length)) * 1e6 / fc::protocol::kSilNominalBitRateBps;
    if (t_first < 0) t_first = t;
    t_last = t;
    const auto fields = fc::protocol::decode_can_id(fr.id);
    const auto us = static_cast<std::uint64_t>(t * 1e6);
    const bool message = fr.extended && fields.fits_29_bits && !fields.service_not_message;
    fc::protocol::CanFrame classic;
    if (message && fields.data_type_id == fc::protocol::kVehicleStateFdDataTypeId) {
      ++state_frames;
      fd_receiver->accept(fr, us);
    } else if (message && fields.data_type_id == fc::protocol::kVehicleStateDataTypeId) {
      ++state_frames;
      if (fc::protocol::to_classic(fr, classic)) {
        receiver->accept(classic, us);
      } else {
        ++classic_state_fd_frames;
      }
    } else if (message && fields.data_type_id == fc::protocol::kRawCommandDataTypeId) {
      ++command_frames;
      if (fc::protocol::to_classic(fr, classic) && fc::protocol::decode_raw_command(classic, scaling).ok()) {
        ++commands_ok;
      } else {
        ++commands_rejected;
      }
    } else {
      ++other_frames;
    }
  }
  std::fclose(f);
  const auto& c = receiver->counters();
  const auto& cf = fd_receiver->counters();
  const double per_tick = ticks > 0 ? static_cast<double>(frames) / static_cast<double>(ticks) : 0.0;
  const double us_per_tick = ticks > 0 ? bus_us / static_cast<double>(ticks) : 0.0;
  std::printf("{\"lines\": %llu, \"unparsed\": %llu, \"frames\": %llu, \"fd_frames\": %llu, \"state_frames\": %llu,"
              " \"command_frames\": %llu, \"other_frames\": %llu,\n \"state_transfers_accepted\": %u, \"state_rejected\": %u,"
              " \"classic_state_rejected_by_reason\": {\"wrong_source_node\": %u, \"wrong_dlc\": %u, \"missing_start\": %u,"
              " \"wrong_toggle\": %u, \"missing_frame\": %u, \"malformed_transfer\": %u, \"bad_crc\": %u,"
              " \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u, \"invalid_value\": %u, \"fd_frame\": %llu},\n"
              " \"fd_state_rejected_by_reason\": {\"wrong_source_node\": %u, \"not_fd\": %u, \"wrong_length\": %u,"
              " \"not_single_frame\": %u, \"bad_crc\": %u, \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u,"
              " \"sample_time_backwards\": %u, \"invalid_value\": %u, \"sample_time_ahead\": %u},"
              " \"fd_repeated_samples\": %u,\n"
              " \"commands_ok\": %llu, \"commands_rejected\": %llu, \"ticks\": %llu, \"frames_per_tick\": %.4f,"
              " \"fd_data_bit_rate\": %.0f, \"worst_case_us_per_tick\": %.2f, \"bus_load_pct\": %.2f,"
              " \"recording_wall_s\": %.3f}\n",
              lines, unparsed, frames, fd_frames, state_frames, command_frames, other_frames, c.accepted + cf.accepted,
              c.rejected() + static_cast<std::uint32_t>(classic_state_fd_frames) + cf.rejected(), c.wrong_source_node,
              c.wrong_dlc, c.missing_start, c.wrong_toggle, c.missing_frame, c.malformed_transfer, c.bad_crc,
              c.duplicate_transfer_id, c.stale_transfer_id, c.invalid_value, classic_state_fd_frames,
              cf.wrong_source_node, cf.not_fd, cf.wrong_length, cf.not_single_frame, cf.bad_crc, cf.duplicate_transfer_id,
              cf.stale_transfer_id, cf.sample_time_backwards, cf.invalid_value, cf.sample_time_ahead, cf.repeated_samples, commands_ok,
              commands_rejected, ticks, per_tick, fc::protocol::kSilFdDataBitRateBps, us_per_tick, us_per_tick / 10.0,
              t_first >= 0 ? t_last - t_first : 0.0);
  return 0;
}
