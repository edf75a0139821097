// A double that reports every value the control core computes with it: each arithmetic
// result and each value of the math facade's functions goes to `Observer::note(op, value)`,
// whose return value is used. Instantiating the core with it observes the laws without
// changing them (a double run: the same operations, except that Eigen does not vectorise
// it, so sums may differ in the last bits).
//
// Two observers use it: the fixed-point range probe (the magnitude of every intermediate,
// tests/integration/fixed_point_range_probe_test.cpp) and the op profile (the calls per
// tick of each operation, tests/integration/fixed_point_op_profile.cpp). Negation, abs,
// sign, clamp and comparisons are not reported (the Q32 build's cost table does not price
// them and they make no new magnitude). Include it before any core header: the overloads
// below must be declared where the core's templates are defined.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

#include "firmware/math/scalar_math.hpp"

namespace fc::test {

/// What produced a reported value: the Q32 build's separately priced operations.
enum class ObservedOp : std::size_t {
  kAdd,  // + and -
  kMul,
  kDiv,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAtan,
  kAtan2,
  kSqrt,
  kSignedPowHalf,
  kCbrt,
  kSignedPowTwoThirds,
  kExp,
  kLog,
  kAtanh,
  kWrapPi,
  kFloor,
  kFma,
  kCubeTimes,
  kCount
};
inline constexpr std::size_t kObservedOpCount = static_cast<std::size_t>(ObservedOp::kCount);
inline constexpr std::array<const char*, kObservedOpCount> kObservedOpNames = {
    "add",  "mul",  "div", "sin",  "cos",      "tan",   "asin",    "atan",  "atan2", "sqrt", "signed_pow_half",
    "cbrt", "signed_pow_two_thirds", "exp", "log", "atanh", "wrap_pi", "floor", "fma", "cube_times"};

/// `Observer` provides `static double note(ObservedOp, double)`.
template <typename Observer>
struct ObservedDouble {
  double v = 0.0;
  constexpr ObservedDouble() = default;
  constexpr explicit ObservedDouble(double x) : v(x) {}
  template <typename I>
    requires std::is_integral_v<I>
  constexpr explicit ObservedDouble(I x) : v(static_cast<double>(x)) {}
  /// The value `x`, produced by `op`, as the observer passes it on.
  static ObservedDouble made_by(ObservedOp op, double x) { return ObservedDouble(Observer::note(op, x)); }

  ObservedDouble operator-() const { return ObservedDouble(-v); }
  friend ObservedDouble operator+(ObservedDouble a, ObservedDouble b) { return made_by(ObservedOp::kAdd, a.v + b.v); }
  friend ObservedDouble operator-(ObservedDouble a, ObservedDouble b) { return made_by(ObservedOp::kAdd, a.v - b.v); }
  friend ObservedDouble operator*(ObservedDouble a, ObservedDouble b) { return made_by(ObservedOp::kMul, a.v * b.v); }
  friend ObservedDouble operator/(ObservedDouble a, ObservedDouble b) { return made_by(ObservedOp::kDiv, a.v / b.v); }
  ObservedDouble& operator+=(ObservedDouble b) { return *this = *this + b; }
  ObservedDouble& operator-=(ObservedDouble b) { return *this = *this - b; }
  ObservedDouble& operator*=(ObservedDouble b) { return *this = *this * b; }
  ObservedDouble& operator/=(ObservedDouble b) { return *this = *this / b; }
  friend bool operator<(ObservedDouble a, ObservedDouble b) { return a.v < b.v; }
  friend bool operator>(ObservedDouble a, ObservedDouble b) { return a.v > b.v; }
  friend bool operator<=(ObservedDouble a, ObservedDouble b) { return a.v <= b.v; }
  friend bool operator>=(ObservedDouble a, ObservedDouble b) { return a.v >= b.v; }
  friend bool operator==(ObservedDouble a, ObservedDouble b) { return a.v == b.v; }
  friend bool operator!=(ObservedDouble a, ObservedDouble b) { return a.v != b.v; }
};

}  // namespace fc::test

