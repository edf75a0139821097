// The barrier-gain PPC law (docs/derivation.md 21.1, 21.8) in every scalar the core is
// instantiated for (float, double and fc::Q32, which the fixed-point core flies): the gain is
// beta = 1 / (1 - lambda^2) inside, beta_max beyond either edge (each clamp counted, per
// axis), and the error filter starts only on a finite error, holds through a non-finite one
// or a step that does not advance time, and otherwise moves by dt / (tau + dt).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/position/ppc_position_law.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;
using scalar_test::not_finite;

template <typename T>
class PpcBarrierBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(PpcBarrierBranches, Scalars);

// rho = 0.5 m for ever (rho_0 - rho_inf tiny, decay fast), lambda_max 0.8: beta_max = 1 / 0.36.
template <typename T>
PpcPositionLaw<T> make_law(T tau_s) {
  PpcPositionLaw<T> law;
  typename PpcPositionLaw<T>::Params p;
  p.ndi = {Vec3<T>::Constant(T(1)), Vec3<T>::Constant(T(1)), T(0)};
  for (auto& axis : p.envelope) axis = {T(0.5001), T(0.5), T(10)};
  p.form = PpcLawForm::kBarrierGain;
  p.barrier_lambda_max = T(0.8);
  p.barrier_error_time_constant_s = tau_s;
  law.configure(p);
  return law;
}

template <typename T>
PositionLawInput<T> at(T t_s, const Vec3<T>& e_m) {
  PositionLawInput<T> in{};
  in.time_s = t_s;
  in.error_m = e_m;
  in.error_rate_m_s.setZero();
  in.velocity_m_s.setZero();
  in.reference_accel_m_s2.setZero();
  in.disturbance_accel_m_s2.setZero();
  return in;
}

TYPED_TEST(PpcBarrierBranches, GainIsBetaInsideAndBetaMaxBeyondEitherEdge) {
  using T = TypeParam;
  PpcPositionLaw<T> law = make_law<T>(T(0));
  // Axis x beyond the lower edge (lambda -2), y beyond the upper (+2), z inside (lambda 0.5).
  const Vec3<T> a = law.update(at<T>(T(5), Vec3<T>(T(-1), T(1), T(0.25))));
  const double beta_max = 1.0 / (1.0 - 0.64);
  EXPECT_NEAR(as_double(law.last_barrier_gain().x()), beta_max, 1e-4);
  EXPECT_NEAR(as_double(law.last_barrier_gain().y()), beta_max, 1e-4);
  EXPECT_NEAR(as_double(law.last_barrier_gain().z()), 1.0 / (1.0 - 0.25), 1e-4);
  EXPECT_EQ(law.clamp_count(), 2U);
  // a_u = -k_p beta e (no rate, drag, reference or disturbance): restoring on every axis.
  EXPECT_NEAR(as_double(a.x()), beta_max * 1.0, 1e-3);
  EXPECT_NEAR(as_double(a.y()), -beta_max * 1.0, 1e-3);
  EXPECT_NEAR(as_double(a.z()), -0.25 / 0.75, 1e-4);
}

TYPED_TEST(PpcBarrierBranches, ErrorFilterStartsOnAFiniteErrorHoldsOnBadStepsAndOtherwiseLowPasses) {
  using T = TypeParam;
  PpcPositionLaw<T> law = make_law<T>(T(0.1));
  law.update(at<T>(T(1), Vec3<T>(not_finite<T>(), T(0), T(0))));  // not started by it
  EXPECT_EQ(law.barrier_error_m().x(), T(0));
  law.update(at<T>(T(1), Vec3<T>(T(0.2), T(0), T(0))));  // started on its error
  EXPECT_EQ(law.barrier_error_m().x(), T(0.2));
  law.update(at<T>(T(1), Vec3<T>(T(0.4), T(0), T(0))));  // no time advanced: held
  EXPECT_EQ(law.barrier_error_m().x(), T(0.2));
  law.update(at<T>(T(0.9), Vec3<T>(T(0.4), T(0), T(0))));  // time backwards: held
  EXPECT_EQ(law.barrier_error_m().x(), T(0.2));
  law.update(at<T>(T(1.1), Vec3<T>(T(0), not_finite<T>(), T(0))));  // a non-finite axis: held
  EXPECT_EQ(law.barrier_error_m().x(), T(0.2));
  // 0.1 s later toward 0.4: x += 0.1 / 0.2 (0.4 - 0.2) = 0.3.
  law.update(at<T>(T(1.1), Vec3<T>(T(0.4), T(0), T(0))));
  EXPECT_NEAR(as_double(law.barrier_error_m().x()), 0.3, 1e-6);
  // tau = 0: the filter is off. beta is taken from the input's own error (by reference,
  // barrier_gain_law_test.cpp checks the gain), and the filter's state stays where reset()
  // left it.
  PpcPositionLaw<T> instantaneous = make_law<T>(T(0));
  instantaneous.update(at<T>(T(1), Vec3<T>(T(0.1), T(0.2), T(0.3))));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(instantaneous.barrier_error_m()[i], T(0)) << "axis " << i;
}

}  // namespace
}  // namespace fc
