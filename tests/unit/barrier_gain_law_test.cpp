// The flight configuration's barrier-gain PPC law (docs/derivation.md 21.1), against an
// independent implementation and against the analytic residual it holds:
//   lambda_c = clamp(e / rho, -lambda_max, lambda_max),  beta = 1 / (1 - lambda_c^2)
//   a_u = (eta/m) v - d_hat + p_ref_ddot - k_d sqrt(beta) e_dot - k_p beta e
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "firmware/control/position/ppc_position_law.hpp"

namespace fc {
namespace {

constexpr double kRho0 = 2.0;
constexpr double kRhoInf = 0.01;
constexpr double kDecay = 0.7;
constexpr double kLambdaMax = 0.7071;
constexpr double kKp = 4.0;
constexpr double kKd = 4.0;
constexpr double kDragOverMass = 0.1125;

double rho(double t) { return (kRho0 - kRhoInf) * std::exp(-kDecay * t) + kRhoInf; }

double expected_accel(double t, double e, double e_dot, double v, double a_ref, double d_hat) {
  const double lambda = std::clamp(e / rho(t), -kLambdaMax, kLambdaMax);
  const double beta = 1.0 / (1.0 - lambda * lambda);
  return kDragOverMass * v - d_hat + a_ref - kKd * std::sqrt(beta) * e_dot - kKp * beta * e;
}

PpcPositionLaw<double> make_law(double barrier_error_time_constant_s = 0.0) {
  PpcPositionLaw<double> law;
  typename PpcPositionLaw<double>::Params p;
  p.ndi = {Vec3<double>::Constant(kKp), Vec3<double>::Constant(kKd), kDragOverMass};
  for (auto& axis : p.envelope) axis = {kRho0, kRhoInf, kDecay};
  p.form = PpcLawForm::kBarrierGain;
  p.barrier_lambda_max = kLambdaMax;
  p.barrier_error_time_constant_s = barrier_error_time_constant_s;
  law.configure(p);
  return law;
}

PositionLawInput<double> input(double t, double e, double e_dot, double v, double a_ref, double d_hat) {
  PositionLawInput<double> in{};
  in.time_s = t;
  in.error_m = Vec3<double>(e, -0.5 * e, 0.25 * e);
  in.error_rate_m_s = Vec3<double>(e_dot, 2.0 * e_dot, -e_dot);
  in.velocity_m_s = Vec3<double>(v, -v, 0.5 * v);
  in.reference_accel_m_s2 = Vec3<double>(a_ref, 0.3 * a_ref, -a_ref);
  in.disturbance_accel_m_s2 = Vec3<double>(d_hat, -d_hat, 2.0 * d_hat);
  return in;
}

TEST(BarrierGainLaw, EveryTermMatchesTheIndependentFormulaInsideAndBeyondTheEdge) {
  PpcPositionLaw<double> law = make_law();
  for (double t : {0.0, 1.0, 5.0, 30.0}) {
    for (double lambda : {-1.5, -0.9, -0.5, 0.0, 0.3, 0.7, 0.7071, 0.95, 3.0}) {
      const double e = lambda * rho(t);
      const PositionLawInput<double> in = input(t, e, 0.2, 0.7, -0.4, 0.15);
      const Vec3<double> a = law.update(in);
      for (int i = 0; i < 3; ++i) {
        const double want = expected_accel(t, in.error_m[i], in.error_rate_m_s[i], in.velocity_m_s[i],
                                           in.reference_accel_m_s2[i], in.disturbance_accel_m_s2[i]);
        EXPECT_NEAR(a[i], want, 1e-12 * (1.0 + std::abs(want))) << "t " << t << " lambda " << lambda << " axis " << i;
      }
    }
  }
}

// With the filter off (time constant 0, flight() and paper()), beta is each tick's own
// error: two ticks at the same time (a step the filter would ignore) and a NaN tick each get
// their own gain, and the filter's state is never written (nothing copied on this path).
TEST(BarrierGainLaw, UnfilteredBarrierTakesEachTicksOwnErrorAndLeavesTheFilterAlone) {
  PpcPositionLaw<double> law = make_law();
  const double t = 30.0;
  for (double lambda : {0.6, -0.3, 0.6}) {
    const PositionLawInput<double> in = input(t, lambda * rho(t), 0.2, 0.7, -0.4, 0.15);
    const Vec3<double> a = law.update(in);
    for (int i = 0; i < 3; ++i) {
      const double lambda_i = in.error_m[i] / rho(t);
      EXPECT_NEAR(law.last_barrier_gain()[i], 1.0 / (1.0 - lambda_i * lambda_i), 1e-12) << "lambda " << lambda;
      const double want = expected_accel(t, in.error_m[i], in.error_rate_m_s[i], in.velocity_m_s[i],
                                         in.reference_accel_m_s2[i], in.disturbance_accel_m_s2[i]);
      EXPECT_NEAR(a[i], want, 1e-12 * (1.0 + std::abs(want))) << "lambda " << lambda << " axis " << i;
    }
    EXPECT_TRUE(law.barrier_error_m().isZero(0.0));
  }
  // NaN compares false both ways: the gain lands on beta_max, as for any error beyond the edge.
  law.update(input(t, std::nan(""), 0.0, 0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(law.last_barrier_gain()[0], 1.0 / (1.0 - kLambdaMax * kLambdaMax));
  EXPECT_TRUE(law.barrier_error_m().isZero(0.0));
}

TEST(BarrierGainLaw, RestoringAuthorityKeepsGrowingBeyondTheEdge) {
  PpcPositionLaw<double> law = make_law();
  const double t = 30.0;
  const double r = rho(t);
  // Beyond lambda_max the gain is capped: the restoring acceleration grows linearly, at
  // k_p beta_max per metre, and never vanishes (the paper's law's vanishes at the edge).
  const double beta_max = 1.0 / (1.0 - kLambdaMax * kLambdaMax);
  const double a1 = law.update(input(t, 1.0 * r, 0.0, 0.0, 0.0, 0.0))[0];
  const double a2 = law.update(input(t, 2.0 * r, 0.0, 0.0, 0.0, 0.0))[0];
  const double a5 = law.update(input(t, 5.0 * r, 0.0, 0.0, 0.0, 0.0))[0];
  EXPECT_NEAR(a2 - a1, -kKp * beta_max * r, 1e-12);
  EXPECT_NEAR(a5 - a2, -3.0 * kKp * beta_max * r, 1e-12);
  EXPECT_LT(a1, -kKp * r);  // stiffer than NDI at the edge
  // Continuous at lambda_max: no switch.
  const double below = law.update(input(t, (kLambdaMax - 1e-9) * r, 0.0, 0.0, 0.0, 0.0))[0];
  const double above = law.update(input(t, (kLambdaMax + 1e-9) * r, 0.0, 0.0, 0.0, 0.0))[0];
  EXPECT_NEAR(below, above, 1e-7);
  EXPECT_GT(law.clamp_count(), 0U);
}

// The analytic residual bound of section 21.1: a constant residual delta is held inside rho
// iff delta < k_p beta_max rho, at the equilibrium k_p beta(lambda) lambda rho = delta.
TEST(BarrierGainLaw, HoldsTheResidualTheDerivationPredictsAndNoMore) {
  PpcPositionLaw<double> law = make_law();
  const double t_settled = 60.0;  // rho = rho_inf to 1e-18
  const double beta_max = 1.0 / (1.0 - kLambdaMax * kLambdaMax);
  const double bound = kKp * beta_max * kRhoInf;
  for (double fraction : {0.3, 0.8, 1.3}) {
    const double delta = fraction * bound;
    // e_ddot = a_u + delta on the settled envelope, every feed-forward input zero.
    double e = 0.0;
    double e_dot = 0.0;
    const double dt = 1e-4;
    for (int k = 0; k < 200000; ++k) {
      PositionLawInput<double> in = input(t_settled, e, e_dot, 0.0, 0.0, 0.0);
      const double a = law.update(in)[0] + delta;
      e_dot += dt * a;
      e += dt * e_dot;
    }
    // Predicted equilibrium: solve k_p beta(lambda_c) e = delta for e.
    double lo = 0.0;
    double hi = 10.0 * kRhoInf;
    for (int n = 0; n < 200; ++n) {
      const double mid = 0.5 * (lo + hi);
      const double lambda = std::min(mid / kRhoInf, kLambdaMax);
      (kKp * mid / (1.0 - lambda * lambda) < delta ? lo : hi) = mid;
    }
    EXPECT_NEAR(e, lo, 1e-6) << "fraction " << fraction;
    if (fraction < 1.0) {
      EXPECT_LT(std::abs(e), kRhoInf) << "held inside rho_inf";
    } else {
      EXPECT_GT(std::abs(e), kRhoInf) << "beyond the bound it leaves, as derived";
    }
  }
}

// barrier_error_time_constant_s > 0 (docs/derivation.md 21.8): beta follows the error
// low-passed by x_k = x_{k-1} + a (e_k - x_{k-1}), a = dt / (T_f + dt).
constexpr double kFilterTimeConstant = 0.2;
constexpr double kPositionPeriod = 0.005;

TEST(BarrierGainLaw, FilteredBarrierStartsOnTheErrorAndHoldsAConstantResidualAsBefore) {
  PpcPositionLaw<double> filtered = make_law(kFilterTimeConstant);
  PpcPositionLaw<double> instantaneous = make_law();
  const double t0 = 30.0;
  const double e = 0.6 * rho(t0);
  // The first update starts the filter on its error: no transient from zero.
  const Vec3<double> first = filtered.update(input(t0, e, 0.1, 0.2, 0.3, 0.05));
  const Vec3<double> want = instantaneous.update(input(t0, e, 0.1, 0.2, 0.3, 0.05));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(first[i], want[i]);
  // A step of the error to 0.3 rho: the filter's state is 0.6 rho + (0.3 - 0.6) rho (1 - (1 - a)^k).
  const double a = kPositionPeriod / (kFilterTimeConstant + kPositionPeriod);
  double t = t0;
  for (int k = 1; k <= 2000; ++k) {
    t += kPositionPeriod;
    filtered.update(input(t, 0.5 * e, 0.0, 0.0, 0.0, 0.0));
    const double expect_m = e + (0.5 * e - e) * (1.0 - std::pow(1.0 - a, k));
    ASSERT_NEAR(filtered.barrier_error_m()[0], expect_m, 1e-12) << "step " << k;
  }
  // After 50 T_f of a constant error the law is the instantaneous one: the static residual
  // bound delta < k_p beta_max rho_inf of 21.1 is unchanged.
  const Vec3<double> settled = filtered.update(input(t + kPositionPeriod, 0.5 * e, 0.1, 0.2, 0.3, 0.05));
  const Vec3<double> reference = instantaneous.update(input(t + kPositionPeriod, 0.5 * e, 0.1, 0.2, 0.3, 0.05));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(settled[i], reference[i], 1e-9 * (1.0 + std::abs(reference[i])));
}

TEST(BarrierGainLaw, FilteredBarrierDoesNotRaiseItsGainWithAnOscillation) {
  // A zero-mean error at the 9 rad/s of the lag / mass breaking modes (21.8), amplitude
  // 0.7 rho: the instantaneous law's gain reaches beta(0.7) = 1.96; the filtered one sees
  // the amplitude times the filter's discrete gain |a / (1 - (1 - a) exp(-j w dt))|.
  const double w = 9.0;
  const double amplitude_over_rho = 0.7;
  const double a = kPositionPeriod / (kFilterTimeConstant + kPositionPeriod);
  const double re = 1.0 - (1.0 - a) * std::cos(w * kPositionPeriod);
  const double im = (1.0 - a) * std::sin(w * kPositionPeriod);
  const double filter_gain = a / std::sqrt(re * re + im * im);
  const double lambda_bound = amplitude_over_rho * filter_gain;
  PpcPositionLaw<double> filtered = make_law(kFilterTimeConstant);
  PpcPositionLaw<double> instantaneous = make_law();
  const double t0 = 60.0;  // rho = rho_inf
  double max_beta_filtered = 0.0;
  double max_beta_instantaneous = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = t0 + kPositionPeriod * k;
    const double e = amplitude_over_rho * kRhoInf * std::sin(w * (t - t0));
    filtered.update(input(t, e, 0.0, 0.0, 0.0, 0.0));
    instantaneous.update(input(t, e, 0.0, 0.0, 0.0, 0.0));
    if (k > 2000) {  // past the filter's start transient ((1 - a)^2000 ~ 1e-22)
      max_beta_filtered = std::max(max_beta_filtered, filtered.last_barrier_gain()[0]);
      max_beta_instantaneous = std::max(max_beta_instantaneous, instantaneous.last_barrier_gain()[0]);
    }
  }
  EXPECT_NEAR(max_beta_instantaneous, 1.0 / (1.0 - amplitude_over_rho * amplitude_over_rho), 1e-3);
  EXPECT_LE(max_beta_filtered, 1.0 / (1.0 - lambda_bound * lambda_bound) + 1e-9);
  // The filter's gain at 9 rad/s is 0.49: beta - 1 falls from 0.96 to at most 0.13.
  EXPECT_LT(max_beta_filtered - 1.0, 0.2 * (max_beta_instantaneous - 1.0));
}

TEST(BarrierGainLaw, FilteredBarrierIgnoresANonFiniteErrorAndResetRestartsIt) {
  PpcPositionLaw<double> law = make_law(kFilterTimeConstant);
  const double t0 = 30.0;
  const double e = 0.5 * rho(t0);
  law.update(input(t0, e, 0.0, 0.0, 0.0, 0.0));
  law.update(input(t0 + kPositionPeriod, std::nan(""), 0.0, 0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(law.barrier_error_m()[0], e);  // held, not poisoned
  const Vec3<double> after = law.update(input(t0 + 2.0 * kPositionPeriod, e, 0.0, 0.0, 0.0, 0.0));
  EXPECT_TRUE(std::isfinite(after[0]));
  EXPECT_DOUBLE_EQ(law.barrier_error_m()[0], e);
  law.reset();
  law.update(input(t0 + 3.0 * kPositionPeriod, -e, 0.0, 0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(law.barrier_error_m()[0], -e);  // restarted on its error
  EXPECT_EQ(law.clamp_count(), 0U);
}

}  // namespace
}  // namespace fc
