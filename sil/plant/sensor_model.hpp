// What the controller measures: the plant's true state through a model of the sensing
// chain (motion capture or an onboard estimator seen as a black box), per channel
//   measured = truth(t - latency) + bias(t) + white noise,   held between samples,
// with the bias a first-order Gauss-Markov process (a slowly wandering offset):
//   b_{k+1} = a b_k + sigma_b sqrt(1 - a^2) w_k,   a = exp(-dt / tau_b),
// so its standard deviation is sigma_b at every time. Channels: position, velocity,
// Euler angles, body rates. Named profiles and their sources: docs/plant-realism.md.
// Fixed size (the latency line holds kMaxLatencyTicks samples); seeded and deterministic.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/interfaces/vehicle_io.hpp"
#include "sil/plant/random_source.hpp"

namespace sil {

struct SensorChannelNoise {
  double white_sigma = 0.0;        ///< per-sample standard deviation (channel's unit)
  double bias_sigma = 0.0;         ///< standard deviation of the wandering bias
  double bias_time_constant_s = 10.0;
};

struct SensorProfile {
  SensorChannelNoise position_m{};
  SensorChannelNoise velocity_m_s{};
  SensorChannelNoise attitude_rad{};
  SensorChannelNoise body_rate_rad_s{};
  double latency_s = 0.0;          ///< age of the sample the controller receives
  double sample_period_s = 0.001;  ///< new samples this often, held in between (>= 1 ms)

  static SensorProfile ideal() { return {}; }
  static SensorProfile mocap();
  static SensorProfile harsh();
  bool is_ideal() const;
};

/// "ideal", "mocap", "harsh" -> the profile; false for any other name.
bool sensor_profile_from_name(std::string_view name, SensorProfile& out);

class SensorModel {
 public:
  static constexpr std::size_t kMaxLatencyTicks = 64;  ///< 64 ms at the 1 kHz tick

  /// tick_s: the period of measure() calls (the 1 kHz tick). latency above
  /// (kMaxLatencyTicks - 1) ticks is capped (reported by latency_ticks()).
  SensorModel(const SensorProfile& profile, std::uint64_t seed, double tick_s = 0.001);

  /// The measurement the controller receives at this tick, given the truth now.
  fc::VehicleState<double> measure(const fc::VehicleState<double>& truth_now);

  std::size_t latency_ticks() const { return latency_ticks_; }
  const SensorProfile& profile() const { return profile_; }

 private:
  void draw_sample(const fc::VehicleState<double>& delayed);

  SensorProfile profile_;
  RandomSource random_;
  double tick_s_;
  std::size_t latency_ticks_ = 0;
  std::size_t ticks_per_sample_ = 1;
  std::array<fc::VehicleState<double>, kMaxLatencyTicks> history_{};
  std::size_t history_count_ = 0;
  std::size_t history_head_ = 0;
  std::uint64_t tick_ = 0;
  std::array<double, 12> bias_{};
  fc::VehicleState<double> held_{};
};

}  // namespace sil
