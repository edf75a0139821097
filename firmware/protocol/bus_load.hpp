// Worst-case length of classic CAN frames (and, further down, of CAN FD frames), so the
// bus load the documentation states is computed by the same code the tests check against
// the 70 % budget.
//
// A classic data frame with a 29-bit ID and n data bytes:
//   SOF 1, ID-A 11, SRR 1, IDE 1, ID-B 18, RTR 1, r1 r0 2, DLC 4, data 8n, CRC 15
//     = 54 + 8n bits subject to bit stuffing;
//   CRC delimiter 1, ACK slot + delimiter 2, EOF 7 = 10 fixed bits; intermission 3.
//   => 67 + 8n bits including the intermission, before stuffing.
// Worst-case stuffing: a stuff bit after the first 5 equal bits, then one per 4 more
// (the stuff bit starts the next run): floor((54 + 8n - 1) / 4). This is the bound of
// Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN) schedulability analysis:
// refuted, revisited and revised", Real-Time Systems 35 (2007), with g = 54.
#pragma once

#include <cstdint>

#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"

namespace fc::protocol {

constexpr std::uint32_t extended_frame_stuffable_bits(std::uint32_t data_bytes) { return 54U + 8U * data_bytes; }

constexpr std::uint32_t extended_frame_worst_case_stuff_bits(std::uint32_t data_bytes) {
  return (extended_frame_stuffable_bits(data_bytes) - 1U) / 4U;
}

/// Bits on the bus for one frame, intermission included, worst-case stuffing included.
constexpr std::uint32_t extended_frame_worst_case_bits(std::uint32_t data_bytes) {
  return 67U + 8U * data_bytes + extended_frame_worst_case_stuff_bits(data_bytes);
}

/// Same without stuffing (the best case).
constexpr std::uint32_t extended_frame_unstuffed_bits(std::uint32_t data_bytes) { return 67U + 8U * data_bytes; }

// --- CAN FD -------------------------------------------------------------------------
// Worst-case length of one CAN FD data frame with a 29-bit ID and bit-rate switching
// (ISO 11898-1:2015, FD extended frame format), n data bytes:
//   arbitration phase, nominal rate:
//     SOF 1, base ID 11, SRR 1, IDE 1, ID extension 18, RRS 1, FDF 1, res 1, BRS 1 = 36
//     (BRS is counted whole at the nominal rate; the switch is at its sample point);
//   data phase, data rate:
//     ESI 1, DLC 4, data 8n;
//     dynamic stuff bits over SOF .. end of data (36 + 5 + 8n bits), worst case
//       floor((36 + 5 + 8n - 1) / 4), the bound of the classic header above;
//     stuff count 4 (3-bit Gray count + parity), CRC 17 bits (n <= 16) or 21 (n > 16);
//     fixed stuff bits: one before the stuff count and one after every 4 bits of stuff
//       count + CRC: ceil((4 + CRC) / 4) = 6 (CRC-17) or 7 (CRC-21);
//   back at the nominal rate: CRC delimiter 1 (the switch back is at its sample point;
//     counted whole at the nominal rate), ACK slot 1, ACK delimiter 1, EOF 7,
//     intermission 3.
// Where the dynamic stuff bits fall: at most floor((36 - 1) / 4) = 8 of them can be
// inside the 36 arbitration bits; 8 are charged at the nominal rate and all the others
// at the data rate. This is conservative: with a stuff bits actually in the arbitration
// phase (a <= 8) and s in all (s <= the bound S, S >= 8), the time
// a Tn + (s - a) Td <= 8 Tn + (S - 8) Td because a nominal bit time Tn is at least a data
// bit time Td, so a stuff bit at the nominal rate only ever costs more.
// Also conservative: BRS and the CRC delimiter, where the rate switches at the sample
// point, count whole at the nominal rate. Not included: error frames and retransmissions.

inline constexpr std::uint32_t kFdArbitrationBits = 36;  ///< SOF .. BRS
inline constexpr std::uint32_t kFdArbitrationWorstCaseStuffBits = (kFdArbitrationBits - 1U) / 4U;  ///< 8
/// CRC delimiter 1 + ACK slot 1 + ACK delimiter 1 + EOF 7 + intermission 3.
inline constexpr std::uint32_t kFdNominalTailBits = 13;

/// CRC length of an FD frame: CRC-17 up to 16 data bytes, CRC-21 above.
constexpr std::uint32_t fd_crc_bits(std::uint32_t data_bytes) { return data_bytes <= 16U ? 17U : 21U; }

/// Dynamic stuff bits over SOF .. end of data, worst case.
constexpr std::uint32_t fd_extended_frame_worst_case_stuff_bits(std::uint32_t data_bytes) {
  return (kFdArbitrationBits + 5U + 8U * data_bytes - 1U) / 4U;
}

/// Bits sent at the nominal rate, worst case, for any data length: arbitration, its stuff
/// bits, and the tail from the CRC delimiter on (57).
inline constexpr std::uint32_t kFdWorstCaseNominalBits =
    kFdArbitrationBits + kFdArbitrationWorstCaseStuffBits + kFdNominalTailBits;

/// Bits sent at the data rate, worst case: ESI, DLC, data, the remaining dynamic stuff
/// bits, stuff count, CRC and the fixed stuff bits.
constexpr std::uint32_t fd_extended_frame_worst_case_data_bits(std::uint32_t data_bytes) {
  const std::uint32_t crc = fd_crc_bits(data_bytes);
  const std::uint32_t fixed_stuff = (4U + crc + 3U) / 4U;
  const std::uint32_t data_phase_stuff =
      fd_extended_frame_worst_case_stuff_bits(data_bytes) - kFdArbitrationWorstCaseStuffBits;
  return 5U + 8U * data_bytes + data_phase_stuff + 4U + crc + fixed_stuff;
}

/// Microseconds on the bus for one CAN FD frame (29-bit ID, bit-rate switching), worst
/// case, intermission included.
constexpr double fd_extended_frame_worst_case_us(std::uint32_t data_bytes, double nominal_bit_rate_bps,
                                                 double data_bit_rate_bps) {
  return 1.0e6 * (static_cast<double>(kFdWorstCaseNominalBits) / nominal_bit_rate_bps +
                  static_cast<double>(fd_extended_frame_worst_case_data_bits(data_bytes)) / data_bit_rate_bps);
}

/// The SIL's bus: nominal (arbitration) rate of the CAN FD frames and rate of the classic
/// frames, and the tick the traffic repeats at.
inline constexpr double kSilNominalBitRateBps = 1.0e6;
/// The data-phase rate the SIL's load is stated for (DroneCAN names 1, 2, 4, 5 and 8
/// Mbit/s; 4 is a common flight-controller setting and leaves margin at 2).
inline constexpr double kSilFdDataBitRateBps = 4.0e6;
inline constexpr double kSilTickUs = 1000.0;

/// Worst-case load of one SIL tick in percent: one classic RawCommand frame at the
/// nominal rate and one 64-byte VehicleStateFD frame at `data_bit_rate_bps`.
constexpr double sil_fd_bus_load_pct(double data_bit_rate_bps) {
  const double raw_command_us =
      1.0e6 * static_cast<double>(extended_frame_worst_case_bits(kRawCommandDlc)) / kSilNominalBitRateBps;
  const double state_us =
      fd_extended_frame_worst_case_us(kVehicleStateFdLength, kSilNominalBitRateBps, data_bit_rate_bps);
  return (raw_command_us + state_us) / kSilTickUs * 100.0;
}

// --- The sensor messages of --state-source estimator -----------------------------------
// Classic CAN: a transfer of more than 7 payload bytes is split into frames of 7 data bytes
// + tail byte, the first starting with the 2-byte transfer CRC (docs/can-protocol.md,
// "Tail byte"): ceil((n + 2) / 7) frames, all DLC 8 but the last.

constexpr std::uint32_t classic_transfer_frame_count(std::uint32_t payload_bytes) {
  return payload_bytes <= 7U ? 1U : (payload_bytes + 2U + 6U) / 7U;
}

/// Worst-case bit times of the whole classic transfer (every frame, stuffing, intermission).
constexpr std::uint32_t classic_transfer_worst_case_bits(std::uint32_t payload_bytes) {
  if (payload_bytes <= 7U) return extended_frame_worst_case_bits(payload_bytes + 1U);
  const std::uint32_t bytes = payload_bytes + 2U;  // with the transfer CRC
  const std::uint32_t frames = classic_transfer_frame_count(payload_bytes);
  const std::uint32_t last_data = bytes - 7U * (frames - 1U);
  return (frames - 1U) * extended_frame_worst_case_bits(8U) + extended_frame_worst_case_bits(last_data + 1U);
}

/// RawIMU on classic CAN: the tail array optimisation applies (no length prefix), so the
/// payload is the 47 fixed bytes and 2 bytes per covariance entry.
constexpr std::uint32_t raw_imu_classic_payload_bytes(std::uint32_t covariance_entries) {
  return static_cast<std::uint32_t>(kRawImuFixedPayloadBits / 8U) + 2U * covariance_entries;
}

inline constexpr double kSilPoseRateHz = 100.0;

/// SIL tick with --state-source estimator, CAN FD: one classic RawCommand, one 64-byte
/// RawIMU frame and, on a mocap frame's tick (`with_pose`), one 48-byte MocapPose frame;
/// worst-case microseconds per 1 ms tick in percent.
constexpr double sil_estimator_tick_load_pct(double data_bit_rate_bps, bool with_pose) {
  const double raw_command_us =
      1.0e6 * static_cast<double>(extended_frame_worst_case_bits(kRawCommandDlc)) / kSilNominalBitRateBps;
  const double imu_us = fd_extended_frame_worst_case_us(kRawImuFrameLength, kSilNominalBitRateBps, data_bit_rate_bps);
  const double pose_us =
      fd_extended_frame_worst_case_us(kMocapPoseFrameLength, kSilNominalBitRateBps, data_bit_rate_bps);
  return (raw_command_us + imu_us + (with_pose ? pose_us : 0.0)) / kSilTickUs * 100.0;
}

/// The same averaged over ticks: the pose frame on kSilPoseRateHz / 1000 of them.
constexpr double sil_estimator_average_load_pct(double data_bit_rate_bps) {
  const double share = kSilPoseRateHz * kSilTickUs * 1.0e-6;
  return (1.0 - share) * sil_estimator_tick_load_pct(data_bit_rate_bps, false) +
         share * sil_estimator_tick_load_pct(data_bit_rate_bps, true);
}

// --- uavcan.equipment.esc.Status from the four ESCs (esc_status.hpp) -------------------
// 14 payload bytes + CRC: frames of DLC 8, 8 and 3 = 2 x 160 + (80 + 30) = 430 bit times per
// transfer, each ESC at kSilEscStatusRateHz. Priority 26, below the loop's traffic: a status
// frame never delays a RawCommand or a state frame except by non-preemptive blocking, at most
// one frame (160 bit times) already on the bus when the tick's traffic starts.

inline constexpr double kSilEscStatusRateHz = 10.0;  ///< per ESC (plant_node_main.cpp)

constexpr std::uint32_t esc_status_transfer_worst_case_bits() {
  return classic_transfer_worst_case_bits(static_cast<std::uint32_t>(kEscStatusPayloadBytes));
}

/// The four ESCs' average share of a 1 Mbit/s nominal rate, in percent (classic frames: the
/// same on a classic bus and in the arbitration rate of a CAN FD bus).
constexpr double sil_esc_status_average_load_pct() {
  return static_cast<double>(kEscCount) * kSilEscStatusRateHz * static_cast<double>(esc_status_transfer_worst_case_bits()) /
         kSilNominalBitRateBps * 100.0;
}

}  // namespace fc::protocol
