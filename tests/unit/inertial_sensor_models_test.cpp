// The plant's raw sensors against physics and their own parameters: the specific force of a
// vehicle at rest and tilted, white noise matching its density, quantisation to the LSB,
// clipping at full scale, the pose fix's latency, frame rate and dropout rate, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sil/plant/inertial_sensor_models.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace sil {
namespace {

constexpr double kG = 9.81;

TEST(ImuModel, IdealPartReadsMinusGravityAtRestAndItsRotationWhenTilted) {
  ImuModel imu(ImuParams::ideal(), 1);
  fc::VehicleState<double> s;
  fc::ImuSample<double> y = imu.sample(s, {0.0, 0.0, 0.0}, kG);
  EXPECT_NEAR(y.specific_force_m_s2[0], 0.0, 1e-12);
  EXPECT_NEAR(y.specific_force_m_s2[1], 0.0, 1e-12);
  EXPECT_NEAR(y.specific_force_m_s2[2], -kG, 1e-12);
  // Rolled by phi at rest: f = R^T (0, 0, -g) = (0, -g sin(phi), -g cos(phi)).
  const double phi = 0.4;
  s.euler_rad = {phi, 0.0, 0.0};
  y = imu.sample(s, {0.0, 0.0, 0.0}, kG);
  EXPECT_NEAR(y.specific_force_m_s2[1], -kG * std::sin(phi), 1e-12);
  EXPECT_NEAR(y.specific_force_m_s2[2], -kG * std::cos(phi), 1e-12);
  // Free fall (a = g e_z) reads zero whatever the attitude.
  s.euler_rad = {0.3, -0.7, 2.0};
  y = imu.sample(s, {0.0, 0.0, kG}, kG);
  for (double f : y.specific_force_m_s2) EXPECT_NEAR(f, 0.0, 1e-12);
  s.body_rate_rad_s = {0.1, -0.2, 0.3};
  y = imu.sample(s, {0.0, 0.0, kG}, kG);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(y.gyro_rad_s[i], s.body_rate_rad_s[i]);
}

TEST(ImuModel, WhiteNoiseMatchesItsDensity) {
  ImuParams p;
  p.gyro.noise_density_per_rt_hz = 1e-3;
  ImuModel imu(p, 7);
  const fc::VehicleState<double> s;
  const int n = 20000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const double v = imu.sample(s, {0.0, 0.0, 0.0}, kG).gyro_rad_s[0];
    sum += v;
    sum_sq += v * v;
  }
  const double sigma = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  const double expected = 1e-3 / std::sqrt(1e-3);  // N / sqrt(dt)
  // Sample sigma of n normal draws: relative standard error 1 / sqrt(2 n) = 0.5 %; 4 sigma.
  EXPECT_NEAR(sigma, expected, 4.0 * expected / std::sqrt(2.0 * n));
}

TEST(ImuModel, DatasheetPartQuantisesToItsLsbAndClipsAtFullScale) {
  const ImuParams p = ImuParams::icm42688p();
  ImuModel imu(p, 3);
  fc::VehicleState<double> s;
  s.body_rate_rad_s = {0.5, -40.0, 0.0};  // y beyond the +-2000 dps range
  const fc::ImuSample<double> y = imu.sample(s, {1.0, 2.0, -3.0}, kG);
  for (std::size_t i = 0; i < 3; ++i) {
    const double g = y.gyro_rad_s[i] / p.gyro.lsb;
    const double a = y.specific_force_m_s2[i] / p.accel.lsb;
    EXPECT_NEAR(g, std::round(g), 1e-6);
    EXPECT_NEAR(a, std::round(a), 1e-6);
  }
  EXPECT_NEAR(y.gyro_rad_s[1], -p.gyro.range, p.gyro.lsb);
}

TEST(ImuModel, SameSeedSameSamplesOtherSeedOtherSamples) {
  ImuModel a(ImuParams::icm42688p(), 11), b(ImuParams::icm42688p(), 11), c(ImuParams::icm42688p(), 12);
  const fc::VehicleState<double> s;
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const auto ya = a.sample(s, {0.0, 0.0, 0.0}, kG);
    const auto yb = b.sample(s, {0.0, 0.0, 0.0}, kG);
    const auto yc = c.sample(s, {0.0, 0.0, 0.0}, kG);
    EXPECT_EQ(ya.gyro_rad_s, yb.gyro_rad_s);
    EXPECT_EQ(ya.specific_force_m_s2, yb.specific_force_m_s2);
    differs = differs || ya.gyro_rad_s != yc.gyro_rad_s;
  }
  EXPECT_TRUE(differs);
}

