// Percentiles against closed forms, and the shard file's exact round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "sil/campaign/campaign_statistics.hpp"
#include "sil/campaign/shard_file.hpp"

namespace sil::campaign {
namespace {

TEST(CampaignStatistics, PercentilesInterpolateBetweenOrderStatistics) {
  std::vector<double> one_to_101;
  for (int i = 101; i >= 1; --i) one_to_101.push_back(i);  // unsorted on purpose
  const std::optional<Quantiles> q = quantiles_of(one_to_101);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->count, 101U);
  EXPECT_DOUBLE_EQ(q->p50, 51.0);  // h = 50
  EXPECT_DOUBLE_EQ(q->p95, 96.0);  // h = 95
  EXPECT_DOUBLE_EQ(q->max, 101.0);
  // Two values: p_q = q * 10 (linear between them).
  EXPECT_DOUBLE_EQ(percentile_of_sorted({0.0, 10.0}, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(percentile_of_sorted({0.0, 10.0}, 0.95), 9.5);
  EXPECT_DOUBLE_EQ(percentile_of_sorted({3.0}, 0.95), 3.0);
}

TEST(CampaignStatistics, NonFiniteValuesAreLeftOutAndNoneGivesNoQuantiles) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::optional<Quantiles> q = quantiles_of({nan, 2.0, std::numeric_limits<double>::infinity(), 4.0});
  ASSERT_TRUE(q);
  EXPECT_EQ(q->count, 2U);
  EXPECT_DOUBLE_EQ(q->max, 4.0);
  EXPECT_FALSE(quantiles_of({nan}));
  EXPECT_FALSE(quantiles_of({}));
}

TEST(CampaignStatistics, CountsTumblesNonFiniteAndHeldEnvelopes) {
  CampaignSpec spec;
  spec.runs = 4;
  spec.controllers = {fc::PositionLawKind::kPpcNdicHdo};
  spec.configs = {ControllerProfile::kFlight};
  CampaignResults r = empty_results(spec);
  FlightOutcome held;
  held.window_err_m = std::array<double, 3>{0.001, 0.003, 0.002};
  FlightOutcome violated = held;
  violated.envelope_violations = 12;
  FlightOutcome tumbled = violated;
  tumbled.tumbled = true;
  FlightOutcome non_finite;
  non_finite.finite = false;
  non_finite.window_err_m = std::array<double, 3>{std::nan(""), 0.0, 0.0};
  r.flights = {held, violated, tumbled, non_finite};
  const ControllerStatistics s = statistics_for(r, 0, 0);
  EXPECT_EQ(s.runs, 4U);
  EXPECT_EQ(s.tumbles, 1U);
  EXPECT_EQ(s.non_finite, 1U);
  EXPECT_EQ(s.envelope_held, 1U);
  ASSERT_TRUE(s.window_err_m);
  EXPECT_DOUBLE_EQ(s.window_err_m->max, 0.003);  // the max over axes; NaN's run left out
}

TEST(CampaignShardFile, RoundTripIsExact) {
  CampaignSpec spec;
  spec.runs = 3;
  spec.seed = 77;
  spec.duration_s = 1.0 / 3.0;
  spec.controllers = {fc::PositionLawKind::kNdicHdo, fc::PositionLawKind::kBndic};
  spec.configs = {ControllerProfile::kFlight};
  spec.position_loop_deferred = true;  // not the default: the file must carry it
  const std::string dir = (std::filesystem::temp_directory_path() / "campaign_shard_roundtrip").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  CampaignResults whole = empty_results(spec);
  for (std::size_t i = 0; i < whole.flights.size(); ++i) {
    FlightOutcome o;
    o.window_err_m = std::array<double, 3>{0.1 / static_cast<double>(i + 3), 1e-300, std::nextafter(1.0, 2.0)};
    if (i % 2 == 0) o.first_tumble_s = 2.0 / 7.0;
    o.tumbled = i % 2 == 0;
    o.envelope_violations = i * 1000003;
    o.max_true_tilt_deg = 91.0 + 1.0 / 3.0;
    o.limit_counts = {1, 2, 3, static_cast<std::uint32_t>(i)};
    whole.flights[i] = o;
  }
  for (int k = 1; k <= 2; ++k) {
    CampaignResults part = whole;
    part.spec.shard = {k, 2};
    for (std::size_t d = 0; d < spec.runs; ++d) {
      if (part.spec.shard.owns(d)) continue;
      for (std::size_t c = 0; c < 2; ++c) part.flights[part.slot(d, c, 0)].reset();
    }
    ASSERT_TRUE(write_shard_file(dir + "/" + shard_file_name(part.spec.shard), part));
  }
  CampaignResults merged;
  std::string error;
  ASSERT_TRUE(merge_shard_directories({dir}, merged, error)) << error;
  EXPECT_EQ(merged.spec.duration_s, spec.duration_s);
  EXPECT_TRUE(merged.spec.position_loop_deferred);
  EXPECT_TRUE(merged.spec.shard.whole());
  ASSERT_EQ(merged.flights.size(), whole.flights.size());
  for (std::size_t i = 0; i < whole.flights.size(); ++i) {
    ASSERT_TRUE(merged.flights[i]);
    EXPECT_EQ(merged.flights[i]->window_err_m, whole.flights[i]->window_err_m);
    EXPECT_EQ(merged.flights[i]->first_tumble_s, whole.flights[i]->first_tumble_s);
    EXPECT_EQ(merged.flights[i]->envelope_violations, whole.flights[i]->envelope_violations);
    EXPECT_EQ(merged.flights[i]->max_true_tilt_deg, whole.flights[i]->max_true_tilt_deg);
    EXPECT_EQ(merged.flights[i]->limit_counts.mixer_saturated, whole.flights[i]->limit_counts.mixer_saturated);
    EXPECT_FALSE(merged.flights[i]->final_window_err_m);
  }
  // One shard alone is not the campaign.
  std::filesystem::remove(dir + "/" + shard_file_name({2, 2}));
  EXPECT_FALSE(merge_shard_directories({dir}, merged, error));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sil::campaign