// The math facade's overloads (firmware/math/scalar_math.hpp's list).
namespace fc::math {
template <typename O>
using Observed = fc::test::ObservedDouble<O>;
using fc::test::ObservedOp;
// clang-format off
template <typename O> Observed<O> sin(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kSin, std::sin(x.v)); }
template <typename O> Observed<O> cos(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kCos, std::cos(x.v)); }
template <typename O> Observed<O> tan(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kTan, std::tan(x.v)); }
template <typename O> Observed<O> asin(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kAsin, std::asin(x.v)); }
template <typename O> Observed<O> atan(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kAtan, std::atan(x.v)); }
template <typename O> Observed<O> atan2(Observed<O> y, Observed<O> x) { return Observed<O>::made_by(ObservedOp::kAtan2, std::atan2(y.v, x.v)); }
template <typename O> Observed<O> sqrt(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kSqrt, std::sqrt(x.v)); }
template <typename O> Observed<O> cbrt(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kCbrt, std::cbrt(x.v)); }
template <typename O> Observed<O> exp(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kExp, std::exp(x.v)); }
template <typename O> Observed<O> log(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kLog, std::log(x.v)); }
template <typename O> Observed<O> floor(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kFloor, std::floor(x.v)); }
template <typename O> Observed<O> fma(Observed<O> x, Observed<O> y, Observed<O> z) { return Observed<O>::made_by(ObservedOp::kFma, std::fma(x.v, y.v, z.v)); }
template <typename O> Observed<O> abs(Observed<O> x) { return Observed<O>(std::fabs(x.v)); }
template <typename O> Observed<O> sign(Observed<O> x) { return Observed<O>(math::sign(x.v)); }
template <typename O> Observed<O> clamp(Observed<O> x, Observed<O> lo, Observed<O> hi) { return Observed<O>(math::clamp(x.v, lo.v, hi.v)); }
template <typename O> Observed<O> square(Observed<O> x) { return x * x; }
template <typename O> bool is_finite(Observed<O> x) { return std::isfinite(x.v); }
template <typename O> bool isfinite(Observed<O> x) { return std::isfinite(x.v); }
template <typename O> bool isnan(Observed<O> x) { return std::isnan(x.v); }
template <typename O> bool isinf(Observed<O> x) { return std::isinf(x.v); }
template <typename O> Observed<O> signed_pow_half(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kSignedPowHalf, math::signed_pow_half(x.v)); }
template <typename O> Observed<O> signed_pow_two_thirds(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kSignedPowTwoThirds, math::signed_pow_two_thirds(x.v)); }
template <typename O> Observed<O> atanh(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kAtanh, math::atanh(x.v)); }
template <typename O> Observed<O> wrap_pi(Observed<O> x) { return Observed<O>::made_by(ObservedOp::kWrapPi, math::wrap_pi(x.v)); }
template <typename O> Observed<O> cube_times(Observed<O> x, Observed<O> k) { return Observed<O>::made_by(ObservedOp::kCubeTimes, math::cube_times(x.v, k.v)); }
// clang-format on
}  // namespace fc::math

// Eigen's unqualified calls find these through the scalar's namespace.
namespace fc::test {
using fc::math::abs;
using fc::math::isfinite;
using fc::math::sqrt;
}  // namespace fc::test

namespace Eigen {
template <typename O>
struct NumTraits<fc::test::ObservedDouble<O>> : NumTraits<double> {
  using Observed = fc::test::ObservedDouble<O>;
  using Real = Observed;
  using NonInteger = Observed;
  using Literal = Observed;
  using Nested = Observed;
  static Observed epsilon() { return Observed(NumTraits<double>::epsilon()); }
  static Observed dummy_precision() { return Observed(1e-12); }
  static Observed highest() { return Observed(NumTraits<double>::highest()); }
  static Observed lowest() { return Observed(NumTraits<double>::lowest()); }
};
}  // namespace Eigen
