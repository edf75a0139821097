// The fixed-point tick's profile by operation (docs/fixed-point.md, "Where the tick's
// instructions go"): the control core instantiated with a counting scalar (a double that
// counts every arithmetic operation and every call of the math facade) flies the M3
// image's flight (tests/target/m3_flight_setup.hpp: PPC+NDIC+HDO, feasible envelope,
// the bare QuadrotorPlant, the helix sampled at k / 1000 s) in the paper's or the flight
// configuration, and prints the calls per tick of each operation: the worst tick and the
// mean over the ticks that run the position loop, and over the attitude-only ticks.
//
// Given the M3 cost table (`op NAME INSTRUCTIONS` lines, out/target/m3_fixed_ops.log) it
// weights each count by its cost: an estimate of where the Q31.32 tick's instructions go
// (it leaves out comparisons, negations, copies and the loops' bookkeeping, which the
// table does not price). A measurement tool, not a test: run by hand,
//   build/host-release/tests/integration/fixed_point_op_profile paper out/target/m3_fixed_ops.log
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "firmware/math/fixed_point.hpp"
#include "firmware/math/scalar_math.hpp"

namespace counting {

// The operations the Q32 build prices separately (its facade's own overloads).
enum Op : std::size_t {
  kAdd,  // + and - (16 instructions each on the M3)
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
  kOpCount
};
inline constexpr std::array<const char*, kOpCount> kOpNames = {
    "add",  "mul",  "div",  "sin",  "cos",  "tan",  "asin",  "atan",  "atan2",   "sqrt",
    "signed_pow_half", "cbrt", "signed_pow_two_thirds", "exp", "log", "atanh", "wrap_pi", "floor", "fma", "cube_times"};
inline std::array<std::uint64_t, kOpCount> g_calls{};
inline double count(Op op, double v) {
  ++g_calls[op];
  return v;
}

struct C {
  double v = 0.0;
  constexpr C() = default;
  constexpr explicit C(double x) : v(x) {}
  template <typename I>
    requires std::is_integral_v<I>
  constexpr explicit C(I x) : v(static_cast<double>(x)) {}
  C operator-() const { return C(-v); }
  friend C operator+(C a, C b) { return C(count(kAdd, a.v + b.v)); }
  friend C operator-(C a, C b) { return C(count(kAdd, a.v - b.v)); }
  friend C operator*(C a, C b) { return C(count(kMul, a.v * b.v)); }
  friend C operator/(C a, C b) { return C(count(kDiv, a.v / b.v)); }
  C& operator+=(C b) { return *this = *this + b; }
  C& operator-=(C b) { return *this = *this - b; }
  C& operator*=(C b) { return *this = *this * b; }
  C& operator/=(C b) { return *this = *this / b; }
  friend bool operator<(C a, C b) { return a.v < b.v; }
  friend bool operator>(C a, C b) { return a.v > b.v; }
  friend bool operator<=(C a, C b) { return a.v <= b.v; }
  friend bool operator>=(C a, C b) { return a.v >= b.v; }
  friend bool operator==(C a, C b) { return a.v == b.v; }
  friend bool operator!=(C a, C b) { return a.v != b.v; }
};

}  // namespace counting

