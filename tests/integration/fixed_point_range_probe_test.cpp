// Range analysis for the fixed-point format (docs/fixed-point.md, "Range"): the control
// core instantiated with a probe scalar, a double that records the magnitude of every
// arithmetic result and every elementary-function value the laws produce, flies the
// paper's helix against the plant (a double run: the same operations, except that Eigen
// does not vectorise the probe, so sums may differ in the last bits). The largest magnitude anywhere in the core must leave Q31.32 (2^31) at
// least 100x headroom; the binade histogram shows how many intermediates are small enough
// to carry few significant bits in Q31.32.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include <Eigen/Core>

#include "tests/support/observed_double.hpp"

// --- The probe scalar (test only) -------------------------------------------------------
namespace probe {

struct Stats {
  double max_abs = 0.0;
  // Binade b counts nonzero |v| in [2^(b - 64), 2^(b - 63)); 0 and 127 catch the tails.
  std::array<std::uint64_t, 128> binades{};
  std::uint64_t zeros = 0;
  std::uint64_t non_finite = 0;
};
inline Stats g_stats;

inline double note(double v) {
  if (!std::isfinite(v)) {
    ++g_stats.non_finite;
    return v;
  }
  const double a = std::fabs(v);
  if (a == 0.0) {
    ++g_stats.zeros;
    return v;
  }
  g_stats.max_abs = std::fmax(g_stats.max_abs, a);
  const int b = std::ilogb(a) + 64;
  ++g_stats.binades[static_cast<std::size_t>(b < 0 ? 0 : (b > 127 ? 127 : b))];
  return v;
}

/// Records the magnitude of every value the core computes; the value passes unchanged.
struct MagnitudeRecorder {
  static double note(fc::test::ObservedOp /*op*/, double v) { return probe::note(v); }
};
using P = fc::test::ObservedDouble<MagnitudeRecorder>;

}  // namespace probe

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/reference_trajectory.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace {

using probe::P;

struct ProbeResult {
  probe::Stats stats;
  bool finite = true;
};

ProbeResult fly_probe(bool flight_config) {
  probe::g_stats = probe::Stats{};
  auto controller = std::make_unique<fc::FlightController<P>>();
  fc::FlightControllerConfig<P> c =
      flight_config ? fc::FlightControllerConfig<P>::flight() : fc::FlightControllerConfig<P>::paper();
  c.position_law = fc::PositionLawKind::kPpcNdicHdo;
  c.set_decay_rates(fc::FlightControllerConfig<P>::kFeasibleDecayRates);
  EXPECT_EQ(controller->configure(c), fc::FlightController<P>::ConfigureResult::kOk);
  const fc::VehicleState<double> start = sil::QuadrotorPlant::paper_initial_state();
  sil::VehicleSimulation vehicle(sil::VehicleScenario{}, start, 0.001, 0.25e-3);
  fc::ReferenceTrajectory<P> reference;
  fc::ReferenceTrajectory<P>::Params rp{};
  rp.kind = fc::ReferenceKind::kPaperHelix;
  rp.start_position_m = fc::Vec3<P>(P(start.position_m[0]), P(start.position_m[1]), P(start.position_m[2]));
  EXPECT_EQ(reference.configure(rp), fc::ReferenceTrajectory<P>::ConfigureResult::kOk);
  ProbeResult out;
  for (std::uint64_t k = 0; k <= 30000; ++k) {
    const fc::VehicleState<double> sensed = vehicle.measure();
    fc::VehicleState<P> measured;
    for (std::size_t i = 0; i < 3; ++i) {
      measured.position_m[i] = P(sensed.position_m[i]);
      measured.velocity_m_s[i] = P(sensed.velocity_m_s[i]);
      measured.euler_rad[i] = P(sensed.euler_rad[i]);
      measured.body_rate_rad_s[i] = P(sensed.body_rate_rad_s[i]);
    }
    const fc::RotorCommand<P> cmd = controller->tick(measured, reference.sample(P(static_cast<double>(k) * 0.001)));
    fc::RotorCommand<double> applied;
    for (std::size_t i = 0; i < 4; ++i) {
      applied.rotor_speed_rad_s[i] = cmd.rotor_speed_rad_s[i].v;
      out.finite = out.finite && std::isfinite(applied.rotor_speed_rad_s[i]);
    }
    if (k == 30000) break;
    vehicle.step(applied);
  }
  out.stats = probe::g_stats;
  return out;
}

void report(const char* name, const probe::Stats& s) {
  std::uint64_t total = s.zeros;
  for (std::uint64_t n : s.binades) total += n;
  std::uint64_t below_2m20 = 0;  // < 2^-20: fewer than 12 significant bits in Q31.32
  std::uint64_t below_2m26 = 0;  // < 2^-26: fewer than 6
  std::uint64_t below_2m32 = 0;  // < 2^-32: rounds to 0 or 1 LSB
  for (std::size_t b = 0; b < s.binades.size(); ++b) {
    const int e = static_cast<int>(b) - 64;  // |v| in [2^e, 2^(e+1))
    if (e < -20) below_2m20 += s.binades[b];
    if (e < -26) below_2m26 += s.binades[b];
    if (e < -32) below_2m32 += s.binades[b];
  }
  std::printf("%s: %llu values, max |v| = %.4g (2^%.1f, headroom to 2^31: %.0fx), zeros %llu\n", name,
              static_cast<unsigned long long>(total), s.max_abs, std::log2(s.max_abs), std::ldexp(1.0, 31) / s.max_abs,
              static_cast<unsigned long long>(s.zeros));
  std::printf("  nonzero below 2^-20: %.3f %%, below 2^-26: %.3f %%, below 2^-32: %.4f %%\n",
              100.0 * static_cast<double>(below_2m20) / static_cast<double>(total),
              100.0 * static_cast<double>(below_2m26) / static_cast<double>(total),
              100.0 * static_cast<double>(below_2m32) / static_cast<double>(total));
  std::printf("  binades (2^e: count):");
  for (std::size_t b = 0; b < s.binades.size(); ++b) {
    if (s.binades[b] != 0) std::printf(" %d:%llu", static_cast<int>(b) - 64, static_cast<unsigned long long>(s.binades[b]));
  }
  std::printf("\n");
}

class RangeProbe : public ::testing::TestWithParam<bool> {};

TEST_P(RangeProbe, EveryIntermediateLeavesQ31HundredfoldHeadroom) {
  const ProbeResult r = fly_probe(GetParam());
  report(GetParam() ? "flight configuration" : "paper configuration", r.stats);
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.stats.non_finite, 0U);
  EXPECT_LT(r.stats.max_abs, std::ldexp(1.0, 31) / 100.0);
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, RangeProbe, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "flight" : "paper"; });

}  // namespace
