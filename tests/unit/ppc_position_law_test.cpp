// PpcPositionLaw (paper Eq. 27, docs/derivation.md section 7) against the error dynamics
// e_ddot = a_u - (eta/m) v + d - p_ref_ddot, with the envelope and its derivatives
// re-derived here, independently of firmware/control/prescribed_performance.hpp.
//
// Mutation table (each term deleted, zeroed or flipped in the firmware header by hand,
// rebuilt, tests run, header restored; mutations never committed). Term -> failing tests:
// PpcPositionLaw (Transformed = TransformedErrorObeysTheDesignedDynamics, Reduces = ReducesToNdi...):
//   + e v_dot deleted, + e_dot v flipped, r_dot (e_dot - e v) deleted  -> Transformed
//   eta v/m deleted, -d_hat flipped, +p_ref_ddot deleted, k_d eps_dot deleted,
//   k_p eps deleted, "/ r" deleted                                     -> Transformed, Reduces
//   clamped axis keeps the PPC formula instead of the NDI fallback     -> ClampedAxisFallsBackToNdiAndCounts
//   ++clamp_count_ deleted                    -> ClampedAxisFallsBackToNdiAndCounts, NaNErrorIsTreatedAsClamped
// CompositeNdiPositionLaw: drag deleted, -d_hat flipped, +p_ref_ddot deleted, k_d flipped,
//   k_p deleted -> ClosedLoopResidualIsTheObserverError, PolesAreTheDesignedDoubleRoot,
//   EachTermMovesTheOutputByItsCoefficient (and Reduces here)
// NdiAttitudeLaw: -f_A flipped, -k_A1 e_dot flipped, -k_A2 e zeroed, +Theta_ddot_cmd zeroed
//   -> EachVirtualTorqueTermHasItsSignAndGain, CommandedTorqueGivesTheDesignedErrorDynamics;
//   -D_hat zeroed -> EachVirtualTorqueTermHasItsSignAndGain; body_torque_N_m without I or with
//   W for W^-1 -> BodyAndVirtualTorqueRoundTrip, CommandedTorque...; virtual_from_body_torque
//   without W or with W^-1 for W -> BodyAndVirtualTorqueRoundTrip
// FilteredDifferentiator: a = 1 or previous_ not stored -> all four of its tests;
//   a = dt/tau -> FirstSample..., RampSlope..., Sinusoid...; first sample differenced against 0
//   -> FirstSampleOnlyStoresTheValue; non-finite guard removed -> NonFiniteSampleIsRejected...
// Yaw: attitude_tick's error[2] wrap deleted -> YawWrap.ReferenceAcrossPiTakesTheShortWayRound;
//   AttitudeCommandFilter difference wrap deleted -> AttitudeCommandFilter.YawPathIsTheShortArc,
//   YawWrap...; its state wrap deleted -> YawPathIsTheShortArc, YawTakesTheShortWayRoundPi
#include "firmware/control/position/ppc_position_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <limits>
#include <random>

