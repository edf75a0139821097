// plant_node: the SIL plant process. sil::QuadrotorPlant (RK4, 0.25 ms steps) behind a
// CAN node that plays the sensors and the four ESCs of the vehicle.
//
//   plant_node [--interface vcan0] [--mode lockstep|realtime] [--duration S] [--out DIR]
//              [--log-every TICKS] [--command-timeout-ms MS] [--state-format fd|classic]
//              [--invalid-state-after-s S]   (sensor fault: NaN position from flight time S on)
//              [--start-on-ground] [--sensor-fault-on-signal] [--pose-fault-on-signal] [--link-lost-exit-s S]
//              [--state-source truth|estimator]   (with the other scenario options)
//              [--esc-status on|off] [--esc-status-from-s S]   (the ESCs' uavcan.equipment.esc.Status)
//
// --state-source estimator: instead of the state, the plant publishes its sensors as the
// onboard estimator reads them (docs/estimation.md): the IMU model's sample as
// uavcan.equipment.ahrs.RawIMU every tick, and, on the ticks the motion-capture model
// delivers a fix, ppcfc.MocapPose before it (so the flight controller has the tick's pose
// when the tick's IMU sample arrives). The RawIMU timestamp is the sample clock (ticks x
// 1 ms, as the state's sample time); the pose's capture time is that minus the pose's
// latency. On the launch stand the vehicle's tick does not advance, so the sensor models
// (memoised per tick) repeat the samples of flight tick 0.
//
// Every tick: publish the TRUE state (fd: one CAN FD frame of float32 values stamped with
// the plant's clock, ticks x 1 ms, hold ticks included; classic: the three-frame
// transfer in one sendmmsg), then (lockstep) wait for the RawCommand answering it (same transfer ID), or
// (real time, 1 kHz timerfd) take the newest command received; map it to rotor speeds with
// the protocol's linear ESC curve (decode_raw_command: w = code * 500 / 8191 rad/s);
// integrate 1 ms.
//
// ESC command timeout: a real ESC stops its motor when commands stop. Here: when no valid
// command arrived for more than --command-timeout-ms (default 50 ms of simulated time =
// 50 ticks) the rotors are commanded to 0.
//
// The ESCs' uavcan.equipment.esc.Status (firmware/protocol/esc_status.hpp): each of the four
// ESCs at 10 Hz, staggered by 25 ms (ESC i on the plant ticks k with k mod 100 = 25 i), after
// the tick's state, from plant time --esc-status-from-s on (default 0; a script delays it to
// see the arm refused). On by default with --start-on-ground (the commanded flights, whose
// pre-arm check needs it); off by default on the launch stand (the paper's experiment: its
// flight controller program does not read it, and its recordings and bus-load figures are the
// paper configuration's traffic); --esc-status on|off overrides. 10 Hz: a real DroneCAN ESC
// publishes esc.Status at the rate its firmware is configured for (two on an ArduPilot
// autopilot were reported at about 10 and 20 Hz, ArduPilot issue 15754; MAVLink's ESC_STATUS,
// the same data, recommends about 10 Hz). The flight controller uses it for liveness and
// errors only, and 10 Hz keeps the four ESCs' 3-frame transfers at 1.72 % of a 1 Mbit/s bus on average
// (docs/can-protocol.md "Bus load", bus_load.hpp).
//   rpm: the simulated rotor speed (QuadrotorPlant::rotor_speeds, rad/s) x 60 / (2 pi);
//   power_rating_pct: 100 x speed / the rotor's maximum speed (the demand as a share of the
//     ESC's range; a model of the speed, not of electrical power);
//   error_count: the RawCommand frames from the flight controller the ESCs refused (decode
//     failures) plus the command timeouts they stopped on; one count for all four ESCs,
//     since one RawCommand frame drives them all;
//   voltage 14.8 V, current 0 A, temperature 298.15 K: NOT MODELLED, fixed nominal values
//     (a 4S battery's nominal voltage, 25 degC), so that no NaN reaches a consumer.
//
// Launch stand: the vehicle is held at the paper's initial state, with the simulated clock
// stopped, until the first command with a rotor above 0 (the controller arms after 0.5 s of
// valid state and sends 0 rad/s until then). That command is the command of flight tick 0,
// so the flight matches the in-process one tick for tick.
//
// --start-on-ground (for the commanded flights of fc_node --flight commanded): no launch
// stand; the vehicle stands at rest, level, on a ground plane at z = 0 directly below the
// paper's initial point (x = -3, y = -1), and the clock runs from the first tick, so arming
// and takeoff are real (QuadrotorPlant::rest_on_ground). The plant does not know the
// commanded reference, so it writes no plant_summary.json (its metrics are against the
// paper's helix) and its CSV's reference columns are NaN.
// SIGTERM then ends the run at the next tick with every output written.
// --sensor-fault-on-signal: each SIGUSR1 toggles a sensor fault (every state sent with a NaN
// position, as --invalid-state-after-s), so a script cuts the state at a moment it chooses.
// --pose-fault-on-signal (with --state-source estimator): each SIGUSR1 toggles the motion
// capture's loss instead: no ppcfc.MocapPose is sent while it lasts, the IMU goes on (the
// pose model still draws its fixes, unsent, so its random stream is the same as without the
// fault). The ticks of the toggles and of the last pose sent before each loss are in
// plant_node.json ("pose_fault"). Either option alone: a signal cuts one thing.
//
// Metrics (sil::RunMetrics) come from the TRUE state; the CSV has sil::FlightLog's truth
// columns only: the plant does not know the controller's attitude command or disturbance
// estimate, so it writes no such columns (sil/run_sil joins them from fc_node's
// controller log by sample time).
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <memory>
#include <string>
#include <string_view>
#include <csignal>
#include <sched.h>
#include <sys/stat.h>
#include <vector>

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/protocol/bus_load.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "hal/linux/batch_scheduling.hpp"
#include "hal/linux/command_line.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/socketcan_bus.hpp"
#include "hal/linux/timerfd_tick.hpp"
#include "sil/experiment/closed_loop_flight.hpp"
#include "sil/experiment/flight_log.hpp"
#include "sil/experiment/summary_report.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace {

