// sin, cos and tan of a float in single precision, for the Cortex-M4F images
// (scalar_math.hpp routes the float overloads here when FC_MATH_OWN_FLOAT_TRIG is defined,
// as tools/toolchains/arm-none-eabi-cortex-m4f.cmake does).
//
// Why not newlib's sinf/cosf/tanf: for a large argument they reduce with the Payne-Hanek
// method, whose table and routines (__kernel_rem_pio2f, __ieee754_rem_pio2f, two_over_pi)
// are 4 kB with their kernels of the flight image's 64 KiB. The firmware's angles are wrapped
// and its reference phases kept below 128 rad (ReferenceTrajectory), so a Cody-Waite reduction
// in float covers every argument it forms.
//
// Method (Cephes sinf/cosf, S. L. Moshier): the octant j = the even integer at or just above
// |x| 4/pi; r = |x| - j pi/4 with pi/4 split into three floats (kPio4Hi has 8 significant
// bits, so j kPio4Hi is exact for j < 2^16); minimax polynomials on [-pi/4, pi/4]:
//   sin r ~ r + r^3 (s1 + s2 r^2 + s3 r^4),   cos r ~ 1 - r^2/2 + r^4 (c1 + c2 r^2 + c3 r^4).
// Error against double (tests/unit/float_trigonometry_test.cpp, dense sweeps, docs/derivation.md
// 22): at most 1e-7 absolute for |x| <= 8 192 rad (measured 7.8e-8; glibc's sinf, correctly
// rounded, 3.3e-8); up to 65 536 rad the rounding of j kPio4Mid (half an ulp of about 20 at
// the limit, 9.5e-7) adds to it: at most 1.2e-6 (measured 9.6e-7). |x| beyond
// kFloatTrigArgumentLimit (65 536 rad) is
// saturated there: a float so large has no fraction of a radian left to mean, and a
// defined bounded value is better than an arbitrary one. NaN and +-inf give NaN, as
// std::sin does; tan is sin / cos on one reduction (an IEEE division, never undefined).
// sin_cos() out of line ([[gnu::noinline]]): one copy in the image, not one per call site.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace fc::math {

inline constexpr float kFloatTrigArgumentLimit = 65536.0F;

namespace float_trig_detail {

inline constexpr float kFourOverPi = 1.27323954473516F;
inline constexpr float kPio4 = 0.785398163397448F;
inline constexpr float kPio4Hi = 0.78515625F;
inline constexpr float kPio4Mid = 2.4187564849853515625e-4F;
inline constexpr float kPio4Lo = 3.77489497744594108e-8F;

struct SinCos {
  float sin;
  float cos;
};

[[gnu::noinline, gnu::const]] inline SinCos sin_cos(float x) {
  if (!(x - x == 0.0F)) {  // NaN or +-inf (inf - inf is NaN)
    const float nan = std::numeric_limits<float>::quiet_NaN();
    return {nan, nan};
  }
  const bool negative = std::signbit(x);  // -0 too: sin(-0) = -0
  float a = negative ? -x : x;
  if (a > kFloatTrigArgumentLimit) a = kFloatTrigArgumentLimit;
  // The attitude angles are mostly within pi/4: no reduction there (j = 0, r = a exactly).
  std::uint32_t j = 0U;
  float r = a;
  if (a > kPio4) {
    j = static_cast<std::uint32_t>(a * kFourOverPi);  // < 2^17: no overflow
    j += j & 1U;                                       // the nearest even octant
    const auto y = static_cast<float>(j);
    r = ((a - y * kPio4Hi) - y * kPio4Mid) - y * kPio4Lo;
  }
  const float z = r * r;
  const float s = ((-1.9515295891e-4F * z + 8.3321608736e-3F) * z - 1.6666654611e-1F) * z * r + r;
  const float c = ((2.443315711809948e-5F * z - 1.388731625493765e-3F) * z + 4.166664568298827e-2F) * z * z -
                  0.5F * z + 1.0F;
  // a = j pi/4 + r, j even: quarter turn q = j/2 (mod 4) rotates (sin r, cos r).
  SinCos out{};
  switch ((j >> 1U) & 3U) {
    case 0U: out = {s, c}; break;
    case 1U: out = {c, -s}; break;
    case 2U: out = {-s, -c}; break;
    default: out = {-c, s}; break;
  }
  if (negative) out.sin = -out.sin;
  return out;
}

}  // namespace float_trig_detail

// Inlined to their one call: sin_cos() is `const` (no state, no side effect), so the compiler
// merges the sin and the cos of one angle into one reduction and one call.
[[gnu::always_inline]] inline float float_sin(float x) { return float_trig_detail::sin_cos(x).sin; }
[[gnu::always_inline]] inline float float_cos(float x) { return float_trig_detail::sin_cos(x).cos; }
[[gnu::always_inline]] inline float float_tan(float x) {
  const float_trig_detail::SinCos sc = float_trig_detail::sin_cos(x);
  return sc.sin / sc.cos;
}

}  // namespace fc::math
