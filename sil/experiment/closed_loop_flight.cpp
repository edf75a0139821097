#include "sil/experiment/closed_loop_flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "firmware/app/flight_controller.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "firmware/guidance/reference_trajectory.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "sil/experiment/flight_log.hpp"
#include "sil/experiment/host_scalar.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace sil {
namespace {

constexpr double kTick_s = 0.001;

template <typename T>
fc::FlightControllerConfig<T> controller_config(const FlightSpec& spec) {
  fc::FlightControllerConfig<T> c = fc::FlightControllerConfig<T>::paper();
  if (spec.profile == ControllerProfile::kFlight) c = fc::FlightControllerConfig<T>::flight();
  if (spec.profile == ControllerProfile::kFlightDecoupled) c = fc::FlightControllerConfig<T>::flight_decoupled();
  c.position_law = spec.controller;
  c.set_decay_rates({from_host_double<T>(spec.decay_rates_1_s[0]), from_host_double<T>(spec.decay_rates_1_s[1]),
                     from_host_double<T>(spec.decay_rates_1_s[2])});
  c.tilt_max_rad = from_host_double<T>(spec.tilt_limit_deg * std::numbers::pi / 180.0);
  return c;
}

/// The state and command exactly as they cross the bus (docs/can-protocol.md): the plant's
/// encoder and the controller's receiver for the state, the controller's encoder and the
/// ESC's decoder for the rotor speeds.
template <typename T>
class CanCodecLink {
 public:
  explicit CanCodecLink(bool classic_state) : classic_state_(classic_state) {}

  fc::VehicleState<T> state(const fc::VehicleState<double>& truth, std::uint64_t tick) {
    const auto transfer_id = static_cast<std::uint8_t>(tick % 32U);
    if (!classic_state_) {
      fc::protocol::CanAnyFrame frame;
      fc::protocol::encode_vehicle_state_fd(truth, 1000U * tick, transfer_id, fc::protocol::kPlantNodeId, frame);
      fd_receiver_.accept(frame, 1000U * tick);
      return fd_receiver_.latest_state();
    }
    fc::protocol::CanFrame frames[4];
    const std::size_t n =
        fc::protocol::encode_vehicle_state(truth, transfer_id, fc::protocol::kPlantNodeId, frames, 4);
    for (std::size_t i = 0; i < n; ++i) receiver_.accept(frames[i], 1000U * tick);
    return receiver_.latest_state();
  }

  fc::RotorCommand<double> command(const fc::RotorCommand<T>& cmd, std::uint64_t tick) const {
    fc::RotorCommand<float> as_float;
    for (std::size_t i = 0; i < 4; ++i) as_float.rotor_speed_rad_s[i] = static_cast<float>(cmd.rotor_speed_rad_s[i]);
    const fc::protocol::RawCommandScaling scaling{};
    const fc::protocol::CanFrame frame = fc::protocol::encode_raw_command(
        as_float, scaling, static_cast<std::uint8_t>(tick % 32U), fc::protocol::kFlightControllerNodeId);
    return fc::protocol::decode_raw_command(frame, scaling).command;
  }

 private:
  bool classic_state_;
  fc::protocol::BasicVehicleStateReceiver<T> receiver_{};
  fc::protocol::BasicVehicleStateFdReceiver<T> fd_receiver_{};
};

template <typename T>
typename fc::InertialNavigationFilter<T>::Params estimator_params(const FlightSpec& spec) {
  typename fc::InertialNavigationFilter<T>::Params p{};
  p.dt_s = static_cast<T>(kTick_s);
  const double latency_s =
      spec.estimator_pose_latency_ms >= 0.0 ? spec.estimator_pose_latency_ms * 1e-3 : spec.scenario.pose.latency_s;
  p.pose_latency_ticks = static_cast<std::size_t>(std::llround(latency_s / kTick_s));
  return p;
}

template <typename To, typename From, std::size_t N>
std::array<To, N> cast_array(const std::array<From, N>& a) {
  std::array<To, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<To>(a[i]);
  return out;
}

/// The estimator in the loop and its accuracy against the truth, tick by tick.
template <typename T>
class EstimatorInLoop {
 public:
  bool configure(const FlightSpec& spec) {
    through_can_codec_ = spec.through_can_codec;
    return filter_.configure(estimator_params<T>(spec)) == fc::InertialNavigationFilter<T>::ConfigureResult::kOk;
  }

