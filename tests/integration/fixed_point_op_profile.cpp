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

#include "tests/support/observed_double.hpp"

namespace counting {

using fc::test::kObservedOpCount;
using fc::test::ObservedOp;
inline std::array<std::uint64_t, kObservedOpCount> g_calls{};

/// Counts each call of each operation; the value passes unchanged.
struct CallCounter {
  static double note(ObservedOp op, double v) {
    ++g_calls[static_cast<std::size_t>(op)];
    return v;
  }
};
using C = fc::test::ObservedDouble<CallCounter>;

}  // namespace counting

#include "firmware/app/flight_controller.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "tests/target/m3_flight_setup.hpp"

namespace {

using counting::C;
using counting::ObservedOp;
constexpr std::size_t kOpCount = counting::kObservedOpCount;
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
double cost_of(std::size_t op_index, const std::map<std::string, double>& c) {
  auto get = [&](const char* n) { return c.count(n) != 0U ? c.at(n) : 0.0; };
  switch (static_cast<ObservedOp>(op_index)) {
    case ObservedOp::kAdd: return get("add");
    case ObservedOp::kMul: return get("mul");
    case ObservedOp::kDiv: return get("div");
    case ObservedOp::kSin: return get("sin");
    case ObservedOp::kCos: return get("cos");
    case ObservedOp::kAtan2: return get("atan2");
    case ObservedOp::kAtan: return c.count("atan") != 0U ? get("atan") : get("atan2");
    case ObservedOp::kAsin: return get("asin_incl_div") - get("div");
    case ObservedOp::kSqrt: return get("sqrt");
    case ObservedOp::kSignedPowHalf: return get("sqrt");
    case ObservedOp::kCbrt: return get("cbrt");
    case ObservedOp::kSignedPowTwoThirds: return get("signed_pow_two_thirds");
    case ObservedOp::kExp: return get("exp_incl_div") - get("div");
    case ObservedOp::kLog: return get("log");
    case ObservedOp::kAtanh: return get("atanh_incl_div") - get("div");
    case ObservedOp::kCubeTimes: return 3.0 * get("mul");
    case ObservedOp::kFma: return get("fma");
    case ObservedOp::kWrapPi: return get("wrap_pi");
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
    std::printf("%-22s %10.0f %12llu %12.1f %10.1f %12.0f\n", fc::test::kObservedOpNames[op], unit,
                static_cast<unsigned long long>(worst[op]), both_mean, att_mean, unit * static_cast<double>(worst[op]));
  }
  if (!costs.empty()) std::printf("priced total of the worst tick: %.0f instructions\n", worst_cost);
  return 0;
}
