// The sweep against its definition: every step of every factor is a value its option
// takes (so each step's command line reproduces it), and a walk ends at its first tumble,
// with the envelope's breaking point no later and every earlier step clean.
#include <gtest/gtest.h>

#include "sil/campaign/sweep.hpp"
#include "sil/experiment/scenario_options.hpp"

namespace sil::campaign {
namespace {

TEST(CampaignSweep, EveryStepOfEveryFactorIsTakenByItsOption) {
  for (DrawProfile profile : {DrawProfile::kRealistic, DrawProfile::kIdeal}) {
    CampaignSpec campaign;
    campaign.profile = profile;
    const FlightSpec base = sweep_base_spec(campaign, fc::PositionLawKind::kPpcNdicHdo, ControllerProfile::kPaper);
    const std::string base_line = scenario_command_line(base);
    for (const SweepFactor& factor : sweep_factors()) {
      const double nominal = factor.nominal(base);
      for (int direction : {1, -1}) {
        if (direction < 0 && !factor.both_directions) continue;
        for (int n = 1;; ++n) {
          const double value = sweep_value(factor, nominal, direction, n);
          if (value < factor.low_limit - 1e-9 || value > factor.high_limit + 1e-9) break;
          FlightSpec spec = base;
          ASSERT_TRUE(factor.apply(spec, value)) << factor.name << " = " << value;
          EXPECT_NE(scenario_command_line(spec), base_line) << factor.name << " = " << value << " changed nothing";
        }
      }
    }
  }
}

TEST(CampaignSweep, GeometricStepsMultiplyAndLinearStepsAdd) {
  const SweepFactor* noise = find_sweep_factor("position-noise-scale");
  const SweepFactor* mass = find_sweep_factor("mass-scale");
  ASSERT_NE(noise, nullptr);
  ASSERT_NE(mass, nullptr);
  EXPECT_DOUBLE_EQ(sweep_value(*noise, 1.0, 1, 3), 8.0);
  EXPECT_DOUBLE_EQ(sweep_value(*mass, 1.0, -1, 4), 0.8);
  EXPECT_EQ(find_sweep_factor("no-such-factor"), nullptr);
}

TEST(CampaignSweep, AWalkEndsAtItsFirstTumbleAndBreaksNoLater) {
  CampaignSpec campaign;
  campaign.profile = DrawProfile::kIdeal;
  campaign.controllers = {fc::PositionLawKind::kPpcNdicHdo};
  campaign.configs = {ControllerProfile::kPaper};
  campaign.duration_s = 2.0;  // the kick at 1 s (short: the walk is some 18 flights)
  const SweepFactor* kick = find_sweep_factor("kick-m-s");
  ASSERT_NE(kick, nullptr);
  const SweepResult r = run_sweep(campaign, *kick, 2);
  ASSERT_EQ(r.walks.size(), 1U);
  const SweepWalk& w = r.walks[0];
  // A kick of up to 20 m/s a second before the end throws the vehicle past 5 m.
  ASSERT_TRUE(w.tumbles_at);
  ASSERT_TRUE(w.breaks_at);
  EXPECT_LE(*w.breaks_at, *w.tumbles_at);
  ASSERT_FALSE(w.steps.empty());
  EXPECT_DOUBLE_EQ(w.steps.back().value, *w.tumbles_at);
  for (std::size_t i = 0; i < w.steps.size(); ++i) {
    EXPECT_DOUBLE_EQ(w.steps[i].value, 0.5 * static_cast<double>(i));
    if (w.steps[i].value < *w.breaks_at) {
      EXPECT_EQ(w.steps[i].outcome.envelope_violations, 0U);
    }
    if (w.steps[i].value < *w.tumbles_at) {
      EXPECT_FALSE(w.steps[i].outcome.tumbled);
    }
  }
}

}  // namespace
}  // namespace sil::campaign
