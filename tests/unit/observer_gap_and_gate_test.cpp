// Gaps and the plausibility gate of the position-loop observers (docs/derivation.md,
// section 5, "Gaps and the plausibility gate", and section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "firmware/estimation/extended_state_observer.hpp"
#include "firmware/estimation/harmonic_disturbance_observer.hpp"

namespace fc {
namespace {

constexpr double kW = 0.3 * 3.14159265358979323846;
constexpr double kDt = 0.005;
constexpr double kMassKg = 0.8;
constexpr double kPeriodS = 2.0 * 3.14159265358979323846 / kW;  // 6.67 s

using Hdo = HarmonicDisturbanceObserver<double>;
using Eso = ExtendedStateObserver<double>;

Hdo::Params hdo_params(bool constant_mode, double max_step_s) {
  Hdo::Params params{10.0, Vec3<double>::Constant(kW), kMassKg};
  params.constant_mode = constant_mode;
  params.max_step_s = max_step_s;
  return params;
}

Eso::Params eso_params(double max_step_s) {
  Eso::Params params{};
  params.max_step_s = max_step_s;
  return params;
}

/// d(t) = c + a sin(w t) [m/s^2] on a double integrator with no known input; e_dot exact.
struct Truth {
  double constant_m_s2;
  double harmonic_m_s2;
  double disturbance(double t) const { return constant_m_s2 + harmonic_m_s2 * std::sin(kW * t); }
  double velocity_error(double t) const {
    return constant_m_s2 * t + harmonic_m_s2 * (1.0 - std::cos(kW * t)) / kW;
  }
  double amplitude() const { return std::abs(constant_m_s2) + std::abs(harmonic_m_s2); }
};

struct GapRun {
  double worst_after_gap_m_s2;      // max |estimate| from the gap to the end
  double error_right_after_m_s2;    // estimate after the bridging update vs d(t + dt)
  double worst_error_before_gap_m_s2;  // max |estimate - truth| over one period before the gap
  double worst_error_after_gap_m_s2;  // max |estimate - truth| from the gap to the end
  double worst_error_late_m_s2;     // max |estimate - truth| over the last 2 s
};

/// Runs 20 s at 200 Hz, drops every sample in [gap_start, gap_start + gap_s), and passes the
/// first sample after it with dt = the time since the last passed one (as FlightController does).
template <typename Observer>
GapRun run_with_gap(Observer& observer, const Truth& truth, double gap_start_s, double gap_s) {
  observer.initialize(Vec3<double>::Zero());
  GapRun run{0.0, 0.0, 0.0, 0.0, 0.0};
  double last_passed_s = -kDt;
  bool bridged = false;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    if (t >= gap_start_s && t < gap_start_s + gap_s - 1e-9) continue;
    observer.update({Vec3<double>::Zero(), Vec3<double>::Constant(truth.velocity_error(t))}, t - last_passed_s);
    last_passed_s = t;
    const double estimate = observer.disturbance_acceleration_m_s2()[0];
    if (t >= gap_start_s) {
      run.worst_after_gap_m_s2 = std::max(run.worst_after_gap_m_s2, std::abs(estimate));
      const double error = std::abs(estimate - truth.disturbance(t + kDt));
      if (!bridged) run.error_right_after_m_s2 = error;
      run.worst_error_after_gap_m_s2 = std::max(run.worst_error_after_gap_m_s2, error);
      bridged = true;
    }
    // After an update the estimate stands for the next sample's time.
    if (t >= gap_start_s - kPeriodS && t < gap_start_s) {
      run.worst_error_before_gap_m_s2 =
          std::max(run.worst_error_before_gap_m_s2, std::abs(estimate - truth.disturbance(t + kDt)));
    }
    if (t >= 18.0) run.worst_error_late_m_s2 = std::max(run.worst_error_late_m_s2, std::abs(estimate - truth.disturbance(t + kDt)));
  }
  return run;
}

TEST(ObserverGap, HdoBridgesAHalfSecondGapWithTheHarmonicInPhase) {
  const Truth harmonic{0.0, 2.0};
  for (const bool constant_mode : {false, true}) {
    const Truth truth = constant_mode ? Truth{0.49, 2.0} : harmonic;
    Hdo hdo;
    ASSERT_EQ(hdo.configure(hdo_params(constant_mode, 0.02)), Hdo::ConfigureResult::kOk);
    // Gap from 12.5 s (w t = 3.75 pi, the harmonic rising through -1.41 m/s^2): across the
    // 0.47 rad of phase it moves to -0.62 m/s^2; rotated the wrong way it would read -1.90.
    const GapRun run = run_with_gap(hdo, truth, 12.5, 0.5);
    std::printf("HDO (constant mode %d), 0.5 s gap: max |F_hat| %.3f N (truth amplitude %.3f N), "
                "error after the gap %.3g m/s^2, worst error before it %.3g, after it %.3g m/s^2\n",
                constant_mode, kMassKg * run.worst_after_gap_m_s2, kMassKg * truth.amplitude(),
                run.error_right_after_m_s2, run.worst_error_before_gap_m_s2, run.worst_error_after_gap_m_s2);
    EXPECT_EQ(hdo.gap_count(), 1U);
    EXPECT_EQ(hdo.rejected_input_count(), 0U);
    EXPECT_LT(run.worst_after_gap_m_s2, 1.02 * truth.amplitude()) << constant_mode;
    // The rotated harmonic matches the truth at the new time: far below the 0.79 m/s^2 a
    // held (not rotated) estimate would be off by, and the 1.28 m/s^2 of a wrong rotation.
    EXPECT_LT(run.error_right_after_m_s2, 0.02 * truth.amplitude()) << constant_mode;
    // No transient after the re-anchoring: the error stays at the size of the Euler residual
    // before the gap (re-anchoring without the zero-innovation step doubles it).
    EXPECT_LT(run.worst_error_after_gap_m_s2, 1.6 * run.worst_error_before_gap_m_s2) << constant_mode;
    EXPECT_LT(run.worst_error_late_m_s2, 0.01 * truth.amplitude()) << constant_mode;
  }
}

TEST(ObserverGap, WithoutGapHandlingOneEulerStepOverTheGapBlowsUp) {
  // The failure the gap rule exists for (the paper's configuration, max_step_s off).
  Hdo hdo;
  ASSERT_EQ(hdo.configure(hdo_params(false, 0.0)), Hdo::ConfigureResult::kOk);
  const Truth truth{0.0, 2.0};
  const GapRun run = run_with_gap(hdo, truth, 12.5, 0.5);
  std::printf("HDO without gap handling, 0.5 s gap: max |F_hat| %.1f N\n", kMassKg * run.worst_after_gap_m_s2);
  EXPECT_EQ(hdo.gap_count(), 0U);
  EXPECT_GT(run.worst_after_gap_m_s2, 5.0 * truth.amplitude());
}

TEST(ObserverGap, EsoHoldsItsConstantOverAGap) {
  const Truth truth{0.49, 0.0};
  Eso bridged;
  ASSERT_EQ(bridged.configure(eso_params(0.02)), Eso::ConfigureResult::kOk);
  const GapRun run = run_with_gap(bridged, truth, 12.5, 0.5);
  EXPECT_EQ(bridged.gap_count(), 1U);
  EXPECT_LT(run.error_right_after_m_s2, 1e-6);
  EXPECT_LT(run.worst_after_gap_m_s2, 0.49 * (1.0 + 1e-6));

  Eso euler;
  ASSERT_EQ(euler.configure(eso_params(0.0)), Eso::ConfigureResult::kOk);
  const GapRun blown = run_with_gap(euler, truth, 12.5, 0.5);
  EXPECT_GT(blown.worst_after_gap_m_s2, 5.0 * 0.49);
}

TEST(ObserverGap, GapsAreCountedOnceEach) {
  Hdo hdo;
  ASSERT_EQ(hdo.configure(hdo_params(true, 0.02)), Hdo::ConfigureResult::kOk);
  hdo.initialize(Vec3<double>::Zero());
  const PositionObserverInput<double> still{Vec3<double>::Zero(), Vec3<double>::Zero()};
  hdo.update(still, 0.005);
  hdo.update(still, 0.02);  // at the limit: an ordinary step
  hdo.update(still, 0.021);
  hdo.update(still, 0.005);
  hdo.update(still, 3.0);
  EXPECT_EQ(hdo.gap_count(), 2U);
  EXPECT_TRUE(hdo.disturbance_acceleration_m_s2().isZero(0.0));
}

TEST(ObserverGap, RejectsNonPositiveAndNonFiniteStepsAndKeepsTheState) {
  Hdo hdo;
  ASSERT_EQ(hdo.configure(hdo_params(true, 0.02)), Hdo::ConfigureResult::kOk);
  hdo.initialize(Vec3<double>::Zero());
  hdo.update({Vec3<double>::Zero(), Vec3<double>::Constant(0.01)}, 0.005);
  const Vec3<double> estimate = hdo.disturbance_acceleration_m_s2();
  const Vec3<double> z1 = hdo.velocity_error_estimate_m_s();
  const PositionObserverInput<double> in{Vec3<double>::Zero(), Vec3<double>::Constant(0.02)};
  for (const double dt : {0.0, -0.005, std::nan(""), std::numeric_limits<double>::infinity()}) hdo.update(in, dt);
  EXPECT_EQ(hdo.rejected_input_count(), 4U);
  EXPECT_EQ(hdo.gap_count(), 0U);
  EXPECT_EQ(hdo.disturbance_acceleration_m_s2(), estimate);
  EXPECT_EQ(hdo.velocity_error_estimate_m_s(), z1);

  Eso eso;
  ASSERT_EQ(eso.configure(eso_params(0.0)), Eso::ConfigureResult::kOk);
  eso.initialize(Vec3<double>::Zero());
  eso.update(in, 0.0);
  eso.update(in, std::nan(""));
  EXPECT_EQ(eso.rejected_input_count(), 2U);
  EXPECT_TRUE(eso.disturbance_acceleration_m_s2().isZero(0.0));
}

TEST(ObserverGap, RejectsInvalidGapAndGateParameters) {
  Hdo hdo;
  Hdo::Params params = hdo_params(false, -0.01);
  EXPECT_EQ(hdo.configure(params), Hdo::ConfigureResult::kInvalidMaxStep);
  params.max_step_s = std::nan("");
  EXPECT_EQ(hdo.configure(params), Hdo::ConfigureResult::kInvalidMaxStep);
  params.max_step_s = 0.02;
  params.max_velocity_error_jump_m_s = 0.1;  // a gate without a rate could lock out for ever
  EXPECT_EQ(hdo.configure(params), Hdo::ConfigureResult::kInvalidJumpGate);
  params.max_velocity_error_rate_m_s2 = 30.0;
  EXPECT_EQ(hdo.configure(params), Hdo::ConfigureResult::kOk);
  Eso eso;
  Eso::Params eso_bad = eso_params(0.0);
  eso_bad.max_velocity_error_jump_m_s = -1.0;
  EXPECT_EQ(eso.configure(eso_bad), Eso::ConfigureResult::kInvalidJumpGate);
}

// --- The plausibility gate -------------------------------------------------------------

Hdo::Params gated_hdo_params() {
  Hdo::Params params = hdo_params(true, 0.0);
  params.max_velocity_error_jump_m_s = 0.05;
  params.max_velocity_error_rate_m_s2 = 5.0;  // above the truth's |e_ddot| <= 2.49 m/s^2
  return params;
}

TEST(ObserverGate, PassesEverySampleOfASmoothFlight) {
  Hdo hdo;
  ASSERT_EQ(hdo.configure(gated_hdo_params()), Hdo::ConfigureResult::kOk);
  const GapRun run = run_with_gap(hdo, Truth{0.49, 2.0}, 100.0, 0.0);
  EXPECT_EQ(hdo.rejected_input_count(), 0U);
  EXPECT_LT(run.worst_error_late_m_s2, 0.02);
}

TEST(ObserverGate, RejectsASpikeAndKeepsTheState) {
  // A twin that never saw the spike: the gated observer must stay bit-identical to it.
  Hdo gated;
  Hdo twin;
  ASSERT_EQ(gated.configure(gated_hdo_params()), Hdo::ConfigureResult::kOk);
  ASSERT_EQ(twin.configure(gated_hdo_params()), Hdo::ConfigureResult::kOk);
  const Truth truth{0.49, 2.0};
  gated.initialize(Vec3<double>::Zero());
  twin.initialize(Vec3<double>::Zero());
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDt;
    const PositionObserverInput<double> in{Vec3<double>::Zero(), Vec3<double>::Constant(truth.velocity_error(t))};
    if (k == 600) {
      PositionObserverInput<double> spike = in;
      spike.velocity_error_m_s[1] += 0.3;  // one axis jumps 0.3 m/s in 5 ms (60 m/s^2)
      const Vec3<double> before = gated.disturbance_acceleration_m_s2();
      gated.update(spike, kDt);
      EXPECT_EQ(gated.rejected_input_count(), 1U);
      EXPECT_EQ(gated.disturbance_acceleration_m_s2(), before);
      continue;
    }
    gated.update(in, kDt);
    twin.update(in, kDt);
  }
  EXPECT_EQ(gated.rejected_input_count(), 1U);
  EXPECT_EQ(gated.disturbance_acceleration_m_s2(), twin.disturbance_acceleration_m_s2());
}

