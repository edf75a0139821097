// The math facade for the Q31.32 scalar (fc::Q32): the overloads scalar_math.hpp offers
// for float and double, in integer arithmetic only (docs/fixed-point.md, "Functions").
//
// Every routine works on the raw integer through a higher-precision internal format
// (Q1.62, Q2.61, Q3.60 or Q7.56 in int64, products through wide::mul_u64), rounds once to
// Q31.32 at the end (to nearest, ties away from zero), and has a fixed iteration count:
// no loop depends on the input's value. Documented bound over the whole Q31.32 domain
// (1 LSB = 2^-32 = 2.33e-10), measured densely against long double in
// tests/unit/fixed_point_math_test.cpp:
//   sin, cos       quarter-turn reduction (exact, 1/(2 pi) to 2^-96), Taylor to x^15 / x^16   1 LSB
//   tan            sin / cos from one reduction, one 128/64 division   1 LSB + 2^-56 tan^2
//   atan2, atan    8 CORDIC steps on operands normalised to 2^60, the residual by its series   1 LSB
//   asin           atan2(x, sqrt(1 - x^2)) with 1 - x^2 exact in 128 bits             1 LSB
//   sqrt           integer Newton from above (32-bit UDIV stage, two 128/64 steps), exact   0.5 LSB
//   cbrt, |x|^2/3  m 2^3k with m in [1, 8); 3 Newton steps for m^-1/3 from a tangent seed   1 LSB
//   log            ln n = b ln 2 + 2 artanh((m - 1)/(m + 1)), m in [0.7, 1.42), 11 terms  1 LSB
//   atanh          one quotient (1 + x)/(1 - x) normalised to [2^60, 2^62), one log      1 LSB
//   exp            x = k ln 2 + j ln2/32 + r2, a 2^(j/32) table, Taylor to r2^7   1 LSB + 2^-56 e^x
// Cost per call on the Cortex-M3: docs/fixed-point.md ("Measured cost on the Cortex-M3").
// Domain errors (sqrt or log of a negative, asin beyond +-1, atanh at or beyond +-1) and
// results beyond the range return a rail (+-max, the fixed-point "non-finite") and count
// in fixed_overflow_count(), as NaN and inf do in the float build.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/math/fixed_point.hpp"
#include "firmware/math/wide_integer.hpp"

