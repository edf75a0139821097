#include "sil/plant/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sil {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

bool channel_ideal(const SensorChannelNoise& c) { return c.white_sigma == 0.0 && c.bias_sigma == 0.0; }

double& channel_value(fc::VehicleState<double>& s, std::size_t index) {
  const std::size_t axis = index % 3;
  switch (index / 3) {
    case 0: return s.position_m[axis];
    case 1: return s.velocity_m_s[axis];
    case 2: return s.euler_rad[axis];
    default: return s.body_rate_rad_s[axis];
  }
}

const SensorChannelNoise& channel_noise(const SensorProfile& p, std::size_t index) {
  switch (index / 3) {
    case 0: return p.position_m;
    case 1: return p.velocity_m_s;
    case 2: return p.attitude_rad;
    default: return p.body_rate_rad_s;
  }
}
}  // namespace

// Values and their sources: docs/plant-realism.md, "Sensing profiles".
SensorProfile SensorProfile::mocap() {
  SensorProfile p;
  p.position_m = {1e-3, 0.5e-3, 30.0};
  p.velocity_m_s = {1e-2, 2e-3, 30.0};
  p.attitude_rad = {0.2 * kDeg, 0.1 * kDeg, 30.0};
  p.body_rate_rad_s = {0.5 * kDeg, 0.1 * kDeg, 60.0};
  p.latency_s = 5e-3;
  return p;
}

SensorProfile SensorProfile::harsh() {
  SensorProfile p;
  p.position_m = {1e-2, 5e-3, 30.0};
  p.velocity_m_s = {5e-2, 1e-2, 30.0};
  p.attitude_rad = {0.5 * kDeg, 0.3 * kDeg, 30.0};
  p.body_rate_rad_s = {1.0 * kDeg, 0.3 * kDeg, 60.0};
  p.latency_s = 10e-3;
  return p;
}

bool SensorProfile::is_ideal() const {
  return channel_ideal(position_m) && channel_ideal(velocity_m_s) && channel_ideal(attitude_rad) &&
         channel_ideal(body_rate_rad_s) && latency_s == 0.0 && sample_period_s <= 0.001;
}

bool sensor_profile_from_name(std::string_view name, SensorProfile& out) {
  if (name == "ideal") {
    out = SensorProfile::ideal();
  } else if (name == "mocap") {
    out = SensorProfile::mocap();
  } else if (name == "harsh") {
    out = SensorProfile::harsh();
  } else {
    return false;
  }
  return true;
}

SensorModel::SensorModel(const SensorProfile& profile, std::uint64_t seed, double tick_s)
    : profile_(profile), random_(seed), tick_s_(tick_s) {
  const double latency_ticks = std::max(0.0, std::round(profile.latency_s / tick_s));
  latency_ticks_ = std::min<std::size_t>(static_cast<std::size_t>(latency_ticks), kMaxLatencyTicks - 1);
  const double per_sample = std::max(1.0, std::round(profile.sample_period_s / tick_s));
  ticks_per_sample_ = static_cast<std::size_t>(std::min(per_sample, 1e6));
  // The bias starts at a draw from its stationary distribution: a sensor is never calibrated
  // to exactly zero.
  for (std::size_t i = 0; i < bias_.size(); ++i) bias_[i] = channel_noise(profile_, i).bias_sigma * random_.normal();
}

fc::VehicleState<double> SensorModel::measure(const fc::VehicleState<double>& truth_now) {
  history_[history_head_] = truth_now;
  history_head_ = (history_head_ + 1) % kMaxLatencyTicks;
  history_count_ = std::min(history_count_ + 1, kMaxLatencyTicks);
  // Before the line has filled, the oldest sample there is stands in for the delayed one.
  const std::size_t age = std::min(latency_ticks_, history_count_ - 1);
  const std::size_t index = (history_head_ + kMaxLatencyTicks - 1 - age) % kMaxLatencyTicks;
  if (tick_ % ticks_per_sample_ == 0) draw_sample(history_[index]);
  ++tick_;
  return held_;
}

void SensorModel::draw_sample(const fc::VehicleState<double>& delayed) {
  held_ = delayed;
  const double dt = tick_s_ * static_cast<double>(ticks_per_sample_);
  for (std::size_t i = 0; i < bias_.size(); ++i) {
    const SensorChannelNoise& noise = channel_noise(profile_, i);
    if (channel_ideal(noise)) continue;
    if (noise.bias_sigma > 0.0) {
      const double a = std::exp(-dt / std::max(noise.bias_time_constant_s, dt));
      bias_[i] = a * bias_[i] + noise.bias_sigma * std::sqrt(1.0 - a * a) * random_.normal();
    }
    channel_value(held_, i) += bias_[i] + noise.white_sigma * random_.normal();
  }
}

}  // namespace sil
