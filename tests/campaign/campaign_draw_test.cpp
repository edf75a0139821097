// The draw against its definition (docs/campaign.md): every drawn value inside its range,
// the uniform draws' sample means at the ranges' midpoints, directions horizontal where
// they must be, and draw i the same whatever the campaign's size.
#include <gtest/gtest.h>

#include <cmath>

#include "sil/campaign/campaign_draw.hpp"
#include "sil/campaign/campaign_results.hpp"

namespace sil::campaign {
namespace {

constexpr std::size_t kDraws = 4000;
constexpr double kDuration_s = 30.0;

/// |sample mean - (lo + hi) / 2| within 5 standard errors of a uniform on [lo, hi].
void expect_uniform_mean(double sum, double lo, double hi) {
  const double mean = sum / static_cast<double>(kDraws);
  const double standard_error = (hi - lo) / std::sqrt(12.0 * static_cast<double>(kDraws));
  EXPECT_NEAR(mean, 0.5 * (lo + hi), 5.0 * standard_error);
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

TEST(CampaignDraw, RealisticValuesStayInTheirRangesWithUniformMeans) {
  double lag = 0, mass = 0, inertia_y = 0, lift = 0, decay = 0, freq = 0, amp = 0, wind = 0, gust = 0, step_t = 0,
         step = 0, offset = 0, offset_z = 0;
  std::array<int, 4> references{};
  for (std::size_t i = 0; i < kDraws; ++i) {
    const Draw d = draw_scenario(DrawProfile::kRealistic, 42, i, kDuration_s);
    const VehicleScenario& s = d.scenario;
    ASSERT_GE(s.rotor_time_constant_s, 0.010);
    ASSERT_LE(s.rotor_time_constant_s, 0.040);
    for (double k : s.scales.inertia) {
      ASSERT_GE(k, 0.8);
      ASSERT_LE(k, 1.2);
    }
    ASSERT_GE(s.scales.mass, 0.8);
    ASSERT_LE(s.scales.mass, 1.2);
    ASSERT_GE(s.scales.lift_coeff, 0.85);
    ASSERT_LE(s.scales.lift_coeff, 1.05);
    ASSERT_GE(s.lift_decay_per_s, 0.0);
    ASSERT_LE(s.lift_decay_per_s, 0.002);
    ASSERT_EQ(s.wind.constant_N[2], 0.0);  // horizontal
    ASSERT_LE(norm(s.wind.constant_N), 2.0);
    ASSERT_EQ(s.wind.step_N[2], 0.0);
    ASSERT_LE(norm(s.wind.step_N), 1.0);
    ASSERT_GT(s.wind.step_time_s, 0.0);
    ASSERT_LT(s.wind.step_time_s, kDuration_s);
    ASSERT_LE(norm(s.initial_offset_m), 1.0);
    ASSERT_EQ(s.seed, d.seed);
    ASSERT_GT(s.sensors.position_m.white_sigma, 0.0);  // mocap, not ideal
    lag += s.rotor_time_constant_s * 1e3;
    mass += s.scales.mass;
    inertia_y += s.scales.inertia[1];
    lift += s.scales.lift_coeff;
    decay += s.lift_decay_per_s;
    freq += s.disturbances.force_frequency_scale;
    amp += s.disturbances.force_scale;
    wind += norm(s.wind.constant_N);
    gust += s.wind.gust_rms_N;
    step_t += s.wind.step_time_s;
    step += norm(s.wind.step_N);
    offset += norm(s.initial_offset_m);
    offset_z += s.initial_offset_m[2] / std::max(norm(s.initial_offset_m), 1e-12);
    for (std::size_t r = 0; r < 4; ++r) references[r] += d.reference == kReferenceNames[r] ? 1 : 0;
  }
  expect_uniform_mean(lag, 10.0, 40.0);
  expect_uniform_mean(mass, 0.8, 1.2);
  expect_uniform_mean(inertia_y, 0.8, 1.2);
  expect_uniform_mean(lift, 0.85, 1.05);
  expect_uniform_mean(decay, 0.0, 0.002);
  expect_uniform_mean(freq, 0.8, 1.25);
  expect_uniform_mean(amp, 0.5, 1.5);
  expect_uniform_mean(wind, 0.0, 2.0);
  expect_uniform_mean(gust, 0.0, 0.4);
  expect_uniform_mean(step_t, 0.0, kDuration_s);
  expect_uniform_mean(step, 0.0, 1.0);
  expect_uniform_mean(offset, 0.0, 1.0);
  expect_uniform_mean(offset_z, -1.0, 1.0);  // uniform on the sphere: the direction's z is uniform
  // Each reference a quarter of the time: binomial, 5 standard deviations.
  const double sd = std::sqrt(kDraws * 0.25 * 0.75);
  for (int count : references) EXPECT_NEAR(count, kDraws * 0.25, 5.0 * sd);
}

TEST(CampaignDraw, DrawIDependsOnlyOnTheSeedAndI) {
  CampaignSpec small;
  small.runs = 3;
  small.seed = 9;
  CampaignSpec large = small;
  large.runs = 50;
  const CampaignResults a = empty_results(small);
  const CampaignResults b = empty_results(large);
  for (std::size_t i = 0; i < small.runs; ++i) {
    EXPECT_EQ(a.draws[i].seed, b.draws[i].seed);
    EXPECT_EQ(a.draws[i].scenario.scales.mass, b.draws[i].scenario.scales.mass);
    EXPECT_EQ(a.draws[i].scenario.initial_offset_m, b.draws[i].scenario.initial_offset_m);
    EXPECT_EQ(a.draws[i].reference, b.draws[i].reference);
  }
  EXPECT_NE(draw_seed(9, 0), draw_seed(9, 1));
  EXPECT_NE(draw_seed(9, 0), draw_seed(10, 0));
}

TEST(CampaignDraw, SeedsFitHelixExperimentsSeedOption) {
  for (std::uint64_t s : {0ULL, 1ULL, 2'000'000'000'000ULL}) {
    for (std::size_t i = 0; i < 1000; ++i) EXPECT_LE(draw_seed(s, i), 2'000'000'000'000ULL);
  }
}

TEST(CampaignDraw, IdealProfileIsTheRealisticDrawWithPerfectSensingAndRotors) {
  for (std::size_t i = 0; i < 20; ++i) {
    const Draw real = draw_scenario(DrawProfile::kRealistic, 5, i, kDuration_s);
    const Draw ideal = draw_scenario(DrawProfile::kIdeal, 5, i, kDuration_s);
    EXPECT_TRUE(ideal.scenario.sensors.is_ideal());
    EXPECT_EQ(ideal.scenario.rotor_time_constant_s, 0.0);
    EXPECT_EQ(ideal.scenario.scales.mass, real.scenario.scales.mass);
    EXPECT_EQ(ideal.scenario.wind.constant_N, real.scenario.wind.constant_N);
  }
}

TEST(CampaignShard, SlicesAreDisjointAndCoverEveryDraw) {
  constexpr int kSlices = 7;
  for (std::size_t d = 0; d < 100; ++d) {
    int owners = 0;
    for (int k = 1; k <= kSlices; ++k) owners += Shard{k, kSlices}.owns(d) ? 1 : 0;
    EXPECT_EQ(owners, 1) << "draw " << d;
  }
}

}  // namespace
}  // namespace sil::campaign
