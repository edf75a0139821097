// The HDO's constant mode (docs/derivation.md, section 5, "HDO with a constant mode"):
// pole placement of the 4x4 error matrix, the discrete poles of the real update(), and the
// steady state against an exact double integrator, beside the paper mode's DC leak.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>

#include "firmware/estimation/harmonic_disturbance_observer.hpp"

namespace fc {
namespace {

constexpr double kPaperW = 0.3 * 3.14159265358979323846;

template <typename T>
HarmonicDisturbanceObserver<T> make_hdo(bool constant_mode, T pole_rad_s, const Vec3<T>& w) {
  HarmonicDisturbanceObserver<T> hdo;
  typename HarmonicDisturbanceObserver<T>::Params params{pole_rad_s, w, T(0.8)};
  params.constant_mode = constant_mode;
  EXPECT_EQ(hdo.configure(params), HarmonicDisturbanceObserver<T>::ConfigureResult::kOk);
  return hdo;
}

/// Coefficients c[0..4] of det(sI - A) = sum c_k s^k (Faddeev-LeVerrier).
std::array<double, 5> characteristic_polynomial(const Mat4<double>& a) {
  std::array<double, 5> c{};
  c[4] = 1.0;
  Mat4<double> m = Mat4<double>::Zero();
  for (int k = 1; k <= 4; ++k) {
    m = a * m + c[static_cast<std::size_t>(5 - k)] * Mat4<double>::Identity();
    c[static_cast<std::size_t>(4 - k)] = -(a * m).trace() / k;
  }
  return c;
}

/// (s + r)^4 = s^4 + 4 r s^3 + 6 r^2 s^2 + 4 r^3 s + r^4.
std::array<double, 5> quadruple_root_polynomial(double r) {
  return {r * r * r * r, 4.0 * r * r * r, 6.0 * r * r, 4.0 * r, 1.0};
}

TEST(HdoConstantMode, GainsMatchTheClosedForm) {
  const auto hdo = make_hdo<double>(true, 10.0, Vec3<double>::Constant(kPaperW));
  const double w2 = kPaperW * kPaperW;
  EXPECT_DOUBLE_EQ(hdo.gains().l1[0], 40.0);
  EXPECT_NEAR(hdo.gains().l4[0], 1.0e4 / w2, 1e-9);
  EXPECT_NEAR(hdo.gains().l2[1], 600.0 - w2 - 1.0e4 / w2, 1e-9);
  EXPECT_NEAR(hdo.gains().l3[2], 40.0 * (100.0 - w2) / kPaperW, 1e-9);
  std::printf("constant-mode gains at p = 10, w = 0.3 pi: l1 %.6g l2 %.6g l3 %.6g l4 %.6g\n", hdo.gains().l1[0],
              hdo.gains().l2[0], hdo.gains().l3[0], hdo.gains().l4[0]);
  // The paper mode keeps its gains and has no constant state.
  const auto paper = make_hdo<double>(false, 10.0, Vec3<double>::Constant(kPaperW));
  EXPECT_DOUBLE_EQ(paper.gains().l1[0], 30.0);
  EXPECT_EQ(paper.gains().l4[0], 0.0);
}

TEST(HdoConstantMode, ErrorPolynomialIsTheQuadruplePole) {
  const Vec3<double> w(kPaperW, 0.5, 2.0);
  for (const double p : {5.0, 10.0, 20.0}) {
    const auto hdo = make_hdo<double>(true, p, w);
    for (int axis = 0; axis < 3; ++axis) {
      const Mat4<double> h = hdo.error_dynamics_matrix_with_constant(axis);
      const auto c = characteristic_polynomial(h);
      const auto expected = quadruple_root_polynomial(p);
      for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_NEAR(c[k], expected[k], 1e-9 * std::abs(expected[k]) + 1e-6) << "p " << p << " axis " << axis << " s^" << k;
      }
      // A quadruple root moves by ~(1e-16 |H|)^(1/4): only a loose check of the eigenvalues.
      const Eigen::EigenSolver<Mat4<double>> solver(h);
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(solver.eigenvalues()[i] + p), 0.0, 2e-2 * p);
    }
  }
}

