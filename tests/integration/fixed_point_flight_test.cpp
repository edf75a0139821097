// The control core in Q31.32 fixed point (docs/fixed-point.md) flying the paper's helix in
// process against the independent plant: the same bounds as the float and double builds,
// no saturation anywhere in the core, and the flown trajectory within 1 mm of double's over
// the whole flight (issue 10's goal), in the paper's and in the flight configuration.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sil/experiment/closed_loop_flight.hpp"

namespace sil {
namespace {

FlightSpec feasible_spec(Precision p, ControllerProfile profile, const std::string& csv) {
  FlightSpec s;
  s.controller = fc::PositionLawKind::kPpcNdicHdo;
  s.precision = p;
  s.profile = profile;
  s.envelope = EnvelopeChoice::kFeasible;
  const auto& h = fc::FlightControllerConfig<double>::kFeasibleDecayRates;
  s.decay_rates_1_s = {h[0], h[1], h[2]};
  s.log_every_ticks = csv.empty() ? 0 : 1;
  s.csv_path = csv;
  return s;
}

/// x, y, z of every logged tick (columns 2-4 of the flight log, docs/flight-log.md).
std::vector<std::array<double, 3>> positions(const std::string& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::array<double, 3>> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::array<double, 4> v{};
    for (double& x : v) {
      std::getline(ss, cell, ',');
      x = std::stod(cell);
    }
    out.push_back({v[1], v[2], v[3]});
  }
  return out;
}

TEST(FixedPointFlight, KeepsTheEnvelopeAndTheCentimetreBandWithoutSaturating) {
  const RunSummary r = fly(feasible_spec(Precision::kFixed, ControllerProfile::kPaper, ""));
  EXPECT_TRUE(r.finite);
  EXPECT_DOUBLE_EQ(r.final_time_s, 30.0);
  EXPECT_EQ(r.envelope_violations, 0U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(r.max_abs_err_window_m[i], 0.01) << "axis " << i;
    EXPECT_LT(r.max_err_over_rho[i], 1.0) << "axis " << i;
  }
  ASSERT_TRUE(r.fixed_overflow_count.has_value());
  EXPECT_EQ(*r.fixed_overflow_count, 0U);
}

class FixedAgainstDouble : public ::testing::TestWithParam<ControllerProfile> {};

TEST_P(FixedAgainstDouble, FliesWithinOneMillimetreOfDoubleOverTheWholeFlight) {
  const std::string dir = ::testing::TempDir();
  const std::string name = profile_name(GetParam());
  const std::string fixed_csv = dir + "/fixed_point_flight_" + name + "_fixed.csv";
  const std::string double_csv = dir + "/fixed_point_flight_" + name + "_double.csv";
  const RunSummary f = fly(feasible_spec(Precision::kFixed, GetParam(), fixed_csv));
  const RunSummary d = fly(feasible_spec(Precision::kDouble, GetParam(), double_csv));
  ASSERT_TRUE(f.finite && d.finite);
  EXPECT_EQ(f.envelope_violations, 0U);
  EXPECT_EQ(*f.fixed_overflow_count, 0U);
  EXPECT_FALSE(d.fixed_overflow_count.has_value());  // absent, not zero, for double
  const auto pf = positions(fixed_csv);
  const auto pd = positions(double_csv);
  ASSERT_EQ(pf.size(), pd.size());
  ASSERT_EQ(pf.size(), 30001U);
  double worst_m = 0.0;
  for (std::size_t k = 0; k < pf.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) worst_m = std::fmax(worst_m, std::fabs(pf[k][i] - pd[k][i]));
  }
  std::printf("%s configuration: max |position fixed - double| = %.4f mm\n", name.c_str(), 1e3 * worst_m);
  EXPECT_LT(worst_m, 1e-3);
  std::remove(fixed_csv.c_str());
  std::remove(double_csv.c_str());
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, FixedAgainstDouble,
                         ::testing::Values(ControllerProfile::kPaper, ControllerProfile::kFlight),
                         [](const ::testing::TestParamInfo<ControllerProfile>& p) {
                           return std::string(profile_name(p.param));
                         });

}  // namespace
}  // namespace sil