TEST(ObserverGate, AcceptsALastingChangeOnceTheRateAllowsIt) {
  // e_dot steps by 0.52 m/s and stays: the gate allows 0.05 + 5 m/s^2 * (k * 5 ms) after k
  // samples, so samples 1..18 are refused (0.05 + 0.45 = 0.50 < 0.52) and the 19th passes.
  Eso eso;
  Eso::Params params = eso_params(0.0);
  params.max_velocity_error_jump_m_s = 0.05;
  params.max_velocity_error_rate_m_s2 = 5.0;
  ASSERT_EQ(eso.configure(params), Eso::ConfigureResult::kOk);
  eso.initialize(Vec3<double>::Zero());
  const PositionObserverInput<double> still{Vec3<double>::Zero(), Vec3<double>::Zero()};
  for (int k = 0; k < 10; ++k) eso.update(still, kDt);
  const PositionObserverInput<double> stepped{Vec3<double>::Zero(), Vec3<double>(0.0, 0.0, 0.52)};
  int accepted_at = 0;
  for (int k = 1; k <= 40 && accepted_at == 0; ++k) {
    eso.update(stepped, kDt);
    if (eso.rejected_input_count() < static_cast<std::uint32_t>(k)) accepted_at = k;
  }
  EXPECT_EQ(accepted_at, 19);
  EXPECT_EQ(eso.rejected_input_count(), 18U);
  // Accepted means integrated: the ESO starts learning the step.
  EXPECT_GT(eso.disturbance_acceleration_m_s2()[2], 0.0);
}