TEST(HdoConstantMode, PaperModeHasTheUncorrectedConstantAtZero) {
  const auto hdo = make_hdo<double>(false, 10.0, Vec3<double>::Constant(kPaperW));
  const auto c = characteristic_polynomial(hdo.error_dynamics_matrix_with_constant(0));
  // det = s (s + p)^3: the constant's error is never corrected.
  EXPECT_NEAR(c[0], 0.0, 1e-9);
  EXPECT_NEAR(c[1], 1000.0, 1e-7);
  EXPECT_NEAR(c[2], 300.0, 1e-9);
  EXPECT_NEAR(c[3], 30.0, 1e-12);
}

// The discrete error dynamics of update() itself: with e_dot = 0 and no input the state
// is the error, so y_k = z1_k must obey the recurrence of Euler's characteristic
// polynomial det(zI - I - dt H4) = (z - r)^4, r = 1 - p dt. (Identifying the coefficients
// from a Hankel matrix instead is too ill-conditioned at a quadruple root.)
TEST(HdoConstantMode, DiscretePolesOfUpdateLieInsideTheUnitCircle) {
  const double dt_s = 0.005;
  for (const double p : {5.0, 10.0, 15.0, 20.0}) {
    auto hdo = make_hdo<double>(true, p, Vec3<double>::Constant(kPaperW));
    hdo.initialize(Vec3<double>::Ones());
    std::array<double, 2001> y{};
    double peak = 0.0;
    for (double& sample : y) {
      sample = hdo.velocity_error_estimate_m_s()[0];
      peak = std::max(peak, std::abs(sample));
      hdo.update({Vec3<double>::Zero(), Vec3<double>::Zero()}, dt_s);
    }
    const double r = 1.0 - p * dt_s;
    ASSERT_LT(r, 1.0);
    for (std::size_t k = 0; k + 4 < 60; ++k) {
      const double residual = y[k + 4] - 4.0 * r * y[k + 3] + 6.0 * r * r * y[k + 2] - 4.0 * r * r * r * y[k + 1] +
                              r * r * r * r * y[k];
      EXPECT_LT(std::abs(residual), 1e-11 * peak) << "p " << p << " k " << k;
    }
    EXPECT_LT(std::abs(y.back()), 1e-9 * peak) << p;
    // The same from the matrix: every eigenvalue of I + dt H4 inside the unit circle.
    const Mat4<double> a = Mat4<double>::Identity() + dt_s * hdo.error_dynamics_matrix_with_constant(0);
    const Eigen::EigenSolver<Mat4<double>> solver(a);
    for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(solver.eigenvalues()[i]), 1.0) << p;
  }
}

struct Disturbance {
  double constant_m_s2;
  double harmonic_m_s2;  // amplitude at the modelled frequency
  double known_m_s2;     // amplitude of the known input u = b cos 2t
};

/// Exact double integrator e_ddot = u + d, u = b cos 2t, d = c + a sin(w t), from e_dot(0).
double exact_velocity_error_m_s(double t, double e_dot0, const Disturbance& d) {
  return e_dot0 + 0.5 * d.known_m_s2 * std::sin(2.0 * t) + d.constant_m_s2 * t +
         d.harmonic_m_s2 * (1.0 - std::cos(kPaperW * t)) / kPaperW;
}

struct Residual {
  double worst_m_s2;
  double mean_m_s2;  // over two whole periods of w
};

