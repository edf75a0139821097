// The HDO's estimate applied ahead (docs/derivation.md 21.7): with lead d the law cancels
// z2 cos(w d) + z3 sin(w d) + z4, the disturbance model of Assumption 1 advanced exactly by
// d. Checked against a velocity error driven by a known harmonic plus constant: the lead
// estimate matches the disturbance d later, where the plain estimate is off by the phase
// the harmonic turns in d; zero lead is the plain estimate bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/flight_controller.hpp"
#include "firmware/estimation/harmonic_disturbance_observer.hpp"

namespace fc {
namespace {

constexpr double kW = 0.3 * 3.14159265358979323846;  // the paper's disturbance frequency
constexpr double kAmplitude = 1.5;                   // m/s^2, harmonic part
constexpr double kConstant = 0.4;                    // m/s^2, constant part
constexpr double kDt = 0.005;                        // the position loop's period

double disturbance(double t_s) { return kAmplitude * std::sin(kW * t_s) + kConstant; }

template <typename T>
HarmonicDisturbanceObserver<T> make_hdo() {
  HarmonicDisturbanceObserver<T> hdo;
  typename HarmonicDisturbanceObserver<T>::Params p{T(6), Vec3<T>::Constant(T(kW)), T(0.8)};
  p.constant_mode = true;
  EXPECT_EQ(hdo.configure(p), HarmonicDisturbanceObserver<T>::ConfigureResult::kOk);
  return hdo;
}

/// Flies the observer for duration_s against e_dot' = disturbance(t) (no known input).
template <typename T>
double run(HarmonicDisturbanceObserver<T>& hdo, double duration_s) {
  double velocity_error = 0.0;
  double t = 0.0;
  hdo.initialize(Vec3<T>::Zero());
  for (; t < duration_s; t += kDt) {
    // Exact integral of the disturbance over the step, so the truth has no Euler error.
    velocity_error += kAmplitude / kW * (std::cos(kW * t) - std::cos(kW * (t + kDt))) + kConstant * kDt;
    hdo.update({Vec3<T>::Zero(), Vec3<T>::Constant(T(velocity_error))}, T(kDt));
  }
  return t;
}

TEST(HdoFeedforwardLead, ZeroLeadIsThePlainEstimateBitForBit) {
  auto hdo = make_hdo<float>();
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<float>::Zero()));
  run(hdo, 7.3);
  const Vec3<float> ahead = hdo.disturbance_acceleration_ahead_m_s2();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ahead[i], hdo.disturbance_acceleration_m_s2()[i]);
  // Never set at all: the same.
  auto fresh = make_hdo<double>();
  run(fresh, 3.1);
  EXPECT_EQ(fresh.disturbance_acceleration_ahead_m_s2()[0], fresh.disturbance_acceleration_m_s2()[0]);
}

TEST(HdoFeedforwardLead, LeadEstimateIsTheDisturbanceThatLaterWhereThePlainOneLagsByThePhase) {
  const double lead_s = 0.05;
  auto hdo = make_hdo<double>();
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<double>(lead_s, 0.1, 0.0)));
  const double t = run(hdo, 20.0);  // 20 s: the quadruple pole at 6 rad/s has long settled
  const double later = disturbance(t + lead_s);
  // The observer's own miss now: explicit Euler at 200 Hz trails the harmonic by about a
  // step and a half (A w 1.5 dt ~ 0.01 m/s^2). The rotation is exact for the model, so the
  // lead estimate misses d(t + lead) by that same amount and no more...
  const double own_miss = std::abs(hdo.disturbance_acceleration_m_s2()[0] - disturbance(t));
  ASSERT_LT(own_miss, kAmplitude * kW * 2.0 * kDt);
  const double ahead_miss = std::abs(hdo.disturbance_acceleration_ahead_m_s2()[0] - later);
  EXPECT_NEAR(ahead_miss, own_miss, 0.1 * own_miss);
  // ...while the plain estimate misses it by the phase the harmonic turns in the lead too.
  const double phase_turn = std::abs(later - disturbance(t));
  ASSERT_GT(phase_turn, 5.0 * own_miss);  // t chosen where the lead matters
  const double plain_miss = std::abs(hdo.disturbance_acceleration_m_s2()[0] - later);
  EXPECT_GT(plain_miss, phase_turn - 1.1 * own_miss);
  // Each axis has its own lead; z with none is the plain estimate.
  const double own_miss_y = std::abs(hdo.disturbance_acceleration_m_s2()[1] - disturbance(t));
  EXPECT_NEAR(std::abs(hdo.disturbance_acceleration_ahead_m_s2()[1] - disturbance(t + 0.1)), own_miss_y,
              0.1 * own_miss_y);
  EXPECT_EQ(hdo.disturbance_acceleration_ahead_m_s2()[2], hdo.disturbance_acceleration_m_s2()[2]);
}