using fc::hal::linux_host::LinuxMonotonicClock;
using fc::hal::linux_host::SocketCanBus;
using fc::protocol::CanFrame;
using fc::protocol::RawCommandDecodeStatus;

constexpr double kDt_s = 0.001;
constexpr double kGroundZ_m = 0.0;  // --start-on-ground: the ground plane (z down)

// --sensor-fault-on-signal: SIGUSR1 toggles the fault (read once per tick).
volatile std::sig_atomic_t g_sensor_fault_toggles = 0;
extern "C" void on_sensor_fault_signal(int) { g_sensor_fault_toggles = g_sensor_fault_toggles + 1; }
// --start-on-ground: SIGTERM ends the run at the next tick, outputs written (a scripted
// flight ends when its script does, not at a guessed duration).
volatile std::sig_atomic_t g_terminate = 0;
extern "C" void on_terminate_signal(int) { g_terminate = 1; }

// Lockstep: the plant waits (wall time) for the command answering this tick's state. If it
// does not come within kCommandWaitUs, the sample may have been lost (a flood) or the
// flight controller descheduled (a loaded host): the plant sends the same sample again
// (same sample time, new transfer ID) and accepts the command answering any of them, up
// to kStateRetransmissions times with waits doubling to kCommandWaitMaxUs (1.9 s in all),
// so that only a flight controller that is gone, not a slow one, makes a tick run without
// its command (which would make the flight differ from the in-process one). The tick's
// transfer IDs must stay within the 16 a receiver takes as "new" (transfer_id.hpp), so
// 1 + 12 of them. While misses follow each other it waits only kCommandWaitAfterMissUs,
// and the ESC timeout runs in simulated time.
constexpr std::uint32_t kCommandWaitUs = 20'000;
constexpr std::uint32_t kCommandWaitMaxUs = 200'000;
constexpr int kStateRetransmissions = 12;
static_assert(kStateRetransmissions + 1 <= fc::protocol::kMaxForwardTransferIdDistance);
constexpr std::uint32_t kCommandWaitAfterMissUs = 5'000;
constexpr std::uint64_t kStartupWaitTicks = 6000;      // no command ever: 6000 x 5 ms = 30 s
constexpr std::uint64_t kLinkLostExitTicks = 500;      // after the ESC timeout, fly on 0.5 s, then stop (default)

struct Options : fc::hal::linux_host::SilNodeOptions {
  int log_every = 5;
  std::uint32_t command_timeout_ms = 50;
  /// After the ESC timeout, how long the plant flies on without a command before it ends its
  /// run (a controller restarted mid-flight must find it still running).
  std::uint64_t link_lost_exit_ticks = kLinkLostExitTicks;
  bool fd_state = true;
  /// Sensor fault injection: from this flight time on, every state is sent with a NaN
  /// position (the encoder marks it invalid; the receiver must drop it). < 0: never.
  double invalid_state_after_s = -1.0;
  bool start_on_ground = false;
  bool sensor_fault_on_signal = false;
  bool pose_fault_on_signal = false;  ///< SIGUSR1 toggles the pose's loss (--state-source estimator)
  /// The ESCs publish uavcan.equipment.esc.Status from this plant time on.
  double esc_status_from_s = 0.0;
  int esc_status = -1;  ///< -1: as --start-on-ground; 0 off; 1 on
  /// The scenario options of helix_experiment (sensing, rotor lag, mismatch, wind, faults,
  /// seed): the plant process applies them, so the SIL flies what the in-process run flies.
  sil::FlightSpec scenario{};
};

void usage() {
  std::puts("usage: plant_node [--interface vcan0] [--mode lockstep|realtime] [--duration S] [--out DIR]\n"
            "                  [--log-every TICKS] [--command-timeout-ms MS] [--state-format fd|classic]\n"
            "                  [--invalid-state-after-s S] [--start-on-ground] [--sensor-fault-on-signal]\n"
            "                  [--pose-fault-on-signal]   (estimator: SIGUSR1 toggles the pose's loss)\n"
            "                  [--esc-status on|off] [--esc-status-from-s S]\n"
            "                  [--link-lost-exit-s S]   (after the ESC timeout, run on S s without commands; 0.5)\n"
            "                  [scenario options]");
  std::fputs(sil::scenario_option_usage(), stdout);
}

