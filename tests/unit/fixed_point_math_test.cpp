// The Q31.32 math facade (fixed_point_math.hpp) against long double over its whole
// domain: dense sweeps of the ranges the controller uses, the last representable values
// before every edge (poles, +-1, 0), and random raw values over the full format with
// magnitudes from 1 LSB to 2^31. Each routine's measured maximum error must be at or
// below the bound documented in the header and in docs/fixed-point.md.
#include "firmware/math/fixed_point_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "firmware/math/fixed_point_host.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc::math {
namespace {

__extension__ typedef __int128 I128;  // the host-only exact reference (GCC, Clang)
__extension__ typedef unsigned __int128 U128Exact;

constexpr long double kLsb = 1.0L / 4294967296.0L;  // 2^-32
constexpr std::int64_t kOne = std::int64_t{1} << 32;
// The sanitizer build (no NDEBUG) is ~20x slower: it runs every tenth sample and all edges.
#ifdef NDEBUG
constexpr int kThinning = 1;
#else
constexpr int kThinning = 10;
#endif

Q32 raw(std::int64_t r) { return Q32::from_raw(r); }
long double ld(Q32 x) { return to_long_double(x); }

/// Sample set: a sweep of n points over [lo, hi] (raw), the `edge` raw values on each
/// side of every point in `edges`, and `random_n` random raw values within [lo, hi]
/// with log-uniform magnitudes (so 1e-9 and 1e9 are both well represented).
std::vector<std::int64_t> samples(std::int64_t lo, std::int64_t hi, int n, const std::vector<std::int64_t>& edges,
                                  int edge, int random_n, std::uint64_t seed) {
  std::vector<std::int64_t> v;
  n /= kThinning;
  random_n /= kThinning;
  edge = edge / kThinning > 1000 ? edge / kThinning : (edge < 1000 ? edge : 1000);
  const long double step = (static_cast<long double>(hi) - static_cast<long double>(lo)) / (n > 0 ? n : 1);
  for (int i = 0; i <= n && n > 0; ++i) v.push_back(lo + static_cast<std::int64_t>(step * i));
  for (std::int64_t e : edges) {
    for (int d = -edge; d <= edge; ++d) {
      const std::int64_t s = e + d;
      if (s >= lo && s <= hi) v.push_back(s);
    }
  }
  std::mt19937_64 rng(seed);
  for (int i = 0; i < random_n; ++i) {
    const auto u = static_cast<std::int64_t>(rng() >> 1);
    const std::int64_t s = u >> (rng() % 63U);
    const std::int64_t signed_s = (rng() & 1U) != 0U ? -s : s;
    if (signed_s >= lo && signed_s <= hi) v.push_back(signed_s);
  }
  return v;
}

struct MaxError {
  long double worst_lsb = 0;
  std::int64_t worst_raw = 0;
};

/// Max of |f(x) - ref(x)| / bound(x) over the samples; the test fails above 1.
MaxError measure(const std::vector<std::int64_t>& xs, const std::function<Q32(Q32)>& f,
                 const std::function<long double(long double)>& ref,
                 const std::function<long double(long double)>& bound_lsb, const char* name) {
  MaxError m;
  long double worst_abs_lsb = 0;
  for (std::int64_t r : xs) {
    const Q32 x = raw(r);
    const long double err_lsb = std::fabs(ld(f(x)) - ref(ld(x))) / kLsb;
    const long double ratio = err_lsb / bound_lsb(ld(x));
    if (ratio > m.worst_lsb) {
      m.worst_lsb = ratio;
      m.worst_raw = r;
    }
    if (err_lsb > worst_abs_lsb) worst_abs_lsb = err_lsb;
  }
  std::printf("%-22s %8zu samples  max error %.3Lf LSB  (%.3Lf of the bound, at x = %.12Lg)\n", name,
              xs.size(), worst_abs_lsb, m.worst_lsb, ld(raw(m.worst_raw)));
  ::testing::Test::RecordProperty(std::string(name) + "_max_error_lsb", std::to_string(static_cast<double>(worst_abs_lsb)));
  return m;
}

long double one_lsb(long double) { return 1.0L; }

class FixedMath : public ::testing::Test {
 protected:
  void SetUp() override { reset_fixed_overflow_count(); }
};

TEST_F(FixedMath, ConstantsMatchLongDouble) {
  const long double pi = 3.141592653589793238462643383279502884L;
  EXPECT_LE(std::fabs(std::ldexp(pi, 61) - static_cast<long double>(fixed_math_detail::kPiQ61)), 1.0L);
  EXPECT_LE(std::fabs(std::ldexp(std::log(2.0L), 62) - static_cast<long double>(fixed_math_detail::kLn2Q62)), 1.0L);
  // ln 2 2^70 needs 70 bits: the split's two parts, checked to long double's 64.
  const long double ln2_split = std::ldexp(static_cast<long double>(fixed_math_detail::kLn2HiQ58), -58) +
                                std::ldexp(static_cast<long double>(fixed_math_detail::kLn2LoQ70), -70);
  EXPECT_LE(std::fabs(ln2_split - std::log(2.0L)), std::ldexp(1.0L, -64));
  EXPECT_LE(std::fabs(std::ldexp(1.0L / std::log(2.0L), 62) - static_cast<long double>(fixed_math_detail::kInvLn2Q62)), 1.0L);
  // Top 64 of the 94 bits of 2^96 / (2 pi).
  const std::uint64_t top = (fixed_math_detail::kInvTwoPiHi << 34) | (fixed_math_detail::kInvTwoPiLo >> 30);
  EXPECT_LE(std::fabs(std::ldexp(1.0L / (2.0L * pi), 66) - static_cast<long double>(top)), 1.0L);
  for (int i = 0; i < fixed_math_detail::kCordicIterations; ++i) {
    const long double expected = std::ldexp(std::atan(std::ldexp(1.0L, -i)), 61);
    EXPECT_LE(std::fabs(expected - static_cast<long double>(fixed_math_detail::kAtanPow2Q61[static_cast<std::size_t>(i)])), 1.0L) << i;
  }
  EXPECT_EQ(kPi<Q32>.raw(), 13493037705);  // round(pi 2^32)
}

std::vector<std::int64_t> quarter_turn_edges() {
  std::vector<std::int64_t> e;
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int k = -16; k <= 16; ++k) e.push_back(std::llround(std::ldexp(k * pi / 4, 32)));
  return e;
}

