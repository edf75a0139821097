// Trajectory admission: the peak-acceleration bounds hold over the whole reference (sampled
// densely, ramp included), and the authority check sits where its formula says.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/trajectory_admission.hpp"

namespace fc::app {
namespace {

struct Sampled {
  double horizontal = 0.0;
  double up = 0.0;
  double down = 0.0;
};

Sampled sampled_peaks(const ReferenceTrajectory<double>& reference, double duration_s) {
  Sampled s;
  for (double t = 0.0; t <= duration_s; t += 1e-3) {
    const Vec3<double> a = reference.sample(t).accel_m_s2;
    s.horizontal = std::fmax(s.horizontal, std::hypot(a.x(), a.y()));
    s.up = std::fmax(s.up, -a.z());
    s.down = std::fmax(s.down, a.z());
  }
  return s;
}

ReferenceTrajectory<double> configured(const ReferenceTrajectory<double>::Params& p) {
  ReferenceTrajectory<double> r;
  EXPECT_EQ(r.configure(p), ReferenceTrajectory<double>::ConfigureResult::kOk);
  return r;
}

void expect_bound_holds(const ReferenceTrajectory<double>& r, double duration_s, double tightness) {
  const AccelerationBound<double> b = peak_acceleration_bound(r);
  const Sampled s = sampled_peaks(r, duration_s);
  const char* name = reference_kind_name(r.kind()).data();
  EXPECT_GE(b.horizontal_m_s2, s.horizontal) << name;
  EXPECT_GE(b.up_m_s2 + 1e-12, s.up) << name;
  EXPECT_GE(b.down_m_s2 + 1e-12, s.down) << name;
  // Not uselessly loose: within `tightness` of what the reference really reaches.
  EXPECT_LE(b.horizontal_m_s2, tightness * s.horizontal) << name;
}

TEST(TrajectoryAdmission, PeakBoundsHoldOverTheRampAndAFullPeriod) {
  ReferenceTrajectory<double>::Params p;
  p.kind = ReferenceKind::kHelix;
  expect_bound_holds(configured(p), 40.0, 2.0);
  p.ramp_time_s = 1.0;  // a short ramp: its term dominates
  expect_bound_holds(configured(p), 40.0, 2.5);
  p.helix.climb_rate_z_m_s = 0.3;  // a descending helix accelerates down during the ramp
  const ReferenceTrajectory<double> down = configured(p);
  EXPECT_GT(peak_acceleration_bound(down).down_m_s2, 0.0);
  EXPECT_EQ(peak_acceleration_bound(down).up_m_s2, 0.0);
  expect_bound_holds(down, 40.0, 2.5);
  p = {};
  p.kind = ReferenceKind::kLemniscate;
  expect_bound_holds(configured(p), 40.0, 2.0);
  p.lemniscate.half_width_y_m = 1.5;  // not the A = 2 (B/2) case of the header
  expect_bound_holds(configured(p), 40.0, 2.0);
  p = {};
  p.kind = ReferenceKind::kWaypoints;
  const ReferenceTrajectory<double> square = configured(p);
  expect_bound_holds(square, square.waypoint_path().total_duration_s() + 1.0, 1.5);
  p.kind = ReferenceKind::kHover;
  const AccelerationBound<double> hover = peak_acceleration_bound(configured(p));
  EXPECT_EQ(hover.horizontal_m_s2 + hover.up_m_s2 + hover.down_m_s2, 0.0);
}

TEST(TrajectoryAdmission, AuthorityEdgesAreWhereTheFormulaPutsThem) {
  const FlightModeConfig<double> c;  // 45 deg, lift 0.25..2.5 weight, half share
  const double g = c.vehicle.gravity_m_s2;
  AccelerationBound<double> b;
  // Down: half of g - 0.25 g.
  b.down_m_s2 = 0.5 * 0.75 * g;
  EXPECT_TRUE(within_authority(b, c));
  b.down_m_s2 *= 1.0 + 1e-9;
  EXPECT_FALSE(within_authority(b, c));
  b = {};
  b.up_m_s2 = 0.5 * 1.5 * g;
  EXPECT_TRUE(within_authority(b, c));
  b.up_m_s2 *= 1.0 + 1e-9;
  EXPECT_FALSE(within_authority(b, c));
  // Horizontal at hover: the tilt term g tan 45 = g binds (the lift term is sqrt(6.25 - 1) g).
  // (tan of the rounded 45 deg is 1 - 1 ulp: the edges are probed 1e-9 either side.)
  b = {};
  b.horizontal_m_s2 = 0.5 * g * (1.0 - 1e-9);
  EXPECT_TRUE(within_authority(b, c));
  b.horizontal_m_s2 = 0.5 * g * (1.0 + 1e-9);
  EXPECT_FALSE(within_authority(b, c));
  // Accelerating down shrinks the tilt authority: (g - a_down) tan 45.
  b.down_m_s2 = 2.0;
  b.horizontal_m_s2 = 0.5 * (g - 2.0) * (1.0 - 1e-9);
  EXPECT_TRUE(within_authority(b, c));
  b.horizontal_m_s2 = 0.5 * (g - 2.0) * (1.0 + 1e-9);
  EXPECT_FALSE(within_authority(b, c));
  // Non-finite never fits.
  b = {};
  b.horizontal_m_s2 = std::nan("");
  EXPECT_FALSE(within_authority(b, c));
}

TEST(TrajectoryAdmission, DefaultsAreAdmittedAndAFastHelixIsNot) {
  const FlightModeConfig<float> c;
  for (const ReferenceKind kind :
       {ReferenceKind::kHelix, ReferenceKind::kLemniscate, ReferenceKind::kWaypoints, ReferenceKind::kHover}) {
    ReferenceTrajectory<float>::Params p;
    p.kind = kind;
    ReferenceTrajectory<float> r;
    EXPECT_EQ(admit_reference(p, c, r), CommandResult::kAccepted) << reference_kind_name(kind);
    EXPECT_EQ(r.kind(), kind);
  }
  ReferenceTrajectory<float>::Params p;
  p.kind = ReferenceKind::kHelix;
  p.helix.angular_rate_rad_s = 2.0f;  // R w^2 = 4, plus the ramp's 1.5 R w / T_r = 0.75: > 4.9
  ReferenceTrajectory<float> r;
  EXPECT_EQ(admit_reference(p, c, r), CommandResult::kAccepted);
  p.helix.angular_rate_rad_s = 2.2f;  // 4.84 + 0.825 = 5.67 > 0.5 g = 4.905
  const ReferenceTrajectory<float> before = r;
  EXPECT_EQ(admit_reference(p, c, r), CommandResult::kBeyondAuthority);
  EXPECT_EQ(r.params().helix.angular_rate_rad_s, before.params().helix.angular_rate_rad_s);  // unchanged
  p.kind = ReferenceKind::kPaperHelix;
  EXPECT_EQ(admit_reference(p, c, r), CommandResult::kNotRelative);
}

}  // namespace
}  // namespace fc::app
