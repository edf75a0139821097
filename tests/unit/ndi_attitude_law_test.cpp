// NdiAttitudeLaw (paper Eq. 28, docs/derivation.md section 12) against the rigid-body
// attitude dynamics written out here, independently of attitude_kinematics.hpp:
//   omega_dot = I^-1 (tau - omega x I omega),   Theta_dot = W(Theta) omega (ZYX Euler).
// Mutations of every term and map fail at least one test (table in ppc_position_law_test.cpp).
#include "firmware/control/attitude/ndi_attitude_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <random>

namespace fc {
namespace {

template <typename T>
constexpr bool kIsFloat = std::is_same_v<T, float>;

using Vec3d = Eigen::Matrix<double, 3, 1>;
using Mat3d = Eigen::Matrix<double, 3, 3>;

const Vec3d kInertia(0.006, 0.0052, 0.0113);  // distinct axes so a swapped index shows
const Vec3d kRateGain(12.0, 10.0, 8.0);
const Vec3d kAngleGain(36.0, 30.0, 20.0);

template <typename T>
NdiAttitudeLaw<T> make_law() {
  NdiAttitudeLaw<T> law;
  law.configure({kRateGain.cast<T>(), kAngleGain.cast<T>(), kInertia.cast<T>()});
  return law;
}

// Euler-rate matrix of ZYX angles: Theta_dot = W omega.
Mat3d euler_rate_matrix(const Vec3d& euler) {
  const double sp = std::sin(euler[0]), cp = std::cos(euler[0]);
  const double tt = std::tan(euler[1]), ct = std::cos(euler[1]);
  Mat3d w;
  w << 1, sp * tt, cp * tt, 0, cp, -sp, 0, sp / ct, cp / ct;
  return w;
}

// Theta_ddot of the rigid body under torque tau: d/dt (W(Theta) omega), evaluated as the
// derivative along the trajectory by a central difference.
Vec3d euler_acceleration(const Vec3d& euler, const Vec3d& omega, const Vec3d& tau) {
  const Vec3d angular_momentum = kInertia.cwiseProduct(omega);
  const Vec3d omega_dot = (tau - omega.cross(angular_momentum)).cwiseQuotient(kInertia);
  const Vec3d euler_rate = euler_rate_matrix(euler) * omega;
  const double h = 1e-5;
  auto rate_at = [&](double s) { return Vec3d(euler_rate_matrix(euler + s * euler_rate) * (omega + s * omega_dot)); };
  return (rate_at(h) - rate_at(-h)) / (2 * h);
}

template <typename T>
class NdiAttitudeLawTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NdiAttitudeLawTest, Scalars);

template <typename T>
constexpr double kTolerance = kIsFloat<T> ? 2e-5 : 1e-12;

TYPED_TEST(NdiAttitudeLawTest, EachVirtualTorqueTermHasItsSignAndGain) {
  using T = TypeParam;
  const NdiAttitudeLaw<T> law = make_law<T>();
  const Vec3<T> zero = Vec3<T>::Zero();
  EXPECT_EQ(law.virtual_torque(zero, zero, zero, zero, zero), zero);
  for (int axis = 0; axis < 3; ++axis) {
    Vec3<T> unit = Vec3<T>::Zero();
    unit[axis] = T(0.5);
    const Vec3<T> drift = law.virtual_torque(unit, zero, zero, zero, zero);
    const Vec3<T> angle = law.virtual_torque(zero, unit, zero, zero, zero);
    const Vec3<T> rate = law.virtual_torque(zero, zero, unit, zero, zero);
    const Vec3<T> disturbance = law.virtual_torque(zero, zero, zero, unit, zero);
    const Vec3<T> command = law.virtual_torque(zero, zero, zero, zero, unit);
    for (int i = 0; i < 3; ++i) {
      const double on = i == axis ? 0.5 : 0.0;
      EXPECT_NEAR(double(drift[i]), -on, kTolerance<T>) << "drift " << axis;
      EXPECT_NEAR(double(angle[i]), -kAngleGain[axis] * on, kTolerance<T>) << "angle " << axis;
      EXPECT_NEAR(double(rate[i]), -kRateGain[axis] * on, kTolerance<T>) << "rate " << axis;
      EXPECT_NEAR(double(disturbance[i]), -on, kTolerance<T>) << "disturbance " << axis;
      EXPECT_NEAR(double(command[i]), on, kTolerance<T>) << "command " << axis;
    }
  }
  // Superposition: the law is linear in its five inputs.
  const Vec3<T> a(T(0.1), T(-0.2), T(0.3)), b(T(-0.4), T(0.5), T(0.6)), c(T(0.7), T(0.8), T(-0.9)),
      d(T(1.0), T(-1.1), T(1.2)), e(T(-1.3), T(1.4), T(1.5));
  const Vec3<T> sum = law.virtual_torque(a, zero, zero, zero, zero) + law.virtual_torque(zero, b, zero, zero, zero) +
                      law.virtual_torque(zero, zero, c, zero, zero) + law.virtual_torque(zero, zero, zero, d, zero) +
                      law.virtual_torque(zero, zero, zero, zero, e);
  const Vec3<T> all = law.virtual_torque(a, b, c, d, e);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(double(all[i]), double(sum[i]), 10 * kTolerance<T>);
}

// tau = I W^-1 tau_v and tau_v = W I^-1 tau invert each other at any non-singular attitude,
// and the virtual torque of a body torque is the Euler acceleration it adds (W I^-1 tau).
TYPED_TEST(NdiAttitudeLawTest, BodyAndVirtualTorqueRoundTrip) {
  using T = TypeParam;
  const NdiAttitudeLaw<T> law = make_law<T>();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), value(-3, 3);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3d euler(angle(rng), angle(rng), 3 * angle(rng));
    const Vec3d tau_v(value(rng), value(rng), value(rng));
    const AttitudeKinematics<T> kin = attitude_kinematics<T>(euler.cast<T>(), Vec3<T>::Zero());
    const Vec3<T> torque = law.body_torque_N_m(kin, tau_v.cast<T>());
    const Vec3<T> back = law.virtual_from_body_torque(kin, torque);
    const double scale = 1.0 / std::cos(euler[1]);  // W grows as sec(theta)
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(double(back[i]), tau_v[i], kTolerance<T> * 10 * scale * scale);
    // Independent check of the forward map: W I^-1 tau from the test's own W.
    const Vec3d expected = euler_rate_matrix(euler) * torque.template cast<double>().cwiseQuotient(kInertia);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(double(back[i]), expected[i], kTolerance<T> * 10 * scale * scale);
  }
}

