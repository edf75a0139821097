// 64 x 64 -> 128-bit unsigned products, rounding shifts and a 128 / 64 division, written
// with 32-bit halves only.
//
// The Cortex-M3 has a 32 x 32 -> 64 multiply (UMULL, one instruction) but no 128-bit type
// and no 64-bit divide; GCC offers no __int128 on 32-bit ARM. Writing the wide arithmetic
// once, in portable unsigned C++, gives the host and the microcontroller the same
// instruction-level algorithm and therefore bit-identical results. Every operation here
// is on unsigned integers, so nothing can overflow in the C++ sense (unsigned arithmetic
// wraps by definition) and no shift is ever applied to a negative value.
//
// Cost on a Cortex-M3 (measured in ./tools/target, emulated_fixed_ops; docs/fixed-point.md):
// mul_u64 is 4 UMULL plus a few adds; divide_u128 is Knuth's algorithm D on 32-bit digits
// with the M3's 32-bit UDIV.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace fc::math::wide {

struct U128 {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
};

inline constexpr std::uint64_t kLow32 = 0xFFFF'FFFFULL;

/// Full 128-bit product of two 64-bit unsigned integers (schoolbook on 32-bit halves).
constexpr U128 mul_u64(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a0 = a & kLow32;
  const std::uint64_t a1 = a >> 32;
  const std::uint64_t b0 = b & kLow32;
  const std::uint64_t b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0;
  const std::uint64_t p01 = a0 * b1;
  const std::uint64_t p10 = a1 * b0;
  const std::uint64_t p11 = a1 * b1;
  // The middle column: at most 3 (2^32 - 1) < 2^34, no overflow.
  const std::uint64_t mid = (p00 >> 32) + (p01 & kLow32) + (p10 & kLow32);
  U128 r;
  r.lo = (mid << 32) | (p00 & kLow32);
  r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  return r;
}

constexpr U128 add(U128 a, U128 b) {
  U128 r;
  r.lo = a.lo + b.lo;
  r.hi = a.hi + b.hi + (r.lo < a.lo ? 1U : 0U);
  return r;
}

constexpr U128 sub(U128 a, U128 b) {  // requires a >= b
  U128 r;
  r.lo = a.lo - b.lo;
  r.hi = a.hi - b.hi - (a.lo < b.lo ? 1U : 0U);
  return r;
}