namespace fc::math {

namespace fixed_math_detail {

using wide::U128;

constexpr std::uint64_t mag(std::int64_t v) {
  return v < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
}
/// A magnitude below 2^63 with a sign, as int64 (callers guarantee the bound).
constexpr std::int64_t with_sign(std::uint64_t m, bool negative) {
  const auto s = static_cast<std::int64_t>(m);
  return negative ? -s : s;
}
/// round(a b / 2^S), ties away from zero, for internal operands whose result fits int64.
/// S is a template argument: every shift of the 128-bit product is then a constant one
/// (a variable 128-bit shift costs about 20 instructions more on the M3).
template <int S>
constexpr std::int64_t mul_shift(std::int64_t a, std::int64_t b) {
  const U128 p = wide::round_shift_right(wide::mul_u64(mag(a), mag(b)), S);
  return with_sign(p.lo, (a < 0) != (b < 0));
}
/// Arithmetic shift right through unsigned operations (floor(v / 2^s)), 0 <= s < 64.
constexpr std::int64_t asr(std::int64_t v, int s) {
  const auto u = static_cast<std::uint64_t>(v);
  const std::uint64_t fill = v < 0 ? ~(~std::uint64_t{0} >> s) : 0U;
  return static_cast<std::int64_t>((u >> s) | fill);
}
/// round(v / 2^s) of a signed internal value, ties away from zero, as a Q32.
constexpr Q32 round_to_q32(std::int64_t v, int s) {
  const U128 m = wide::round_shift_right(U128{0, mag(v)}, s);
  return Q32::from_magnitude(m.lo, v < 0);
}
/// round(a 2^s / b) for magnitudes, b > 0; returns 2^63 (beyond Q32's max) when the
/// quotient does not fit, so from_magnitude saturates.
constexpr std::uint64_t div_shift(std::uint64_t a, int s, std::uint64_t b) {
  const U128 n = wide::shift_left(U128{0, a}, s);
  constexpr std::uint64_t kTooBig = std::uint64_t{1} << 63;
  if (n.hi >= b) return kTooBig;
  const wide::DivResult d = wide::divide_u128(n, b);
  const std::uint64_t q = d.remainder >= b - d.remainder ? d.quotient + 1U : d.quotient;
  return q > kTooBig ? kTooBig : q;
}

constexpr std::int64_t kOneQ62 = std::int64_t{1} << 62;
// pi 2^61 = (pi/2) 2^62 = (2 pi) 2^60 (mpmath, 300 bits; checked in the test).
constexpr std::int64_t kPiQ61 = 0x6487ED5110B4611A;
// round(2^96 / (2 pi)) = kInvTwoPiHi 2^64 + kInvTwoPiLo: 94 bits, so the phase of any
// Q31.32 angle is exact to 2^-64 turn.
constexpr std::uint64_t kInvTwoPiHi = 0x28BE60DBULL;
constexpr std::uint64_t kInvTwoPiLo = 0x9391054A7F09D5F4ULL;
constexpr std::int64_t kLn2Q62 = 0x2C5C85FDF473DE6B;
constexpr std::int64_t kInvLn2Q62 = 0x5C551D94AE0BF85E;
constexpr std::int64_t kLn2Q56 = (kLn2Q62 + 32) >> 6;  // rounded; a positive value
// Cody-Waite split for exp's reduction: ln 2 = (kLn2HiQ58 + kLn2LoQ70 2^-12) 2^-58 to 2^-71,
// so k ln 2 stays exact to 2^-64 for every |k| <= 33.
constexpr std::int64_t kLn2HiQ58 = 0x2C5C85FDF473DE6;  // floor(ln 2 2^58)
constexpr std::int64_t kLn2LoQ70 = 2802;                // round(ln 2 2^70) - kLn2HiQ58 2^12

/// round(2^62 / n!) and round(2^62 / n): Taylor coefficients from integers alone,
/// evaluated at compile time into the tables below (no division at run time).
constexpr std::int64_t inv_factorial_q62(int n) {
  std::uint64_t f = 1;
  for (int i = 2; i <= n; ++i) f *= static_cast<std::uint64_t>(i);
  return static_cast<std::int64_t>(((std::uint64_t{1} << 62) + f / 2U) / f);
}
constexpr std::int64_t inv_q62(int n) {
  const auto d = static_cast<std::uint64_t>(n);
  return static_cast<std::int64_t>(((std::uint64_t{1} << 62) + d / 2U) / d);
}
template <std::size_t N>
constexpr std::array<std::int64_t, N> inv_factorial_table() {
  std::array<std::int64_t, N> t{};
  for (std::size_t n = 0; n < N; ++n) t[n] = inv_factorial_q62(static_cast<int>(n));
  return t;
}
template <std::size_t N>
constexpr std::array<std::int64_t, N> inv_odd_table() {
  std::array<std::int64_t, N> t{};
  for (std::size_t k = 0; k < N; ++k) t[k] = inv_q62(2 * static_cast<int>(k) + 1);
  return t;
}
inline constexpr std::array<std::int64_t, 17> kInvFactorialQ62 = inv_factorial_table<17>();  // 1/n!, n = 0..16
inline constexpr std::array<std::int64_t, 11> kInvOddQ62 = inv_odd_table<11>();              // 1/(2k+1), k = 0..10
inline constexpr std::int64_t kInvThreeQ62 = inv_q62(3);
constexpr std::int64_t inv_fact(int n) { return kInvFactorialQ62[static_cast<std::size_t>(n)]; }

constexpr std::int64_t kLn2Over32Q62 = (kLn2Q62 + 16) >> 5;  // round(ln 2 2^57)
/// e^r (Q1.62) for |r| <= ln 2 / 2 by Taylor to r^15 (truncation below 1e-17): only for the
/// compile-time table below (the run-time exp reduces further and needs fewer terms).
constexpr std::int64_t exp_taylor15_q62(std::int64_t r) {
  std::int64_t e = inv_fact(15);
  for (int n = 14; n >= 0; --n) e = inv_fact(n) + mul_shift<62>(r, e);
  return e;
}
/// e^(j C) for j = -16..16 (Q1.62, index j + 16), C = kLn2Over32Q62 ~ ln 2 / 32: 2^(j/32)
/// up to C's rounding, which cancels, as exp reduces by the same C.
constexpr std::array<std::int64_t, 33> exp2_thirty_seconds_table() {
  std::array<std::int64_t, 33> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = exp_taylor15_q62((static_cast<std::int64_t>(i) - 16) * kLn2Over32Q62);
  return t;
}
inline constexpr std::array<std::int64_t, 33> kExp2ThirtySecondsQ62 = exp2_thirty_seconds_table();

/// Phase of x in turns, Q0.64: frac(x / (2 pi)) 2^64, wrapping for negative x.
constexpr std::uint64_t phase_turns_q64(Q32 x) {
  const std::uint64_t u = x.magnitude();
  const std::uint64_t p = wide::mul_u64(u, kInvTwoPiLo).hi + wide::mul_u64(u, kInvTwoPiHi).lo;
  return x.is_negative() ? std::uint64_t{0} - p : p;
}

struct SinCosQ62 {
  std::int64_t sin;
  std::int64_t cos;
};

/// sin and cos of theta in [0, pi/4] (Q1.62): Taylor to theta^15 and theta^16, Horner in
/// theta^2; truncation below 5e-17.
constexpr std::int64_t sin_octant(std::int64_t theta_q62, std::int64_t z) {
  std::int64_t s = inv_fact(15);
  for (int k = 6; k >= 0; --k) s = inv_fact(2 * k + 1) - mul_shift<62>(z, s);
  return mul_shift<62>(theta_q62, s);
}
constexpr std::int64_t cos_octant(std::int64_t z) {
  std::int64_t c = inv_fact(16);
  for (int k = 7; k >= 0; --k) c = inv_fact(2 * k) - mul_shift<62>(z, c);
  return c;
}
constexpr SinCosQ62 sincos_octant(std::int64_t theta_q62) {
  const std::int64_t z = mul_shift<62>(theta_q62, theta_q62);
  return SinCosQ62{sin_octant(theta_q62, z), cos_octant(z)};
}

/// sin and cos (Q1.62) of the angle whose phase is p turns (Q0.64).
constexpr SinCosQ62 sincos_phase(std::uint64_t p) {
  constexpr std::uint64_t kQuarter = std::uint64_t{1} << 62;
  constexpr std::uint64_t kEighth = std::uint64_t{1} << 61;
  const std::uint64_t quadrant = p >> 62;
  const std::uint64_t f = p & (kQuarter - 1U);  // fraction of the quarter turn, Q0.62
  const bool mirrored = f > kEighth;            // sin(pi/2 - t) = cos t
  const auto g = static_cast<std::int64_t>(mirrored ? kQuarter - f : f);
  const SinCosQ62 o = sincos_octant(mul_shift<62>(g, kPiQ61));
  const std::int64_t s = mirrored ? o.cos : o.sin;
  const std::int64_t c = mirrored ? o.sin : o.cos;
  switch (quadrant) {
    case 0: return SinCosQ62{s, c};
    case 1: return SinCosQ62{c, -s};
    case 2: return SinCosQ62{-s, -c};
    default: return SinCosQ62{-c, s};
  }
}

/// sin (cosine = false) or cos (Q1.62) of the angle whose phase is p turns: the values
/// sincos_phase gives, evaluating only the one polynomial the result needs (sin and cos
/// are called separately by the laws; the other half of the work was thrown away).
constexpr std::int64_t sin_or_cos_phase(std::uint64_t p, bool cosine) {
  constexpr std::uint64_t kQuarter = std::uint64_t{1} << 62;
  constexpr std::uint64_t kEighth = std::uint64_t{1} << 61;
  // cos x = sin(x + pi/2): the next quadrant, the same fraction.
  const std::uint64_t quadrant = ((p >> 62) + (cosine ? 1U : 0U)) & 3U;
  const std::uint64_t f = p & (kQuarter - 1U);
  const bool mirrored = f > kEighth;
  const auto g = static_cast<std::int64_t>(mirrored ? kQuarter - f : f);
  const std::int64_t theta = mul_shift<62>(g, kPiQ61);
  // sin in quadrant q of the angle t within it: sin t, cos t, -sin t, -cos t; mirrored
  // (t = pi/2 - theta) swaps sin and cos of theta.
  const bool octant_cos = ((quadrant & 1U) != 0U) != mirrored;
  const std::int64_t z = mul_shift<62>(theta, theta);
  const std::int64_t v = octant_cos ? cos_octant(z) : sin_octant(theta, z);
  return quadrant >= 2U ? -v : v;
}

// CORDIC angles atan(2^-i), Q2.61, i = 0..7 (mpmath; checked against atanl in the test).
inline constexpr int kCordicIterations = 8;
inline constexpr std::array<std::int64_t, kCordicIterations> kAtanPow2Q61 = {
    1811004864519280711, 1069098597953152948, 564882337777596249, 286743094836456889,
    143927976672616092,  72034151524184357,   36025865417378411,  18014032019027246};

/// atan2 of raw operands (any common scale), Q2.61. (0, 0) gives 0.
constexpr std::int64_t atan2_q61(std::int64_t y, std::int64_t x) {
  if (x == 0 && y == 0) return 0;
  std::int64_t offset = 0;
  if (x < 0) {  // rotate by pi into the right half plane; atan2(0, -1) = +pi
    offset = y >= 0 ? kPiQ61 : -kPiQ61;
    x = -x;
    y = -y;
  }
  // Normalise so the larger magnitude has its top bit at 2^60: the CORDIC gain (1.65)
  // and the rotation keep |x|, |y| below 2^62.3, and the ratio is kept to 2^-60.
  const std::uint64_t m = mag(x) > mag(y) ? mag(x) : mag(y);
  const int top = wide::highest_bit(m);
  if (top < 60) {
    x *= std::int64_t{1} << (60 - top);
    y *= std::int64_t{1} << (60 - top);
  } else {
    x = asr(x, top - 60);
    y = asr(y, top - 60);
  }
  // 8 CORDIC steps leave a residual angle of at most atan(2^-7): (x, y) is now the gain
  // times the input rotated by -z, so y / x = tan(residual), |y / x| < 2^-7.
  std::int64_t z = 0;
  for (int i = 0; i < kCordicIterations; ++i) {
    const std::int64_t dx = asr(y, i);
    const std::int64_t dy = asr(x, i);
    if (y > 0) {
      x += dx;
      y -= dy;
      z += kAtanPow2Q61[static_cast<std::size_t>(i)];
    } else {
      x -= dx;
      y += dy;
      z -= kAtanPow2Q61[static_cast<std::size_t>(i)];
    }
  }
  // The residual by its series: atan u = u (1 - u^2/3 + u^4/5 - u^6/7), truncation below
  // u^9/9 < 2^-66. x > 0 here (it only grew from the normalised max >= 2^59).
  const std::int64_t u = with_sign(div_shift(mag(y), 62, mag(x)), y < 0);  // Q1.62
  const std::int64_t u2 = mul_shift<62>(u, u);
  std::int64_t series = kInvOddQ62[3];
  for (int k = 2; k >= 0; --k) series = kInvOddQ62[static_cast<std::size_t>(k)] - mul_shift<62>(u2, series);
  return offset + z + mul_shift<63>(u, series);  // Q1.62 -> Q2.61
}

// Coarse seeds m^-1/3 at m = k + 1/2 for m in [k, k + 1), k = 1..7 (Q1.62; error <= 13 %):
// only for computing the run-time table below at compile time.
inline constexpr std::array<std::int64_t, 7> kInvCbrtCoarseSeedQ62 = {
    4028678815195689275, 3397919310745193484, 3037412083848021027, 2793329877253488282,
    2612595461065998488, 2471090279263798031, 2355985663438917678};

/// One Newton step for m^-1/3: z <- z + z (1 - m z^3) / 3 (no division); the relative
/// error e becomes -2 e^2 (to first order).
constexpr std::int64_t inv_cbrt_step(std::int64_t m_q60, std::int64_t z) {
  const std::int64_t z3 = mul_shift<62>(mul_shift<62>(z, z), z);
  const std::int64_t residual = kOneQ62 - mul_shift<60>(m_q60, z3);
  return z + mul_shift<62>(mul_shift<62>(z, residual), kInvThreeQ62);
}

/// The run-time seed, a tangent line per eighth of [1, 8): at the centre c of
/// [1 + i/8, 1 + (i + 1)/8), z0 = f(c) - g(c) (m - c) with f = m^-1/3 and g = -f' = f / (3 c).
/// Its error is below max f'' (1/16)^2 / 2 = 8.7e-4 of f (f'' <= 4/9 on [1, 8)).
/// f(c) by 6 steps from the coarse seed (0.13 -> 1e-20), at compile time.
struct InvCbrtTangent {
  std::int64_t f_q62;
  std::int64_t g_q62;
};
constexpr std::array<InvCbrtTangent, 56> inv_cbrt_tangent_table() {
  std::array<InvCbrtTangent, 56> t{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::int64_t c_q60 = (std::int64_t{1} << 60) + ((2 * static_cast<std::int64_t>(i) + 1) << 56);
    std::int64_t f = kInvCbrtCoarseSeedQ62[static_cast<std::size_t>((c_q60 >> 60) - 1)];
    for (int n = 0; n < 6; ++n) f = inv_cbrt_step(c_q60, f);
    const auto f_over_c = static_cast<std::int64_t>(div_shift(mag(f), 60, static_cast<std::uint64_t>(c_q60)));
    t[i] = InvCbrtTangent{f, mul_shift<62>(f_over_c, kInvThreeQ62)};  // g = f / (3 c), Q1.62
  }
  return t;
}
inline constexpr std::array<InvCbrtTangent, 56> kInvCbrtTangentQ62 = inv_cbrt_tangent_table();

/// m^-1/3 (Q1.62) for m in [1, 8) (Q3.60): the tangent seed, then 3 Newton steps:
/// relative error 8.7e-4 -> 1.5e-6 -> 4.6e-12 -> 4e-23 (was a 7-entry seed and 5 steps).
constexpr std::int64_t inv_cbrt_q62(std::int64_t m_q60) {
  const auto i = static_cast<std::size_t>((m_q60 >> 57) - 8);  // eighths above 1
  const InvCbrtTangent& t = kInvCbrtTangentQ62[i];
  const std::int64_t c_q60 = (std::int64_t{1} << 60) + ((2 * static_cast<std::int64_t>(i) + 1) << 56);
  std::int64_t z = t.f_q62 - mul_shift<60>(t.g_q62, m_q60 - c_q60);
  for (int n = 0; n < 3; ++n) z = inv_cbrt_step(m_q60, z);
  return z;
}

struct CbrtParts {
  std::int64_t m_q60;   // mantissa in [1, 8)
  std::int64_t z_q62;   // m^-1/3
  int k;                // |x| = m 2^3k
};

/// |x| = m 2^3k for a nonzero magnitude (raw, Q31.32).
constexpr CbrtParts cbrt_parts(std::uint64_t r) {
  const int e = wide::highest_bit(r) - 32;  // floor(log2 |x|), in [-32, 30]
  const int k = (e + 33) / 3 - 11;          // floor(e / 3) for negative e as well
  const int shift = 28 - 3 * k;             // m 2^60 = r 2^(28 - 3k)
  const std::uint64_t m = shift >= 0 ? r << shift : r >> (-shift);
  const auto m_q60 = static_cast<std::int64_t>(m);
  return CbrtParts{m_q60, inv_cbrt_q62(m_q60), k};
}

/// ln n in Q7.56 for n >= 1 (n < 2^63): b ln 2 + 2 artanh((m - 1)/(m + 1)) with
/// n = m 2^b, m in [1/sqrt2, sqrt2); |s| <= 0.172, 11 series terms (truncation < 1e-18).
constexpr std::int64_t ln_q56(std::uint64_t n) {
  int b = wide::highest_bit(n);
  std::uint64_t m = n << (62 - b);  // Q.62 in [1, 2)
  constexpr std::uint64_t kSqrt2Q62 = 0x5A827999FCEF3242ULL;
  if (m > kSqrt2Q62) {
    m >>= 1;  // the dropped bit is at most 2^-62: below the internal precision
    ++b;
  }
  const auto m_signed = static_cast<std::int64_t>(m);
  const std::int64_t num = m_signed - kOneQ62;
  const std::uint64_t den = m + static_cast<std::uint64_t>(kOneQ62);
  const std::int64_t s = with_sign(div_shift(mag(num), 62, den), num < 0);
  const std::int64_t z = mul_shift<62>(s, s);
  std::int64_t acc = kInvOddQ62[10];
  for (int k = 9; k >= 0; --k) acc = kInvOddQ62[static_cast<std::size_t>(k)] + mul_shift<62>(z, acc);
  const std::int64_t ln_m_q62 = mul_shift<62>(2 * s, acc);
  return std::int64_t{b} * kLn2Q56 + mul_shift<6>(ln_m_q62, 1);
}

}  // namespace fixed_math_detail

// --- Piecewise helpers ------------------------------------------------------------------
constexpr Q32 abs(Q32 x) { return x.is_negative() ? -x : x; }
constexpr Q32 sign(Q32 x) { return x > Q32{} ? Q32(1) : (x < Q32{} ? Q32(-1) : Q32{}); }
constexpr Q32 clamp(Q32 x, Q32 lo, Q32 hi) { return x < lo ? lo : (x > hi ? hi : x); }
constexpr Q32 square(Q32 x) { return x * x; }
/// Finite = not on a rail: a saturated value is this format's infinity.
constexpr bool is_finite(Q32 x) { return !x.is_saturated(); }
constexpr bool isfinite(Q32 x) { return is_finite(x); }  // Eigen's spelling, found by ADL
constexpr bool isnan(Q32) { return false; }
constexpr bool isinf(Q32 x) { return x.is_saturated(); }

/// floor to an integer; only -max (not a multiple of 1) saturates, onto itself.
constexpr Q32 floor(Q32 x) {
  const auto raw = static_cast<std::uint64_t>(x.raw());
  const std::uint64_t frac = raw & (Q32::kOneRaw - 1U);
  if (x.raw() < -Q32::kMaxRaw + static_cast<std::int64_t>(Q32::kOneRaw)) {
    return frac == 0U ? x : Q32::from_magnitude(Q32::kMaxMagnitude + 1U, true);
  }
  return Q32::from_raw(static_cast<std::int64_t>(raw - frac));
}

/// x y + z rounded once (the exact 128-bit sum, then one rounding), saturating.
constexpr Q32 fma(Q32 x, Q32 y, Q32 z) {
  using wide::U128;
  const U128 p = wide::mul_u64(x.magnitude(), y.magnitude());
  const U128 zz = wide::shift_left(U128{0, z.magnitude()}, 32);
  const bool p_negative = x.is_negative() != y.is_negative();
  U128 sum;
  bool negative = false;
  if (p_negative == z.is_negative()) {
    sum = wide::add(p, zz);
    negative = p_negative;
  } else if (wide::less(p, zz)) {
    sum = wide::sub(zz, p);
    negative = z.is_negative();
  } else {
    sum = wide::sub(p, zz);
    negative = p_negative;
  }
  const U128 r = wide::round_shift_right(sum, 32);
  if (r.hi != 0U) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, negative);
  return Q32::from_magnitude(r.lo, negative);
}