// With e_dot and D exact (D = 0, e_dot = Theta_dot - Theta_dot_cmd), the torque of the law,
// fed to the rigid body, gives Theta_ddot = -k_A1 e_dot - k_A2 e + Theta_ddot_cmd, that is
// e_ddot = -k_A1 e_dot - k_A2 e.
TYPED_TEST(NdiAttitudeLawTest, CommandedTorqueGivesTheDesignedErrorDynamics) {
  using T = TypeParam;
  const NdiAttitudeLaw<T> law = make_law<T>();
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-3, 3), accel(-20, 20);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3d euler(angle(rng), angle(rng), 3 * angle(rng));
    const Vec3d omega(rate(rng), rate(rng), rate(rng));
    const Vec3d cmd_angle = euler + 0.3 * Vec3d(angle(rng), angle(rng), angle(rng));
    const Vec3d cmd_rate(rate(rng), rate(rng), rate(rng));
    const Vec3d cmd_accel(accel(rng), accel(rng), accel(rng));
    const Vec3d error = euler - cmd_angle;
    const Vec3d error_rate = euler_rate_matrix(euler) * omega - cmd_rate;

    const AttitudeKinematics<T> kin = attitude_kinematics<T>(euler.cast<T>(), omega.cast<T>());
    const Vec3<T> drift = attitude_drift<T>(kin, omega.cast<T>(), kInertia.cast<T>());
    const Vec3<T> tau_v = law.virtual_torque(drift, error.cast<T>(), error_rate.cast<T>(), Vec3<T>::Zero(),
                                             cmd_accel.cast<T>());
    const Vec3<T> torque = law.body_torque_N_m(kin, tau_v);

    const Vec3d euler_accel = euler_acceleration(euler, omega, torque.template cast<double>());
    const Vec3d expected = -kRateGain.cwiseProduct(error_rate) - kAngleGain.cwiseProduct(error) + cmd_accel;
    const double scale = 100.0 / std::pow(std::cos(euler[1]), 2);  // size of the terms
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(euler_accel[i], expected[i], (kIsFloat<T> ? 1e-5 : 1e-8) * scale) << "axis " << i;
    }
  }
}

}  // namespace
}  // namespace fc
