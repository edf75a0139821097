#include "sil/experiment/closed_loop_flight.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/reference_trajectory.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "sil/experiment/flight_log.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace sil {
namespace {

constexpr double kTick_s = 0.001;

template <typename T>
fc::FlightControllerConfig<T> controller_config(const FlightSpec& spec) {
  fc::FlightControllerConfig<T> c = spec.profile == ControllerProfile::kFlight ? fc::FlightControllerConfig<T>::flight()
                                                                               : fc::FlightControllerConfig<T>::paper();
  c.position_law = spec.controller;
  c.set_decay_rates({static_cast<T>(spec.decay_rates_1_s[0]), static_cast<T>(spec.decay_rates_1_s[1]),
                     static_cast<T>(spec.decay_rates_1_s[2])});
  c.tilt_max_rad = static_cast<T>(spec.tilt_limit_deg * std::numbers::pi / 180.0);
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
RunSummary fly_as(const FlightSpec& spec) {
  const auto wall_start = std::chrono::steady_clock::now();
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
    p.start_position_m = fc::Vec3<T>(static_cast<T>(start.position_m[0]), static_cast<T>(start.position_m[1]),
                                     static_cast<T>(start.position_m[2]));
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
  CanCodecLink<T> codec(spec.classic_state_codec);

  const auto ticks = static_cast<std::uint64_t>(std::llround(spec.duration_s / kTick_s));
  for (std::uint64_t k = 0; k <= ticks; ++k) {
    const double t_s = static_cast<double>(k) * kTick_s;
    const fc::VehicleState<double> truth = vehicle.truth();
    const fc::VehicleState<double> sensed = vehicle.measure();
    const fc::VehicleState<T> measured = spec.through_can_codec ? codec.state(sensed, k) : fc::cast_state<T>(sensed);
    const fc::RotorCommand<T> command = controller->tick(measured, reference_for_controller.sample(static_cast<T>(t_s)));

    fc::RotorCommand<double> applied;
    if (spec.through_can_codec) {
      applied = codec.command(command, k);
    } else {
      for (std::size_t i = 0; i < 4; ++i) applied.rotor_speed_rad_s[i] = static_cast<double>(command.rotor_speed_rad_s[i]);
    }
    std::array<double, 4> speeds{};
    for (std::size_t i = 0; i < 4; ++i) speeds[i] = applied.rotor_speed_rad_s[i];
    const fc::PositionReference<double> ref = reference_truth.sample(t_s);
    std::array<double, 3> error{};
    for (std::size_t i = 0; i < 3; ++i) error[i] = truth.position_m[i] - ref.position_m[static_cast<int>(i)];
    metrics.add_sample(t_s, error, truth.euler_rad, speeds);
    log.add(k, t_s, truth, ref, envelope, controller->status(), speeds, vehicle.total_disturbance_force_N());
    if (k == ticks) break;
    vehicle.step(applied);
  }
  RunSummary summary = metrics.summary();
  const fc::FlightControllerStatus<T>& status = controller->status();
  summary.limit_counts = {status.tilt_limited_count, status.thrust_limited_count, status.envelope_clamp_count,
                          status.mixer_saturation_count};
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace

EnvelopeSpec envelope_of(const FlightSpec& spec) {
  EnvelopeSpec e;
  e.decay_rate_1_s = spec.decay_rates_1_s;
  return e;
}

RunSummary fly(const FlightSpec& spec) {
  return spec.precision == Precision::kDouble ? fly_as<double>(spec) : fly_as<float>(spec);
}

}  // namespace sil