TEST_F(FixedMath, SinCosWithinOneLsbEverywhere) {
  const auto xs = samples(-32 * kOne, 32 * kOne, 1000000, quarter_turn_edges(), 200, 300000, 11);
  const auto full = samples(-Q32::kMaxRaw, Q32::kMaxRaw, 0, {}, 0, 300000, 12);
  for (const auto* set : {&xs, &full}) {
    EXPECT_LE(measure(*set, [](Q32 x) { return sin(x); }, [](long double x) { return std::sin(x); }, one_lsb, "sin").worst_lsb, 1.0L);
    EXPECT_LE(measure(*set, [](Q32 x) { return cos(x); }, [](long double x) { return std::cos(x); }, one_lsb, "cos").worst_lsb, 1.0L);
  }
  EXPECT_EQ(sin(Q32{}), Q32{});
  EXPECT_EQ(cos(Q32{}), Q32(1));
  EXPECT_TRUE(is_finite(sin(Q32::max_value())));  // the rail is a number to the reduction
  EXPECT_EQ(fixed_overflow_count(), 0U);
}

// sin and cos evaluate one octant polynomial each (sin_or_cos_phase); tan still takes both
// from sincos_phase. Both paths must give the same values in every quadrant and octant.
TEST_F(FixedMath, SinAndCosEqualTheJointSinCosEvaluation) {
  const auto xs = samples(-32 * kOne, 32 * kOne, 200000, quarter_turn_edges(), 200, 200000, 13);
  for (std::int64_t r : xs) {
    const std::uint64_t p = fixed_math_detail::phase_turns_q64(raw(r));
    const fixed_math_detail::SinCosQ62 both = fixed_math_detail::sincos_phase(p);
    ASSERT_EQ(fixed_math_detail::sin_or_cos_phase(p, false), both.sin) << r;
    ASSERT_EQ(fixed_math_detail::sin_or_cos_phase(p, true), both.cos) << r;
  }
}

