#include "firmware/estimation/higher_order_sliding_mode_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace fc {
namespace {

struct Accuracy {
  double rate_error_max;         ///< max |z2 - e_dot| after convergence
  double disturbance_error_max;  ///< max |z3 - D| after convergence
};

// Known signal e(t) = 0.2 sin(t) + 0.1 sin(2 t) with known input u(t) = cos(3 t), so
// e_ddot = u + D with D = e_ddot - u and |D_dot| <= 0.2 + 0.8 + 3 = 4 rad/s^3.
// The observer starts with a rate 0.5 rad/s wrong and no knowledge of D.
template <typename T>
Accuracy run(double lipschitz, HosmDiscretisation disc, double dt = 1e-3) {
  HigherOrderSlidingModeObserver<T> hosm;
  EXPECT_EQ(hosm.configure({Vec3<T>::Constant(T(lipschitz)), disc}),
            HigherOrderSlidingModeObserver<T>::ConfigureResult::kOk);
  auto e = [](double t) { return 0.2 * std::sin(t) + 0.1 * std::sin(2 * t); };
  auto e_dot = [](double t) { return 0.2 * std::cos(t) + 0.2 * std::cos(2 * t); };
  auto e_ddot = [](double t) { return -0.2 * std::sin(t) - 0.4 * std::sin(2 * t); };
  auto u = [](double t) { return std::cos(3 * t); };
  hosm.initialize(Vec3<T>::Constant(T(e(0))), Vec3<T>::Constant(T(e_dot(0) + 0.5)));
  Accuracy acc{0, 0};
  const int steps = static_cast<int>(std::lround(8.0 / dt));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    hosm.update(Vec3<T>::Constant(T(e(t))), Vec3<T>::Constant(T(u(t - dt))), T(dt));
    if (t > 3.0) {
      acc.rate_error_max =
          std::max(acc.rate_error_max, std::abs(double(hosm.error_rate_estimate_rad_s()[0]) - e_dot(t)));
      acc.disturbance_error_max = std::max(
          acc.disturbance_error_max, std::abs(double(hosm.lumped_disturbance_rad_s2()[0]) - (e_ddot(t) - u(t))));
    }
  }
  std::printf("HOSM %s %s L=%g: max |z2 - e_dot| = %.3g rad/s, max |z3 - D| = %.3g rad/s^2\n",
              disc == HosmDiscretisation::kImplicitEuler ? "implicit" : "explicit", sizeof(T) == 4 ? "float" : "double",
              lipschitz, acc.rate_error_max, acc.disturbance_error_max);
  return acc;
}

constexpr double kDt = 1e-3;

TEST(HigherOrderSlidingModeObserver, ExplicitEulerConvergesAndChattersByAboutOnePointOneLdt) {
  // Forward Euler of the discontinuous row moves z3 by +-1.1 L dt each step, so its
  // accuracy is of that order: a few multiples of it, and not less than a tenth.
  for (double l : {20.0, 600.0}) {
    const Accuracy a = run<double>(l, HosmDiscretisation::kExplicitEuler);
    EXPECT_LT(a.disturbance_error_max, 3.0 * 1.1 * l * kDt);
    EXPECT_GT(a.disturbance_error_max, 0.1 * 1.1 * l * kDt);
    EXPECT_LT(a.rate_error_max, 5.0 * l * kDt * kDt + 1e-3);
  }
}

TEST(HigherOrderSlidingModeObserver, ImplicitEulerIsChatterFreeAtThePapersGain) {
  // Backward Euler keeps s = 0 exactly once sliding, so the estimate's error no longer
  // scales with L: what is left is the O(dt) delay on D (|D_dot| dt = 4e-3 rad/s^2).
  const double d_dot_bound = 4.0;
  for (double l : {20.0, 100.0, 600.0}) {
    const Accuracy a = run<double>(l, HosmDiscretisation::kImplicitEuler);
    EXPECT_LT(a.disturbance_error_max, 1.5 * d_dot_bound * kDt);
    EXPECT_LT(a.rate_error_max, 1e-3);
  }
  // At L = 600 that is more than a hundred times better than forward Euler.
  const Accuracy implicit = run<double>(600.0, HosmDiscretisation::kImplicitEuler);
  const Accuracy explicit_euler = run<double>(600.0, HosmDiscretisation::kExplicitEuler);
  EXPECT_LT(implicit.disturbance_error_max * 100.0, explicit_euler.disturbance_error_max);
}