  fc::VehicleState<T> state(VehicleSimulation& vehicle) {
    const fc::ImuSample<double> imu = vehicle.imu_sample();
    const fc::PoseFix<double> fix = vehicle.pose_fix();
    fc::ImuSample<T> imu_t;
    imu_t.gyro_rad_s = cast_array<T>(imu.gyro_rad_s);
    imu_t.specific_force_m_s2 = cast_array<T>(imu.specific_force_m_s2);
    imu_t.valid = imu.valid;
    fc::PoseFix<T> fix_t;
    fix_t.position_m = cast_array<T>(fix.position_m);
    fix_t.attitude_wxyz = cast_array<T>(fix.attitude_wxyz);
    fix_t.valid = fix.valid;
    if (through_can_codec_) through_codecs(vehicle, imu, fix, imu_t, fix_t);
    const fc::VehicleState<T> estimate = filter_.update(imu_t, fix_t);
    record(vehicle, estimate);
    return estimate;
  }

  const fc::InertialNavigationFilter<T>& filter() const { return filter_; }
  EstimatorAccuracy accuracy(const VehicleSimulation& vehicle) const {
    EstimatorAccuracy a = accuracy_;
    const double n = samples_ > 0 ? static_cast<double>(samples_) : 1.0;
    for (std::size_t i = 0; i < 3; ++i) {
      a.rms_position_err_m[i] = std::sqrt(sum_sq_p_[i] / n);
      a.rms_velocity_err_m_s[i] = std::sqrt(sum_sq_v_[i] / n);
      a.final_gyro_bias_err_rad_s[i] =
          static_cast<double>(filter_.gyro_bias_rad_s()[static_cast<int>(i)]) - vehicle.imu_model().gyro_bias_rad_s()[i];
    }
    a.rms_attitude_err_rad = std::sqrt(sum_sq_att_ / n);
    const auto& c = filter_.counters();
    a.position_gated = c.position_gated;
    a.attitude_gated = c.attitude_gated;
    a.position_resets = c.position_resets;
    a.imu_rejected = c.imu_invalid + c.imu_saturated;
    a.fixes_used = c.fixes_used;
    return a;
  }

 private:
  // The SIL's sensor path (plant_node --state-source estimator, estimator_state_source.hpp):
  // RawIMU and MocapPose through their encoders and receivers, stamped on the tick clock.
  void through_codecs(const VehicleSimulation& vehicle, const fc::ImuSample<double>& imu,
                      const fc::PoseFix<double>& fix, fc::ImuSample<T>& imu_t, fc::PoseFix<T>& fix_t) {
    const std::uint64_t tick = vehicle.tick();
    const std::uint64_t now_us = 1000U * tick;
    const auto tid = static_cast<std::uint8_t>(tick % 32U);
    fix_t.valid = false;
    if (fix.valid) {
      const std::uint64_t age = std::min<std::uint64_t>(vehicle.pose_model().latency_ticks(), tick);
      fc::protocol::CanAnyFrame frame;
      fc::protocol::encode_mocap_pose(fix, now_us - 1000U * age, static_cast<std::uint8_t>(pose_count_++ % 32U),
                                      fc::protocol::kPlantNodeId, frame);
      if (pose_rx_.accept(frame, now_us)) fix_t = pose_rx_.latest_fix();
    }
    const ImuParams& p = vehicle.imu_model().params();
    fc::protocol::RawImuCovariance cov;
    for (std::size_t i = 0; i < 3; ++i) {
      cov.diagonal[i] = p.gyro.noise_density_per_rt_hz * p.gyro.noise_density_per_rt_hz / kTick_s;
      cov.diagonal[3 + i] = p.accel.noise_density_per_rt_hz * p.accel.noise_density_per_rt_hz / kTick_s;
    }
    fc::protocol::CanAnyFrame frame;
    fc::protocol::encode_raw_imu(imu, now_us, kTick_s, cov, tid, fc::protocol::kPlantNodeId, frame);
    imu_t = imu_rx_.accept(frame, now_us) ? imu_rx_.latest_sample() : fc::ImuSample<T>{};
  }