// Noise off: every fix is the truth exactly latency ticks earlier, on every frame tick only.
TEST(PoseFixModel, FixIsTheTruthOfLatencyAgoAtTheFrameRate) {
  PoseFixParams p;
  p.position_m = {};
  p.attitude_rad = {};
  p.dropout_probability = 0.0;
  p.latency_s = 0.007;
  p.frame_period_s = 0.004;
  PoseFixModel model(p, 1);
  for (int k = 0; k < 100; ++k) {
    fc::VehicleState<double> truth;
    truth.position_m = {static_cast<double>(k), 0.0, 0.0};
    truth.euler_rad = {0.0, 0.0, 0.01 * k};
    const fc::PoseFix<double> fix = model.sample(truth);
    EXPECT_EQ(fix.valid, k % 4 == 0) << k;
    if (fix.valid && k >= 7) {
      EXPECT_DOUBLE_EQ(fix.position_m[0], static_cast<double>(k - 7));
      const std::array<double, 4> q = quaternion_from_euler({0.0, 0.0, 0.01 * (k - 7)});
      for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(fix.attitude_wxyz[i], q[i], 1e-15);
    }
  }
}

TEST(PoseFixModel, DropoutRateMatchesItsProbability) {
  PoseFixParams p;
  p.dropout_probability = 0.1;
  p.frame_period_s = 0.001;
  PoseFixModel model(p, 5);
  const int n = 20000;
  int lost = 0;
  for (int k = 0; k < n; ++k) lost += model.sample(fc::VehicleState<double>{}).valid ? 0 : 1;
  // Binomial(n, 0.1): mean 2000, sigma 42; 4 sigma.
  EXPECT_NEAR(lost, 2000, 4 * 42);
}

// The raw sensors draw from their own streams: asking for them changes nothing the
// truth-fed runs see (the noisy-state sample of the same seed is the same).
TEST(VehicleSimulation, RawSensorsDoNotDisturbTheNoisyStateStream) {
  VehicleScenario s;
  s.sensors = SensorProfile::mocap();
  VehicleSimulation a(s, fc::VehicleState<double>{}), b(s, fc::VehicleState<double>{});
  fc::RotorCommand<double> hover;
  hover.rotor_speed_rad_s.fill(300.0);
  for (int k = 0; k < 50; ++k) {
    b.imu_sample();
    b.pose_fix();
    const auto ma = a.measure();
    const auto mb = b.measure();
    EXPECT_EQ(ma.position_m, mb.position_m);
    EXPECT_EQ(ma.body_rate_rad_s, mb.body_rate_rad_s);
    a.step(hover);
    b.step(hover);
  }
}

TEST(VehicleSimulation, DropoutSilencesThePoseFix) {
  VehicleScenario s;
  s.pose.dropout_probability = 0.0;
  s.faults.dropout_start_s = 0.1;
  s.faults.dropout_length_s = 0.05;
  VehicleSimulation v(s, fc::VehicleState<double>{});
  fc::RotorCommand<double> hover;
  hover.rotor_speed_rad_s.fill(300.0);
  for (int k = 0; k < 200; ++k) {
    const bool in_dropout = k >= 100 && k < 150;
    EXPECT_EQ(v.pose_fix().valid, k % 10 == 0 && !in_dropout) << k;
    v.step(hover);
  }
}

// Standing on the ground (fc_node --flight commanded's start, plant_node --start-on-ground)
// the vehicle does not accelerate: the accelerometer reads -g, as at rest. Without the
// ground, the same vehicle with its rotors stopped falls freely and reads zero (at release,
// before drag acts).
TEST(VehicleSimulation, OnTheGroundTheAccelerometerReadsMinusGravityNotFreeFall) {
  VehicleScenario s;
  s.imu = ImuParams::ideal();
  s.disturbances.enabled = false;  // free fall reads exactly zero only without F_d
  VehicleSimulation grounded(s, fc::VehicleState<double>{}), falling(s, fc::VehicleState<double>{});
  const double g = grounded.plant().params().gravity_m_s2;
  grounded.set_ground(0.0);
  EXPECT_NEAR(falling.imu_sample().specific_force_m_s2[2], 0.0, 1e-9);
  const fc::RotorCommand<double> stopped{};
  for (int k = 0; k < 20; ++k) grounded.step(stopped);
  ASSERT_TRUE(grounded.on_ground());
  const fc::ImuSample<double> on_ground = grounded.imu_sample();
  EXPECT_NEAR(on_ground.specific_force_m_s2[0], 0.0, 1e-9);
  EXPECT_NEAR(on_ground.specific_force_m_s2[1], 0.0, 1e-9);
  EXPECT_NEAR(on_ground.specific_force_m_s2[2], -g, 1e-9);
}

}  // namespace
}  // namespace sil
