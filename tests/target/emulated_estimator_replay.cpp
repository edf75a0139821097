// The estimator on the emulated Cortex-M4F (qemu-system-arm -M netduinoplus2 -icount
// shift=0): the float receivers, estimator and controller, compiled as in the flight image
// (hard float, fpv4-sp-d16), fed the CAN frames of an estimator-fed helix flight recorded on
// the host (estimator_replay_record.cpp, read through semihosting from
// estimator_replay.bin). Per 1 kHz tick, counted separately (instructions, see
// instruction_counter.hpp):
//  - can_rx: RawIMU and (on frame ticks) MocapPose accepted by their receivers;
//  - estimator: InertialNavigationFilter::update, split by whether a fix arrived (fusion
//    step + correction + buffered-IMU replay) or not (fusion step + one strapdown step);
//  - controller: FlightController::tick, split by whether the 200 Hz position loop ran
//    (both loops) or only the attitude loop did;
//  - can_tx: one RawCommand encoded;
//  - their sum per tick, and its worst.
// Then the largest difference of its rotor commands from the host's (float on both, but a
// different compiler and FPU: not expected bit-exact) and the painted stack's high-water mark.
#include <cstdint>

#include "firmware/app/flight_controller.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "hal/stm32f405/startup.hpp"
#include "tests/target/estimator_replay_setup.hpp"
#include "tests/target/instruction_counter.hpp"
#include "tests/target/semihosting.hpp"