// Near a pole tan's condition number is tan^2: the reduction's 2^-64-turn phase error
// and the polynomials' 1e-17 become an error growing as tan^2, bounded by 2^-56 tan^2.
long double tan_bound_lsb(long double x) {
  const long double t = std::tan(x);
  return 1.0L + std::ldexp(t * t, -56) / kLsb;
}

TEST_F(FixedMath, TanWithinBoundAndSaturatesAtThePole) {
  const auto xs = samples(-8 * kOne, 8 * kOne, 1000000, quarter_turn_edges(), 2000, 300000, 13);
  std::vector<std::int64_t> in_range;
  for (std::int64_t r : xs) {
    if (std::fabs(std::tan(ld(raw(r)))) < 2.0e9L) in_range.push_back(r);
  }
  EXPECT_LE(measure(in_range, [](Q32 x) { return tan(x); }, [](long double x) { return std::tan(x); }, tan_bound_lsb, "tan").worst_lsb, 1.0L);
  // The representable value nearest pi/2 is within 2^-33 of it: tan > 4e9 > 2^31.
  const Q32 near_pole = Q32(1.5707963267948966);
  EXPECT_EQ(tan(near_pole), Q32::max_value());
  EXPECT_EQ(tan(-near_pole), Q32::min_value());
  EXPECT_EQ(fixed_overflow_count(), 2U);
}

TEST_F(FixedMath, WrapPiWithinOneLsbModuloTwoPi) {
  const auto xs = samples(-Q32::kMaxRaw, Q32::kMaxRaw, 0, quarter_turn_edges(), 200, 300000, 14);
  const auto dense = samples(-64 * kOne, 64 * kOne, 1000000, {}, 0, 0, 15);
  const long double two_pi = 6.283185307179586476925286766559005768L;
  for (const auto* set : {&xs, &dense}) {
    long double worst = 0;
    for (std::int64_t r : *set) {
      const Q32 w = wrap_pi(raw(r));
      ASSERT_LE(std::fabs(ld(w)), 3.1415926536L);
      // The reference angle, accurate to long double: atan2(sin, cos) of the input.
      const long double ref = std::atan2(std::sin(ld(raw(r))), std::cos(ld(raw(r))));
      long double d = std::fabs(ld(w) - ref);
      d = std::fmin(d, std::fabs(d - two_pi));  // -pi and pi are the same angle
      worst = std::fmax(worst, d / kLsb);
    }
    std::printf("wrap_pi max error %.3Lf LSB\n", worst);
    EXPECT_LE(worst, 1.0L);
  }
}

TEST_F(FixedMath, Atan2WithinOneLsbInEveryQuadrantAndScale) {
  std::mt19937_64 rng(16);
  long double worst = 0;
  auto check = [&](std::int64_t y, std::int64_t x) {
    const long double ref = std::atan2(ld(raw(y)), ld(raw(x)));
    const long double err = std::fabs(ld(atan2(raw(y), raw(x))) - ref) / kLsb;
    worst = std::fmax(worst, err);
  };
  for (int i = 0; i < 400000; ++i) {
    const auto y = static_cast<std::int64_t>(rng() >> 1) >> (rng() % 63U);
    const auto x = static_cast<std::int64_t>(rng() >> 1) >> (rng() % 63U);
    check((i & 1) != 0 ? -y : y, (i & 2) != 0 ? -x : x);
  }
  for (std::int64_t a : {std::int64_t{1}, kOne, Q32::kMaxRaw}) {  // the axes, the diagonals
    for (std::int64_t b : {std::int64_t{0}, a, -a}) {
      check(a, b);
      check(-a, b);
      check(b, a);
      check(b, -a);
    }
  }
  std::printf("atan2 max error %.3Lf LSB\n", worst);
  EXPECT_LE(worst, 1.0L);
  EXPECT_EQ(atan2(Q32{}, Q32{}), Q32{});
  EXPECT_EQ(atan2(Q32{}, Q32(-1)), kPi<Q32>);  // as atan2(+0, -1) = pi
  const auto xs = samples(-1000 * kOne, 1000 * kOne, 1000000, {0}, 1000, 300000, 17);
  EXPECT_LE(measure(xs, [](Q32 x) { return atan(x); }, [](long double x) { return std::atan(x); }, one_lsb, "atan").worst_lsb, 1.0L);
  EXPECT_EQ(fixed_overflow_count(), 0U);
}