constexpr bool less(U128 a, U128 b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

/// a << s for 0 <= s < 128 (bits shifted out of the top are lost).
constexpr U128 shift_left(U128 a, int s) {
  if (s == 0) return a;
  if (s >= 64) return U128{a.lo << (s - 64), 0};
  return U128{(a.hi << s) | (a.lo >> (64 - s)), a.lo << s};
}

/// a >> s for 0 <= s < 128 (truncating).
constexpr U128 shift_right(U128 a, int s) {
  if (s == 0) return a;
  if (s >= 64) return U128{0, a.hi >> (s - 64)};
  return U128{a.hi >> s, (a.lo >> s) | (a.hi << (64 - s))};
}

/// round(a / 2^s), ties away from zero (a is a magnitude), 0 < s < 128. The addition of
/// 2^(s-1) cannot wrap for any a below 2^127, which every caller guarantees.
constexpr U128 round_shift_right(U128 a, int s) {
  if (s == 0) return a;
  return shift_right(add(a, shift_left(U128{0, 1}, s - 1)), s);
}

/// Index of the highest set bit (0..63); x must be nonzero. std::countl_zero compiles to
/// the M3's CLZ (one instruction per 32-bit half; the former binary search of six 64-bit
/// compares cost about 25 instructions) and is exact, hence the same on every machine.
constexpr int highest_bit(std::uint64_t x) { return 63 - std::countl_zero(x); }

struct DivResult {
  std::uint64_t quotient = 0;
  std::uint64_t remainder = 0;
};

struct Div32Result {
  std::uint32_t quotient = 0;
  std::uint32_t remainder = 0;
};

/// (u1 2^32 + u0) / v and its remainder for u1 < v and v >= 2^31 (normalised): Knuth D in
/// base 2^16 with 32-bit divisions only (Hacker's Delight 9-3, divlu). Each estimate is
/// at most two too large; the loops stop after two corrections.
constexpr Div32Result divide_64_by_32(std::uint32_t u1, std::uint32_t u0, std::uint32_t v) {
  constexpr std::uint32_t kB = 0x10000U;
  const std::uint32_t vn1 = v >> 16;
  const std::uint32_t vn0 = v & 0xFFFFU;
  const std::uint32_t un1 = u0 >> 16;
  const std::uint32_t un0 = u0 & 0xFFFFU;
  std::uint32_t q1 = u1 / vn1;
  std::uint32_t rhat = u1 - q1 * vn1;
  for (int i = 0; i < 2 && rhat < kB && (q1 >= kB || q1 * vn0 > ((rhat << 16) | un1)); ++i) {
    --q1;
    rhat += vn1;
  }
  const std::uint32_t un21 = (u1 << 16) + un1 - q1 * v;  // exact mod 2^32: the true value is < v
  std::uint32_t q0 = un21 / vn1;
  rhat = un21 - q0 * vn1;
  for (int i = 0; i < 2 && rhat < kB && (q0 >= kB || q0 * vn0 > ((rhat << 16) | un0)); ++i) {
    --q0;
    rhat += vn1;
  }
  return Div32Result{(q1 << 16) + q0, (un21 << 16) + un0 - q0 * v};
}

struct DigitResult {
  std::uint32_t digit = 0;
  std::uint64_t remainder = 0;
};

/// One base-2^32 digit of algorithm D: floor((top 2^32 + low) / d) for top < d and a
/// normalised d (top bit set), and the remainder. With a two-digit divisor the test
/// qhat v0 > rhat 2^32 + low is exactly qhat d > numerator, so the corrected estimate is
/// the quotient.
constexpr DigitResult divide_digit(std::uint64_t top, std::uint32_t low, std::uint64_t d) {
  const auto v1 = static_cast<std::uint32_t>(d >> 32);
  const auto v0 = static_cast<std::uint32_t>(d & kLow32);
  const auto t1 = static_cast<std::uint32_t>(top >> 32);
  const auto t0 = static_cast<std::uint32_t>(top & kLow32);
  std::uint32_t qhat = 0;
  std::uint64_t rhat = 0;
  if (t1 >= v1) {  // t1 == v1 (top < d): the estimate is capped at 2^32 - 1
    qhat = 0xFFFF'FFFFU;
    rhat = std::uint64_t{t0} + v1;  // top - qhat v1
  } else {
    const Div32Result e = divide_64_by_32(t1, t0, v1);
    qhat = e.quotient;
    rhat = e.remainder;
  }
  for (int i = 0; i < 2 && (rhat >> 32) == 0U && std::uint64_t{qhat} * v0 > ((rhat << 32) | low); ++i) {
    --qhat;
    rhat += v1;
  }
  // The true remainder is below d < 2^64, so arithmetic mod 2^64 gives it exactly.
  return DigitResult{qhat, ((top << 32) | low) - std::uint64_t{qhat} * d};
}

/// floor(n / d) and its remainder for a 128-bit n whose quotient fits 64 bits
/// (the caller checks n.hi < d, which guarantees it) and d > 0.
///
/// Knuth's algorithm D (TAOCP 4.3.1) in base 2^32 on the normalised divisor, each quotient
/// digit estimated by a 64 / 32 division that is itself algorithm D in base 2^16
/// (Hacker's Delight, divlu), so the Cortex-M3 divides only with its 32-bit UDIV and never
/// calls the run-time library's 64-bit division. Every correction loop is bounded (at most
/// two steps, Knuth's theorem B); the result is exact, hence identical on every machine.
/// Measured on the M3 (tools/target, emulated_fixed_ops): one Q31.32 division went from
/// 1 723 instructions (the former 64-step restoring division) to the figure in
/// docs/fixed-point.md.
constexpr DivResult divide_u128(U128 n, std::uint64_t d) {
  const int s = 63 - highest_bit(d);  // normalise: d's top bit set
  const std::uint64_t dn = d << s;
  const U128 nn = shift_left(n, s);  // nn.hi < dn still, as n.hi < d
  const DigitResult hi = divide_digit(nn.hi, static_cast<std::uint32_t>(nn.lo >> 32), dn);
  const DigitResult lo = divide_digit(hi.remainder, static_cast<std::uint32_t>(nn.lo & kLow32), dn);
  return DivResult{(std::uint64_t{hi.digit} << 32) | lo.digit, lo.remainder >> s};
}

struct SqrtResult {
  std::uint64_t root = 0;
  std::uint64_t remainder = 0;
};

/// ceil(sqrt(n)) for n < 2^63, by bisection: for the seed table below (evaluated at compile time).
constexpr std::uint64_t ceil_sqrt_u64(std::uint64_t n) {
  std::uint64_t lo = 0;
  std::uint64_t hi = 1ULL << 32;  // hi^2 >= n for every n < 2^64
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2U;
    if (mid * mid >= n) {
      hi = mid;
    } else {
      lo = mid + 1U;
    }
  }
  return lo;
}