// --- Trigonometry -------------------------------------------------------------------
constexpr Q32 sin(Q32 x) {
  return fixed_math_detail::round_to_q32(fixed_math_detail::sin_or_cos_phase(fixed_math_detail::phase_turns_q64(x), false), 30);
}
constexpr Q32 cos(Q32 x) {
  return fixed_math_detail::round_to_q32(fixed_math_detail::sin_or_cos_phase(fixed_math_detail::phase_turns_q64(x), true), 30);
}
/// sin / cos; beyond the range (next to a pole) it saturates and counts.
constexpr Q32 tan(Q32 x) {
  namespace d = fixed_math_detail;
  const d::SinCosQ62 sc = d::sincos_phase(d::phase_turns_q64(x));
  const bool negative = (sc.sin < 0) != (sc.cos < 0);
  if (sc.cos == 0) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, negative);
  return Q32::from_magnitude(d::div_shift(d::mag(sc.sin), 32, d::mag(sc.cos)), negative);
}
constexpr Q32 atan2(Q32 y, Q32 x) { return fixed_math_detail::round_to_q32(fixed_math_detail::atan2_q61(y.raw(), x.raw()), 29); }
constexpr Q32 atan(Q32 x) { return atan2(x, Q32(1)); }
/// |x| > 1 is a domain error: the rail with x's sign, counted.
constexpr Q32 asin(Q32 x) {
  namespace d = fixed_math_detail;
  const std::uint64_t r = x.magnitude();
  if (r > Q32::kOneRaw) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, x.is_negative());
  // sqrt(1 - x^2) 2^32 = sqrt((2^32 - r)(2^32 + r)): the radicand is exact in 128 bits.
  const wide::U128 radicand = wide::mul_u64(Q32::kOneRaw - r, Q32::kOneRaw + r);
  // Taken to 2^-48 (radicand 2^32, root < 2^49), so near |x| = 1, where w is small and
  // asin's sensitivity to it is 1, its rounding adds 2^-49 instead of half an LSB.
  const wide::SqrtResult s = wide::isqrt_u128(wide::shift_left(radicand, 32));
  const std::uint64_t w_q48 = s.remainder > s.root ? s.root + 1U : s.root;
  return d::round_to_q32(d::atan2_q61(x.raw() * (std::int64_t{1} << 16), static_cast<std::int64_t>(w_q48)), 29);
}
/// [-pi, pi]: x - 2 pi k from the exact phase (pi itself maps to -pi, as in double).
constexpr Q32 wrap_pi(Q32 angle_rad) {
  namespace d = fixed_math_detail;
  const auto signed_turns = static_cast<std::int64_t>(d::phase_turns_q64(angle_rad));
  const wide::U128 p = wide::round_shift_right(wide::mul_u64(d::mag(signed_turns), d::kPiQ61), 92);
  return Q32::from_magnitude(p.lo, signed_turns < 0);
}

