// Fixed-size Eigen types of the control core. Dynamic-size Eigen types are forbidden
// here (EIGEN_NO_MALLOC turns any heap use into an assertion).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include "firmware/math/fixed_point_eigen.hpp"  // NumTraits for fc::Q32

namespace fc {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Mat4 = Eigen::Matrix<T, 4, 4>;

namespace math {

/// True if no element is NaN or infinite (for fc::Q32: none sits on a saturation rail).
/// Eigen's allFinite() tests x - x == 0, which a saturated fixed value passes, so the
/// core asks through this facade; for float and double it is allFinite() itself.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& v) {
  if constexpr (kIsFixed<typename Derived::Scalar>) {
    return v.derived().array().isFinite().all();
  } else {
    return v.allFinite();
  }
}

}  // namespace math
}  // namespace fc
