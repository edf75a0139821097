// The bar, in process: the nominal helix flown by the flight configuration of
// ppc-ndic-hdo, float, on the ESTIMATE (datasheet IMU, motion-capture pose at 100 Hz with
// 5 ms latency), judged on the TRUE position: no tumble, the envelope held throughout, and
// max |e| below 10 mm on every axis in 18-22 s; and the estimator's own errors at the
// motion-capture noise level (position RMS below the 1 mm white noise of the pose).
#include <gtest/gtest.h>

#include "sil/experiment/closed_loop_flight.hpp"

namespace sil {
namespace {

FlightSpec estimator_flight(std::uint64_t seed) {
  FlightSpec spec;
  spec.controller = fc::PositionLawKind::kPpcNdicHdo;
  spec.precision = Precision::kFloat;
  spec.envelope = EnvelopeChoice::kFeasible;
  spec.profile = ControllerProfile::kFlight;
  spec.state_source = StateSource::kEstimator;
  spec.log_every_ticks = 0;
  spec.scenario.seed = seed;
  return spec;
}

TEST(EstimatorFlight, NominalHelixOnTheEstimateHoldsTheBand) {
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    const RunSummary s = fly(estimator_flight(seed));
    ASSERT_TRUE(s.finite);
    EXPECT_FALSE(s.tumbled) << "seed " << seed;
    EXPECT_EQ(s.envelope_violations, 0U) << "seed " << seed;
    ASSERT_TRUE(s.window_err_m.has_value());
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT((*s.window_err_m)[i], 0.01) << "seed " << seed << " axis " << i;
    ASSERT_TRUE(s.estimator.has_value());
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(s.estimator->rms_position_err_m[i], 1e-3) << "axis " << i;
    EXPECT_EQ(s.estimator->position_resets, 0U);
  }
}

// The truth-fed run has no estimator figures at all (absent, not zero).
TEST(EstimatorFlight, TruthFedRunHasNoEstimatorFigures) {
  FlightSpec spec = estimator_flight(1);
  spec.state_source = StateSource::kTruth;
  spec.duration_s = 2.0;
  EXPECT_FALSE(fly(spec).estimator.has_value());
}

}  // namespace
}  // namespace sil
