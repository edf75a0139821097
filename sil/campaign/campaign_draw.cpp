#include "sil/campaign/campaign_draw.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sil/experiment/scenario_options.hpp"
#include "sil/plant/random_source.hpp"
#include "sil/plant/sensor_model.hpp"

namespace sil::campaign {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint64_t kDrawSeedMask = (std::uint64_t{1} << 40U) - 1U;

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

/// A horizontal vector (x, y; z = 0) of the given magnitude, direction uniform.
std::array<double, 3> horizontal(RandomSource& rng, double magnitude) {
  const double heading_rad = rng.uniform(0.0, kTwoPi);
  return {magnitude * std::cos(heading_rad), magnitude * std::sin(heading_rad), 0.0};
}

/// A vector of the given magnitude, direction uniform on the sphere (Archimedes: z uniform).
std::array<double, 3> spherical(RandomSource& rng, double magnitude) {
  const double z = rng.uniform(-1.0, 1.0);
  const double heading_rad = rng.uniform(0.0, kTwoPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {magnitude * r * std::cos(heading_rad), magnitude * r * std::sin(heading_rad), magnitude * z};
}

}  // namespace

std::uint64_t draw_seed(std::uint64_t campaign_seed, std::size_t index) {
  const std::uint64_t key = mix64(campaign_seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
  return mix64(key ^ mix64(static_cast<std::uint64_t>(index) + 1U)) & kDrawSeedMask;
}

Draw draw_scenario(DrawProfile profile, std::uint64_t campaign_seed, std::size_t index, double duration_s) {
  Draw d;
  d.index = index;
  d.seed = draw_seed(campaign_seed, index);
  RandomSource rng(d.seed);
  VehicleScenario& s = d.scenario;
  // The order of the draws below is part of the campaign's definition (docs/campaign.md):
  // reordering them changes every draw of every seed.
  s.sensors = SensorProfile::mocap();
  s.seed = d.seed;
  s.rotor_time_constant_s = rng.uniform(10.0, 40.0) * 1e-3;
  s.scales.mass = rng.uniform(0.8, 1.2);
  for (double& k : s.scales.inertia) k = rng.uniform(0.8, 1.2);
  s.scales.lift_coeff = rng.uniform(0.85, 1.05);
  s.lift_decay_per_s = rng.uniform(0.0, 0.002);
  const double frequency_scale = rng.uniform(0.8, 1.25);
  s.disturbances.force_frequency_scale = s.disturbances.torque_frequency_scale = frequency_scale;
  const double amplitude_scale = rng.uniform(0.5, 1.5);
  s.disturbances.force_scale = s.disturbances.torque_scale = amplitude_scale;
  s.wind.constant_N = horizontal(rng, rng.uniform(0.0, 2.0));
  s.wind.gust_rms_N = rng.uniform(0.0, 0.4);
  // (0, duration): a step at exactly t = 0 would be a constant wind.
  s.wind.step_time_s = std::max(rng.uniform(0.0, duration_s), duration_s * 1e-9);
  s.wind.step_N = horizontal(rng, rng.uniform(0.0, 1.0));
  s.initial_offset_m = spherical(rng, rng.uniform(0.0, 1.0));
  const auto reference = static_cast<std::size_t>(rng.uniform(0.0, 4.0));
  d.reference = kReferenceNames[std::min<std::size_t>(reference, 3)];
  if (profile == DrawProfile::kIdeal) {
    // The same vehicle, wind and offset with perfect sensing and instantaneous rotors: what
    // the sensing chain and the rotor lag cost, draw by draw.
    s.sensors = SensorProfile::ideal();
    s.rotor_time_constant_s = 0.0;
  }
  return d;
}

FlightSpec flight_spec_for(const CampaignSpec& campaign, const Draw& draw, fc::PositionLawKind controller,
                           ControllerProfile config, bool* reference_applied) {
  FlightSpec spec;
  spec.controller = controller;
  spec.precision = campaign.precision;
  spec.state_source = campaign.state_source;
  spec.position_loop_deferred = campaign.position_loop_deferred;
  spec.envelope = EnvelopeChoice::kFeasible;
  const auto& h = fc::FlightControllerConfig<double>::kFeasibleDecayRates;
  spec.decay_rates_1_s = {h[0], h[1], h[2]};
  spec.duration_s = campaign.duration_s;
  spec.profile = config;
  spec.scenario = draw.scenario;
  spec.log_every_ticks = 0;
  const bool applied = apply_scenario_option("--reference", draw.reference, spec) == OptionResult::kTaken;
  if (reference_applied != nullptr) *reference_applied = applied;
  return spec;
}

std::string reproducing_command_line(const CampaignSpec& campaign, const Draw& draw, ControllerProfile config) {
  bool reference_applied = false;
  const FlightSpec spec = flight_spec_for(campaign, draw, campaign.controllers.front(), config, &reference_applied);
  std::string controllers;
  for (fc::PositionLawKind c : campaign.controllers) {
    if (!controllers.empty()) controllers += ',';
    controllers += fc::position_law_name(c);
  }
  char duration[40];
  std::snprintf(duration, sizeof duration, "%.17g", campaign.duration_s);
  std::string line = "helix_experiment --controllers ";
  line += controllers;
  line += " --precisions ";
  line += precision_name(campaign.precision);
  line += " --envelopes feasible --duration ";
  line += duration;
  line += ' ';
  line += scenario_command_line(spec);
  if (reference_applied && line.find("--reference") == std::string::npos) {
    line += " --reference ";
    line += draw.reference;
  }
  return line;
}

}  // namespace sil::campaign
