#include "sil/plant/wind_model.hpp"

#include <cmath>

namespace sil {

bool WindParams::any() const {
  for (std::size_t i = 0; i < 3; ++i) {
    if (constant_N[i] != 0.0 || (step_time_s >= 0.0 && step_N[i] != 0.0)) return true;
  }
  return gust_rms_N > 0.0;
}

WindModel::WindModel(const WindParams& params, std::uint64_t seed, double tick_s)
    : params_(params), random_(seed), tick_s_(tick_s) {
  // Start the turbulence in its stationary distribution (no quiet first seconds).
  for (std::size_t i = 0; i < 3; ++i) {
    const double sigma = params_.gust_rms_N * (i == 2 ? params_.gust_vertical_ratio : 1.0);
    gust_N_[i] = sigma * random_.normal();
  }
}

std::array<double, 3> WindModel::force_N(double time_s) {
  std::array<double, 3> f = params_.constant_N;
  if (params_.step_time_s >= 0.0 && time_s >= params_.step_time_s) {
    for (std::size_t i = 0; i < 3; ++i) f[i] += params_.step_N[i];
  }
  if (params_.gust_rms_N > 0.0) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double sigma = params_.gust_rms_N * (i == 2 ? params_.gust_vertical_ratio : 1.0);
      const double tau = i == 2 ? params_.gust_vertical_time_constant_s : params_.gust_horizontal_time_constant_s;
      const double a = std::exp(-tick_s_ / tau);
      gust_N_[i] = a * gust_N_[i] + sigma * std::sqrt(1.0 - a * a) * random_.normal();
      f[i] += gust_N_[i];
    }
  }
  return f;
}

}  // namespace sil