// --- Roots, exponentials ----------------------------------------------------------------
/// Correctly rounded; sqrt of a negative is a domain error (+max, counted).
constexpr Q32 sqrt(Q32 x) {
  if (x.is_negative()) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, false);
  const std::uint64_t r = x.magnitude();
  const wide::SqrtResult s = wide::isqrt_u128(wide::U128{r >> 32, r << 32});
  return Q32::from_magnitude(s.remainder > s.root ? s.root + 1U : s.root, false);
}
constexpr Q32 cbrt(Q32 x) {
  namespace d = fixed_math_detail;
  if (x.raw() == 0) return x;
  const d::CbrtParts c = d::cbrt_parts(x.magnitude());
  const std::int64_t y_q61 = d::mul_shift<61>(c.m_q60, d::mul_shift<62>(c.z_q62, c.z_q62));  // m z^2 = m^1/3
  return d::round_to_q32(x.is_negative() ? -y_q61 : y_q61, 29 - c.k);
}
/// |x|^(2/3) sign(x) = m z 2^2k: one cube-root evaluation, no squaring of a rounded root.
constexpr Q32 signed_pow_two_thirds(Q32 x) {
  namespace d = fixed_math_detail;
  if (x.raw() == 0) return x;
  const d::CbrtParts c = d::cbrt_parts(x.magnitude());
  const std::int64_t y_q60 = d::mul_shift<62>(c.m_q60, c.z_q62);  // m^2/3 in [1, 4)
  return d::round_to_q32(x.is_negative() ? -y_q60 : y_q60, 28 - 2 * c.k);
}
/// x^3 k as x (x (x k)): for x = dt = 1e-3 s, dt^3 alone would be 4 LSB (a 7 % error
/// in the HOSM's threshold dt^3 k3, docs/fixed-point.md "Precision"), while each partial
/// product here keeps k's relative precision down to the last multiply.
constexpr Q32 cube_times(Q32 x, Q32 k) { return x * (x * (x * k)); }

