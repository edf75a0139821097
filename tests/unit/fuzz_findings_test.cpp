// Regression tests for the defects the project's own fuzz targets found (tests/fuzz,
// docs/reliability.md "Findings"). Each failed before its fix.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "firmware/app/flight_controller.hpp"
#include "hal/linux/command_line.hpp"
#include "sil/experiment/scenario_options.hpp"
#include "sil/nodes/candump_line.hpp"

namespace fc {
namespace {

template <typename T>
class FuzzFindingsController : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FuzzFindingsController, Scalars);

// fuzz_flight_controller: a finite but huge reference acceleration (max()) passed the
// entrance (which checked the reference only for finiteness), overflowed inside the HDO
// to NaN, and from then on every position tick was stopped inside the inversion: the
// position loop held hover for good. Now the reference is bounded like the state, and
// such a sample is refused and counted like NaN.
TYPED_TEST(FuzzFindingsController, HugeFiniteReferenceIsRefusedAndTheLoopFliesOn) {
  using T = TypeParam;
  const T big = std::numeric_limits<T>::max();
  for (const PositionLawKind law : kAllPositionLaws) {
    for (const bool flight : {false, true}) {
      for (int channel = 0; channel < 4; ++channel) {
        FlightControllerConfig<T> config =
            flight ? FlightControllerConfig<T>::flight() : FlightControllerConfig<T>::paper();
        config.position_law = law;
        FlightController<T> fc;
        ASSERT_EQ(fc.configure(config), FlightController<T>::ConfigureResult::kOk);
        VehicleState<T> hover;
        hover.position_m = {T(0), T(0), T(-1)};
        PositionReference<T> at_hover;
        at_hover.position_m = Vec3<T>(T(0), T(0), T(-1));
        for (int k = 0; k < 50; ++k) fc.tick(hover, at_hover);
        PositionReference<T> garbage = at_hover;
        if (channel == 0) garbage.position_m[0] = big;
        if (channel == 1) garbage.velocity_m_s[1] = big;
        if (channel == 2) garbage.accel_m_s2[0] = big;
        if (channel == 3) garbage.yaw_rad = big;
        for (int k = 0; k < 10; ++k) fc.tick(hover, garbage);  // two position ticks
        EXPECT_EQ(fc.status().rejected_position_samples, 2U) << int(law) << flight << channel;
        const std::uint32_t stopped_inside = fc.status().position_component_rejections;
        RotorCommand<T> cmd{};
        for (int k = 0; k < 300; ++k) cmd = fc.tick(hover, at_hover);
        EXPECT_TRUE(fc.status().disturbance_force_estimate_N.allFinite()) << int(law) << flight << channel;
        EXPECT_TRUE(fc.status().requested_accel_m_s2.allFinite()) << int(law) << flight << channel;
        EXPECT_EQ(fc.status().position_component_rejections, stopped_inside) << int(law) << flight << channel;
        const T w_hover = std::sqrt(config.vehicle.mass_kg * config.vehicle.gravity_m_s2 /
                                    (T(4) * config.vehicle.lift_coeff_N_s2));
        for (T w : cmd.rotor_speed_rad_s) {
          EXPECT_NEAR(double(w), double(w_hover), 1e-2 * double(w_hover)) << int(law) << flight << channel;
        }
      }
    }
  }
}

// fuzz_candump_line: "FFF#..." was read as a standard frame with ID 0xFFF, and
// "FFFFFFFF#..." as an extended one with 32 bits of ID, though the reader promises an
// 11-bit frame for 3 digits and a 29-bit one for 8 (candump writes no other).
TEST(FuzzFindingsCandump, IdBeyondItsFormatIsNotAFrame) {
  double t = 0;
  protocol::CanAnyFrame f;
  bool remote = false;
  EXPECT_TRUE(sil::parse_candump_line("(1.000000) vcan0 7FF#01", t, f, remote));
  EXPECT_EQ(f.id, 0x7FFU);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(sil::parse_candump_line("(1.000000) vcan0 800#01", t, f, remote));
  EXPECT_FALSE(sil::parse_candump_line("(1.000000) vcan0 F14#1EFE7A", t, f, remote));
  EXPECT_TRUE(sil::parse_candump_line("(1.000000) vcan0 1FFFFFFF#01", t, f, remote));
  EXPECT_EQ(f.id, 0x1FFFFFFFU);
  EXPECT_TRUE(f.extended);
  EXPECT_FALSE(sil::parse_candump_line("(1.000000) vcan0 20000000#01", t, f, remote));
  EXPECT_FALSE(sil::parse_candump_line("(1.000000) vcan0 FFFFFFFF#R", t, f, remote));
}

// fuzz_command_line: a refused option changed the options it refused. `--duration 5e77`
// returned kBadValue but left duration_s = 5e77 behind; `--mass-scale -1` left the mass
// scale at -1 (every parse-then-check option did). The programs exit on a refusal, but a
// caller that reports and carries on (a campaign reading a sweep) flew the refused value.
TEST(FuzzFindingsCommandLine, RefusedNodeOptionLeavesTheOptionsUntouched) {
  hal::linux_host::SilNodeOptions o;
  EXPECT_EQ(hal::linux_host::take_sil_node_option("--duration", "5e77", o), hal::linux_host::OptionUse::kBadValue);
  EXPECT_EQ(o.duration_s, 30.0);
  EXPECT_EQ(hal::linux_host::take_sil_node_option("--duration", "-2", o), hal::linux_host::OptionUse::kBadValue);
  EXPECT_EQ(o.duration_s, 30.0);
  EXPECT_EQ(hal::linux_host::take_sil_node_option("--duration", "12.5", o), hal::linux_host::OptionUse::kTaken);
  EXPECT_EQ(o.duration_s, 12.5);
}

TEST(FuzzFindingsCommandLine, RefusedScenarioOptionLeavesTheSpecUntouched) {
  const sil::FlightSpec clean;
  const std::string clean_line = sil::scenario_command_line(clean);
  const char* refused[][2] = {{"--mass-scale", "-1"},        {"--inertia-scale", "1,-1,1"},
                              {"--lift-decay-per-s", "0.5"},  {"--wind-step", "-1:1,2,3"},
                              {"--wind-step", "2:1,2"},       {"--dropout", "3:-1"},
                              {"--glitch", "2:1,x,3"},        {"--drag-scale", "-0.1"},
                              {"--lift-coeff-scale", "0"},    {"--kick", "1:1,2,3,4"}};
  for (const auto& option : refused) {
    sil::FlightSpec spec;
    EXPECT_EQ(sil::apply_scenario_option(option[0], option[1], spec), sil::OptionResult::kBadValue) << option[0];
    EXPECT_EQ(sil::scenario_command_line(spec), clean_line) << option[0] << " " << option[1];
  }
  sil::FlightSpec spec;
  EXPECT_EQ(sil::apply_scenario_option("--mass-scale", "1.25", spec), sil::OptionResult::kTaken);
  EXPECT_EQ(spec.scenario.scales.mass, 1.25);
}

}  // namespace
}  // namespace fc
