// The estimator replay's host side (tools/target): the float build flies the paper's helix
// on the estimate in process, with the SIL's sensor path (closed_loop_flight.cpp with
// --state-source estimator --through-can-codec: the scenario's ICM-42688-P and 100 Hz
// motion capture with 5 ms latency, RawIMU and MocapPose encoded by the plant's side and
// received by the controller's), and records per tick the two frames the controller
// received and the rotor command it produced (estimator_replay_setup.hpp). The emulated
// image emulated_estimator_replay runs the same receivers, estimator and controller on the
// frames and compares its commands with these.
//
//   estimator_replay_record OUT_DIR   writes OUT_DIR/estimator_replay.bin
// Prints the true tracking of the recorded flight (max |e| 18-22 s per axis, m) so the
// recording is known to be a flight worth timing. Exit 0 on success.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"
#include "tests/target/estimator_replay_setup.hpp"

namespace {

constexpr double kTick_s = 0.001;

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: estimator_replay_record OUT_DIR\n");
    return 2;
  }
  using namespace fc::target;
  const sil::VehicleScenario scenario{};
  sil::VehicleSimulation vehicle(scenario, sil::QuadrotorPlant::paper_initial_state(), kTick_s, 0.25e-3);
  const auto latency_ticks = static_cast<std::uint32_t>(vehicle.pose_model().latency_ticks());
  auto controller = std::make_unique<fc::FlightController<float>>();
  auto filter = std::make_unique<fc::InertialNavigationFilter<float>>();
  if (controller->configure(estimator_replay_controller_config()) != fc::FlightController<float>::ConfigureResult::kOk ||
      filter->configure(estimator_replay_params(latency_ticks)) !=
          fc::InertialNavigationFilter<float>::ConfigureResult::kOk) {
    std::fprintf(stderr, "configuration rejected\n");
    return 1;
  }
  fc::protocol::BasicRawImuReceiver<float> imu_rx;
  fc::protocol::BasicMocapPoseReceiver<float> pose_rx;
  const fc::HelixTrajectory<float> helix;
  const fc::HelixTrajectory<double> helix_truth;
  const sil::ImuParams& ip = vehicle.imu_model().params();
  fc::protocol::RawImuCovariance cov;
  for (std::size_t i = 0; i < 3; ++i) {
    cov.diagonal[i] = ip.gyro.noise_density_per_rt_hz * ip.gyro.noise_density_per_rt_hz / kTick_s;
    cov.diagonal[3 + i] = ip.accel.noise_density_per_rt_hz * ip.accel.noise_density_per_rt_hz / kTick_s;
  }

  std::vector<EstimatorReplayRecord> records(kEstimatorReplayTicks);
  std::array<double, 3> max_err_window_m{};
  std::uint64_t pose_count = 0;
  bool finite = true;
  for (std::uint32_t k = 0; k < kEstimatorReplayTicks; ++k) {
    EstimatorReplayRecord& r = records[k];
    const std::uint64_t now_us = receive_time_us(k);
    const auto tid = static_cast<std::uint8_t>(k % 32U);
    const fc::ImuSample<double> imu = vehicle.imu_sample();
    const fc::PoseFix<double> fix = vehicle.pose_fix();
    fc::protocol::encode_raw_imu(imu, now_us, kTick_s, cov, tid, fc::protocol::kPlantNodeId, r.imu_frame);
    fc::PoseFix<float> fix_f;
    if (fix.valid) {
      const std::uint64_t age = std::min<std::uint64_t>(latency_ticks, k);
      fc::protocol::encode_mocap_pose(fix, now_us - 1000U * age, static_cast<std::uint8_t>(pose_count++ % 32U),
                                      fc::protocol::kPlantNodeId, r.pose_frame);
      r.pose_present = 1;
      if (pose_rx.accept(r.pose_frame, now_us)) fix_f = pose_rx.latest_fix();
    }
    const fc::ImuSample<float> imu_f = imu_rx.accept(r.imu_frame, now_us) ? imu_rx.latest_sample() : fc::ImuSample<float>{};
    const fc::VehicleState<float> estimate = filter->update(imu_f, fix_f);
    const double t_s = static_cast<double>(k) * kTick_s;
    const fc::RotorCommand<float> cmd = controller->tick(estimate, helix.sample(static_cast<float>(t_s)));
    for (std::size_t i = 0; i < 3; ++i) {
      r.host_estimate_position_m[i] = estimate.position_m[i];
      r.host_estimate_euler_rad[i] = estimate.euler_rad[i];
    }
    fc::RotorCommand<double> applied;
    for (std::size_t i = 0; i < 4; ++i) {
      r.host_command_rad_s[i] = cmd.rotor_speed_rad_s[i];
      applied.rotor_speed_rad_s[i] = cmd.rotor_speed_rad_s[i];
      finite = finite && std::isfinite(cmd.rotor_speed_rad_s[i]);
    }
    const fc::VehicleState<double> truth = vehicle.truth();
    if (t_s >= 18.0 && t_s <= 22.0) {
      const fc::PositionReference<double> ref = helix_truth.sample(t_s);
      for (std::size_t i = 0; i < 3; ++i) {
        max_err_window_m[i] =
            std::max(max_err_window_m[i], std::abs(truth.position_m[i] - ref.position_m[static_cast<int>(i)]));
      }
    }
    vehicle.step(applied);
  }

  EstimatorReplayHeader header;
  header.ticks = kEstimatorReplayTicks;
  header.pose_latency_ticks = latency_ticks;
  const std::string path = std::string(argv[1]) + "/estimator_replay.bin";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(&header, sizeof header, 1, f) != 1 ||
      std::fwrite(records.data(), sizeof(EstimatorReplayRecord), records.size(), f) != records.size() ||
      std::fclose(f) != 0) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::printf("estimator_record ticks %u pose_latency_ticks %u fixes_used %u finite %d max_abs_err_window_m %.6g %.6g %.6g\n",
              kEstimatorReplayTicks, latency_ticks, filter->counters().fixes_used, finite ? 1 : 0,
              max_err_window_m[0], max_err_window_m[1], max_err_window_m[2]);
  return finite ? 0 : 1;
}
