// Fixed-size Eigen types over fc::Q32 (NumTraits in fixed_point_eigen.hpp): the
// operations the control core uses agree with double to the rounding of each product,
// and nothing allocates (fc_core's consumers compile with EIGEN_NO_MALLOC).
#include "firmware/math/fixed_point_eigen.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware/math/fixed_point_host.hpp"
#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {
namespace {

#ifndef EIGEN_NO_MALLOC
#error "the core's Eigen types must be built with EIGEN_NO_MALLOC"
#endif

Vec3<Q32> q(const Eigen::Vector3d& v) {
  return Vec3<Q32>(math::from_double_host<std::int64_t, 32>(v[0]), math::from_double_host<std::int64_t, 32>(v[1]),
                   math::from_double_host<std::int64_t, 32>(v[2]));
}
Eigen::Vector3d d(const Vec3<Q32>& v) {
  return Eigen::Vector3d(math::to_double(v[0]), math::to_double(v[1]), math::to_double(v[2]));
}

constexpr double kLsb = 1.0 / 4294967296.0;

TEST(FixedEigen, VectorAndMatrixOperationsMatchDouble) {
  math::reset_fixed_overflow_count();
  const Eigen::Vector3d a(0.75, -2.5, 9.8125);
  const Eigen::Vector3d b(-0.125, 4.0, 0.5);  // exactly representable: the errors are the products'
  EXPECT_LE((d(q(a).cross(q(b))) - a.cross(b)).cwiseAbs().maxCoeff(), 2 * kLsb);
  EXPECT_LE(std::abs(math::to_double(q(a).dot(q(b))) - a.dot(b)), 3 * kLsb);
  EXPECT_LE(std::abs(math::to_double(q(a).norm()) - a.norm()), 4 * kLsb);
  EXPECT_LE((d(q(a).cwiseProduct(q(b))) - a.cwiseProduct(b)).cwiseAbs().maxCoeff(), kLsb);
  EXPECT_EQ(math::to_double(q(a).sum()), a.sum());
  Mat3<Q32> m;
  m << Q32(1), Q32(2), Q32(0.5), Q32(-1), Q32(0.25), Q32(3), Q32(0), Q32(-2), Q32(1);
  Eigen::Matrix3d md;
  md << 1, 2, 0.5, -1, 0.25, 3, 0, -2, 1;
  EXPECT_LE((d(m * q(a)) - md * a).cwiseAbs().maxCoeff(), 3 * kLsb);
  EXPECT_LE((d(m.transpose() * q(b)) - md.transpose() * b).cwiseAbs().maxCoeff(), 3 * kLsb);
  Vec3<Q32> z = Vec3<Q32>::Zero();
  z.setZero();
  EXPECT_EQ(z, Vec3<Q32>::Zero());
  EXPECT_TRUE(q(a).array().isFinite().all());
  EXPECT_EQ(math::fixed_overflow_count(), 0U);
}

TEST(FixedEigen, SaturatedElementsAreNotFinite) {
  Vec3<Q32> v(Q32(1), Q32::max_value(), Q32(2));
  EXPECT_FALSE(v.array().isFinite().all());
  // Eigen's allFinite() tests x - x == 0, which every fixed value passes: the core must
  // ask element by element (math::is_finite) for the fixed-point build.
  EXPECT_TRUE(v.allFinite());
}

}  // namespace
}  // namespace fc