namespace fc::math {
using counting::C;
using counting::count;
inline C sin(C x) { return C(count(counting::kSin, std::sin(x.v))); }
inline C cos(C x) { return C(count(counting::kCos, std::cos(x.v))); }
inline C tan(C x) { return C(count(counting::kTan, std::tan(x.v))); }
inline C asin(C x) { return C(count(counting::kAsin, std::asin(x.v))); }
inline C atan(C x) { return C(count(counting::kAtan, std::atan(x.v))); }
inline C atan2(C y, C x) { return C(count(counting::kAtan2, std::atan2(y.v, x.v))); }
inline C sqrt(C x) { return C(count(counting::kSqrt, std::sqrt(x.v))); }
inline C cbrt(C x) { return C(count(counting::kCbrt, std::cbrt(x.v))); }
inline C exp(C x) { return C(count(counting::kExp, std::exp(x.v))); }
inline C log(C x) { return C(count(counting::kLog, std::log(x.v))); }
inline C floor(C x) { return C(count(counting::kFloor, std::floor(x.v))); }
inline C fma(C x, C y, C z) { return C(count(counting::kFma, std::fma(x.v, y.v, z.v))); }
inline C abs(C x) { return C(std::fabs(x.v)); }
inline C sign(C x) { return C(math::sign(x.v)); }
inline C clamp(C x, C lo, C hi) { return C(math::clamp(x.v, lo.v, hi.v)); }
inline C square(C x) { return x * x; }
inline bool is_finite(C x) { return std::isfinite(x.v); }
inline bool isfinite(C x) { return std::isfinite(x.v); }
inline bool isnan(C x) { return std::isnan(x.v); }
inline bool isinf(C x) { return std::isinf(x.v); }
inline C signed_pow_half(C x) { return C(count(counting::kSignedPowHalf, math::signed_pow_half(x.v))); }
inline C signed_pow_two_thirds(C x) { return C(count(counting::kSignedPowTwoThirds, math::signed_pow_two_thirds(x.v))); }
inline C atanh(C x) { return C(count(counting::kAtanh, math::atanh(x.v))); }
inline C wrap_pi(C x) { return C(count(counting::kWrapPi, math::wrap_pi(x.v))); }
inline C cube_times(C x, C k) { return C(count(counting::kCubeTimes, math::cube_times(x.v, k.v))); }
}  // namespace fc::math

namespace counting {
using fc::math::abs;
using fc::math::isfinite;
using fc::math::sqrt;
}  // namespace counting

namespace Eigen {
template <>
struct NumTraits<counting::C> : NumTraits<double> {
  using Real = counting::C;
  using NonInteger = counting::C;
  using Literal = counting::C;
  using Nested = counting::C;
  static counting::C epsilon() { return counting::C(NumTraits<double>::epsilon()); }
  static counting::C dummy_precision() { return counting::C(1e-12); }
  static counting::C highest() { return counting::C(NumTraits<double>::highest()); }
  static counting::C lowest() { return counting::C(NumTraits<double>::lowest()); }
};
}  // namespace Eigen

#include "firmware/app/flight_controller.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "tests/target/m3_flight_setup.hpp"

namespace {

using counting::C;
using counting::kOpCount;
using Calls = std::array<std::uint64_t, kOpCount>;

std::map<std::string, double> read_costs(const char* path) {
  std::map<std::string, double> costs;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    std::string name;
    double n = 0.0;
    if (s >> tag >> name >> n && tag == "op") costs[name] = n;
  }
  return costs;
}

/// The M3 cost of one call; ops the table does not list directly are priced by what
/// their Q32 overload calls (fixed_point_math.hpp).
double cost_of(std::size_t op, const std::map<std::string, double>& c) {
  auto get = [&](const char* n) { return c.count(n) != 0U ? c.at(n) : 0.0; };
  switch (op) {
    case counting::kAdd: return get("add");
    case counting::kMul: return get("mul");
    case counting::kDiv: return get("div");
    case counting::kSin: return get("sin");
    case counting::kCos: return get("cos");
    case counting::kAtan2: return get("atan2");
    case counting::kAtan: return c.count("atan") != 0U ? get("atan") : get("atan2");
    case counting::kAsin: return get("asin_incl_div") - get("div");
    case counting::kSqrt: return get("sqrt");
    case counting::kSignedPowHalf: return get("sqrt");
    case counting::kCbrt: return get("cbrt");
    case counting::kSignedPowTwoThirds: return get("signed_pow_two_thirds");
    case counting::kExp: return get("exp_incl_div") - get("div");
    case counting::kLog: return get("log");
    case counting::kAtanh: return get("atanh_incl_div") - get("div");
    case counting::kCubeTimes: return 3.0 * get("mul");
    case counting::kFma: return get("fma");
    case counting::kWrapPi: return get("wrap_pi");
    default: return 0.0;
  }
}

