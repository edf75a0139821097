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

/// Index of the highest set bit (0..63); x must be nonzero. A loop-free binary search,
/// so the count is the same for every input (the CLZ instruction would do on the target;
/// this form keeps the code portable and constexpr).
constexpr int highest_bit(std::uint64_t x) {
  int n = 0;
  if (x >= (1ULL << 32)) { n += 32; x >>= 32; }
  if (x >= (1ULL << 16)) { n += 16; x >>= 16; }
  if (x >= (1ULL << 8)) { n += 8; x >>= 8; }
  if (x >= (1ULL << 4)) { n += 4; x >>= 4; }
  if (x >= (1ULL << 2)) { n += 2; x >>= 2; }
  if (x >= (1ULL << 1)) { n += 1; }
  return n;
}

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

/// floor(sqrt(n)) and n - root^2 for a 128-bit n whose root is below 2^61, digit by
/// digit (two input bits per step, `pairs` steps from bit 2 pairs - 1 down; bits above
/// are ignored). Exact. The input is consumed from the top by shifts of 2, which costs a
/// few instructions per step on a 32-bit core (a variable 128-bit shift per step cost
/// about 37 on the Cortex-M3).
constexpr SqrtResult isqrt_u128(U128 n, int pairs) {
  U128 x = shift_left(n, 128 - 2 * pairs);  // the first pair now in bits 127..126
  std::uint64_t root = 0;
  std::uint64_t rem = 0;
  for (int i = 0; i < pairs; ++i) {
    const std::uint64_t two_bits = x.hi >> 62;
    x = U128{(x.hi << 2) | (x.lo >> 62), x.lo << 2};
    rem = (rem << 2) | two_bits;  // rem <= 2 root < 2^61 before the shift: no loss
    const std::uint64_t trial = (root << 2) | 1U;
    root <<= 1;
    if (rem >= trial) {
      rem -= trial;
      root |= 1U;
    }
  }
  return SqrtResult{root, rem};
}

}  // namespace fc::math::wide
