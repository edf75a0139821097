// Long flights: every periodic reference of ReferenceTrajectory hands sin and cos a phase in
// [-pi, pi] once the raw phase is large (so the sample's cost does not grow with flight time),
// and a sample after an hour is the analytic value to the precision the scalar allows.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/guidance/reference_trajectory.hpp"

namespace fc {
namespace {

template <typename T>
struct LongFlight;
// Position tolerance after an hour: the reduced phase is good to a few ulp of pi (float 1e-6
// rad on a 1 m radius); z = -0.5 - 0.1 t is rounded at ulp(360 m) (float 3.1e-5 m).
template <>
struct LongFlight<float> {
  static constexpr double kHorizontal_m = 2e-6;
  static constexpr double kVertical_m = 6.2e-5;
};
template <>
struct LongFlight<double> {
  static constexpr double kHorizontal_m = 1e-12;
  static constexpr double kVertical_m = 1e-12;
};

template <typename T>
class ReferenceLongFlight : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ReferenceLongFlight, Scalars);

/// The largest |phase| the reduction can return: pi plus the overshoot of a rounded turn
/// count, 2 pi ulp(w t / 2 pi) (periodic_phase.hpp).
template <typename T>
double phase_limit(double raw_phase_rad) {
  const double turns = raw_phase_rad / (2.0 * M_PI);
  const double ulp = double(std::nextafter(T(turns), std::numeric_limits<T>::infinity()) - T(turns));
  return M_PI + 2.0 * M_PI * ulp;
}

TYPED_TEST(ReferenceLongFlight, PaperHelixAfterAnHourIsTheAnalyticHelixWithAReducedPhase) {
  using T = TypeParam;
  ReferenceTrajectory<T> reference;  // default: kPaperHelix
  double worst_h = 0.0;
  double worst_v = 0.0;
  for (int k = 0; k < 400; ++k) {
    const T t_s = T(3600) + T(0.0731) * T(k);
    const T phase = reference.paper_helix_phase_rad(t_s);
    EXPECT_LE(std::fabs(double(phase)), phase_limit<T>(0.5 * double(t_s))) << t_s;
    const PositionReference<T> got = reference.sample(t_s);
    // The argument sample() used is that phase: the same bits come out.
    EXPECT_EQ(got.position_m.x(), math::sin(phase)) << t_s;
    EXPECT_EQ(got.position_m.y(), math::cos(phase)) << t_s;
    const long double exact = 0.5L * static_cast<long double>(t_s);
    worst_h = std::fmax(worst_h, double(std::fabs(got.position_m.x() - std::sin(exact))));
    worst_h = std::fmax(worst_h, double(std::fabs(got.position_m.y() - std::cos(exact))));
    worst_h = std::fmax(worst_h, double(std::fabs(got.velocity_m_s.x() - 0.5L * std::cos(exact))));
    worst_v = std::fmax(worst_v, double(std::fabs(got.position_m.z() - (-0.5L - 0.1L * static_cast<long double>(t_s)))));
  }
  EXPECT_LE(worst_h, LongFlight<T>::kHorizontal_m);
  EXPECT_LE(worst_v, LongFlight<T>::kVertical_m);
}

TYPED_TEST(ReferenceLongFlight, PaperHelixIsTheRecordedHelixBitForBitBelowTheSwitch) {
  using T = TypeParam;
  const ReferenceTrajectory<T> reference;
  const HelixTrajectory<T> paper{};
  const T switch_s = T(ReferenceTrajectory<T>::kPaperHelixExactPhaseRad) / paper.angular_rate_rad_s;
  for (T t_s = T(-1); t_s <= switch_s; t_s += T(0.0137)) {
    const PositionReference<T> a = reference.sample(t_s);
    const PositionReference<T> b = paper.sample(t_s);
    ASSERT_EQ(a.position_m, b.position_m) << t_s;
    ASSERT_EQ(a.velocity_m_s, b.velocity_m_s) << t_s;
    ASSERT_EQ(a.accel_m_s2, b.accel_m_s2) << t_s;
    ASSERT_EQ(a.yaw_rad, b.yaw_rad) << t_s;
  }
  // Across the switch the reference moves by the rounding of w t only (under 8 um in float).
  const T after_s = std::nextafter(switch_s, std::numeric_limits<T>::infinity());
  const PositionReference<T> reduced = reference.sample(after_s);
  const PositionReference<T> unreduced = paper.sample(after_s);
  EXPECT_LE(double((reduced.position_m - unreduced.position_m).norm()), 8e-6);
  EXPECT_LE(std::fabs(double(reference.paper_helix_phase_rad(after_s))), phase_limit<T>(128.0));
}

/// The start-ramped shapes: sample(t) uses periodic_phase_rad(w, tau(t)), in [-pi, pi].
template <typename T, typename Offset>
void expect_reduced_shape_phase(ReferenceKind kind, T w, Offset x_offset_at_phase) {
  typename ReferenceTrajectory<T>::Params p;
  p.kind = kind;
  p.start_position_m = Vec3<T>(T(1), T(2), T(-3));
  ReferenceTrajectory<T> reference;
  ASSERT_EQ(reference.configure(p), ReferenceTrajectory<T>::ConfigureResult::kOk);
  for (int k = 0; k < 200; ++k) {
    const T t_s = T(3600) + T(0.0917) * T(k);
    const T tau_s = start_ramp_warp(t_s, p.ramp_time_s).tau_s;
    const T phase = periodic_phase_rad(w, tau_s);
    EXPECT_LE(std::fabs(double(phase)), phase_limit<T>(double(w) * double(tau_s))) << t_s;
    EXPECT_EQ(reference.sample(t_s).position_m.x(), p.start_position_m.x() + x_offset_at_phase(phase)) << t_s;
  }
}

TYPED_TEST(ReferenceLongFlight, HelixAndLemniscateSinesTakeAReducedPhaseAfterAnHour) {
  using T = TypeParam;
  const typename ReferenceTrajectory<T>::Params defaults;
  expect_reduced_shape_phase<T>(ReferenceKind::kHelix, defaults.helix.angular_rate_rad_s,
                                [&](T phase) { return defaults.helix.radius_m * math::sin(phase); });
  expect_reduced_shape_phase<T>(ReferenceKind::kLemniscate, defaults.lemniscate.angular_rate_rad_s,
                                [&](T phase) { return defaults.lemniscate.half_width_x_m * math::sin(phase); });
}

}  // namespace
}  // namespace fc
