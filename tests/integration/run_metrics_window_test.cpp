// The 18-22 s window metrics exist only for a run that sampled the whole window: a
// shorter run (or one that starts inside it) reports no window, never a max of 0.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "sil/experiment/run_metrics.hpp"

namespace {

sil::RunSummary fly_from_to(double start_s, double end_s) {
  sil::RunMetrics m(sil::EnvelopeSpec{}, 18.0, 22.0);
  const auto first = static_cast<std::uint64_t>(start_s * 1000.0 + 0.5);
  const auto last = static_cast<std::uint64_t>(end_s * 1000.0 + 0.5);
  for (std::uint64_t k = first; k <= last; ++k) {
    const double t_s = static_cast<double>(k) * 0.001;
    m.add_sample(t_s, {0.002, -0.003, 0.004}, {0.0, 0.0, 0.0}, {400.0, 400.0, 400.0, 400.0});
  }
  return m.summary();
}

TEST(RunMetricsWindow, ShortRunHasNoWindow) {
  const sil::RunSummary s = fly_from_to(0.0, 5.0);
  EXPECT_FALSE(s.window_flown);
}

TEST(RunMetricsWindow, RunEndingInsideTheWindowHasNoWindow) {
  EXPECT_FALSE(fly_from_to(0.0, 21.999).window_flown);
}

TEST(RunMetricsWindow, RunStartingInsideTheWindowHasNoWindow) {
  EXPECT_FALSE(fly_from_to(19.0, 30.0).window_flown);
}

TEST(RunMetricsWindow, FullRunHasTheWindowsMaxima) {
  const sil::RunSummary s = fly_from_to(0.0, 22.0);
  ASSERT_TRUE(s.window_flown);
  EXPECT_DOUBLE_EQ(s.max_abs_err_window_m[0], 0.002);
  EXPECT_DOUBLE_EQ(s.max_abs_err_window_m[1], 0.003);
  EXPECT_DOUBLE_EQ(s.max_abs_err_window_m[2], 0.004);
}

}  // namespace
