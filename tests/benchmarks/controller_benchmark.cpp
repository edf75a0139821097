// Benchmarks of the control core on recorded flight states (a real 30 s helix flight,
// so every branch the flight takes is in the mix).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "firmware/app/controller_log_record.hpp"
#include "firmware/app/flight_controller.hpp"
#include "firmware/app/spsc_ring.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "sil/experiment/closed_loop_flight.hpp"
#include "sil/plant/quadrotor_plant.hpp"

namespace {

constexpr int kTicks = 30000;

struct Recording {
  std::vector<fc::VehicleState<double>> states;
  std::vector<fc::PositionReference<double>> references;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    auto controller = std::make_unique<fc::FlightController<double>>();
    controller->configure({});
    sil::QuadrotorPlant plant(sil::PlantParams::paper_perturbed(), sil::DisturbanceConfig{});
    plant.reset(sil::QuadrotorPlant::paper_initial_state());
    const fc::HelixTrajectory<double> helix;
    for (int k = 0; k < kTicks; ++k) {
      r.states.push_back(plant.state());
      r.references.push_back(helix.sample(k * 1e-3));
      plant.set_rotor_speeds(controller->tick(r.states.back(), r.references.back()));
      plant.advance(1e-3);
    }
    return r;
  }();
  return rec;
}

template <typename T>
struct Converted {
  std::vector<fc::VehicleState<T>> states;
  std::vector<fc::PositionReference<T>> references;
};

template <typename T>
const Converted<T>& converted() {
  static const Converted<T> c = [] {
    Converted<T> out;
    for (const auto& s : recording().states) out.states.push_back(fc::cast_state<T>(s));
    for (const auto& r : recording().references) {
      fc::PositionReference<T> t;
      t.position_m = r.position_m.cast<T>();
      t.velocity_m_s = r.velocity_m_s.cast<T>();
      t.accel_m_s2 = r.accel_m_s2.cast<T>();
      t.yaw_rad = static_cast<T>(r.yaw_rad);
      out.references.push_back(t);
    }
    return out;
  }();
  return c;
}

/// position_divider = 1: every tick runs both loops; a huge divider: attitude only
/// (after the first tick). The position loop's own cost is the difference.
template <typename T>
void run_ticks(benchmark::State& state, int position_divider) {
  const Converted<T>& data = converted<T>();
  fc::FlightControllerConfig<T> config;
  config.position_divider = position_divider;
  auto controller = std::make_unique<fc::FlightController<T>>();
  controller->configure(config);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller->tick(data.states[k], data.references[k]));
    if (++k == data.states.size()) k = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <typename T>
void BM_AttitudeTick(benchmark::State& state) {
  run_ticks<T>(state, 1 << 30);
}
template <typename T>
void BM_TickWithPositionLoop(benchmark::State& state) {
  run_ticks<T>(state, 1);
}

/// fc_node's per-tick controller work (1 kHz tick, position loop every 5th) without and
/// with the controller log's push (record from status() into the SPSC ring, as fc_node
/// does). The consumer's drain is the writer's work, not the tick's: it runs with the
/// timer paused, once per ring's worth of records.
template <typename T, bool kWithLog>
void BM_FcNodeTick(benchmark::State& state) {
  const Converted<T>& data = converted<T>();
  fc::FlightControllerConfig<T> config;
  auto controller = std::make_unique<fc::FlightController<T>>();
  controller->configure(config);
  using Ring = fc::SpscRing<fc::ControllerLogRecord<T>, 1024>;
  auto ring = std::make_unique<Ring>();
  fc::ControllerLogRecord<T> drained{};
  const auto divider = static_cast<std::size_t>(config.position_divider);
  std::size_t k = 0;
  std::uint64_t sample_time_us = 0;
  for (auto _ : state) {
    const fc::RotorCommand<T> command = controller->tick(data.states[k], data.references[k]);
    benchmark::DoNotOptimize(command);
    if constexpr (kWithLog) {
      if (k % divider == 0) {
        ring->push(fc::make_controller_log_record(controller->status(), sample_time_us,
                                                  static_cast<std::uint32_t>(k), command));
        if (ring->size() == Ring::capacity()) {
          state.PauseTiming();
          while (ring->pop(drained)) benchmark::DoNotOptimize(drained);
          state.ResumeTiming();
        }
      }
    }
    sample_time_us += 1000;
    if (++k == data.states.size()) k = 0;
  }
  if constexpr (kWithLog) state.counters["dropped"] = static_cast<double>(ring->dropped());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// The log's cost alone, once per position tick: build the record from a flown
/// controller's status() and push it (drain paused, as above).
template <typename T>
void BM_ControllerLogPush(benchmark::State& state) {
  const Converted<T>& data = converted<T>();
  auto controller = std::make_unique<fc::FlightController<T>>();
  controller->configure(fc::FlightControllerConfig<T>{});
  for (std::size_t k = 0; k < 1000; ++k) controller->tick(data.states[k], data.references[k]);
  const fc::RotorCommand<T> command = controller->tick(data.states[1000], data.references[1000]);
  using Ring = fc::SpscRing<fc::ControllerLogRecord<T>, 1024>;
  auto ring = std::make_unique<Ring>();
  fc::ControllerLogRecord<T> drained{};
  std::uint64_t sample_time_us = 0;
  for (auto _ : state) {
    ring->push(fc::make_controller_log_record(controller->status(), sample_time_us, 0U, command));
    sample_time_us += 5000;
    if (ring->size() == Ring::capacity()) {
      state.PauseTiming();
      while (ring->pop(drained)) benchmark::DoNotOptimize(drained);
      state.ResumeTiming();
    }
  }
  state.counters["record_bytes"] = static_cast<double>(sizeof(fc::ControllerLogRecord<T>));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_InProcessFlight30s(benchmark::State& state) {
  sil::FlightSpec spec;
  spec.precision = state.range(0) == 0 ? sil::Precision::kFloat : sil::Precision::kDouble;
  spec.log_every_ticks = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sil::fly(spec));
  // Simulated seconds per wall-clock second.
  state.counters["real_time_factor"] =
      benchmark::Counter(spec.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_AttitudeTick<float>);
BENCHMARK(BM_AttitudeTick<double>);
BENCHMARK(BM_TickWithPositionLoop<float>);
BENCHMARK(BM_TickWithPositionLoop<double>);
BENCHMARK(BM_FcNodeTick<float, false>);
BENCHMARK(BM_FcNodeTick<float, true>);
BENCHMARK(BM_FcNodeTick<double, false>);
BENCHMARK(BM_FcNodeTick<double, true>);
BENCHMARK(BM_ControllerLogPush<float>);
BENCHMARK(BM_ControllerLogPush<double>);
BENCHMARK(BM_InProcessFlight30s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
