// The raw sensors a real flight controller reads, modelled from the plant's truth
// (docs/estimation.md, "Sensor models"):
//  - ImuModel: a 6-axis MEMS IMU (defaults: TDK ICM-42688-P, DS-000347), gyro and
//    accelerometer in body axes, per axis
//      y = Q_lsb( clamp( (I + S + M) x + b(t) + n, +-range ) ),
//    S diagonal scale-factor error, M off-diagonal cross-axis (misalignment) coupling, both
//    drawn once per unit; b = b0 + b_gm(t) + b_rw(t) (initial offset, first-order
//    Gauss-Markov bias instability, random walk); n white with density N (per-sample sigma
//    N sqrt(1/dt)); the accelerometer's x is the specific force R^T (a - g_vec).
//  - PoseFixModel: motion capture, position and attitude of the truth `latency` ago at its
//    frame rate, with white noise and a Gauss-Markov bias per channel, and frames lost at
//    random (marker occlusion).
// Seeded (sil::RandomSource), deterministic, fixed size.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/interfaces/inertial_sensors.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "sil/plant/random_source.hpp"
#include "sil/plant/sensor_model.hpp"

namespace sil {

/// Error model of one 3-axis inertial sensor (gyro or accelerometer), its unit throughout
/// (rad/s for the gyro, m/s^2 for the accelerometer). Zero everywhere is an ideal sensor.
struct InertialAxisErrors {
  double noise_density_per_rt_hz = 0.0;    ///< white noise, unit/sqrt(Hz)
  double bias_initial_sigma = 0.0;         ///< offset at power-on (drawn once per axis)
  double bias_instability_sigma = 0.0;     ///< stationary sigma of the Gauss-Markov part
  double bias_instability_time_s = 100.0;  ///< its correlation time
  double bias_random_walk_per_rt_s = 0.0;  ///< unit/sqrt(s)
  double scale_factor_sigma = 0.0;         ///< fraction (0.001 = 0.1 %)
  double cross_axis_sigma = 0.0;           ///< fraction per off-diagonal entry
  double range = 0.0;                      ///< full scale, +-; 0: unbounded
  double lsb = 0.0;                        ///< quantisation step; 0: none
};

struct ImuParams {
  InertialAxisErrors gyro{};
  InertialAxisErrors accel{};
  /// The datasheet part (docs/estimation.md cites every value).
  static ImuParams icm42688p();
  static ImuParams ideal() { return {}; }
};

class ImuModel {
 public:
  ImuModel(const ImuParams& params, std::uint64_t seed, double sample_period_s = 0.001);

  /// One sample from the truth now: body rates and the specific force computed from the
  /// inertial kinematic acceleration (m/s^2, z down, gravity included as the plant gives it).
  fc::ImuSample<double> sample(const fc::VehicleState<double>& truth, const std::array<double, 3>& accel_m_s2,
                               double gravity_m_s2);

  /// The additive biases in effect at the last sample (truth, for the estimator's tests).
  const std::array<double, 3>& gyro_bias_rad_s() const { return gyro_.bias_now; }
  const std::array<double, 3>& accel_bias_m_s2() const { return accel_.bias_now; }
  const ImuParams& params() const { return params_; }

 private:
  struct Channel {
    std::array<std::array<double, 3>, 3> gain{};  // I + S + M
    std::array<double, 3> bias_initial{};
    std::array<double, 3> bias_gm{};
    std::array<double, 3> bias_rw{};
    std::array<double, 3> bias_now{};
  };
  void init_channel(const InertialAxisErrors& e, Channel& c);
  std::array<double, 3> measure(const InertialAxisErrors& e, Channel& c, const std::array<double, 3>& truth);

  ImuParams params_;
  RandomSource random_;
  double dt_s_;
  Channel gyro_{};
  Channel accel_{};
};

struct PoseFixParams {
  double frame_period_s = 0.01;            ///< 100 Hz
  double latency_s = 0.005;                ///< age of the pose when it reaches the controller
  SensorChannelNoise position_m{1e-3, 0.5e-3, 30.0};
  SensorChannelNoise attitude_rad{0.2 * 3.14159265358979323846 / 180.0, 0.1 * 3.14159265358979323846 / 180.0, 30.0};
  double dropout_probability = 0.01;       ///< each frame lost with this probability
};

class PoseFixModel {
 public:
  static constexpr std::size_t kMaxLatencyTicks = 64;

  /// tick_s: the period of sample() calls. Latency and frame period are rounded to ticks.
  PoseFixModel(const PoseFixParams& params, std::uint64_t seed, double tick_s = 0.001);

  /// Called once per tick with the truth now; a valid fix on frame ticks (unless lost).
  fc::PoseFix<double> sample(const fc::VehicleState<double>& truth_now);

  std::size_t latency_ticks() const { return latency_ticks_; }
  std::size_t frame_ticks() const { return frame_ticks_; }
  const PoseFixParams& params() const { return params_; }

 private:
  PoseFixParams params_;
  RandomSource random_;
  double tick_s_;
  std::size_t latency_ticks_ = 0;
  std::size_t frame_ticks_ = 10;
  std::array<fc::VehicleState<double>, kMaxLatencyTicks> history_{};
  std::size_t history_count_ = 0;
  std::size_t history_head_ = 0;
  std::uint64_t tick_ = 0;
  std::array<double, 6> bias_{};  // position (m), attitude (rad, body axes)
};

/// Body-to-inertial quaternion (w, x, y, z) of roll-pitch-yaw angles, R = Rz Ry Rx.
std::array<double, 4> quaternion_from_euler(const std::array<double, 3>& euler_rad);

}  // namespace sil
