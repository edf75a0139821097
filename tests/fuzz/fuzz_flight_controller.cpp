// FlightController::tick (firmware/app/flight_controller.hpp) for every position law, both
// configurations (paper(), flight()) and both precisions, on garbage states and references.
//
// Input: byte 0 picks law (bits 0-1), configuration (bit 2), precision (bit 3); then up to
// kMaxSegments segments, each: length byte (1..64 ticks), a mask of the 16 channels that
// carry garbage (12 state values, reference position, velocity, acceleration, yaw), a mode
// byte (bit 0: garbage on every other tick only, bit 1: the garbage value ramps each tick)
// and one value per garbage channel of any class (finite, huge, denormal, inf, NaN;
// fuzz_input.hpp take_scalar). The other channels hold a level hover at the reference.
//
// Invariants:
//   - every tick: every rotor speed finite and inside the mixer's limits
//     [rotor_speed_min_rad_s, rotor_speed_max_rad_s]; no status counter decreases; the
//     estimates the status reports are finite;
//   - recovery: once garbage stops (clean hover samples at the reference), the controller
//     is back in normal operation within kRecoveryTicks ticks: over the kCleanCheckTicks
//     ticks that follow no sample is rejected or gated, no observer resets, no value is
//     stopped inside a component, and the command stays finite and in range.
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/app/flight_controller.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

constexpr int kMaxSegments = 12;
// 10 position periods: the jump gates accept a new level after gate_accept_after (3)
// consecutive rejections, a non-finite observer state resets on the tick it is seen.
constexpr int kRecoveryTicks = 50;
constexpr int kCleanCheckTicks = 100;

template <typename T>
struct Channels {
  fc::VehicleState<T> state;
  fc::PositionReference<T> reference;
};

template <typename T>
Channels<T> hover() {
  Channels<T> c;
  c.state.position_m = {T(0), T(0), T(-1)};
  c.reference.position_m = fc::Vec3<T>(T(0), T(0), T(-1));
  return c;
}

template <typename T>
T* channel(Channels<T>& c, int i, int component) {
  const auto k = static_cast<std::size_t>(component);
  switch (i) {
    case 0: return &c.state.position_m[k];
    case 1: return &c.state.velocity_m_s[k];
    case 2: return &c.state.euler_rad[k];
    case 3: return &c.state.body_rate_rad_s[k];
    case 4: return &c.reference.position_m[component];
    case 5: return &c.reference.velocity_m_s[component];
    case 6: return &c.reference.accel_m_s2[component];
    default: return &c.reference.yaw_rad;
  }
}

template <typename T>
struct CounterSnapshot {
  std::uint32_t values[12];
  explicit CounterSnapshot(const fc::FlightControllerStatus<T>& s)
      : values{s.tilt_limited_count,          s.thrust_limited_count,          s.envelope_clamp_count,
               s.rejected_position_samples,   s.position_component_rejections, s.implausible_position_samples,
               s.mixer_saturation_count,      s.pitch_floor_count,             s.rejected_attitude_samples,
               s.observer_resets,             s.attitude_component_rejections, s.tilt_over_limit_count} {}
  bool none_below(const CounterSnapshot& before) const {
    for (int i = 0; i < 12; ++i) {
      if (values[i] < before.values[i]) return false;
    }
    return true;
  }
};

template <typename T>
std::uint64_t fault_counters(const fc::FlightControllerStatus<T>& s) {
  return std::uint64_t{s.rejected_position_samples} + s.position_component_rejections + s.implausible_position_samples +
         s.rejected_attitude_samples + s.observer_resets + s.attitude_component_rejections;
}

template <typename T>
void check_tick(fc::FlightController<T>& fc, const Channels<T>& in) {
  const CounterSnapshot<T> before(fc.status());
  const fc::RotorCommand<T> cmd = fc.tick(in.state, in.reference);
  const auto& v = fc.config().vehicle;
  for (T w : cmd.rotor_speed_rad_s) {
    FUZZ_CHECK(std::isfinite(w));
    FUZZ_CHECK(w >= v.rotor_speed_min_rad_s && w <= v.rotor_speed_max_rad_s);
  }
  const fc::FlightControllerStatus<T>& s = fc.status();
  FUZZ_CHECK(CounterSnapshot<T>(s).none_below(before));
  FUZZ_CHECK(s.disturbance_force_estimate_N.allFinite());
  FUZZ_CHECK(s.attitude_disturbance_estimate_rad_s2.allFinite());
  FUZZ_CHECK(s.attitude_command_rad.allFinite());
  FUZZ_CHECK(s.envelope_m.allFinite());
  FUZZ_CHECK(std::isfinite(s.lift_N));
}

template <typename T>
void run(fc::fuzz::FuzzInput& in, fc::PositionLawKind law, bool flight) {
  fc::FlightControllerConfig<T> config = flight ? fc::FlightControllerConfig<T>::flight() : fc::FlightControllerConfig<T>::paper();
  config.position_law = law;
  fc::FlightController<T> fc;
  FUZZ_CHECK(fc.configure(config) == fc::FlightController<T>::ConfigureResult::kOk);

  for (int segment = 0; segment < kMaxSegments && !in.empty(); ++segment) {
    const int length = 1 + in.take<std::uint8_t>() % 64;
    const auto mask = in.take<std::uint16_t>();
    const auto mode = in.take<std::uint8_t>();
    Channels<T> garbage = hover<T>();
    Channels<T> ramp{};  // per-tick increments of the ramping channels
    constexpr T kScales[8] = {T(1000), T(100), T(3.2), T(35), T(1000), T(100), T(50), T(3.2)};
    for (int bit = 0; bit < 16; ++bit) {
      if ((mask >> bit & 1U) == 0) continue;
      const int group = bit < 12 ? bit / 3 : 4 + (bit - 12);
      const int component = bit < 12 ? bit % 3 : 0;
      const int n = group == 7 ? 1 : (bit < 12 ? 1 : 3);  // reference vectors: all three components
      for (int k = 0; k < n; ++k) {
        const T value = fc::fuzz::take_scalar<T>(in, kScales[group]);
        *channel(garbage, group, n == 3 ? k : component) = value;
        *channel(ramp, group, n == 3 ? k : component) = value / T(64);
      }
    }
    for (int t = 0; t < length; ++t) {
      Channels<T> sample = (mode & 1U) != 0 && t % 2 == 1 ? hover<T>() : garbage;
      if ((mode & 2U) != 0) {
        for (int group = 0; group < 8; ++group) {
          for (int k = 0; k < (group == 7 ? 1 : 3); ++k) {
            *channel(sample, group, k) += static_cast<T>(t) * *channel(ramp, group, k);
          }
        }
      }
      check_tick(fc, sample);
    }
  }

  const Channels<T> clean = hover<T>();
  for (int t = 0; t < kRecoveryTicks; ++t) check_tick(fc, clean);
  const std::uint64_t faults = fault_counters(fc.status());
  for (int t = 0; t < kCleanCheckTicks; ++t) check_tick(fc, clean);
  FUZZ_CHECK(fault_counters(fc.status()) == faults);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  const auto select = in.take<std::uint8_t>();
  const fc::PositionLawKind law = fc::kAllPositionLaws[select & 3U];
  const bool flight = (select & 4U) != 0;
  if ((select & 8U) != 0) {
    run<double>(in, law, flight);
  } else {
    run<float>(in, law, flight);
  }
  return 0;
}
