// CompositeNdiPositionLaw (docs/derivation.md section 8) against the error dynamics
// e_ddot = a_u - (eta/m) v + d - p_ref_ddot.
// Every term deleted or flipped fails all three tests (table in ppc_position_law_test.cpp).
#include "firmware/control/position/composite_ndi_position_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <random>

namespace fc {
namespace {

template <typename T>
constexpr bool kIsFloat = std::is_same_v<T, float>;

constexpr double kKp[3] = {4.0, 6.5, 2.5};
constexpr double kKd[3] = {4.0, 3.0, 5.5};
constexpr double kDragOverMass = 0.2;

template <typename T>
typename CompositeNdiPositionLaw<T>::Params distinct_params() {
  typename CompositeNdiPositionLaw<T>::Params p;
  for (int i = 0; i < 3; ++i) {
    p.k_p_1_s2[i] = T(kKp[i]);
    p.k_d_1_s[i] = T(kKd[i]);
  }
  p.drag_over_mass_1_s = T(kDragOverMass);
  return p;
}

template <typename T>
constexpr double kTolerance = kIsFloat<T> ? 1e-5 : 1e-13;

template <typename T>
class CompositeNdiPositionLawTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(CompositeNdiPositionLawTest, Scalars);

template <typename T>
PositionLawInput<T> random_input(std::mt19937& rng) {
  auto uniform = [&rng](double lo, double hi) { return T(std::uniform_real_distribution<double>(lo, hi)(rng)); };
  PositionLawInput<T> in{uniform(0, 10), {}, {}, {}, {}, {}};
  for (int i = 0; i < 3; ++i) {
    in.error_m[i] = uniform(-2, 2);
    in.error_rate_m_s[i] = uniform(-2, 2);
    in.velocity_m_s[i] = uniform(-3, 3);
    in.reference_accel_m_s2[i] = uniform(-3, 3);
    in.disturbance_accel_m_s2[i] = uniform(-2, 2);
  }
  return in;
}

// e_ddot + k_d e_dot + k_p e = d - d_hat for any state and any true disturbance d.
TYPED_TEST(CompositeNdiPositionLawTest, ClosedLoopResidualIsTheObserverError) {
  using T = TypeParam;
  CompositeNdiPositionLaw<T> law;
  law.configure(distinct_params<T>());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const PositionLawInput<T> in = random_input<T>(rng);
    const double d = std::uniform_real_distribution<double>(-2, 2)(rng);
    const Vec3<T> a_u = law.update(in);
    for (int i = 0; i < 3; ++i) {
      const double e_ddot = double(a_u[i]) - kDragOverMass * double(in.velocity_m_s[i]) + d -
                            double(in.reference_accel_m_s2[i]);
      const double lhs = e_ddot + kKd[i] * double(in.error_rate_m_s[i]) + kKp[i] * double(in.error_m[i]);
      ASSERT_NEAR(lhs, d - double(in.disturbance_accel_m_s2[i]), kTolerance<T> * 30) << "axis " << i;
    }
  }
}

// The law is affine in (e, e_dot); its closed loop e_ddot = a1 e_dot + a0 e (d = d_hat, the
// model terms cancelled) has characteristic polynomial s^2 - a1 s - a0, which for the
// paper's k_p = k_d = 4 must be (s + 2)^2. Then e(t) = (1 + 2t) exp(-2t) from e = 1, e_dot = 0.
TYPED_TEST(CompositeNdiPositionLawTest, PolesAreTheDesignedDoubleRoot) {
  using T = TypeParam;
  CompositeNdiPositionLaw<T> law;
  law.configure({});  // k_p = 4, k_d = 4
  auto closed_loop_accel = [&law](double e, double e_dot) {
    const Vec3<T> velocity(T(0.7), T(-0.4), T(1.1));
    const Vec3<T> ref_accel(T(0.3), T(0.2), T(-0.6));
    const Vec3<T> d_hat(T(0.5), T(-0.25), T(0.125));
    const PositionLawInput<T> in{T(0), Vec3<T>::Constant(T(e)), Vec3<T>::Constant(T(e_dot)), velocity, ref_accel,
                                 d_hat};
    const Vec3<T> a_u = law.update(in);
    const T drag = law.params().drag_over_mass_1_s;
    return Vec3<T>(a_u - drag * velocity + d_hat - ref_accel);  // true d equal to d_hat
  };
  const Vec3<T> a0 = closed_loop_accel(1, 0) - closed_loop_accel(0, 0);
  const Vec3<T> a1 = closed_loop_accel(0, 1) - closed_loop_accel(0, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(double(closed_loop_accel(0, 0)[i]), 0.0, kTolerance<T> * 10);
    const double discriminant = double(a1[i]) * double(a1[i]) + 4.0 * double(a0[i]);
    EXPECT_NEAR(discriminant, 0.0, kTolerance<T> * 100);
    EXPECT_NEAR(double(a1[i]) / 2.0, -2.0, kTolerance<T> * 10);  // the double root
  }
  // Integrate the closed loop (RK4, 1 ms) and compare with the closed-form solution.
  double e = 1.0, e_dot = 0.0, worst = 0.0;
  const double h = 1e-3;
  for (int k = 1; k <= 4000; ++k) {
    auto f = [&](double x, double xd) { return double(closed_loop_accel(x, xd)[0]); };
    const double k1x = e_dot, k1v = f(e, e_dot);
    const double k2x = e_dot + h / 2 * k1v, k2v = f(e + h / 2 * k1x, e_dot + h / 2 * k1v);
    const double k3x = e_dot + h / 2 * k2v, k3v = f(e + h / 2 * k2x, e_dot + h / 2 * k2v);
    const double k4x = e_dot + h * k3v, k4v = f(e + h * k3x, e_dot + h * k3v);
    e += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    e_dot += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double t = k * h;
    worst = std::max(worst, std::abs(e - (1.0 + 2.0 * t) * std::exp(-2.0 * t)));
  }
  EXPECT_LT(worst, (kIsFloat<T> ? 1e-4 : 1e-9));
}

// One input changed at a time moves a_u by exactly its coefficient in the law, on its own
// axis only.
TYPED_TEST(CompositeNdiPositionLawTest, EachTermMovesTheOutputByItsCoefficient) {
  using T = TypeParam;
  CompositeNdiPositionLaw<T> law;
  law.configure(distinct_params<T>());
  std::mt19937 rng(5);
  const PositionLawInput<T> base = random_input<T>(rng);
  const Vec3<T> a_base = law.update(base);
  const T delta = T(0.25);
  for (int axis = 0; axis < 3; ++axis) {
    struct Case {
      const char* name;
      Vec3<T> PositionLawInput<T>::*field;
      double coefficient;
    };
    const Case cases[] = {
        {"drag", &PositionLawInput<T>::velocity_m_s, kDragOverMass},
        {"disturbance", &PositionLawInput<T>::disturbance_accel_m_s2, -1.0},
        {"reference accel", &PositionLawInput<T>::reference_accel_m_s2, 1.0},
        {"k_d", &PositionLawInput<T>::error_rate_m_s, -kKd[axis]},
        {"k_p", &PositionLawInput<T>::error_m, -kKp[axis]},
    };
    for (const Case& c : cases) {
      PositionLawInput<T> in = base;
      (in.*c.field)[axis] += delta;
      const Vec3<T> change = law.update(in) - a_base;
      for (int i = 0; i < 3; ++i) {
        const double expected = i == axis ? c.coefficient * double(delta) : 0.0;
        EXPECT_NEAR(double(change[i]), expected, kTolerance<T> * 20) << c.name << " axis " << axis << " out " << i;
      }
    }
  }
}

}  // namespace
}  // namespace fc
