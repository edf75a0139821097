// Wind as the force it puts on the airframe (N, inertial frame, z down): a constant part,
// a step at a chosen time, and Dryden-type turbulence. The Dryden longitudinal spectrum
// (MIL-F-8785C) is a first-order shaping filter sigma sqrt(2 L / (pi V)) / (1 + (L/V) s)
// on white noise; at the scale of a small vehicle the gust force follows the gust speed
// linearly, so each axis is the first-order Gauss-Markov process
//   g_{k+1} = a g_k + sigma sqrt(1 - a^2) w_k,   a = exp(-dt / tau),   tau = L / V,
// stationary with standard deviation sigma (N). Defaults and their derivation:
// docs/plant-realism.md, "Wind".
#pragma once

#include <array>
#include <cstdint>

#include "sil/plant/random_source.hpp"

namespace sil {

struct WindParams {
  std::array<double, 3> constant_N{};     ///< from t = 0
  double step_time_s = -1.0;              ///< < 0: no step
  std::array<double, 3> step_N{};         ///< added from step_time_s on
  double gust_rms_N = 0.0;                ///< turbulence standard deviation per horizontal axis
  double gust_vertical_ratio = 0.5;       ///< vertical sigma / horizontal sigma
  double gust_horizontal_time_constant_s = 4.6;  ///< L_u / V
  double gust_vertical_time_constant_s = 0.6;    ///< L_w / V
  bool any() const;
};

class WindModel {
 public:
  WindModel(const WindParams& params, std::uint64_t seed, double tick_s = 0.001);

  /// The wind force over the tick that starts at time_s; call once per tick, in order.
  std::array<double, 3> force_N(double time_s);

 private:
  WindParams params_;
  RandomSource random_;
  double tick_s_;
  std::array<double, 3> gust_N_{};
};

}  // namespace sil
