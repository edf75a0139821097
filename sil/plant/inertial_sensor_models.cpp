#include "sil/plant/inertial_sensor_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sil {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStandardGravity_m_s2 = 9.80665;  // the datasheet's g

using Mat3 = std::array<std::array<double, 3>, 3>;

// R = Rz(psi) Ry(theta) Rx(phi), body to inertial (the plant's convention).
Mat3 rotation_from_euler(const std::array<double, 3>& e) {
  const double sf = std::sin(e[0]), cf = std::cos(e[0]);
  const double st = std::sin(e[1]), ct = std::cos(e[1]);
  const double sp = std::sin(e[2]), cp = std::cos(e[2]);
  return {{{ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp},
           {ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp},
           {-st, sf * ct, cf * ct}}};
}

std::array<double, 4> quaternion_product(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// exp of a rotation vector (rad) as a unit quaternion.
std::array<double, 4> quaternion_from_rotation_vector(const std::array<double, 3>& v) {
  const double angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (angle < 1e-12) return {1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2]};
  const double s = std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), s * v[0], s * v[1], s * v[2]};
}
}  // namespace

std::array<double, 4> quaternion_from_euler(const std::array<double, 3>& e) {
  const std::array<double, 4> qx{std::cos(0.5 * e[0]), std::sin(0.5 * e[0]), 0.0, 0.0};
  const std::array<double, 4> qy{std::cos(0.5 * e[1]), 0.0, std::sin(0.5 * e[1]), 0.0};
  const std::array<double, 4> qz{std::cos(0.5 * e[2]), 0.0, 0.0, std::sin(0.5 * e[2])};
  return quaternion_product(qz, quaternion_product(qy, qx));
}

// Values and their sources: docs/estimation.md, "IMU model" (TDK DS-000347 rev 1.7).
ImuParams ImuParams::icm42688p() {
  ImuParams p;
  // Gyro, FS_SEL = +-2000 dps, 16-bit registers (16.4 LSB/dps).
  p.gyro.noise_density_per_rt_hz = 2.8e-3 * kDeg;     // 2.8 mdps/sqrt(Hz)
  p.gyro.bias_initial_sigma = (0.5 / 3.0) * kDeg;     // ZRO tolerance +-0.5 dps read as 3 sigma
  p.gyro.bias_instability_sigma = (5.0 / 3600.0) * kDeg;  // assumption: 5 deg/h (no Allan figure)
  p.gyro.bias_instability_time_s = 100.0;
  p.gyro.bias_random_walk_per_rt_s = 2e-5;            // assumption (ZRO drift +-0.005 dps/degC)
  p.gyro.scale_factor_sigma = 0.005 / 3.0;            // sensitivity tolerance +-0.5 %
  p.gyro.cross_axis_sigma = 0.0125 / 3.0;             // cross-axis sensitivity +-1.25 %
  p.gyro.range = 2000.0 * kDeg;
  p.gyro.lsb = kDeg / 16.4;
  // Accelerometer, FS_SEL = +-16 g (2048 LSB/g).
  p.accel.noise_density_per_rt_hz = 70e-6 * kStandardGravity_m_s2;  // 70 ug/sqrt(Hz)
  p.accel.bias_initial_sigma = (20e-3 / 3.0) * kStandardGravity_m_s2;  // zero-g offset +-20 mg
  p.accel.bias_instability_sigma = 0.0;
  p.accel.bias_random_walk_per_rt_s = 3e-4;           // assumption (zero-g drift +-0.15 mg/degC)
  p.accel.scale_factor_sigma = 0.005 / 3.0;           // sensitivity tolerance +-0.5 %
  p.accel.cross_axis_sigma = 0.01 / 3.0;              // cross-axis sensitivity +-1 %
  p.accel.range = 16.0 * kStandardGravity_m_s2;
  p.accel.lsb = kStandardGravity_m_s2 / 2048.0;
  return p;
}

ImuModel::ImuModel(const ImuParams& params, std::uint64_t seed, double sample_period_s)
    : params_(params), random_(seed), dt_s_(sample_period_s) {
  init_channel(params_.gyro, gyro_);
  init_channel(params_.accel, accel_);
}

void ImuModel::init_channel(const InertialAxisErrors& e, Channel& c) {
  // Per-unit errors, drawn once (a part is what it is; calibration is the estimator's job).
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      c.gain[i][j] = (i == j) ? 1.0 + e.scale_factor_sigma * random_.normal() : e.cross_axis_sigma * random_.normal();
    }
    c.bias_initial[i] = e.bias_initial_sigma * random_.normal();
    c.bias_gm[i] = e.bias_instability_sigma * random_.normal();  // from its stationary law
    c.bias_rw[i] = 0.0;
    c.bias_now[i] = c.bias_initial[i] + c.bias_gm[i];
  }
}

