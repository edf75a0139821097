// Fixed-size Eigen types of the control core. Dynamic-size Eigen types are forbidden
// here (EIGEN_NO_MALLOC turns any heap use into an assertion).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace fc {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Mat4 = Eigen::Matrix<T, 4, 4>;

}  // namespace fc