bool parse(int argc, char** argv, Options& o) {
  using fc::hal::linux_host::to_double;
  using fc::hal::linux_host::to_long;
  long n = 0;
  const bool ok = fc::hal::linux_host::parse_sil_node_command_line(
      argc, argv, usage, o, {"--start-on-ground", "--sensor-fault-on-signal", "--pose-fault-on-signal"},
      [&](std::string_view name, std::string_view v) {
    const sil::OptionResult scenario_option = sil::apply_scenario_option(name, v, o.scenario);
    if (scenario_option != sil::OptionResult::kNotMine) return scenario_option == sil::OptionResult::kTaken;
    if (name == "--log-every") {
      if (!to_long(v, 0, 1'000'000, n)) return false;
      o.log_every = static_cast<int>(n);
    } else if (name == "--state-format") {
      if (v != "fd" && v != "classic") return false;
      o.fd_state = v == "fd";
    } else if (name == "--invalid-state-after-s") {
      return to_double(v, o.invalid_state_after_s);
    } else if (name == "--esc-status") {
      if (v != "on" && v != "off") return false;
      o.esc_status = v == "on" ? 1 : 0;
    } else if (name == "--esc-status-from-s") {
      return to_double(v, o.esc_status_from_s) && o.esc_status_from_s >= 0.0;
    } else if (name == "--start-on-ground") {
      o.start_on_ground = true;
    } else if (name == "--sensor-fault-on-signal") {
      o.sensor_fault_on_signal = true;
    } else if (name == "--pose-fault-on-signal") {
      o.pose_fault_on_signal = true;
    } else if (name == "--link-lost-exit-s") {
      if (!to_long(v, 0, 3600, n)) return false;
      o.link_lost_exit_ticks = static_cast<std::uint64_t>(n) * 1000U;
    } else if (name == "--command-timeout-ms") {
      if (!to_long(v, 1, 60'000, n)) return false;
      o.command_timeout_ms = static_cast<std::uint32_t>(n);
    } else {
      return false;
    }
    return true;
  });
  // One thing per signal; the pose exists only on the estimator's sensors.
  const bool pose_fault_ok = !o.pose_fault_on_signal ||
                             (!o.sensor_fault_on_signal && o.scenario.state_source == sil::StateSource::kEstimator);
  return ok && pose_fault_ok && o.duration_s > 0.0 && o.command_timeout_ms > 0;
}

struct DecodeCounters {
  std::uint64_t ok = 0, not_extended = 0, unknown_id = 0, wrong_source_node = 0, wrong_dlc = 0, not_single_frame = 0,
                invalid_scaling = 0, negative_values = 0;
  std::uint64_t rejected() const {
    return not_extended + unknown_id + wrong_source_node + wrong_dlc + not_single_frame + invalid_scaling;
  }
};

class PlantNode {
 public:
  explicit PlantNode(const Options& o)
      : options_(o),
        vehicle_(o.scenario.scenario, start_state(o), kDt_s, 0.25e-3),
        envelope_(sil::envelope_of(spec())),
        metrics_(envelope_, sil::kWindowStart_s, sil::kWindowEnd_s) {}

  /// The paper's initial state, or (--start-on-ground) at rest on the ground below it.
  static fc::VehicleState<double> start_state(const Options& o) {
    fc::VehicleState<double> s = sil::QuadrotorPlant::paper_initial_state();
    if (o.start_on_ground) s.position_m[2] = kGroundZ_m;
    return s;
  }

  sil::FlightSpec spec() const {
    sil::FlightSpec s;
    s.controller = fc::PositionLawKind::kPpcNdicHdo;
    s.precision = sil::Precision::kFloat;
    s.envelope = sil::EnvelopeChoice::kFeasible;
    const auto& h = fc::FlightControllerConfig<double>::kFeasibleDecayRates;
    s.decay_rates_1_s = {h[0], h[1], h[2]};
    s.duration_s = options_.duration_s;
    s.log_every_ticks = options_.log_every;
    s.profile = options_.scenario.profile;
    s.scenario = options_.scenario.scenario;
    s.state_source = options_.scenario.state_source;
    return s;
  }

  static const char* csv_name() { return "ppc-ndic-hdo_float_feasible.csv"; }

  int run() {
    const fc::protocol::AcceptanceFilter filter = fc::protocol::kPlantRxFilter;
    fc::hal::linux_host::SocketCanOptions so;
    so.interface_name = options_.interface_name.c_str();
    so.filters = &filter;
    so.filter_count = 1;
    so.fd_frames = options_.fd_state || on_estimate();
    if (!bus_.open(so)) {
      std::fprintf(stderr, "plant_node: %s: %s (%s)\n", options_.interface_name.c_str(), bus_.last_error(),
                   std::strerror(errno));
      return 1;
    }
    ::mkdir(options_.out_dir.c_str(), 0755);
    sil::FlightLog log(options_.log_every > 0 ? options_.out_dir + "/" + csv_name() : std::string(), options_.log_every,
                       sil::FlightLog::Columns::kTruthOnly);
    flight_ticks_ = static_cast<std::uint64_t>(std::llround(options_.duration_s / kDt_s));
    command_timeout_ticks_ = options_.command_timeout_ms;  // 1 tick = 1 ms
    link_lost_exit_ticks_ = options_.link_lost_exit_ticks;

    fc::hal::linux_host::TimerfdTick timer;
    if (!options_.lockstep && !timer.start(1000)) {
      std::fprintf(stderr, "plant_node: timerfd failed\n");
      return 1;
    }
    if (options_.start_on_ground) {
      vehicle_.set_ground(kGroundZ_m);
      held_ = false;  // no launch stand: the vehicle stands on the ground, the clock runs
      release_us_ = clock_.now_us();
      std::signal(SIGTERM, on_terminate_signal);
    }
    if (options_.sensor_fault_on_signal || options_.pose_fault_on_signal) std::signal(SIGUSR1, on_sensor_fault_signal);
    start_us_ = clock_.now_us();
    const fc::FlightControllerStatus<float> no_status{};  // not written (Columns::kTruthOnly)
    int rc = 0;
    for (;;) {
      if (!options_.lockstep) {
        if (timer.wait() == 0) {
          rc = 1;
          break;
        }
      }
      // 1. Publish the true state of this tick.
      const fc::VehicleState<double> truth = vehicle_.truth();
      tick_first_tid_ = state_tid_;
      publish_tick(true);
      publish_esc_status();

      // 2. The command for it.
      bool got = false;
      if (options_.lockstep) {
        const bool link_lost = ever_commanded_ && ticks_ - last_command_tick_ > command_timeout_ticks_;
        const std::uint32_t wait_us = link_lost ? 0U : consecutive_misses_ == 0 ? kCommandWaitUs : kCommandWaitAfterMissUs;
        got = receive_command(wait_us, true);
        std::uint32_t retry_wait_us = wait_us;
        for (int r = 0; !got && !link_lost && consecutive_misses_ == 0 && r < kStateRetransmissions; ++r) {
          ++state_retransmissions_;
          state_tid_ = fc::protocol::next_transfer_id(state_tid_);
          publish_tick(false);
          got = receive_command(retry_wait_us, true);
          retry_wait_us = std::min(2U * retry_wait_us, kCommandWaitMaxUs);
        }
        if (!got && !link_lost) ++command_wait_timeouts_;
        consecutive_misses_ = got ? 0U : consecutive_misses_ + 1U;
      } else {
        got = receive_command(0U, false);
      }
      if (got) {
        last_command_tick_ = ticks_;
        ever_commanded_ = true;
        if (esc_stopped_) {
          esc_stopped_ = false;
          ++esc_resumes_;
        }
      }
      // 3. ESC command timeout.
      if (ever_commanded_ && ticks_ - last_command_tick_ > command_timeout_ticks_ && !esc_stopped_) {
        esc_stopped_ = true;
        ++esc_timeout_stops_;
        esc_stop_flight_s_ = static_cast<double>(flight_tick_) * kDt_s;
        esc_stop_after_last_command_ms_ = static_cast<double>(ticks_ - last_command_tick_);
        esc_command_ = fc::RotorCommand<double>{};
      }
      if (!ever_commanded_ && ticks_ >= kStartupWaitTicks && options_.lockstep) {
        std::fprintf(stderr, "plant_node: no RawCommand from the flight controller, giving up\n");
        ended_by_ = "no-command-at-start";
        rc = 1;
        break;
      }
      if (held_ && got && std::any_of(esc_command_.rotor_speed_rad_s.begin(), esc_command_.rotor_speed_rad_s.end(),
                                      [](double w) { return w > 0.0; })) {
        held_ = false;
        release_us_ = clock_.now_us();
        release_tick_ = ticks_;
      }
      ++ticks_;
      state_tid_ = fc::protocol::next_transfer_id(state_tid_);
      // The controller gone while the vehicle is still on the launch stand (its stop commands
      // had come, then none): the same end as in flight below, or a real-time run would wait
      // for a release forever (its clock stands still on the stand).
      if (held_ && esc_stopped_ && ticks_ - last_command_tick_ > command_timeout_ticks_ + link_lost_exit_ticks_) {
        ended_by_ = "command-timeout";
        break;
      }
      if (held_) continue;

      // 4. Metrics and log of flight tick k (true state, the command applied from now).
      const double t_s = static_cast<double>(flight_tick_) * kDt_s;
      fc::PositionReference<double> ref = helix_.sample(t_s);
      if (options_.start_on_ground) ref.position_m.setConstant(std::numeric_limits<double>::quiet_NaN());
      std::array<double, 3> error{};
      for (std::size_t i = 0; i < 3; ++i) error[i] = truth.position_m[i] - ref.position_m[static_cast<int>(i)];
      const std::array<double, 4> speeds = esc_command_.rotor_speed_rad_s;
      metrics_.add_sample(t_s, error, truth.euler_rad, speeds);
      log.add(flight_tick_, t_s, truth, ref, envelope_, no_status, speeds, vehicle_.total_disturbance_force_N());
      if (flight_tick_ == flight_ticks_) {
        ended_by_ = "duration";
        break;
      }
      if (g_terminate != 0) {
        ended_by_ = "terminated";
        break;
      }
      if (esc_stopped_ && ticks_ - last_command_tick_ > command_timeout_ticks_ + link_lost_exit_ticks_) {
        ended_by_ = "command-timeout";
        break;
      }
      vehicle_.step(esc_command_);
      ++flight_tick_;
    }
    end_us_ = clock_.now_us();
    if (!options_.lockstep) {
      missed_expirations_ = timer.missed();
      timer_syscalls_ = timer.syscalls();
    }
    write_outputs();
    return rc;
  }

 private:
  bool on_estimate() const { return options_.scenario.state_source == sil::StateSource::kEstimator; }

  // This tick's sensor frames: the state, or (estimator) the pose fix if one is delivered
  // now (not again on a retransmission) and the IMU sample.
  void publish_tick(bool first_of_tick) {
    // The signal is read once per tick, at its first send: a retransmission carries the same
    // sample, so a SIGUSR1 landing between a tick's sends takes effect on the next tick (the
    // toggle tick recorded is then the first tick whose samples are all faulty).
    if (first_of_tick) signal_toggles_this_tick_ = g_sensor_fault_toggles;
    if (!on_estimate()) {
      publish(sensed(vehicle_.measure()));
      return;
    }
    const std::uint64_t now_us = ticks_ * 1000U;
    std::array<fc::protocol::CanAnyFrame, 2> frames{};
    std::size_t n = 0;
    if (first_of_tick) {
      const fc::PoseFix<double> fix = vehicle_.pose_fix();
      const bool pose_lost = pose_fault_now();  // every tick: a toggle is recorded on the tick it is seen
      const bool withheld = fix.valid && pose_lost;
      if (withheld) ++poses_withheld_;
      if (fix.valid && !withheld) {
        last_pose_sent_tick_ = ticks_;
        const std::uint64_t age_ticks =
            std::min<std::uint64_t>(vehicle_.pose_model().latency_ticks(), flight_tick_);
        fc::protocol::MocapPoseEncodeReport report;
        fc::protocol::encode_mocap_pose(fix, now_us - 1000U * age_ticks, pose_tid_, fc::protocol::kPlantNodeId,
                                        frames[n++], &report);
        if (report.invalid_field_mask != 0U) ++poses_with_invalid_fields_;
        pose_tid_ = fc::protocol::next_transfer_id(pose_tid_);
        ++poses_sent_;
      }
    }
    fc::ImuSample<double> imu = vehicle_.imu_sample();
    if (sensor_fault_now()) {
      imu.gyro_rad_s[0] = std::numeric_limits<double>::quiet_NaN();
      ++invalid_states_injected_;
    }
    fc::protocol::RawImuEncodeReport report;
    fc::protocol::encode_raw_imu(imu, now_us, kDt_s, imu_covariance(), state_tid_, fc::protocol::kPlantNodeId,
                                 frames[n++], &report);
    if (report.invalid_field_mask != 0U) ++states_with_invalid_fields_;
    if (bus_.send_batch(frames.data(), n) != n) ++state_send_failures_;
    ++states_sent_;
  }

  // One ESC's uavcan.equipment.esc.Status when its 10 Hz slot is this tick (header comment).
  void publish_esc_status() {
    constexpr std::uint64_t kPeriodTicks = 100, kStaggerTicks = 25;
    const bool on = options_.esc_status < 0 ? options_.start_on_ground : options_.esc_status == 1;
    if (!on || static_cast<double>(ticks_) * kDt_s < options_.esc_status_from_s) return;
    const std::uint64_t slot = ticks_ % kPeriodTicks;
    if (slot % kStaggerTicks != 0U) return;
    const auto esc = static_cast<std::size_t>(slot / kStaggerTicks);
    const double speed_rad_s = vehicle_.plant().rotor_speeds().rotor_speed_rad_s[esc];
    const double max_rad_s = vehicle_.plant().params().rotor_speed_max_rad_s;
    fc::protocol::EscStatusMessage m;
    m.error_count = static_cast<std::uint32_t>(std::min<std::uint64_t>(dec_.rejected() + esc_timeout_stops_, 0xFFFFFFFFU));
    m.voltage_v = kEscNominalVoltage_V;
    m.current_a = 0.0F;
    m.temperature_k = kEscNominalTemperature_K;
    m.rpm = static_cast<std::int32_t>(std::lround(speed_rad_s * 60.0 / (2.0 * std::numbers::pi)));
    m.power_rating_pct = static_cast<std::uint8_t>(std::clamp(std::lround(100.0 * speed_rad_s / max_rad_s), 0L, 127L));
    m.esc_index = static_cast<std::uint8_t>(esc);
    std::array<CanFrame, fc::protocol::kEscStatusFrameCount> frames{};
    const std::size_t n = fc::protocol::encode_esc_status(m, esc_status_tid_, fc::protocol::kPlantNodeId, frames);
    esc_status_tid_ = fc::protocol::next_transfer_id(esc_status_tid_);  // one counter: one type from one node
    if (bus_.send_batch(frames.data(), n) == n) {
      ++esc_statuses_sent_;
    } else {
      ++esc_status_send_failures_;
    }
  }
  static constexpr float kEscNominalVoltage_V = 14.8F;        // not modelled: a 4S battery's nominal
  static constexpr float kEscNominalTemperature_K = 298.15F;  // not modelled: 25 degC

  // The datasheet white noise per 1 kHz sample, the diagonal RawIMU carries.
  fc::protocol::RawImuCovariance imu_covariance() const {
    const sil::ImuParams& p = vehicle_.imu_model().params();
    fc::protocol::RawImuCovariance c;
    for (std::size_t i = 0; i < 3; ++i) {
      c.diagonal[i] = p.gyro.noise_density_per_rt_hz * p.gyro.noise_density_per_rt_hz / kDt_s;
      c.diagonal[3 + i] = p.accel.noise_density_per_rt_hz * p.accel.noise_density_per_rt_hz / kDt_s;
    }
    return c;
  }

  // The signalled fault (SIGUSR1 toggles it) on this tick, its toggles recorded (with the
  // last pose sent before each one).
  bool signalled_fault_now() {
    const bool signalled_fault = (signal_toggles_this_tick_ % 2) == 1;
    if (signalled_fault != sensor_fault_on_) {
      sensor_fault_on_ = signalled_fault;
      if (fault_toggle_count_ < fault_toggle_ticks_.size()) {
        fault_toggle_ticks_[fault_toggle_count_] = ticks_;
        last_pose_before_toggle_ticks_[fault_toggle_count_++] = last_pose_sent_tick_;
      }
    }
    return sensor_fault_on_;
  }
  // A sensor fault on this tick: scheduled (--invalid-state-after-s) or signalled
  // (--sensor-fault-on-signal). Both state sources honour it.
  bool sensor_fault_now() {
    const bool scheduled_fault = options_.invalid_state_after_s >= 0.0 && !held_ &&
                                 static_cast<double>(flight_tick_) * kDt_s >= options_.invalid_state_after_s;
    const bool signalled_fault = options_.sensor_fault_on_signal && signalled_fault_now();
    return scheduled_fault || signalled_fault;
  }
  // The pose withheld on this tick (--pose-fault-on-signal).
  bool pose_fault_now() { return options_.pose_fault_on_signal && signalled_fault_now(); }

  // What the sensors report: the scenario's measurement, or (fault injection) a sample with
  // a NaN position.
  fc::VehicleState<double> sensed(const fc::VehicleState<double>& truth) {
    if (!sensor_fault_now()) return truth;
    fc::VehicleState<double> s = truth;
    s.position_m[0] = std::numeric_limits<double>::quiet_NaN();
    ++invalid_states_injected_;
    return s;
  }

  // A retransmission within a tick carries the same sample time (ticks_ has not moved),
  // so the flight controller answers it without ticking twice.
  void publish(const fc::VehicleState<double>& truth) {
    if (options_.fd_state) {
      fc::protocol::VehicleStateFdEncodeReport report;
      fc::protocol::CanAnyFrame frame;
      fc::protocol::encode_vehicle_state_fd(truth, ticks_ * 1000U, state_tid_, fc::protocol::kPlantNodeId, frame, &report);
      if (report.invalid_field_mask != 0U) ++states_with_invalid_fields_;
      if (bus_.send_batch(&frame, 1) != 1) ++state_send_failures_;
    } else {
      fc::protocol::VehicleStateEncodeReport report;
      const std::size_t nf = fc::protocol::encode_vehicle_state(truth, state_tid_, fc::protocol::kPlantNodeId,
                                                                out_.data(), out_.size(), &report);
      if (report.invalid_field_mask != 0U) ++states_with_invalid_fields_;
      if (bus_.send_batch(out_.data(), nf) != nf) ++state_send_failures_;
    }
    ++states_sent_;
  }

  /// The transfer IDs this tick's state went out with (first .. current, mod 32).
  bool answers_this_tick(std::uint8_t tid) const {
    return fc::protocol::transfer_id_forward_distance(tick_first_tid_, tid) <=
           fc::protocol::transfer_id_forward_distance(tick_first_tid_, state_tid_);
  }

  // Takes the command answering this tick (lockstep: same transfer ID as the state just
  // sent) or, in real time, the newest valid one. Returns true if one was applied.
  bool receive_command(std::uint32_t wait_us, bool match_transfer_id) {
    bool applied = false;
    for (int round = 0; round < 8; ++round) {
      const std::size_t n = wait_us > 0 && !applied
                                ? bus_.receive_batch_wait(in_.data(), in_ts_.data(), in_.size(), wait_us)
                                : bus_.receive_batch(in_.data(), in_ts_.data(), in_.size());
      for (std::size_t i = 0; i < n; ++i) {
        const fc::protocol::RawCommandDecodeResult r = fc::protocol::decode_raw_command(in_[i], scaling_);
        count(r);
        if (!r.ok()) continue;
        if (match_transfer_id && !answers_this_tick(r.transfer_id)) {
          ++late_commands_;  // answers an older state (or a stop sent while waiting)
          continue;
        }
        esc_command_ = r.command;
        applied = true;
      }
      if (applied || n == 0) break;
      if (wait_us == 0 && n < in_.size()) break;
    }
    return applied;
  }

  void count(const fc::protocol::RawCommandDecodeResult& r) {
    switch (r.status) {
      case RawCommandDecodeStatus::kOk: ++dec_.ok; break;
      case RawCommandDecodeStatus::kNotExtended: ++dec_.not_extended; break;
      case RawCommandDecodeStatus::kUnknownId: ++dec_.unknown_id; break;
      case RawCommandDecodeStatus::kWrongSourceNode: ++dec_.wrong_source_node; break;
      case RawCommandDecodeStatus::kWrongDlc: ++dec_.wrong_dlc; break;
      case RawCommandDecodeStatus::kNotSingleFrame: ++dec_.not_single_frame; break;
      case RawCommandDecodeStatus::kInvalidScaling: ++dec_.invalid_scaling; break;
    }
    dec_.negative_values += r.negative_count;
  }

  void write_outputs() {
    const double wall_s = static_cast<double>(end_us_ - start_us_) * 1e-6;
    const double flight_wall_s = release_us_ != 0 ? static_cast<double>(end_us_ - release_us_) * 1e-6 : 0.0;
    const double flight_sim_s = static_cast<double>(flight_tick_) * kDt_s;
    sil::RunSummary summary = metrics_.summary();
    summary.wall_time_s = wall_s;
    // The foundation's summary.json for this one run (run_sil adds the transport fields).
    sil::RunRecord record;
    record.spec = spec();
    record.csv_name = options_.log_every > 0 ? csv_name() : "";
    record.summary = summary;
    if (!options_.start_on_ground &&
        !sil::write_summary_json(options_.out_dir + "/plant_summary.json", options_.duration_s, {record})) {
      std::fprintf(stderr, "plant_node: cannot write plant_summary.json\n");
    }
    const std::string path = options_.out_dir + "/plant_node.json";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) return;
    const auto& b = bus_.counters();
    const std::uint64_t syscalls = b.syscalls + LinuxMonotonicClock::reads() + timer_syscalls_;
    std::fprintf(f, "{\"node\": \"plant_node\", \"mode\": \"%s\", \"interface\": \"%s\", \"ended_by\": \"%s\","
                 " \"state_format\": \"%s\", \"state_source\": \"%s\",\n",
                 options_.lockstep ? "lockstep" : "realtime", options_.interface_name.c_str(), ended_by_,
                 options_.fd_state ? "fd" : "classic", on_estimate() ? "estimator" : "truth");
    if (on_estimate()) {
      std::fprintf(f, " \"sensor_messages\": {\"raw_imu_sent\": %llu, \"mocap_pose_sent\": %llu,"
                   " \"mocap_pose_with_invalid_fields\": %llu, \"raw_imu_frame_worst_case_us\": %.2f,"
                   " \"mocap_pose_frame_worst_case_us\": %.2f},\n",
                   static_cast<unsigned long long>(states_sent_), static_cast<unsigned long long>(poses_sent_),
                   static_cast<unsigned long long>(poses_with_invalid_fields_),
                   fc::protocol::fd_extended_frame_worst_case_us(fc::protocol::kRawImuFrameLength,
                                                                 fc::protocol::kSilNominalBitRateBps,
                                                                 fc::protocol::kSilFdDataBitRateBps),
                   fc::protocol::fd_extended_frame_worst_case_us(fc::protocol::kMocapPoseFrameLength,
                                                                 fc::protocol::kSilNominalBitRateBps,
                                                                 fc::protocol::kSilFdDataBitRateBps));
    }
    std::fprintf(f, " \"ticks\": %llu, \"hold_ticks\": %llu, \"flight_ticks\": %llu, \"flight_s\": %.3f,\n",
                 static_cast<unsigned long long>(ticks_), static_cast<unsigned long long>(release_tick_),
                 static_cast<unsigned long long>(flight_tick_), flight_sim_s);
    std::fprintf(f, " \"wall_s\": %.3f, \"flight_wall_s\": %.3f, \"real_time_factor\": %.3f,"
                 " \"real_time_factor_all_ticks\": %.3f,\n",
                 wall_s, flight_wall_s, flight_wall_s > 0 ? flight_sim_s / flight_wall_s : 0.0,
                 wall_s > 0 ? static_cast<double>(ticks_) * kDt_s / wall_s : 0.0);
    std::fprintf(f, " \"frames_tx\": %llu, \"frames_rx\": %llu, \"frames_rejected\": %llu, \"frames_per_tick_tx\": %.3f,"
                 " \"states_sent\": %llu, \"state_retransmissions\": %llu, \"state_send_failures\": %llu,"
                 " \"states_with_invalid_fields\": %llu, \"invalid_states_injected\": %llu,\n",
                 static_cast<unsigned long long>(b.frames_tx), static_cast<unsigned long long>(b.frames_rx),
                 static_cast<unsigned long long>(dec_.rejected()),
                 static_cast<double>(b.frames_tx) / static_cast<double>(std::max<std::uint64_t>(ticks_, 1)),
                 static_cast<unsigned long long>(states_sent_), static_cast<unsigned long long>(state_retransmissions_),
                 static_cast<unsigned long long>(state_send_failures_),
                 static_cast<unsigned long long>(states_with_invalid_fields_),
                 static_cast<unsigned long long>(invalid_states_injected_));
    // With the sensors, the mean over the frames sent (RawIMU 64 bytes, MocapPose 48), so that
    // run_sil's load from the node counters (frames x this) stays right without a recording.
    const double imu_us = fc::protocol::fd_extended_frame_worst_case_us(
        fc::protocol::kRawImuFrameLength, fc::protocol::kSilNominalBitRateBps, fc::protocol::kSilFdDataBitRateBps);
    const double pose_us = fc::protocol::fd_extended_frame_worst_case_us(
        fc::protocol::kMocapPoseFrameLength, fc::protocol::kSilNominalBitRateBps, fc::protocol::kSilFdDataBitRateBps);
    const double sensor_frames = static_cast<double>(std::max<std::uint64_t>(states_sent_ + poses_sent_, 1));
    std::fprintf(f, " \"state_frame_worst_case_us\": %.2f,\n",
                 on_estimate() ? (static_cast<double>(states_sent_) * imu_us + static_cast<double>(poses_sent_) * pose_us) /
                                     sensor_frames
                 : options_.fd_state ? fc::protocol::fd_extended_frame_worst_case_us(fc::protocol::kVehicleStateFdLength,
                                                                                   fc::protocol::kSilNominalBitRateBps, fc::protocol::kSilFdDataBitRateBps)
                                   : static_cast<double>(fc::protocol::extended_frame_worst_case_bits(8)) * 1e6 / fc::protocol::kSilNominalBitRateBps);
    std::fprintf(f, " \"commands\": {\"ok\": %llu, \"late\": %llu, \"wait_timeouts\": %llu, \"not_extended\": %llu,"
                 " \"unknown_id\": %llu, \"wrong_source_node\": %llu, \"wrong_dlc\": %llu, \"not_single_frame\": %llu,"
                 " \"negative_values\": %llu},\n",
                 static_cast<unsigned long long>(dec_.ok), static_cast<unsigned long long>(late_commands_),
                 static_cast<unsigned long long>(command_wait_timeouts_), static_cast<unsigned long long>(dec_.not_extended),
                 static_cast<unsigned long long>(dec_.unknown_id), static_cast<unsigned long long>(dec_.wrong_source_node),
                 static_cast<unsigned long long>(dec_.wrong_dlc), static_cast<unsigned long long>(dec_.not_single_frame),
                 static_cast<unsigned long long>(dec_.negative_values));
    std::fprintf(f, " \"esc\": {\"curve\": \"linear: w = code * %.1f / 8191 rad/s, code < 0 -> 0\", \"command_timeout_ms\": %u,"
                 " \"timeout_stops\": %llu, \"resumes\": %llu, \"stopped_at_end\": %s, \"stop_flight_time_s\": %.3f,"
                 " \"stop_after_last_command_ms\": %.1f, \"status_sent\": %llu, \"status_send_failures\": %llu,"
                 " \"status_rate_hz_each\": 10, \"status_from_s\": %.3f,"
                 " \"status_not_modelled\": \"voltage 14.8 V, current 0 A, temperature 298.15 K (fixed nominal)\"},\n",
                 static_cast<double>(scaling_.max_rotor_speed_rad_s), options_.command_timeout_ms,
                 static_cast<unsigned long long>(esc_timeout_stops_), static_cast<unsigned long long>(esc_resumes_),
                 esc_stopped_ ? "true" : "false", esc_stop_flight_s_, esc_stop_after_last_command_ms_,
                 static_cast<unsigned long long>(esc_statuses_sent_), static_cast<unsigned long long>(esc_status_send_failures_),
                 options_.esc_status_from_s);
    std::fprintf(f, " \"plant\": {\"rejected_commands\": %zu, \"clamped_commands\": %zu, \"final_z_m\": %.4f},\n",
                 vehicle_.plant().rejected_command_count(), vehicle_.plant().clamped_command_count(),
                 vehicle_.truth().position_m[2]);
    if (options_.start_on_ground) {
      std::fprintf(f, " \"ground\": {\"z_m\": %.3f, \"ticks_on_ground\": %llu, \"arrivals\": %llu,"
                   " \"max_impact_speed_m_s\": %.4f, \"on_ground_at_end\": %s},\n",
                   kGroundZ_m, static_cast<unsigned long long>(vehicle_.ground_ticks()),
                   static_cast<unsigned long long>(vehicle_.ground_arrivals()), vehicle_.max_impact_speed_m_s(),
                   vehicle_.on_ground() ? "true" : "false");
    }
    if (options_.sensor_fault_on_signal) {
      std::fprintf(f, " \"sensor_fault_toggles_at_tick\": [");
      for (std::size_t i = 0; i < fault_toggle_count_; ++i) {
        std::fprintf(f, "%s%llu", i ? ", " : "", static_cast<unsigned long long>(fault_toggle_ticks_[i]));
      }
      std::fprintf(f, "],\n");
    }
    if (options_.pose_fault_on_signal) {
      std::fprintf(f, " \"pose_fault\": {\"poses_withheld\": %llu, \"toggles_at_tick\": [",
                   static_cast<unsigned long long>(poses_withheld_));
      for (std::size_t i = 0; i < fault_toggle_count_; ++i) {
        std::fprintf(f, "%s%llu", i ? ", " : "", static_cast<unsigned long long>(fault_toggle_ticks_[i]));
      }
      std::fprintf(f, "], \"last_pose_sent_before_toggle_at_tick\": [");
      for (std::size_t i = 0; i < fault_toggle_count_; ++i) {
        std::fprintf(f, "%s%llu", i ? ", " : "", static_cast<unsigned long long>(last_pose_before_toggle_ticks_[i]));
      }
      std::fprintf(f, "]},\n");
    }
    std::fprintf(f, " \"bus\": {\"syscalls\": %llu, \"error_frames\": %llu, \"tx_would_block\": %llu, \"rx_kernel_drops\": %llu,"
                 " \"rx_fd_dropped\": %llu, \"wait_timeouts\": %llu, \"tx_errors\": %llu, \"tx_network_down\": %llu,"
                 " \"rx_errors\": %llu, \"network_down_reports\": %llu},\n",
                 static_cast<unsigned long long>(b.syscalls), static_cast<unsigned long long>(b.error_frames),
                 static_cast<unsigned long long>(b.tx_would_block), static_cast<unsigned long long>(b.rx_kernel_drops),
                 static_cast<unsigned long long>(b.rx_fd_dropped), static_cast<unsigned long long>(b.wait_timeouts),
                 static_cast<unsigned long long>(b.tx_errors), static_cast<unsigned long long>(b.tx_network_down),
                 static_cast<unsigned long long>(b.rx_errors), static_cast<unsigned long long>(b.network_down_reports));
    std::fprintf(f, " \"syscalls\": %llu, \"syscalls_per_tick\": %.3f", static_cast<unsigned long long>(syscalls),
                 static_cast<double>(syscalls) / static_cast<double>(std::max<std::uint64_t>(ticks_, 1)));
    if (!options_.lockstep) {
      std::fprintf(f, ", \"missed_expirations\": %llu", static_cast<unsigned long long>(missed_expirations_));
    }
    std::fprintf(f, "}\n");
    std::fclose(f);
  }

  Options options_;
  SocketCanBus bus_;
  LinuxMonotonicClock clock_;
  sil::VehicleSimulation vehicle_;
  sil::EnvelopeSpec envelope_;
  sil::RunMetrics metrics_;
  const fc::HelixTrajectory<double> helix_{};
  const fc::protocol::RawCommandScaling scaling_{};
  std::array<CanFrame, fc::protocol::kVehicleStateFrameCount> out_{};
  std::array<CanFrame, SocketCanBus::kMaxBatch> in_{};
  std::array<std::uint64_t, SocketCanBus::kMaxBatch> in_ts_{};
  fc::RotorCommand<double> esc_command_{};
  DecodeCounters dec_{};

  std::uint8_t state_tid_ = 0;
  std::uint8_t pose_tid_ = 0;
  std::uint8_t esc_status_tid_ = 0;
  std::uint64_t esc_statuses_sent_ = 0, esc_status_send_failures_ = 0;
  std::uint64_t poses_sent_ = 0, poses_with_invalid_fields_ = 0;
  std::uint8_t tick_first_tid_ = 0;
  std::uint64_t state_retransmissions_ = 0;
  bool held_ = true, ever_commanded_ = false, esc_stopped_ = false;
  bool sensor_fault_on_ = false;
  std::sig_atomic_t signal_toggles_this_tick_ = 0;  ///< g_sensor_fault_toggles at this tick's first send
  std::array<std::uint64_t, 16> fault_toggle_ticks_{};  ///< plant ticks at which the signalled fault toggled
  std::size_t fault_toggle_count_ = 0;
  std::array<std::uint64_t, 16> last_pose_before_toggle_ticks_{};  ///< the last pose sent before each toggle
  std::uint64_t last_pose_sent_tick_ = 0, poses_withheld_ = 0;
  std::uint64_t ticks_ = 0, flight_tick_ = 0, flight_ticks_ = 0, release_tick_ = 0, last_command_tick_ = 0;
  std::uint64_t command_timeout_ticks_ = 50;
  std::uint64_t link_lost_exit_ticks_ = kLinkLostExitTicks;
  std::uint64_t consecutive_misses_ = 0;
  std::uint64_t states_sent_ = 0, state_send_failures_ = 0, states_with_invalid_fields_ = 0;
  std::uint64_t invalid_states_injected_ = 0;
  std::uint64_t late_commands_ = 0, command_wait_timeouts_ = 0, esc_timeout_stops_ = 0, esc_resumes_ = 0;
  double esc_stop_flight_s_ = -1.0, esc_stop_after_last_command_ms_ = -1.0;
  std::uint64_t start_us_ = 0, end_us_ = 0, release_us_ = 0;
  std::uint64_t missed_expirations_ = 0, timer_syscalls_ = 0;
  const char* ended_by_ = "running";
};


}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    usage();
    return 2;
  }
  if (o.lockstep && !fc::hal::linux_host::use_batch_scheduling()) std::perror("plant_node: SCHED_BATCH");
  auto node = std::make_unique<PlantNode>(o);
  return node->run();
}