constexpr Q32 signed_pow_half(Q32 x) {
  const Q32 root = sqrt(abs(x));
  return x.is_negative() ? -root : root;
}
/// ln x; x <= 0 is a domain error (-max, counted, as log(0) = -inf).
constexpr Q32 log(Q32 x) {
  namespace d = fixed_math_detail;
  if (x.raw() <= 0) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, true);
  return d::round_to_q32(d::ln_q56(x.magnitude()) - 32 * d::kLn2Q56, 24);
}
/// 0.5 ln((1 + x) / (1 - x)) from the exact integers 2^32 +- raw; |x| >= 1 is a domain
/// error (the rail with x's sign, counted).
constexpr Q32 atanh(Q32 x) {
  namespace d = fixed_math_detail;
  const std::uint64_t r = x.magnitude();
  if (r >= Q32::kOneRaw) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, x.is_negative());
  // ln((2^32 + r) / (2^32 - r)) from one quotient q 2^s in [2^60, 2^62) (the bit lengths
  // of the two integers fix s to within one) and one logarithm: ln(q 2^s) - s ln 2.
  // Relative rounding of q: 2^-61; s ln 2 to 31 2^-56. (Was two logarithms, one of each.)
  const std::uint64_t num = Q32::kOneRaw + r;
  const std::uint64_t den = Q32::kOneRaw - r;  // >= 1
  const int s = 61 - (wide::highest_bit(num) - wide::highest_bit(den));  // 28..62
  const std::int64_t two_atanh_abs = d::ln_q56(d::div_shift(num, s, den)) - std::int64_t{s} * d::kLn2Q56;
  const std::int64_t two_atanh = x.is_negative() ? -two_atanh_abs : two_atanh_abs;
  return d::round_to_q32(two_atanh, 25);
}
/// e^x; beyond ln(max) = 21.49 it saturates (counted); below -23 it is 0 (e^-23 < 2^-33).
constexpr Q32 exp(Q32 x) {
  namespace d = fixed_math_detail;
  constexpr std::int64_t kUnderflowRaw = -(std::int64_t{23} << 32);
  constexpr std::int64_t kOverflowRaw = std::int64_t{22} << 32;
  if (x.raw() < kUnderflowRaw) return Q32{};
  if (x.raw() >= kOverflowRaw) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, false);
  const std::int64_t k = d::mul_shift<94>(x.raw(), d::kInvLn2Q62);  // round(x / ln 2)
  const std::int64_t r_q58 = x.raw() * (std::int64_t{1} << 26) - k * d::kLn2HiQ58;  // exact
  const std::int64_t r = r_q58 * 16 - d::mul_shift<8>(k, d::kLn2LoQ70);  // Q1.62, |r| <= ln2 / 2 + 2^-62
  // Second reduction by a table: r = j ln2/32 + r2, |j| <= 16, |r2| <= ln2/64 + 2^-58,
  // e^r = 2^(j/32) e^r2 with e^r2 by Taylor to r2^7 (truncation r2^8/8! < 2^-67).
  const std::int64_t j = d::mul_shift<119>(r, d::kInvLn2Q62);  // round(32 r / ln 2)
  const std::int64_t r2 = r - j * d::kLn2Over32Q62;
  std::int64_t e2 = d::inv_fact(7);
  for (int n = 6; n >= 0; --n) e2 = d::inv_fact(n) + d::mul_shift<62>(r2, e2);
  const std::int64_t e = d::mul_shift<62>(d::kExp2ThirtySecondsQ62[static_cast<std::size_t>(j + 16)], e2);  // < 1.43 2^62
  const int shift = 30 - static_cast<int>(k);  // result 2^32 = e^r 2^62 2^(k - 30)
  if (shift <= 0) {
    const wide::U128 big = wide::shift_left(wide::U128{0, static_cast<std::uint64_t>(e)}, -shift);
    if (big.hi != 0U) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, false);
    return Q32::from_magnitude(big.lo, false);
  }
  return d::round_to_q32(e, shift);
}

}  // namespace fc::math