TEST(HigherOrderSlidingModeObserver, ImplicitEulerInFloatIsLimitedByFloatResolutionOnly) {
  // In float, s = z1 - e is the difference of two numbers near 0.3 (resolution 3e-8)
  // against a sliding threshold dt^3 1.1 L = 6.6e-7: the selection of Sgn jitters by
  // ~5 %, i.e. ~0.03 rad/s^2 per step at L = 600; still 10x under forward Euler.
  const Accuracy a = run<float>(600.0, HosmDiscretisation::kImplicitEuler);
  EXPECT_LT(a.disturbance_error_max, 0.2);
  EXPECT_LT(a.rate_error_max, 1e-3);
}

TEST(HigherOrderSlidingModeObserver, RejectsBadConfigurationAndInput) {
  HigherOrderSlidingModeObserver<float> hosm;
  using R = HigherOrderSlidingModeObserver<float>::ConfigureResult;
  EXPECT_EQ(hosm.configure({Vec3<float>::Zero()}), R::kNonPositiveGain);
  ASSERT_EQ(hosm.configure({Vec3<float>::Ones()}), R::kOk);
  hosm.update(Vec3<float>::Constant(NAN), Vec3<float>::Zero(), 1e-3f);
  hosm.update(Vec3<float>::Zero(), Vec3<float>::Constant(INFINITY), 1e-3f);
  EXPECT_EQ(hosm.rejected_input_count(), 2U);
  EXPECT_TRUE(hosm.lumped_disturbance_rad_s2().allFinite());
}

// A step that is not a positive, finite time is refused and counted like a bad sample, and
// leaves the estimate where it was (no step, no state change); so does a configuration whose
// Lipschitz bound on any axis is not positive (NaN included), which keeps the previous gains.
TEST(HigherOrderSlidingModeObserver, RejectsNonPositiveOrNonFiniteStepsAndGains) {
  using Hosm = HigherOrderSlidingModeObserver<double>;
  Hosm hosm;
  ASSERT_EQ(hosm.configure({Vec3<double>::Constant(600.0)}), Hosm::ConfigureResult::kOk);
  hosm.initialize(Vec3<double>(0.01, -0.02, 0.03), Vec3<double>::Zero());
  hosm.update(Vec3<double>(0.01, -0.02, 0.03), Vec3<double>(1.0, 0.0, 0.0), 1e-3);
  const Vec3<double> z1 = hosm.error_estimate_rad();
  const Vec3<double> z2 = hosm.error_rate_estimate_rad_s();
  const Vec3<double> z3 = hosm.lumped_disturbance_rad_s2();
  for (const double dt : {0.0, -1e-3, std::nan("")}) hosm.update(Vec3<double>::Constant(0.5), Vec3<double>::Ones(), dt);
  EXPECT_EQ(hosm.rejected_input_count(), 3U);
  EXPECT_EQ(hosm.error_estimate_rad(), z1);
  EXPECT_EQ(hosm.error_rate_estimate_rad_s(), z2);
  EXPECT_EQ(hosm.lumped_disturbance_rad_s2(), z3);
  for (int axis = 0; axis < 3; ++axis) {
    for (const double bad : {0.0, -1.0, std::nan("")}) {
      Vec3<double> l = Vec3<double>::Constant(600.0);
      l[axis] = bad;
      EXPECT_EQ(hosm.configure({l}), Hosm::ConfigureResult::kNonPositiveGain) << axis << " " << bad;
    }
  }
  EXPECT_TRUE(hosm.initialized());  // a refused configuration does not reset the observer
  EXPECT_EQ(hosm.error_estimate_rad(), z1);
}

}  // namespace
}  // namespace fc
