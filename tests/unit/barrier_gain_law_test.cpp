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

PpcPositionLaw<double> make_law() {
  PpcPositionLaw<double> law;
  typename PpcPositionLaw<double>::Params p;
  p.ndi = {Vec3<double>::Constant(kKp), Vec3<double>::Constant(kKd), kDragOverMass};
  for (auto& axis : p.envelope) axis = {kRho0, kRhoInf, kDecay};
  p.form = PpcLawForm::kBarrierGain;
  p.barrier_lambda_max = kLambdaMax;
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

}  // namespace
}  // namespace fc