double weighted(const Calls& calls, const std::map<std::string, double>& costs) {
  double sum = 0.0;
  for (std::size_t op = 0; op < kOpCount; ++op) sum += static_cast<double>(calls[op]) * cost_of(op, costs);
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  const bool flight = argc > 1 && std::strcmp(argv[1], "flight") == 0;
  const std::map<std::string, double> costs = argc > 2 ? read_costs(argv[2]) : std::map<std::string, double>{};
  const fc::target::M3Profile profile = flight ? fc::target::M3Profile::kFlight : fc::target::M3Profile::kPaper;
  auto controller = std::make_unique<fc::FlightController<C>>();
  if (controller->configure(fc::target::m3_config<C>(profile)) != fc::FlightController<C>::ConfigureResult::kOk) {
    std::fprintf(stderr, "configure failed\n");
    return 1;
  }
  sil::QuadrotorPlant plant(sil::PlantParams::paper_perturbed(), sil::DisturbanceConfig{});
  plant.reset(sil::QuadrotorPlant::paper_initial_state());
  const auto divider = static_cast<std::uint64_t>(fc::target::m3_config<double>(profile).position_divider);

  Calls worst{};
  double worst_cost = -1.0;
  std::uint64_t worst_tick = 0;
  std::array<double, kOpCount> both_sum{};
  std::array<double, kOpCount> attitude_sum{};
  std::uint64_t both_ticks = 0;
  std::uint64_t attitude_ticks = 0;
  constexpr std::uint64_t kTicks = 30000;
  for (std::uint64_t k = 0; k <= kTicks; ++k) {
    const fc::VehicleState<C> measured = fc::target::state_from_plant<C>(plant.state());
    const fc::PositionReference<C> ref = fc::target::m3_reference<C>(k);
    counting::g_calls = Calls{};
    const fc::RotorCommand<C> cmd = controller->tick(measured, ref);
    const Calls calls = counting::g_calls;
    const bool both = k % divider == 0U;
    for (std::size_t op = 0; op < kOpCount; ++op) {
      (both ? both_sum : attitude_sum)[op] += static_cast<double>(calls[op]);
    }
    ++(both ? both_ticks : attitude_ticks);
    // The worst tick: by the weighted cost if a table is given, else by the op count.
    double c = weighted(calls, costs);
    if (costs.empty()) {
      c = 0.0;
      for (std::uint64_t n : calls) c += static_cast<double>(n);
    }
    if (c > worst_cost) {
      worst_cost = c;
      worst = calls;
      worst_tick = k;
    }
    if (k == kTicks) break;
    fc::RotorCommand<double> applied;
    for (std::size_t i = 0; i < 4; ++i) applied.rotor_speed_rad_s[i] = cmd.rotor_speed_rad_s[i].v;
    plant.set_rotor_speeds(applied);
    plant.advance(1e-3);
  }
  std::printf("configuration %s, %llu ticks (%llu with the position loop), worst tick %llu\n", flight ? "flight" : "paper",
              static_cast<unsigned long long>(kTicks + 1U), static_cast<unsigned long long>(both_ticks),
              static_cast<unsigned long long>(worst_tick));
  std::printf("%-22s %10s %12s %12s %10s %12s\n", "op", "M3 cost", "worst tick", "mean both", "mean att.", "worst insn");
  for (std::size_t op = 0; op < kOpCount; ++op) {
    const double both_mean = both_sum[op] / static_cast<double>(both_ticks);
    const double att_mean = attitude_sum[op] / static_cast<double>(attitude_ticks);
    if (worst[op] == 0U && both_mean == 0.0 && att_mean == 0.0) continue;
    const double unit = cost_of(op, costs);
    std::printf("%-22s %10.0f %12llu %12.1f %10.1f %12.0f\n", counting::kOpNames[op], unit,
                static_cast<unsigned long long>(worst[op]), both_mean, att_mean, unit * static_cast<double>(worst[op]));
  }
  if (!costs.empty()) std::printf("priced total of the worst tick: %.0f instructions\n", worst_cost);
  return 0;
}