  void record(const VehicleSimulation& vehicle, const fc::VehicleState<T>& estimate) {
    if (!filter_.initialized()) return;
    const fc::VehicleState<double> truth = vehicle.truth();
    for (std::size_t i = 0; i < 3; ++i) {
      const double ep = static_cast<double>(estimate.position_m[i]) - truth.position_m[i];
      const double ev = static_cast<double>(estimate.velocity_m_s[i]) - truth.velocity_m_s[i];
      sum_sq_p_[i] += ep * ep;
      sum_sq_v_[i] += ev * ev;
      accuracy_.max_position_err_m[i] = std::max(accuracy_.max_position_err_m[i], std::abs(ep));
    }
    const std::array<double, 4> qt = quaternion_from_euler(truth.euler_rad);
    const auto& qe = filter_.output_attitude_wxyz();
    double dot = 0.0;
    for (std::size_t i = 0; i < 4; ++i) dot += qt[i] * static_cast<double>(qe[static_cast<int>(i)]);
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(dot)));
    sum_sq_att_ += angle * angle;
    if (!filter_.health().pose) ++accuracy_.pose_unhealthy_ticks;
    ++samples_;
  }

  fc::InertialNavigationFilter<T> filter_{};
  bool through_can_codec_ = false;
  fc::protocol::BasicRawImuReceiver<T> imu_rx_{};
  fc::protocol::BasicMocapPoseReceiver<T> pose_rx_{};
  std::uint64_t pose_count_ = 0;
  EstimatorAccuracy accuracy_{};
  std::array<double, 3> sum_sq_p_{};
  std::array<double, 3> sum_sq_v_{};
  double sum_sq_att_ = 0.0;
  std::uint64_t samples_ = 0;
};

/// The scripted dropout's figures (PoseGapReport), tick by tick after the controller ran.
template <typename T>
class PoseGapProbe {
 public:
  explicit PoseGapProbe(const FaultSchedule& f)
      : active_(f.dropout_start_s >= 0.0 && f.dropout_length_s > 0.0),
        start_s_(f.dropout_start_s),
        end_s_(f.dropout_start_s + f.dropout_length_s) {
    report_.start_s = f.dropout_start_s;
    report_.length_s = f.dropout_length_s;
  }

  void add(double t_s, const fc::VehicleState<double>& truth, const fc::VehicleState<T>& estimate,
           const fc::InertialNavigationFilter<T>& filter, const std::array<double, 4>& speeds, double lift_N,
           const std::array<double, 3>& attitude_ref_rad, const std::array<double, 3>& error_m) {
    if (!active_) return;
    const double eps = 0.5 * kTick_s;
    const bool in_gap = t_s >= start_s_ - eps && t_s < end_s_ - eps;
    double rotor_step = 0.0, att_step = 0.0;
    for (std::size_t i = 0; i < 4; ++i) rotor_step = std::max(rotor_step, std::abs(speeds[i] - prev_speeds_[i]));
    for (std::size_t i = 0; i < 3; ++i) att_step = std::max(att_step, std::abs(attitude_ref_rad[i] - prev_att_[i]));
    const double lift_step = std::abs(lift_N - prev_lift_N_);
    if (has_prev_ && t_s >= start_s_ - 1.0 - eps && t_s < start_s_ - eps) {
      report_.rotor_step_before_rad_s = std::max(report_.rotor_step_before_rad_s, rotor_step);
      report_.lift_step_before_N = std::max(report_.lift_step_before_N, lift_step);
      report_.attitude_ref_step_before_rad = std::max(report_.attitude_ref_step_before_rad, att_step);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (t_s >= start_s_ - report_.length_s - 1.0 - eps && t_s < start_s_ - eps) {
        report_.tracking_err_before_m[i] = std::max(report_.tracking_err_before_m[i], std::abs(error_m[i]));
      }
      if (t_s >= start_s_ - eps && t_s < end_s_ + 1.0 - eps) {
        report_.tracking_err_gap_m[i] = std::max(report_.tracking_err_gap_m[i], std::abs(error_m[i]));
      }
      const double sigma = std::sqrt(static_cast<double>(filter.translation_covariance(i)(0, 0)));
      if (t_s < start_s_ - eps) report_.position_sigma_before_m[i] = sigma;
      if (in_gap) {
        report_.position_sigma_at_end_m[i] = sigma;
        report_.max_position_drift_m[i] = std::max(report_.max_position_drift_m[i],
            std::abs(static_cast<double>(estimate.position_m[i]) - truth.position_m[i]));
        report_.max_velocity_drift_m_s[i] = std::max(report_.max_velocity_drift_m_s[i],
            std::abs(static_cast<double>(estimate.velocity_m_s[i]) - truth.velocity_m_s[i]));
      }
    }
    if (in_gap) gated_at_end_ = filter.counters().position_gated;
    if (t_s >= end_s_ - eps && !report_.first_fix_s && filter.position_updated()) {
      report_.first_fix_s = t_s;
      report_.gated_after_gap = filter.counters().position_gated - gated_at_end_;
      double nis = 0.0;
      for (int i = 0; i < 3; ++i) {
        nis += static_cast<double>(filter.position_innovation_m()[i]) * static_cast<double>(filter.position_innovation_m()[i]) /
               static_cast<double>(filter.position_innovation_variance_m2()[i]);
        const auto u = static_cast<std::size_t>(i);
        report_.recovery_position_step_m[u] = (static_cast<double>(estimate.position_m[u]) - prev_estimate_[u]) -
                                              (truth.position_m[u] - prev_truth_[u]);
      }
      report_.first_fix_nis = nis;
    }
    if (report_.first_fix_s && t_s < *report_.first_fix_s + 0.05 - eps) {
      report_.rotor_step_recovery_rad_s = std::max(report_.rotor_step_recovery_rad_s, rotor_step);
      report_.lift_step_recovery_N = std::max(report_.lift_step_recovery_N, lift_step);
      report_.attitude_ref_step_recovery_rad = std::max(report_.attitude_ref_step_recovery_rad, att_step);
    }
    prev_speeds_ = speeds;
    prev_lift_N_ = lift_N;
    prev_att_ = attitude_ref_rad;
    for (std::size_t i = 0; i < 3; ++i) {
      prev_estimate_[i] = static_cast<double>(estimate.position_m[i]);
      prev_truth_[i] = truth.position_m[i];
    }
    has_prev_ = true;
  }