template <typename T>
Residual steady_state_residual(bool constant_mode, const Disturbance& d, T dt_s) {
  auto hdo = make_hdo<T>(constant_mode, T(10), Vec3<T>::Constant(T(kPaperW)));
  const double dt = static_cast<double>(dt_s);
  const double e_dot0 = 0.3;
  hdo.initialize(Vec3<T>::Constant(T(e_dot0)));
  const double start_s = 6.0;
  const double period_s = 2.0 * 3.14159265358979323846 / kPaperW;
  const int steps = static_cast<int>(std::lround((start_s + 2.0 * period_s) / dt));
  Residual residual{0.0, 0.0};
  int counted = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    if (t >= start_s) {
      const double truth = d.constant_m_s2 + d.harmonic_m_s2 * std::sin(kPaperW * t);
      const double error = static_cast<double>(hdo.disturbance_acceleration_m_s2()[1]) - truth;
      residual.worst_m_s2 = std::max(residual.worst_m_s2, std::abs(error));
      residual.mean_m_s2 += error;
      ++counted;
    }
    const double u = d.known_m_s2 * std::cos(2.0 * t);
    hdo.update({Vec3<T>::Constant(T(u)), Vec3<T>::Constant(T(exact_velocity_error_m_s(t, e_dot0, d)))}, dt_s);
  }
  residual.mean_m_s2 /= counted;
  return residual;
}

TEST(HdoConstantMode, EstimatesAConstantWithoutResidual) {
  // No known input: Euler's O(dt) error on it would show as a small fake disturbance.
  const Disturbance constant{0.49, 0.0, 0.0};
  const Residual r = steady_state_residual<double>(true, constant, 0.005);
  EXPECT_LT(r.worst_m_s2, 1e-6 * 0.49);
}

TEST(HdoConstantMode, PaperModeLeaksWhatItsTransferFunctionPredicts) {
  // No known input: Euler's O(dt) error on it would show as a small fake disturbance.
  const Disturbance constant{0.49, 0.0, 0.0};
  const Residual r = steady_state_residual<double>(false, constant, 0.005);
  // (Z2 - D)/D = -(s^2 + w^2)(s + l1)/(s + p)^3 at s = 0: -l1 w^2 / p^3 = -2.66 %.
  const std::complex<double> s(0.0, 0.0);
  const double leak = std::abs((s * s + kPaperW * kPaperW) * (s + 30.0) / std::pow(s + 10.0, 3));
  EXPECT_NEAR(leak, 0.0266, 1e-4);
  EXPECT_NEAR(r.mean_m_s2, -leak * 0.49, 1e-6);
  EXPECT_NEAR(r.worst_m_s2, leak * 0.49, 1e-6);
}

TEST(HdoConstantMode, ConstantPlusHarmonicLeavesOnlyTheDiscretisationError) {
  const Disturbance both{0.49, 2.0, 0.5};
  for (const bool use_float : {false, true}) {
    const Residual coarse = use_float ? steady_state_residual<float>(true, both, 0.005f)
                                      : steady_state_residual<double>(true, both, 0.005);
    // The Euler residual on the sinusoid is O(dt) (< 1 % of its amplitude); its mean is zero.
    EXPECT_LT(coarse.worst_m_s2, 0.01 * 2.0) << use_float;
    EXPECT_LT(std::abs(coarse.mean_m_s2), 1e-3 * 0.49) << use_float;
  }
  const Residual coarse = steady_state_residual<double>(true, both, 0.005);
  const Residual fine = steady_state_residual<double>(true, both, 0.0025);
  std::printf("constant mode on 0.49 + 2 sin(wt) m/s^2: residual %.3g at 5 ms, %.3g at 2.5 ms (mean %.2g)\n",
              coarse.worst_m_s2, fine.worst_m_s2, coarse.mean_m_s2);
  EXPECT_NEAR(coarse.worst_m_s2 / fine.worst_m_s2, 2.0, 0.5);
  // The paper mode on the same input keeps its DC leak.
  const Residual paper = steady_state_residual<double>(false, both, 0.005);
  EXPECT_NEAR(paper.mean_m_s2, -0.0266 * 0.49, 2e-4);
}

}  // namespace
}  // namespace fc