TEST(ObserverGate, ANonFiniteSampleIsCountedAndItsTimeCarried) {
  // With gap handling on, the time of a rejected sample joins the next accepted step:
  // two 5 ms intervals with the middle sample rejected integrate like one 10 ms step.
  Hdo carried;
  Hdo single;
  Hdo::Params params = hdo_params(false, 0.02);
  ASSERT_EQ(carried.configure(params), Hdo::ConfigureResult::kOk);
  ASSERT_EQ(single.configure(params), Hdo::ConfigureResult::kOk);
  carried.initialize(Vec3<double>::Zero());
  single.initialize(Vec3<double>::Zero());
  const PositionObserverInput<double> in{Vec3<double>::Constant(0.1), Vec3<double>::Constant(0.01)};
  carried.update({Vec3<double>::Constant(std::nan("")), Vec3<double>::Zero()}, 0.005);
  carried.update(in, 0.005);
  single.update(in, 0.010);
  EXPECT_EQ(carried.rejected_input_count(), 1U);
  EXPECT_EQ(carried.disturbance_acceleration_m_s2(), single.disturbance_acceleration_m_s2());
  EXPECT_EQ(carried.velocity_error_estimate_m_s(), single.velocity_error_estimate_m_s());
}

}  // namespace
}  // namespace fc