namespace {

using fc::target::InstructionCounter;
using fc::target::Line;

constexpr std::uint32_t kChunkRecords = 32;

fc::FlightController<float> g_controller;
fc::InertialNavigationFilter<float> g_filter;
fc::protocol::BasicRawImuReceiver<float> g_imu_rx;
fc::protocol::BasicMocapPoseReceiver<float> g_pose_rx;
fc::target::EstimatorReplayRecord g_chunk[kChunkRecords];

using fc::target::InstructionMaximum;

struct Parts {
  InstructionMaximum can_rx, estimator_fix, estimator_no_fix, controller_both, controller_attitude, can_tx, total;
};

void print(const char* key, const InstructionMaximum& m) { Line().text("est_insn ").text(key).text(" ").u64(m.value).text(" ").u64(m.tick).emit(); }

float absolute(float v) { return v < 0.0f ? -v : v; }

bool replay(std::uint32_t overhead) {
  const int handle = fc::target::semihosting_open_read("estimator_replay.bin");
  if (handle < 0) {
    Line().text("est_error cannot_open estimator_replay.bin").emit();
    return false;
  }
  fc::target::EstimatorReplayHeader header;
  if (!fc::target::semihosting_read(handle, &header, sizeof header) || header.magic != fc::target::kEstimatorReplayMagic ||
      header.version != fc::target::kEstimatorReplayVersion) {
    Line().text("est_error bad_header").emit();
    fc::target::semihosting_close(handle);
    return false;
  }
  if (g_controller.configure(fc::target::estimator_replay_controller_config()) !=
          fc::FlightController<float>::ConfigureResult::kOk ||
      g_filter.configure(fc::target::estimator_replay_params(header.pose_latency_ticks)) !=
          fc::InertialNavigationFilter<float>::ConfigureResult::kOk) {
    Line().text("est_error configuration_rejected").emit();
    fc::target::semihosting_close(handle);
    return false;
  }
  const fc::HelixTrajectory<float> helix;
  Parts parts;
  float max_command_diff = 0.0f;
  std::uint64_t max_diff_tick = 0;
  std::uint64_t exact_ticks = 0;
  std::uint64_t first_over_0p1_tick = 0;
  bool over_0p1 = false;
  float max_position_diff = 0.0f;
  float max_euler_diff = 0.0f;
  std::uint64_t estimate_nan_mismatches = 0;
  double sum_sq_diff = 0.0;  // accumulated in double: a statistic of the harness, not the product
  bool finite = true;
  bool read_ok = true;
  for (std::uint32_t k0 = 0; k0 < header.ticks && read_ok; k0 += kChunkRecords) {
    const std::uint32_t n = header.ticks - k0 < kChunkRecords ? header.ticks - k0 : kChunkRecords;
    read_ok = fc::target::semihosting_read(handle, g_chunk, n * sizeof(fc::target::EstimatorReplayRecord));
    for (std::uint32_t i = 0; i < n && read_ok; ++i) {
      const fc::target::EstimatorReplayRecord& r = g_chunk[i];
      const std::uint64_t k = k0 + i;
      const std::uint64_t now_us = fc::target::receive_time_us(k);
      const fc::PositionReference<float> ref = helix.sample(static_cast<float>(k) * 0.001f);

      const std::uint32_t t0 = InstructionCounter::now();
      fc::PoseFix<float> fix;
      if (r.pose_present != 0U && g_pose_rx.accept(r.pose_frame, now_us)) fix = g_pose_rx.latest_fix();
      const fc::ImuSample<float> imu = g_imu_rx.accept(r.imu_frame, now_us) ? g_imu_rx.latest_sample() : fc::ImuSample<float>{};
      const std::uint32_t t1 = InstructionCounter::now();
      const fc::VehicleState<float> estimate = g_filter.update(imu, fix);
      const std::uint32_t t2 = InstructionCounter::now();
      const fc::RotorCommand<float> cmd = g_controller.tick(estimate, ref);
      const std::uint32_t t3 = InstructionCounter::now();
      const fc::protocol::CanFrame frame = fc::protocol::encode_raw_command(
          cmd, fc::protocol::RawCommandScaling{}, static_cast<std::uint8_t>(k % 32U), fc::protocol::kFlightControllerNodeId);
      const std::uint32_t t4 = InstructionCounter::now();
      (void)frame;

      const std::uint32_t rx = t1 - t0 - overhead, est = t2 - t1 - overhead, ctl = t3 - t2 - overhead,
                          tx = t4 - t3 - overhead;
      parts.can_rx.add(rx, k);
      (r.pose_present != 0U ? parts.estimator_fix : parts.estimator_no_fix).add(est, k);
      (k % fc::target::kPositionDivider == 0U ? parts.controller_both : parts.controller_attitude).add(ctl, k);
      parts.can_tx.add(tx, k);
      parts.total.add(rx + est + ctl + tx, k);

      bool exact = true;
      for (std::size_t m = 0; m < 4; ++m) {
        const float c = cmd.rotor_speed_rad_s[m];
        finite = finite && c - c == 0.0f;
        const float d = absolute(c - r.host_command_rad_s[m]);
        exact = exact && c == r.host_command_rad_s[m];
        sum_sq_diff += static_cast<double>(d) * static_cast<double>(d);
        if (!over_0p1 && d > 0.1f) {
          over_0p1 = true;
          first_over_0p1_tick = k;
        }
        if (d > max_command_diff) {
          max_command_diff = d;
          max_diff_tick = k;
        }
      }
      exact_ticks += exact ? 1U : 0U;
      // The estimate against the host's: both NaN before the first fix, or both finite.
      for (std::size_t m = 0; m < 3; ++m) {
        const float hp = r.host_estimate_position_m[m], he = r.host_estimate_euler_rad[m];
        const bool host_nan = hp != hp, here_nan = estimate.position_m[m] != estimate.position_m[m];
        if (host_nan != here_nan) ++estimate_nan_mismatches;
        if (host_nan || here_nan) continue;
        const float dp = absolute(estimate.position_m[m] - hp), de = absolute(estimate.euler_rad[m] - he);
        max_position_diff = dp > max_position_diff ? dp : max_position_diff;
        max_euler_diff = de > max_euler_diff ? de : max_euler_diff;
      }
    }
  }
  fc::target::semihosting_close(handle);
  if (!read_ok) {
    Line().text("est_error short_read").emit();
    return false;
  }
  Line().text("est_ticks ").u64(header.ticks).text(" pose_latency_ticks ").u64(header.pose_latency_ticks).emit();
  print("can_rx", parts.can_rx);
  print("estimator_fix", parts.estimator_fix);
  print("estimator_no_fix", parts.estimator_no_fix);
  print("controller_both_loops", parts.controller_both);
  print("controller_attitude_only", parts.controller_attitude);
  print("can_tx", parts.can_tx);
  print("total", parts.total);
  const auto& c = g_filter.counters();
  Line().text("est_filter fixes_used ").u64(c.fixes_used).text(" position_gated ").u64(c.position_gated)
      .text(" attitude_gated ").u64(c.attitude_gated).text(" imu_rejected ").u64(c.imu_invalid + c.imu_saturated).emit();
  Line().text("est_command max_abs_diff_rad_s ").f64_bits(static_cast<double>(max_command_diff)).text(" at_tick ").u64(max_diff_tick)
      .text(" exact_ticks ").u64(exact_ticks).text(" finite ").u64(finite ? 1U : 0U).emit();
  Line line;
  line.text("est_command_rms_diff_rad_s ").f64_bits(__builtin_sqrt(sum_sq_diff / (4.0 * header.ticks)))
      .text(" first_tick_over_0p1_rad_s ");
  if (over_0p1) {
    line.u64(first_over_0p1_tick);
  } else {
    line.text("none");
  }
  line.emit();
  Line().text("est_estimate max_position_diff_m ").f64_bits(static_cast<double>(max_position_diff))
      .text(" max_euler_diff_rad ").f64_bits(static_cast<double>(max_euler_diff))
      .text(" nan_mismatches ").u64(estimate_nan_mismatches).emit();
  return finite && estimate_nan_mismatches == 0;
}

}  // namespace

[[noreturn]] void fc::hal::image_main() {
  InstructionCounter::start();
  const std::uint32_t overhead = InstructionCounter::overhead();
  Line().text("counter_overhead ").u64(overhead).emit();
  const bool ok = replay(overhead);
  Line().text("stack_high_water_bytes ").u64(fc::hal::stack_high_water_bytes()).emit();
  Line().text("stack_size_bytes ").u64(fc::hal::stack_size_bytes()).emit();
  Line().text("done ").u64(ok ? 1U : 0U).emit();
  fc::target::semihosting_exit(ok);
}