TEST_F(FixedMath, AsinWithinOneLsbUpToTheEdgesAndRejectsBeyond) {
  const auto xs = samples(-kOne, kOne, 1000000, {-kOne, 0, kOne}, 100000, 100000, 18);
  EXPECT_LE(measure(xs, [](Q32 x) { return asin(x); }, [](long double x) { return std::asin(x); }, one_lsb, "asin").worst_lsb, 1.0L);
  EXPECT_EQ(fixed_overflow_count(), 0U);
  EXPECT_EQ(asin(raw(kOne + 1)), Q32::max_value());
  EXPECT_EQ(asin(raw(-kOne - 1)), Q32::min_value());
  EXPECT_EQ(fixed_overflow_count(), 2U);
}

TEST_F(FixedMath, SqrtIsCorrectlyRounded) {
  const auto xs = samples(0, Q32::kMaxRaw, 1000000, {0, kOne}, 100000, 400000, 19);
  for (std::int64_t r : xs) {
    // root = round(sqrt(r 2^32)) iff (2 root - 1)^2 <= 4 r 2^32 < (2 root + 1)^2 (exact).
    const auto root = static_cast<I128>(sqrt(raw(r)).raw());
    const I128 n4 = (static_cast<I128>(r) << 34);
    if (root > 0) {
      ASSERT_LE((2 * root - 1) * (2 * root - 1), n4) << r;
    }
    ASSERT_LT(n4, (2 * root + 1) * (2 * root + 1)) << r;
  }
  EXPECT_EQ(sqrt(Q32(4)), Q32(2));
  EXPECT_EQ(sqrt(Q32::max_value()).raw(), 199032864766430);  // round(sqrt(2^95 - 2^32))
  EXPECT_EQ(fixed_overflow_count(), 0U);
  EXPECT_EQ(sqrt(-Q32::lsb()), Q32::max_value());
  EXPECT_EQ(fixed_overflow_count(), 1U);
  EXPECT_EQ(signed_pow_half(Q32(-9)), Q32(-3));
}

// The integer square root under sqrt and asin (Newton from above, wide_integer.hpp) is
// exact: floor and remainder against __int128 over the whole input range n < 2^98, dense
// at the bottom, random at every bit length, and at the squares and their neighbours.
TEST_F(FixedMath, IntegerSquareRootIsExact) {
  using U = U128Exact;
  auto check = [](U n) {
    const wide::SqrtResult s = wide::isqrt_u128(wide::U128{static_cast<std::uint64_t>(n >> 64), static_cast<std::uint64_t>(n)});
    const U root = s.root;
    ASSERT_LE(root * root, n);
    ASSERT_GT((root + 1) * (root + 1), n);
    ASSERT_EQ(static_cast<U>(s.remainder), n - root * root);
  };
  for (std::uint64_t n = 0; n < 200000U / kThinning; ++n) check(n);
  std::mt19937_64 rng(31);
  for (int i = 0; i < 2000000 / kThinning; ++i) {
    const U v = ((static_cast<U>(rng()) << 64) | rng()) >> (127 - rng() % 98U);
    check(v);
    check(v + 1);
  }
  for (std::uint64_t k = 1; k < (std::uint64_t{1} << 49); k = k * 3 / 2 + 1) {
    const U q = static_cast<U>(k) * k;
    for (const U n : {q - 1, q, q + 1, q + 2 * k, q + 2 * k + 1}) check(n);
  }
  check((static_cast<U>(1) << 98) - 1);
}