  std::optional<PoseGapReport> report() const {
    if (!active_) return std::nullopt;
    return report_;
  }

 private:
  bool active_;
  double start_s_, end_s_;
  PoseGapReport report_{};
  std::uint32_t gated_at_end_ = 0;
  bool has_prev_ = false;
  std::array<double, 4> prev_speeds_{};
  double prev_lift_N_ = 0.0;
  std::array<double, 3> prev_att_{}, prev_estimate_{}, prev_truth_{};
};

template <typename T>
RunSummary fly_as(const FlightSpec& spec) {
  const auto wall_start = std::chrono::steady_clock::now();
  if constexpr (fc::math::kIsFixed<T>) fc::math::reset_fixed_overflow_count();
  // The controller is large (fixed-size state only); keep it off the stack.
  auto controller = std::make_unique<fc::FlightController<T>>();
  if (controller->configure(controller_config<T>(spec)) != fc::FlightController<T>::ConfigureResult::kOk) {
    std::fprintf(stderr, "flight controller rejected its configuration\n");
    RunSummary failed;
    failed.finite = false;
    return failed;
  }
  VehicleSimulation vehicle(spec.scenario, QuadrotorPlant::paper_initial_state(), kTick_s, spec.plant_step_s);


  const fc::VehicleState<double> start = QuadrotorPlant::paper_initial_state();
  fc::ReferenceTrajectory<T> reference_for_controller;
  fc::ReferenceTrajectory<double> reference_truth;
  {
    typename fc::ReferenceTrajectory<T>::Params p{};
    p.kind = spec.reference;
    p.start_position_m = fc::Vec3<T>(from_host_double<T>(start.position_m[0]), from_host_double<T>(start.position_m[1]),
                                     from_host_double<T>(start.position_m[2]));
    fc::ReferenceTrajectory<double>::Params q{};
    q.kind = spec.reference;
    q.start_position_m = fc::Vec3<double>(start.position_m[0], start.position_m[1], start.position_m[2]);
    if (reference_for_controller.configure(p) != fc::ReferenceTrajectory<T>::ConfigureResult::kOk ||
        reference_truth.configure(q) != fc::ReferenceTrajectory<double>::ConfigureResult::kOk) {
      std::fprintf(stderr, "reference rejected its configuration\n");
      RunSummary failed;
      failed.finite = false;
      return failed;
    }
  }
  const EnvelopeSpec envelope = envelope_of(spec);
  RunMetrics metrics(envelope, kWindowStart_s, kWindowEnd_s, spec.duration_s - kFinalWindowLength_s,
                     spec.duration_s, spec.tilt_limit_deg);
  FlightLog log(spec.csv_path, spec.log_every_ticks);
  // The CAN codecs and the estimator exist for float and double only: the fixed-point
  // build's codec twin is fc_node's (node_scalar.hpp), the float receiver and encoder with
  // the state converted to Q31.32 and the command back to float at the boundary; it does
  // not estimate yet.
  using HostScalar = std::conditional_t<fc::math::kIsFixed<T>, float, T>;
  CanCodecLink<HostScalar> codec(spec.classic_state_codec);
  const bool on_estimate = spec.state_source == StateSource::kEstimator;
  auto estimator = std::make_unique<EstimatorInLoop<HostScalar>>();
  if (fc::math::kIsFixed<T> && on_estimate) {
    std::fprintf(stderr, "the fixed-point build has no estimator yet\n");
    RunSummary failed;
    failed.finite = false;
    return failed;
  }
  if (on_estimate && !estimator->configure(spec)) {
    std::fprintf(stderr, "estimator rejected its configuration\n");
    RunSummary failed;
    failed.finite = false;
    return failed;
  }

  PoseGapProbe<HostScalar> gap_probe(spec.scenario.faults);
  const auto ticks = static_cast<std::uint64_t>(std::llround(spec.duration_s / kTick_s));
  for (std::uint64_t k = 0; k <= ticks; ++k) {
    const double t_s = static_cast<double>(k) * kTick_s;
    const fc::VehicleState<double> truth = vehicle.truth();
    fc::VehicleState<T> measured;
    if constexpr (fc::math::kIsFixed<T>) {
      const fc::VehicleState<double> sensed = vehicle.measure();
      measured = cast_state_from_host<T>(spec.through_can_codec ? fc::cast_state<double>(codec.state(sensed, k)) : sensed);
    } else if (on_estimate) {
      measured = estimator->state(vehicle);
    } else {
      const fc::VehicleState<double> sensed = vehicle.measure();
      measured = spec.through_can_codec ? codec.state(sensed, k) : cast_state_from_host<T>(sensed);
    }
    const fc::PositionReference<T> sampled = reference_for_controller.sample(from_host_double<T>(t_s));
    const fc::RotorCommand<T> command = spec.position_loop_deferred ? controller->tick_position_deferred(measured, sampled)
                                                                    : controller->tick(measured, sampled);

    fc::RotorCommand<double> applied;
    if constexpr (fc::math::kIsFixed<T>) {
      if (spec.through_can_codec) {
        fc::RotorCommand<float> as_float;
        for (std::size_t i = 0; i < 4; ++i) {
          as_float.rotor_speed_rad_s[i] = static_cast<float>(to_host_double(command.rotor_speed_rad_s[i]));
        }
        applied = codec.command(as_float, k);
      }
    } else {
      if (spec.through_can_codec) applied = codec.command(command, k);
    }
    if (!spec.through_can_codec) {
      for (std::size_t i = 0; i < 4; ++i) applied.rotor_speed_rad_s[i] = to_host_double(command.rotor_speed_rad_s[i]);
    }
    std::array<double, 4> speeds{};
    for (std::size_t i = 0; i < 4; ++i) speeds[i] = applied.rotor_speed_rad_s[i];
    const fc::PositionReference<double> ref = reference_truth.sample(t_s);
    std::array<double, 3> error{};
    for (std::size_t i = 0; i < 3; ++i) error[i] = truth.position_m[i] - ref.position_m[static_cast<int>(i)];
    metrics.add_sample(t_s, error, truth.euler_rad, speeds);
    if constexpr (!fc::math::kIsFixed<T>) {
      if (on_estimate) {
        const fc::FlightControllerStatus<T>& st = controller->status();
        gap_probe.add(t_s, truth, measured, estimator->filter(), speeds, static_cast<double>(st.lift_N),
                      {static_cast<double>(st.attitude_reference_rad[0]), static_cast<double>(st.attitude_reference_rad[1]),
                       static_cast<double>(st.attitude_reference_rad[2])},
                      error);
      }
    }
    log.add(k, t_s, truth, ref, envelope, controller->status(), speeds, vehicle.total_disturbance_force_N());
    if (k == ticks) break;
    vehicle.step(applied);
  }
  RunSummary summary = metrics.summary();
  const fc::FlightControllerStatus<T>& status = controller->status();
  summary.limit_counts = {status.tilt_limited_count, status.thrust_limited_count, status.envelope_clamp_count,
                          status.mixer_saturation_count};
  if (on_estimate) {
    summary.estimator = estimator->accuracy(vehicle);
    summary.pose_gap = gap_probe.report();
  }
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if constexpr (fc::math::kIsFixed<T>) summary.fixed_overflow_count = fc::math::fixed_overflow_count();
  return summary;
}

}  // namespace

EnvelopeSpec envelope_of(const FlightSpec& spec) {
  EnvelopeSpec e;
  e.decay_rate_1_s = spec.decay_rates_1_s;
  return e;
}

RunSummary fly(const FlightSpec& spec) {
  switch (spec.precision) {
    case Precision::kDouble: return fly_as<double>(spec);
    case Precision::kFixed: return fly_as<fc::Q32>(spec);
    case Precision::kFloat: break;
  }
  return fly_as<float>(spec);
}

}  // namespace sil