namespace fc {
namespace {

template <typename T>
constexpr bool kIsFloat = std::is_same_v<T, float>;

struct Envelope {
  double rho_0_m, rho_inf_m, h_1_s;
  double rho(double t) const { return (rho_0_m - rho_inf_m) * std::exp(-h_1_s * t) + rho_inf_m; }
  double rho_dot(double t) const { return -h_1_s * (rho_0_m - rho_inf_m) * std::exp(-h_1_s * t); }
  double rho_ddot(double t) const { return h_1_s * h_1_s * (rho_0_m - rho_inf_m) * std::exp(-h_1_s * t); }
};

// Per-axis values that differ, so a term read from the wrong axis shows.
constexpr Envelope kEnvelopes[3] = {{3.5, 0.01, 0.6}, {2.0, 0.05, 1.1}, {1.0, 0.2, 0.3}};
constexpr double kKp[3] = {4.0, 6.5, 2.5};
constexpr double kKd[3] = {4.0, 3.0, 5.5};
constexpr double kDragOverMass = 0.2;

template <typename T>
typename PpcPositionLaw<T>::Params ppc_params() {
  typename PpcPositionLaw<T>::Params p;
  for (int i = 0; i < 3; ++i) {
    p.ndi.k_p_1_s2[i] = T(kKp[i]);
    p.ndi.k_d_1_s[i] = T(kKd[i]);
    p.envelope[static_cast<std::size_t>(i)] = {T(kEnvelopes[i].rho_0_m), T(kEnvelopes[i].rho_inf_m),
                                               T(kEnvelopes[i].h_1_s)};
  }
  p.ndi.drag_over_mass_1_s = T(kDragOverMass);
  return p;
}

template <typename T>
constexpr double kRelativeTolerance = kIsFloat<T> ? 3e-5 : 1e-11;

template <typename T>
class PpcPositionLawTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(PpcPositionLawTest, Scalars);

// Section 7: substituting Eq. 27 into the error dynamics must leave
//   eps_ddot = -k_d eps_dot - k_p eps - r (d_hat - d),
// eps_ddot = r_dot (e_dot - e v) + r (e_ddot - e_dot v - e v_dot), at any point inside the
// envelope, while it is still shrinking (v, v_dot != 0).
TYPED_TEST(PpcPositionLawTest, TransformedErrorObeysTheDesignedDynamics) {
  using T = TypeParam;
  PpcPositionLaw<T> law;
  law.configure(ppc_params<T>());
  std::mt19937 rng(7);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (int trial = 0; trial < 2000; ++trial) {
    const T t = T(uniform(0.0, 4.0));
    PositionLawInput<T> in{t, {}, {}, {}, {}, {}};
    Vec3<T> true_disturbance;
    for (int i = 0; i < 3; ++i) {
      in.error_m[i] = T(uniform(-0.9, 0.9) * kEnvelopes[i].rho(double(t)));
      in.error_rate_m_s[i] = T(uniform(-2.0, 2.0));
      in.velocity_m_s[i] = T(uniform(-3.0, 3.0));
      in.reference_accel_m_s2[i] = T(uniform(-3.0, 3.0));
      in.disturbance_accel_m_s2[i] = T(uniform(-2.0, 2.0));
      true_disturbance[i] = T(uniform(-2.0, 2.0));
    }
    const Vec3<T> a_u = law.update(in);
    ASSERT_EQ(law.clamp_count(), 0U);
    for (int i = 0; i < 3; ++i) {
      const Envelope& env = kEnvelopes[i];
      const double time = double(t);
      const double e = double(in.error_m[i]);
      const double e_dot = double(in.error_rate_m_s[i]);
      const double velocity = double(in.velocity_m_s[i]);
      const double d = double(true_disturbance[i]);
      const double d_hat = double(in.disturbance_accel_m_s2[i]);
      const double drag = kDragOverMass * velocity;
      const double ref_accel = double(in.reference_accel_m_s2[i]);
      const double e_ddot = double(a_u[i]) - drag + d - ref_accel;

      const double rho = env.rho(time);
      const double v = env.rho_dot(time) / rho;
      const double v_dot = env.rho_ddot(time) / rho - v * v;
      const double lambda = e / rho;
      const double r = 1.0 / ((1.0 - lambda * lambda) * rho);
      const double bracket = e_dot - e * v;
      const double eps = std::atanh(lambda);
      const double eps_dot = r * bracket;
      const double r_dot = 2.0 * lambda * r * r * bracket - r * v;
      const double eps_ddot = r_dot * bracket + r * (e_ddot - e_dot * v - e * v_dot);
      const double expected = -kKd[i] * eps_dot - kKp[i] * eps - r * (d_hat - d);
      // Scale: every term of a_u, carried through the factor r, plus the r_dot bracket.
      const double scale = r * (std::abs(double(a_u[i])) + std::abs(drag) + std::abs(d_hat) + std::abs(ref_accel) +
                                std::abs(e_dot * v) + std::abs(e * v_dot)) +
                           std::abs(r_dot * bracket) + kKd[i] * std::abs(eps_dot) + kKp[i] * std::abs(eps);
      ASSERT_NEAR(eps_ddot, expected, kRelativeTolerance<T> * scale)
          << "axis " << i << " t " << time << " lambda " << lambda;
    }
  }
}

// Section 7: for lambda -> 0 and v, v_dot -> 0 (a wide envelope long after its decay) the
// law is the composite NDI law of section 8; the difference is O(lambda^2).
TYPED_TEST(PpcPositionLawTest, ReducesToNdiForSmallLambdaAndSettledEnvelope) {
  using T = TypeParam;
  auto params = ppc_params<T>();
  for (auto& axis : params.envelope) axis = {T(200), T(100), T(1)};
  PpcPositionLaw<T> law;
  law.configure(params);
  CompositeNdiPositionLaw<T> ndi;
  ndi.configure(params.ndi);
  std::mt19937 rng(11);
  auto uniform = [&rng](double lo, double hi) { return T(std::uniform_real_distribution<double>(lo, hi)(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    PositionLawInput<T> in{T(60), {}, {}, {}, {}, {}};  // exp(-60) of the decay left
    for (int i = 0; i < 3; ++i) {
      in.error_m[i] = uniform(-0.1, 0.1);
      in.error_rate_m_s[i] = uniform(-0.1, 0.1);
      in.velocity_m_s[i] = uniform(-3, 3);
      in.reference_accel_m_s2[i] = uniform(-3, 3);
      in.disturbance_accel_m_s2[i] = uniform(-2, 2);
    }
    const Vec3<T> ppc_accel = law.update(in);
    const Vec3<T> ndi_accel = ndi.update(in);
    // |lambda| <= 1e-3: the proportional term differs by k_p e lambda^2 (< 1e-6), the
    // barrier term by 2 lambda r e_dot^2 (< 1e-6). In float, atanh = 0.5 ln((1+l)/(1-l))
    // carries an absolute error of about one ulp of 1 (6e-8), which k_p eps / r scales by
    // k_p rho = 650.
    const double tolerance = kIsFloat<T> ? 1e-4 : 3e-6;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(double(ppc_accel[i]), double(ndi_accel[i]), tolerance) << i;
  }
}

// Outside |e| < 0.999 rho the axis uses the NDI law with the same inputs, the other axes
// keep the PPC law, and every clamped axis-tick is counted.
TYPED_TEST(PpcPositionLawTest, ClampedAxisFallsBackToNdiAndCounts) {
  using T = TypeParam;
  const auto params = ppc_params<T>();
  PpcPositionLaw<T> law;
  law.configure(params);
  CompositeNdiPositionLaw<T> ndi;
  ndi.configure(params.ndi);
  const T t = T(1.5);
  PositionLawInput<T> in{t, {}, Vec3<T>(T(0.3), T(-0.2), T(0.1)), Vec3<T>(T(1), T(2), T(-1)),
                         Vec3<T>(T(0.5), T(-0.5), T(0.2)), Vec3<T>(T(0.1), T(0.2), T(-0.3))};
  for (int i = 0; i < 3; ++i) in.error_m[i] = T(0.5 * kEnvelopes[i].rho(double(t)));
  in.error_m[1] = T(-1.5 * kEnvelopes[1].rho(double(t)));  // outside the envelope
  const Vec3<T> ndi_accel = ndi.update(in);
  const Vec3<T> a_u = law.update(in);
  EXPECT_EQ(a_u[1], ndi_accel[1]);
  EXPECT_TRUE(law.last_transform()[1].clamped);
  EXPECT_NE(a_u[0], ndi_accel[0]);  // inside: still the PPC law (its barrier term differs)
  EXPECT_NE(a_u[2], ndi_accel[2]);
  EXPECT_EQ(law.clamp_count(), 1U);
  // Exactly at the clamp bound counts too; two clamped axes add two.
  in.error_m[2] = T(0.9995 * kEnvelopes[2].rho(double(t)));
  const Vec3<T> ndi_2 = ndi.update(in);
  const Vec3<T> a_u_2 = law.update(in);
  EXPECT_EQ(a_u_2[2], ndi_2[2]);
  EXPECT_EQ(law.clamp_count(), 3U);
  // Back inside: no new counts.
  in.error_m[1] = T(0);
  in.error_m[2] = T(0);
  law.update(in);
  EXPECT_EQ(law.clamp_count(), 3U);
}

// A NaN error is outside every envelope (the transform's test is !(|lambda| < max)), so
// the axis is clamped and counted, and the transform's state stays finite. That axis's
// output is the NDI fallback's, NaN for a NaN error; the defined reaction to it is
// ThrustVectorInversion's (hover, counted; derivation section 16).
TYPED_TEST(PpcPositionLawTest, NaNErrorIsTreatedAsClamped) {
  using T = TypeParam;
  PpcPositionLaw<T> law;
  law.configure(ppc_params<T>());
  PositionLawInput<T> in{T(1), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(),
                         Vec3<T>::Zero()};
  in.error_m[0] = std::numeric_limits<T>::quiet_NaN();
  const Vec3<T> a_u = law.update(in);
  EXPECT_EQ(law.clamp_count(), 1U);
  const auto& s = law.last_transform()[0];
  EXPECT_TRUE(s.clamped);
  EXPECT_TRUE(std::isfinite(double(s.epsilon)) && std::isfinite(double(s.r)) && std::isfinite(double(s.r_dot)));
  // The finite axes are unaffected by the bad one.
  EXPECT_TRUE(std::isfinite(double(a_u[1])) && std::isfinite(double(a_u[2])));
}

}  // namespace
}  // namespace fc