TEST_F(FixedMath, CubeRootAndTwoThirdsPowerWithinOneLsb) {
  const auto xs = samples(-Q32::kMaxRaw, Q32::kMaxRaw, 0, {0}, 100000, 400000, 20);
  const auto dense = samples(-16 * kOne, 16 * kOne, 1000000, {}, 0, 0, 21);
  for (const auto* set : {&xs, &dense}) {
    EXPECT_LE(measure(*set, [](Q32 x) { return cbrt(x); }, [](long double x) { return std::cbrt(x); }, one_lsb, "cbrt").worst_lsb, 1.0L);
    EXPECT_LE(measure(*set, [](Q32 x) { return signed_pow_two_thirds(x); },
                      [](long double x) { return std::copysign(std::pow(std::fabs(x), 2.0L / 3.0L), x); }, one_lsb,
                      "signed_pow_two_thirds").worst_lsb,
              1.0L);
  }
  EXPECT_EQ(cbrt(Q32(-8)), Q32(-2));
  EXPECT_EQ(signed_pow_two_thirds(Q32(-8)), Q32(-4));
  EXPECT_TRUE(is_finite(signed_pow_two_thirds(Q32::max_value())));
  EXPECT_EQ(fixed_overflow_count(), 0U);
}

TEST_F(FixedMath, LogAndAtanhWithinOneLsbUpToTheEdges) {
  const auto xs = samples(1, Q32::kMaxRaw, 1000000, {1, kOne}, 100000, 400000, 22);
  EXPECT_LE(measure(xs, [](Q32 x) { return log(x); }, [](long double x) { return std::log(x); }, one_lsb, "log").worst_lsb, 1.0L);
  const auto us = samples(-kOne + 1, kOne - 1, 1000000, {-kOne, 0, kOne}, 100000, 100000, 23);
  EXPECT_LE(measure(us, [](Q32 x) { return atanh(x); }, [](long double x) { return std::atanh(x); }, one_lsb, "atanh").worst_lsb, 1.0L);
  EXPECT_EQ(fixed_overflow_count(), 0U);
  EXPECT_EQ(log(Q32{}), Q32::min_value());
  EXPECT_EQ(log(Q32(-1)), Q32::min_value());
  EXPECT_EQ(atanh(Q32(1)), Q32::max_value());
  EXPECT_EQ(atanh(Q32(-1)), Q32::min_value());
  EXPECT_EQ(fixed_overflow_count(), 4U);
}

long double exp_bound_lsb(long double x) { return 1.0L + std::ldexp(std::exp(x), -56) / kLsb; }

TEST_F(FixedMath, ExpWithinBoundAndSaturatesAbove) {
  const long double ln_max = std::log(std::ldexp(1.0L, 31));
  const auto xs = samples(-24 * kOne, static_cast<std::int64_t>(std::ldexp(ln_max, 32)) - 1, 1000000, {0}, 10000, 300000, 24);
  EXPECT_LE(measure(xs, [](Q32 x) { return exp(x); }, [](long double x) { return std::exp(x); }, exp_bound_lsb, "exp").worst_lsb, 1.0L);
  EXPECT_EQ(exp(Q32{}), Q32(1));
  EXPECT_EQ(exp(Q32(-30)), Q32{});
  EXPECT_EQ(fixed_overflow_count(), 0U);
  EXPECT_EQ(exp(Q32(22)), Q32::max_value());
  EXPECT_EQ(exp(Q32::from_raw(static_cast<std::int64_t>(std::ldexp(ln_max, 32)) + 4)), Q32::max_value());
  EXPECT_EQ(fixed_overflow_count(), 2U);
}