/// Seeds of the 32-bit stage: kSqrtSeed[i - 16] = ceil(sqrt((i + 1) 2^26)) >= sqrt(t) for
/// every t in [i 2^26, (i + 1) 2^26), i = 16..63 (t in [2^30, 2^32)); relative error below
/// sqrt(17/16) - 1 = 3.1 %.
constexpr std::array<std::uint32_t, 48> sqrt_seed_table() {
  std::array<std::uint32_t, 48> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<std::uint32_t>(ceil_sqrt_u64((static_cast<std::uint64_t>(i) + 17U) << 26));
  return t;
}
inline constexpr std::array<std::uint32_t, 48> kSqrtSeed = sqrt_seed_table();

/// floor(sqrt(n)) and n - root^2 for n < 2^98 (root < 2^49). Exact, by Newton's iteration
/// on integers from above, x <- floor((x + floor(n / x)) / 2), which never goes below
/// floor(sqrt(n)) (AM-GM with floors):
/// 1. t = the top 31-32 bits of n at an even shift e (t in [2^30, 2^32)); two steps with the
///    M3's 32-bit UDIV from a 48-entry seed give v <= floor(sqrt(t)) + 1 (3.1 % -> 5e-4 -> 1e-7).
/// 2. x0 = (v + 1) 2^(e/2) >= sqrt(n), relative error <= 2^-14; two steps with the 128 / 64
///    division (divide_u128) take it to 2^-29, then below 2^-58: x <= floor(sqrt(n)) + 1.
/// 3. One exact check of x^2 against n (mul_u64) removes that last unit.
/// Fixed step counts. Replaces a 48-step digit-by-digit root (1 090 instructions on the M3
/// for Q31.32's sqrt) with the same results.
constexpr SqrtResult isqrt_u128(U128 n) {
  if (n.hi == 0U && n.lo < (std::uint64_t{1} << 32)) {  // small n: the 32-bit stage is exact
    const auto t = static_cast<std::uint32_t>(n.lo);
    if (t == 0U) return SqrtResult{0, 0};
    // 2^ceil(bits/2) > sqrt(t), at most twice it: 5 steps (1 -> 0.25 -> 0.03 -> 3e-4 -> 5e-8)
    // end at floor(sqrt(t)) or one above.
    std::uint32_t v = std::uint32_t{1} << ((std::bit_width(t) + 1) / 2);
    for (int i = 0; i < 5; ++i) v = (v + t / v) >> 1;
    if (std::uint64_t{v} * v > t) --v;
    return SqrtResult{v, t - std::uint64_t{v} * v};
  }
  const int bits = n.hi != 0U ? 128 - std::countl_zero(n.hi) : 64 - std::countl_zero(n.lo);  // >= 33
  const int e = (bits - 31) & ~1;  // even, so t = n >> e has 31 or 32 bits
  const auto t = static_cast<std::uint32_t>(shift_right(n, e).lo);
  std::uint32_t v = kSqrtSeed[(t >> 26) - 16U];
  v = (v + t / v) >> 1;
  v = (v + t / v) >> 1;
  std::uint64_t x = std::uint64_t{v + 1U} << (e / 2);
  for (int i = 0; i < 2; ++i) {
    // n < x^2 and x < 2^51, so n.hi < x and the quotient fits 64 bits.
    const DivResult d = divide_u128(n, x);
    x = (x + d.quotient) >> 1;
  }
  if (less(n, mul_u64(x, x))) --x;
  return SqrtResult{x, sub(n, mul_u64(x, x)).lo};
}

}  // namespace fc::math::wide
