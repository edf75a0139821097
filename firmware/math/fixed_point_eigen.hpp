// Eigen::NumTraits for fc::Fixed, so the core's fixed-size Eigen types (Vec3, Mat3, ...)
// work with the fixed-point scalar. Fixed-size only: no heap (EIGEN_NO_MALLOC).
// Eigen finds sqrt, abs, isfinite for Fixed by argument-dependent lookup in fc::math.
#pragma once

#include <Eigen/Core>

#include "firmware/math/fixed_point.hpp"

namespace Eigen {

template <typename S, int F>
struct NumTraits<fc::math::Fixed<S, F>> : GenericNumTraits<fc::math::Fixed<S, F>> {
  using Q = fc::math::Fixed<S, F>;
  using Real = Q;
  using NonInteger = Q;
  using Literal = Q;
  using Nested = Q;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 2,   // add with saturation check
    MulCost = 16,  // 4 UMULL + carries + rounding on a Cortex-M3
  };
  static constexpr Q epsilon() { return Q::lsb(); }
  /// Tolerance of Eigen's isApprox family: 2^12 LSB (1e-6 for Q31.32).
  static constexpr Q dummy_precision() { return Q::from_raw(S{1} << (F > 12 ? 12 : 0)); }
  static constexpr Q highest() { return Q::from_raw(Q::kMaxRaw - 1); }  // largest finite value
  static constexpr Q lowest() { return Q::from_raw(-(Q::kMaxRaw - 1)); }
  static constexpr Q infinity() { return Q::max_value(); }
  static constexpr Q quiet_NaN() { return Q::max_value(); }  // no NaN: the rail stands in
  static constexpr int digits10() { return static_cast<int>((F * 30103) / 100000); }
  static constexpr int digits() { return std::numeric_limits<S>::digits; }
};

}  // namespace Eigen
