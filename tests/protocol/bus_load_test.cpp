// Frame lengths and the bus load of one 1 kHz tick, against the 70 % budget; the
// worst-case stuffing bound is checked against a brute-force stuffing simulation. CAN FD:
// the hand-computed length of the 64-byte VehicleStateFD frame and the SIL tick's load.
#include "firmware/protocol/bus_load.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <utility>

#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"

namespace fc::protocol {
namespace {

TEST(BusLoad, ExtendedFrameLengths) {
  // 54 + 8n stuffable, 67 + 8n with the fixed tail and the 3-bit intermission.
  EXPECT_EQ(extended_frame_stuffable_bits(8), 118U);
  EXPECT_EQ(extended_frame_unstuffed_bits(0), 67U);
  EXPECT_EQ(extended_frame_unstuffed_bits(8), 131U);
  EXPECT_EQ(extended_frame_worst_case_stuff_bits(8), 29U);  // floor(117 / 4)
  EXPECT_EQ(extended_frame_worst_case_bits(8), 160U);
  EXPECT_EQ(extended_frame_worst_case_bits(0), 80U);
  // With 8n stuffable bits adding 2n stuff bits, a frame costs 80 + 10 n bit times.
  for (std::uint32_t n = 0; n <= 8; ++n) EXPECT_EQ(extended_frame_worst_case_bits(n), 80U + 10U * n);
}

// Bits the CAN rule inserts into `bits` (a stuff bit after 5 equal bits, stuff bits
// counting towards the next run, including a stuff bit after the last bit).
unsigned stuff_bits(std::uint32_t bits, unsigned length) {
  unsigned inserted = 0;
  unsigned run = 0;
  int previous = -1;
  for (unsigned i = 0; i < length; ++i) {
    const int b = static_cast<int>((bits >> (length - 1U - i)) & 1U);
    run = (b == previous) ? run + 1U : 1U;
    previous = b;
    if (run == 5U) {
      ++inserted;
      previous = 1 - b;
      run = 1;
    }
  }
  return inserted;
}

TEST(BusLoad, WorstCaseStuffingBoundIsTightForShortStrings) {
  for (unsigned length = 1; length <= 18; ++length) {
    unsigned worst = 0;
    for (std::uint32_t bits = 0; bits < (1U << length); ++bits) {
      const unsigned s = stuff_bits(bits, length);
      worst = s > worst ? s : worst;
    }
    EXPECT_EQ(worst, (length - 1U) / 4U) << "length " << length;
  }
}

TEST(BusLoad, OneTickFitsTheSeventyPercentBudget) {
  // Per 1 ms: one RawCommand frame and the three frames of one vehicle state transfer.
  const std::uint32_t raw_command_bits = extended_frame_worst_case_bits(kRawCommandDlc);
  std::uint32_t state_bits = 0;
  for (std::size_t k = 0; k < kVehicleStateFrameCount; ++k) {
    state_bits += extended_frame_worst_case_bits(kVehicleStateFrameDlc);
  }
  const std::uint32_t tick_bits = raw_command_bits + state_bits;
  EXPECT_EQ(tick_bits, 640U);
  const double bits_per_tick_at_1_mbit_s = 1.0e6 * 1.0e-3;
  const double load = tick_bits / bits_per_tick_at_1_mbit_s;
  EXPECT_NEAR(load, 0.64, 1e-12);
  EXPECT_LE(load, 0.70);
  // A fourth state frame would break the budget: 800 bit times = 80 %.
  EXPECT_GT((tick_bits + extended_frame_worst_case_bits(8)) / bits_per_tick_at_1_mbit_s, 0.70);
}

// --- CAN FD (29-bit ID, bit-rate switching) -----------------------------------------

TEST(BusLoadFd, BitCountsOfTheModel) {
  EXPECT_EQ(kFdArbitrationBits, 36U);  // SOF 1 + 11 + SRR 1 + IDE 1 + 18 + RRS 1 + FDF 1 + res 1 + BRS 1
  EXPECT_EQ(kFdArbitrationWorstCaseStuffBits, 8U);  // floor(35 / 4)
  EXPECT_EQ(kFdWorstCaseNominalBits, 57U);          // 36 + 8 + CRC delimiter 1 + ACK 2 + EOF 7 + IFS 3
  EXPECT_EQ(fd_crc_bits(16), 17U);
  EXPECT_EQ(fd_crc_bits(20), 21U);
  // n = 0: stuff floor(40 / 4) = 10, 2 of them in the data phase; CRC-17 with 6 fixed
  // stuff bits: ESI 1 + DLC 4 + 2 + stuff count 4 + 17 + 6 = 34.
  EXPECT_EQ(fd_extended_frame_worst_case_stuff_bits(0), 10U);
  EXPECT_EQ(fd_extended_frame_worst_case_data_bits(0), 34U);
  // n = 16: stuff floor(168 / 4) = 42 -> 34; 5 + 128 + 34 + 4 + 17 + 6 = 194.
  EXPECT_EQ(fd_extended_frame_worst_case_data_bits(16), 194U);
  // n = 20: stuff floor(200 / 4) = 50 -> 42; CRC-21 with 7 fixed stuff bits:
  // 5 + 160 + 42 + 4 + 21 + 7 = 239.
  EXPECT_EQ(fd_extended_frame_worst_case_data_bits(20), 239U);
  // n = 64: stuff floor((36 + 5 + 512 - 1) / 4) = floor(552 / 4) = 138 -> 130;
  // 1 + 4 + 512 + 130 + 4 + 21 + 7 = 679.
  EXPECT_EQ(fd_extended_frame_worst_case_stuff_bits(64), 138U);
  EXPECT_EQ(fd_extended_frame_worst_case_data_bits(64), 679U);
}

TEST(BusLoadFd, EveryBitIsChargedOnce) {
  // Nominal + data bits = the unstuffed frame (36 + 5 + 8n + 4 + CRC + 13) plus all the
  // dynamic stuff bits plus the fixed ones: the split moves bits, it drops none.
  for (std::uint32_t n = 0; n <= 64; ++n) {
    const std::uint32_t crc = fd_crc_bits(n);
    const std::uint32_t unstuffed = 36U + 5U + 8U * n + 4U + crc + 13U;
    const std::uint32_t fixed_stuff = crc == 17U ? 6U : 7U;
    EXPECT_EQ(kFdWorstCaseNominalBits + fd_extended_frame_worst_case_data_bits(n),
              unstuffed + fd_extended_frame_worst_case_stuff_bits(n) + fixed_stuff)
        << n;
  }
}

TEST(BusLoadFd, SixtyFourByteFrameByHand) {
  // 57 bits at the nominal rate, 679 at the data rate (BitCountsOfTheModel):
  //   1 / 5 Mbit/s: 57 us + 679 / 5 us = 57 + 135.8 = 192.8 us;
  //   1 / 2 Mbit/s: 57 us + 679 / 2 us = 57 + 339.5 = 396.5 us.
  EXPECT_NEAR(fd_extended_frame_worst_case_us(64, 1.0e6, 5.0e6), 192.8, 1e-9);
  EXPECT_NEAR(fd_extended_frame_worst_case_us(64, 1.0e6, 2.0e6), 396.5, 1e-9);
  static_assert(fd_extended_frame_worst_case_us(kVehicleStateFdLength, 1.0e6, 5.0e6) > 192.0, "usable at compile time");
}

TEST(BusLoadFd, LongerFramesTakeLonger) {
  for (const double data_rate : {1.0e6, 2.0e6, 5.0e6, 8.0e6}) {
    for (std::uint32_t n = 1; n <= 64; ++n) {
      EXPECT_GT(fd_extended_frame_worst_case_us(n, 1.0e6, data_rate),
                fd_extended_frame_worst_case_us(n - 1U, 1.0e6, data_rate))
          << n << " bytes at " << data_rate;
    }
  }
  // And a faster data phase never makes a frame longer.
  EXPECT_LT(fd_extended_frame_worst_case_us(64, 1.0e6, 8.0e6), fd_extended_frame_worst_case_us(64, 1.0e6, 5.0e6));
}

TEST(BusLoadFd, SilTickFitsTheSeventyPercentBudget) {
  // Per 1 ms: one classic RawCommand frame (160 bit times at 1 Mbit/s) and one 64-byte
  // VehicleStateFD frame: (160 + 57 + 679 / r) us per 1000 us.
  ASSERT_EQ(extended_frame_worst_case_bits(kRawCommandDlc), 160U);
  const std::array<std::pair<double, double>, 4> expected_pct{{
      {2.0e6, (160.0 + 57.0 + 339.5) / 10.0},     // 55.65 %
      {4.0e6, (160.0 + 57.0 + 169.75) / 10.0},    // 38.675 %
      {5.0e6, (160.0 + 57.0 + 135.8) / 10.0},     // 35.28 %
      {8.0e6, (160.0 + 57.0 + 84.875) / 10.0},    // 30.1875 %
  }};
  for (const auto& [data_rate, pct] : expected_pct) {
    const double fd_us = fd_extended_frame_worst_case_us(kVehicleStateFdLength, 1.0e6, data_rate);
    EXPECT_NEAR(sil_fd_bus_load_pct(data_rate), (160.0 + fd_us) / 1000.0 * 100.0, 1e-9) << data_rate;
    EXPECT_NEAR(sil_fd_bus_load_pct(data_rate), pct, 1e-9) << data_rate;
    EXPECT_LE(sil_fd_bus_load_pct(data_rate), 70.0) << data_rate;
  }
  // At 1 Mbit/s throughout (no bit-rate switch) the FD state alone would not fit.
  EXPECT_GT(sil_fd_bus_load_pct(1.0e6), 70.0);
}

// The two sensor messages of --state-source estimator (docs/can-protocol.md, bus-load
// table), each number derived by hand from the frame formulas above.
TEST(BusLoadSensors, FdFramesOfRawImuAndMocapPose) {
  // 48 bytes: dynamic stuff floor((36 + 5 + 384 - 1) / 4) = 106, 98 of them in the data
  // phase; data bits 5 + 384 + 98 + 4 + 21 + 7 = 519.
  EXPECT_EQ(fd_extended_frame_worst_case_data_bits(48), 519U);
  EXPECT_NEAR(fd_extended_frame_worst_case_us(kMocapPoseFrameLength, 1.0e6, 4.0e6), 57.0 + 519.0 / 4.0, 1e-9);
  EXPECT_NEAR(fd_extended_frame_worst_case_us(kRawImuFrameLength, 1.0e6, 4.0e6), 226.75, 1e-9);
  // Worst tick at 4 Mbit/s: 160 + 226.75 + 186.75 = 573.5 us; on the other nine ticks of ten
  // 386.75 us; average 405.425 us.
  EXPECT_NEAR(sil_estimator_tick_load_pct(4.0e6, true), 57.35, 1e-9);
  EXPECT_NEAR(sil_estimator_tick_load_pct(4.0e6, false), 38.675, 1e-9);
  EXPECT_NEAR(sil_estimator_average_load_pct(4.0e6), 40.5425, 1e-9);
  EXPECT_LE(sil_estimator_tick_load_pct(4.0e6, true), 70.0);
  EXPECT_LE(sil_estimator_tick_load_pct(5.0e6, true), 70.0);
  EXPECT_LE(sil_estimator_tick_load_pct(8.0e6, true), 70.0);
  // At 2 Mbit/s a pose tick is over the budget (160 + 396.5 + 316.5 = 873 us), the average is not.
  EXPECT_NEAR(sil_estimator_tick_load_pct(2.0e6, true), 87.3, 1e-9);
  EXPECT_GT(sil_estimator_tick_load_pct(2.0e6, true), 70.0);
  EXPECT_LT(sil_estimator_average_load_pct(2.0e6), 70.0);
  // Without bit-rate switching it does not fit: 160 + 736 = 896 us, with the pose + 576 us.
  EXPECT_NEAR(sil_estimator_tick_load_pct(1.0e6, false), 89.6, 1e-9);
  EXPECT_NEAR(sil_estimator_tick_load_pct(1.0e6, true), 147.2, 1e-9);
}

TEST(BusLoadSensors, ClassicTransfersOfRawImuAndMocapPose) {
  // RawIMU classic, tail array optimisation: 47 + 2 x 6 = 59 payload bytes + CRC 2 = 61:
  // 8 frames of DLC 8 and one of 5 data bytes + tail (DLC 6): 8 x 160 + (80 + 60) = 1420.
  EXPECT_EQ(raw_imu_classic_payload_bytes(6), 59U);
  EXPECT_EQ(classic_transfer_frame_count(59), 9U);
  EXPECT_EQ(classic_transfer_worst_case_bits(59), 1420U);
  // Without covariance: 47 + 2 = 49 = 7 full frames: 1120 bit times, still above 1 ms at 1 Mbit/s.
  EXPECT_EQ(classic_transfer_frame_count(raw_imu_classic_payload_bytes(0)), 7U);
  EXPECT_EQ(classic_transfer_worst_case_bits(raw_imu_classic_payload_bytes(0)), 1120U);
  EXPECT_GT(classic_transfer_worst_case_bits(raw_imu_classic_payload_bytes(0)), 1000U);
  // MocapPose classic: 35 + 2 = 37: 5 frames of DLC 8 and one of 2 + tail (DLC 3): 800 + 110.
  EXPECT_EQ(classic_transfer_frame_count(kMocapPosePayloadBytes), 6U);
  EXPECT_EQ(classic_transfer_worst_case_bits(kMocapPosePayloadBytes), 910U);
  // The classic VehicleState's 19 bytes: 3 frames of DLC 8 (the existing 480 bit times).
  EXPECT_EQ(classic_transfer_worst_case_bits(19), 480U);
  // A single-frame transfer: RawCommand's 7 bytes.
  EXPECT_EQ(classic_transfer_worst_case_bits(7), 160U);
}

TEST(BusLoadEscStatus, FourEscsAtTenHertz) {
  // 16 bytes (CRC + 14): frames of 7, 7 and 2 data bytes: 160 + 160 + (80 + 10 x 3) = 430.
  EXPECT_EQ(classic_transfer_frame_count(static_cast<std::uint32_t>(kEscStatusPayloadBytes)), 3U);
  EXPECT_EQ(esc_status_transfer_worst_case_bits(), 430U);
  // 4 x 10 Hz x 430 bit times per second of 1 Mbit/s: 1.72 %.
  EXPECT_NEAR(sil_esc_status_average_load_pct(), 1.72, 1e-12);
  // Classic state, on average: 64 % + 1.72 % inside the 70 % budget.
  EXPECT_LE(64.0 + sil_esc_status_average_load_pct(), 70.0);
  // A tick's own traffic (640 bit times) behind one lower-priority status frame already on
  // the bus (160): still inside the 1 ms tick.
  EXPECT_LE(640U + extended_frame_worst_case_bits(8), 1000U);
}

}  // namespace
}  // namespace fc::protocol