TEST(HdoFeedforwardLead, RefusesNegativeNonFiniteAndTooLongLeadsAndKeepsTheOldOne) {
  auto hdo = make_hdo<double>();
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<double>::Constant(0.05)));
  run(hdo, 5.0);
  const Vec3<double> before = hdo.disturbance_acceleration_ahead_m_s2();
  EXPECT_FALSE(hdo.set_feedforward_lead(Vec3<double>(-0.01, 0.0, 0.0)));
  EXPECT_FALSE(hdo.set_feedforward_lead(Vec3<double>(0.0, std::nan(""), 0.0)));
  EXPECT_FALSE(hdo.set_feedforward_lead(Vec3<double>(0.0, 0.0, INFINITY)));
  EXPECT_FALSE(hdo.set_feedforward_lead(Vec3<double>::Constant(HarmonicDisturbanceObserver<double>::kMaxFeedforwardLead_s + 1e-3)));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(hdo.disturbance_acceleration_ahead_m_s2()[i], before[i]);
}

TEST(HdoFeedforwardLead, ReconfiguringClearsTheLead) {
  auto hdo = make_hdo<double>();
  ASSERT_TRUE(hdo.set_feedforward_lead(Vec3<double>::Constant(0.2)));
  typename HarmonicDisturbanceObserver<double>::Params p{6.0, Vec3<double>::Constant(2.0 * kW), 0.8};
  p.constant_mode = true;
  ASSERT_EQ(hdo.configure(p), HarmonicDisturbanceObserver<double>::ConfigureResult::kOk);
  run(hdo, 2.0);
  EXPECT_EQ(hdo.disturbance_acceleration_ahead_m_s2()[0], hdo.disturbance_acceleration_m_s2()[0]);
}

// flight_decoupled(): the lead is the command filter's ramp delay 2 zeta / w_n on x and y,
// none on z; the controller takes it, and refuses a negative one.
TEST(HdoFeedforwardLead, FlightDecoupledLeadsByTheCommandFilterDelay) {
  const auto c = FlightControllerConfig<float>::flight_decoupled();
  EXPECT_EQ(c.position_observer_feed, PositionObserverFeed::kCommandedAttitude);
  const float delay_s = 2.0F * c.command_filter.damping_ratio / c.command_filter.natural_frequency_rad_s;
  EXPECT_FLOAT_EQ(c.hdo_feedforward_lead_s[0], delay_s);
  EXPECT_FLOAT_EQ(c.hdo_feedforward_lead_s[1], delay_s);
  EXPECT_EQ(c.hdo_feedforward_lead_s[2], 0.0F);
  FlightController<float> controller;
  EXPECT_EQ(controller.configure(c), FlightController<float>::ConfigureResult::kOk);
  auto bad = c;
  bad.hdo_feedforward_lead_s[2] = -0.01F;
  EXPECT_EQ(controller.configure(bad), FlightController<float>::ConfigureResult::kBadObserver);
}

}  // namespace
}  // namespace fc