TEST_F(FixedMath, PiecewiseHelpers) {
  EXPECT_EQ(abs(Q32::min_value()), Q32::max_value());
  EXPECT_EQ(sign(Q32(-0.001)), Q32(-1));
  EXPECT_EQ(sign(Q32{}), Q32{});
  EXPECT_EQ(clamp(Q32(5), Q32(-1), Q32(2)), Q32(2));
  EXPECT_EQ(clamp(Q32::min_value(), Q32(-1), Q32(2)), Q32(-1));
  EXPECT_EQ(square(Q32(-3)), Q32(9));
  EXPECT_EQ(floor(Q32(-1.5)), Q32(-2));
  EXPECT_EQ(floor(Q32(1.5)), Q32(1));
  EXPECT_EQ(floor(Q32(-2)), Q32(-2));
  EXPECT_FALSE(is_finite(Q32::max_value()));
  EXPECT_FALSE(is_finite(Q32::min_value()));
  EXPECT_TRUE(is_finite(Q32::from_raw(Q32::kMaxRaw - 1)));
  EXPECT_EQ(fixed_overflow_count(), 0U);
  EXPECT_EQ(floor(Q32::min_value()), Q32::min_value());  // floor(-max) = -2^31 - 1 beyond: saturates
  EXPECT_EQ(fixed_overflow_count(), 1U);
}

TEST_F(FixedMath, FmaRoundsOnce) {
  std::mt19937_64 rng(25);
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t a = static_cast<std::int64_t>(rng() >> 1) >> (rng() % 63U);
    const std::int64_t b = (static_cast<std::int64_t>(rng() >> 1) >> (rng() % 63U)) >> 20;
    const std::int64_t c = static_cast<std::int64_t>(rng() >> 2) >> (rng() % 63U);
    const std::int64_t sa = (i & 1) != 0 ? -a : a;
    const std::int64_t sc = (i & 2) != 0 ? -c : c;
    const I128 exact = static_cast<I128>(sa) * b + (static_cast<I128>(sc) << 32);
    const I128 half = I128{1} << 31;
    const I128 rounded = exact >= 0 ? (exact + half) >> 32 : -((-exact + half) >> 32);
    const I128 m = Q32::kMaxRaw;
    const I128 expected = rounded > m ? m : (rounded < -m ? -m : rounded);
    ASSERT_EQ(fma(raw(sa), raw(b), raw(sc)).raw(), static_cast<std::int64_t>(expected));
  }
  // (1 + 2^-17)^2 - (1 + 2^-16) = 2^-34: lost by a rounded product, kept (rounded once) by fma.
  const Q32 x = raw(kOne + (kOne >> 17));
  EXPECT_EQ(x * x - raw(kOne + (kOne >> 16)), Q32{});
  EXPECT_EQ(fma(x, x, -raw(kOne + (kOne >> 16))), Q32{});  // 2^-34 = 0.25 LSB rounds to 0
  EXPECT_EQ(fma(raw(3), Q32(0.5), Q32{}), raw(2));      // one tie, away from zero
}

TEST_F(FixedMath, CubeTimesKeepsTheRelativePrecisionOfTheHosmThreshold) {
  // dt^3 k3 at dt = 1 ms and k3 = 660 (1.1 L_A, the HOSM's third gain): 6.6e-7.
  const Q32 dt = Q32(0.001);
  const Q32 k3 = Q32(660);
  const long double exact = std::pow(ld(dt), 3.0L) * ld(k3);
  const long double naive = ld((dt * dt * dt) * k3);  // dt^3 = 4.29 LSB rounds to 4
  const long double ordered = ld(cube_times(dt, k3));
  EXPECT_GT(std::fabs(naive - exact) / exact, 0.05);
  EXPECT_LE(std::fabs(ordered - exact), 2 * kLsb);
  // The floating-point overload is the observer's former expression, operation for operation.
  const double x = 0.001;
  const double k = 660.25;
  const double x2 = x * x;
  const double x3 = x2 * x;
  EXPECT_EQ(cube_times(x, k), x3 * k);
}

}  // namespace
}  // namespace fc::math