std::array<double, 3> ImuModel::measure(const InertialAxisErrors& e, Channel& c, const std::array<double, 3>& x) {
  const double a = std::exp(-dt_s_ / std::max(e.bias_instability_time_s, dt_s_));
  const double white_sigma = e.noise_density_per_rt_hz / std::sqrt(dt_s_);
  std::array<double, 3> y{};
  for (std::size_t i = 0; i < 3; ++i) {
    c.bias_gm[i] = a * c.bias_gm[i] + e.bias_instability_sigma * std::sqrt(1.0 - a * a) * random_.normal();
    c.bias_rw[i] += e.bias_random_walk_per_rt_s * std::sqrt(dt_s_) * random_.normal();
    c.bias_now[i] = c.bias_initial[i] + c.bias_gm[i] + c.bias_rw[i];
    double v = c.gain[i][0] * x[0] + c.gain[i][1] * x[1] + c.gain[i][2] * x[2] + c.bias_now[i] +
               white_sigma * random_.normal();
    if (e.range > 0.0) v = std::clamp(v, -e.range, e.range);
    if (e.lsb > 0.0) v = e.lsb * std::round(v / e.lsb);
    y[i] = v;
  }
  return y;
}

fc::ImuSample<double> ImuModel::sample(const fc::VehicleState<double>& truth, const std::array<double, 3>& accel_m_s2,
                                       double gravity_m_s2) {
  const Mat3 r = rotation_from_euler(truth.euler_rad);
  // f = R^T (a - g_vec), g_vec = (0, 0, +g): z points down.
  const std::array<double, 3> d{accel_m_s2[0], accel_m_s2[1], accel_m_s2[2] - gravity_m_s2};
  std::array<double, 3> f{};
  for (std::size_t i = 0; i < 3; ++i) f[i] = r[0][i] * d[0] + r[1][i] * d[1] + r[2][i] * d[2];
  fc::ImuSample<double> s;
  s.gyro_rad_s = measure(params_.gyro, gyro_, truth.body_rate_rad_s);
  s.specific_force_m_s2 = measure(params_.accel, accel_, f);
  s.valid = true;
  return s;
}

PoseFixModel::PoseFixModel(const PoseFixParams& params, std::uint64_t seed, double tick_s)
    : params_(params), random_(seed), tick_s_(tick_s) {
  const double latency = std::max(0.0, std::round(params.latency_s / tick_s));
  latency_ticks_ = std::min<std::size_t>(static_cast<std::size_t>(latency), kMaxLatencyTicks - 1);
  frame_ticks_ = static_cast<std::size_t>(std::clamp(std::round(params.frame_period_s / tick_s), 1.0, 1e6));
  for (std::size_t i = 0; i < 3; ++i) {
    bias_[i] = params_.position_m.bias_sigma * random_.normal();
    bias_[3 + i] = params_.attitude_rad.bias_sigma * random_.normal();
  }
}

fc::PoseFix<double> PoseFixModel::sample(const fc::VehicleState<double>& truth_now) {
  history_[history_head_] = truth_now;
  history_head_ = (history_head_ + 1) % kMaxLatencyTicks;
  history_count_ = std::min(history_count_ + 1, kMaxLatencyTicks);
  const bool frame = tick_ % frame_ticks_ == 0;
  ++tick_;
  fc::PoseFix<double> fix;
  if (!frame) return fix;
  const std::size_t age = std::min(latency_ticks_, history_count_ - 1);
  const fc::VehicleState<double>& then = history_[(history_head_ + kMaxLatencyTicks - 1 - age) % kMaxLatencyTicks];
  const double dt = tick_s_ * static_cast<double>(frame_ticks_);
  std::array<double, 3> rotation_noise{};
  for (std::size_t i = 0; i < 6; ++i) {
    const SensorChannelNoise& n = i < 3 ? params_.position_m : params_.attitude_rad;
    if (n.bias_sigma > 0.0) {
      const double a = std::exp(-dt / std::max(n.bias_time_constant_s, dt));
      bias_[i] = a * bias_[i] + n.bias_sigma * std::sqrt(1.0 - a * a) * random_.normal();
    }
    const double e = bias_[i] + n.white_sigma * random_.normal();
    if (i < 3) {
      fix.position_m[i] = then.position_m[i] + e;
    } else {
      rotation_noise[i - 3] = e;
    }
  }
  // Drawn whatever happens next, so a lost frame does not reshuffle the later draws.
  const bool lost = random_.uniform_open_closed() <= params_.dropout_probability;
  // The attitude error is a small rotation in body axes: q_fix = q_true * exp(noise).
  fix.attitude_wxyz = quaternion_product(quaternion_from_euler(then.euler_rad),
                                         quaternion_from_rotation_vector(rotation_noise));
  fix.valid = !lost;
  return fix;
}

}  // namespace sil
