// The onboard state estimator (docs/estimation.md): IMU (gyro + accelerometer, 1 kHz) fused
// with a delayed motion-capture pose fix, in two decoupled Kalman filters that run on a
// delayed "fusion horizon" (the time the newest fix describes):
//  - attitude: a multiplicative EKF on (delta theta, gyro bias), 6 states, the quaternion
//    propagated with the bias-corrected gyro and corrected by the fix's attitude;
//  - translation: per inertial axis (p, v, b_a), 3 states, driven by the accelerometer's
//    specific force rotated into the inertial frame with gravity added back, corrected by the
//    fix's position; b_a is an inertial-frame acceleration bias.
// The output at the present tick is the fusion state propagated through the IMU samples
// buffered since the horizon (buffered-IMU replay, redone only on ticks with a correction;
// one strapdown step per tick otherwise). Innovation gating (chi-square, counted) per
// source, a health flag per source, and the body rates for the controller = gyro - b_g.
// Fixed size (kMaxDelayTicks of buffered IMU samples), no heap, no exceptions.
// Bad input: a non-finite or saturated IMU sample is counted and replaced by the last good
// one; a non-finite fix is counted and ignored; neither advances the state with NaN.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "firmware/interfaces/inertial_sensors.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
class InertialNavigationFilter {
 public:
  static constexpr std::size_t kMaxDelayTicks = 32;  ///< largest compensable fix latency, ticks

  using Mat6 = Eigen::Matrix<T, 6, 6>;

  /// Noise figures are the estimator's model of the sensors (docs/estimation.md, "Tuning").
  struct Params {
    T dt_s = T(0.001);
    T gravity_m_s2 = T(9.81);
    // Defaults: the ICM-42688-P and the motion-capture figures of docs/estimation.md
    // ("Tuning" derives each from the datasheet and the pose model).
    // Gyro: white noise density (rad/s/sqrt(Hz)), bias random walk (rad/s/sqrt(s)), prior.
    T gyro_noise_density = T(5.0e-5);
    T gyro_bias_random_walk = T(2e-5);
    T gyro_bias_initial_sigma_rad_s = T(0.005);
    T gyro_scale_error_sigma = T(0.005);          ///< scale + cross-axis, fraction of the rate
    T gyro_scale_error_correlation_s = T(0.5);    ///< how long a manoeuvre's rate persists
    // Accelerometer and the inertial acceleration bias.
    T accel_noise_density = T(7.0e-4);
    T accel_bias_random_walk = T(5e-4);
    /// The body-axis accelerometer bias (offset, scale and cross-axis at 1 g) the inertial
    /// bias state stands for: as the body turns at omega, R b_body moves at |omega| |b_body|,
    /// added to the bias state's random walk (docs/estimation.md, "Decoupling").
    T accel_body_bias_sigma_m_s2 = T(0.05);
    T accel_bias_initial_sigma_m_s2 = T(0.3);
    /// Correlation time of the attitude error, s: the tilt error times the specific force is
    /// an acceleration error the translational filter sees as extra white noise of density
    /// |f|^2 trace(P_theta) 2 tau (decoupling, docs/estimation.md).
    T attitude_error_correlation_s = T(0.3);
    // The pose fix.
    T pose_position_sigma_m = T(1.0e-3);
    T pose_attitude_sigma_rad = T(3.5e-3);
    std::size_t pose_latency_ticks = 5;
    T initial_velocity_sigma_m_s = T(0.5);
    // Gating and health.
    T position_gate_chi2 = T(16.27);  ///< chi-square, 3 dof, 0.999
    T attitude_gate_chi2 = T(16.27);
    std::uint32_t reset_after_rejections = 5;  ///< consecutive gated fixes, then re-anchor
    std::uint32_t pose_timeout_ticks = 50;     ///< no accepted fix for this long: unhealthy
    T gyro_range_rad_s = T(34.9);              ///< +-2000 dps: a reading at full scale is clipped
    T accel_range_m_s2 = T(156.9);             ///< +-16 g
  };

  enum class ConfigureResult { kOk, kInvalidPeriod, kInvalidNoise, kLatencyTooLong, kInvalidGate };

  struct Counters {
    std::uint32_t imu_invalid = 0;      ///< invalid or non-finite samples (held instead)
    std::uint32_t imu_saturated = 0;    ///< samples at full scale on any axis (held instead)
    std::uint32_t pose_invalid = 0;     ///< fixes flagged valid but non-finite or not unit
    std::uint32_t position_gated = 0;   ///< position parts refused by the gate
    std::uint32_t attitude_gated = 0;   ///< attitude parts refused by the gate
    std::uint32_t position_resets = 0;  ///< re-anchored after reset_after_rejections
    std::uint32_t attitude_resets = 0;
    std::uint32_t fixes_used = 0;
  };

  struct Health {
    bool imu = false;   ///< this tick's IMU sample was usable
    bool pose = false;  ///< a fix was accepted within pose_timeout_ticks
  };

  ConfigureResult configure(const Params& p) {
    if (!(p.dt_s > T(0)) || !(p.gravity_m_s2 > T(0))) return ConfigureResult::kInvalidPeriod;
    const T noises[] = {p.gyro_noise_density, p.gyro_bias_random_walk, p.gyro_bias_initial_sigma_rad_s,
                        p.accel_noise_density, p.accel_bias_random_walk, p.accel_bias_initial_sigma_m_s2,
                        p.pose_position_sigma_m, p.pose_attitude_sigma_rad, p.initial_velocity_sigma_m_s};
    for (T n : noises) {
      if (!(n > T(0)) || !math::is_finite(n)) return ConfigureResult::kInvalidNoise;
    }
    if (!(p.attitude_error_correlation_s >= T(0)) || !(p.gyro_scale_error_sigma >= T(0)) ||
        !(p.accel_body_bias_sigma_m_s2 >= T(0)) ||
        !(p.gyro_scale_error_correlation_s >= T(0))) {
      return ConfigureResult::kInvalidNoise;
    }
    if (p.pose_latency_ticks > kMaxDelayTicks) return ConfigureResult::kLatencyTooLong;
    if (!(p.position_gate_chi2 > T(0)) || !(p.attitude_gate_chi2 > T(0)) || p.reset_after_rejections == 0 ||
        !(p.gyro_range_rad_s > T(0)) || !(p.accel_range_m_s2 > T(0))) {
      return ConfigureResult::kInvalidGate;
    }
    params_ = p;
    reset();
    return ConfigureResult::kOk;
  }

  void reset() {
    initialized_ = false;
    counters_ = Counters{};
    health_ = Health{};
    buffer_count_ = 0;
    buffer_head_ = 0;
    tick_ = 0;
    last_accepted_tick_ = 0;
    position_rejections_ = 0;
    attitude_rejections_ = 0;
    have_good_imu_ = false;
    position_updated_ = false;
    attitude_updated_ = false;
  }

  /// One 1 kHz tick: this tick's IMU sample and the pose fix delivered on it (valid or not).
  /// Returns the estimate at this tick; NaN everywhere until the first fix initialises it.
  VehicleState<T> update(const ImuSample<T>& imu_in, const PoseFix<T>& fix) {
    const ImuSample<T> imu = accept_imu(imu_in);
    push(imu);  // buffered(0) is now this tick's sample
    position_updated_ = false;
    attitude_updated_ = false;
    const std::size_t lag = params_.pose_latency_ticks;
    bool corrected = false;
    if (!initialized_) {
      if (fix.valid) {
        if (fix_finite(fix)) {
          corrected = initialize(fix);
        } else {
          ++counters_.pose_invalid;  // refused before the first good fix too
        }
      }
    } else {
      // Bring the fusion horizon to the time this tick's fix describes (t_k - lag): one step
      // over [t_{k-lag-1}, t_{k-lag}] with the samples at both ends.
      if (buffer_count_ > lag + 1) propagate_fusion(buffered(lag + 1), buffered(lag));
      if (fix.valid) corrected = correct(fix);
    }
    if (initialized_) {
      if (corrected) {
        replay_output(lag);
      } else if (buffer_count_ > 1) {
        propagate_strapdown(buffered(1), buffered(0), output_q_, output_p_, output_v_);
      }
    }
    health_.pose = initialized_ && tick_ - last_accepted_tick_ <= params_.pose_timeout_ticks;
    ++tick_;
    return estimate(imu);
  }

  // --- inspection (tests, logs) --------------------------------------------------------
  bool initialized() const { return initialized_; }
  /// Ticks since the last accepted fix (0 on a tick that accepted one; 0 before the first):
  /// how long the position and velocity have been the IMU's dead reckoning. The flight mode
  /// machine's pose-loss failsafe is timed on it (docs/flight-modes.md, section 3b).
  std::uint64_t ticks_since_accepted_fix() const { return initialized_ && tick_ > 0 ? tick_ - 1 - last_accepted_tick_ : 0; }
  const Counters& counters() const { return counters_; }
  const Health& health() const { return health_; }
  const Params& params() const { return params_; }
  /// The fusion horizon's state: the time of this tick minus pose_latency_ticks.
  const Vec4<T>& fusion_attitude_wxyz() const { return q_; }
  const Vec3<T>& gyro_bias_rad_s() const { return gyro_bias_; }
  const Vec3<T>& fusion_position_m() const { return p_; }
  const Vec3<T>& fusion_velocity_m_s() const { return v_; }
  const Vec3<T>& accel_bias_m_s2() const { return accel_bias_; }
  const Mat6& attitude_covariance() const { return attitude_P_; }
  const Mat3<T>& translation_covariance(std::size_t axis) const { return translation_P_[axis]; }
  /// This tick's corrections: whether each part was applied, its innovation and variance.
  bool position_updated() const { return position_updated_; }
  bool attitude_updated() const { return attitude_updated_; }
  const Vec3<T>& position_innovation_m() const { return position_innovation_; }
  const Vec3<T>& position_innovation_variance_m2() const { return position_innovation_var_; }
  const Vec4<T>& output_attitude_wxyz() const { return output_q_; }

  /// Roll-pitch-yaw of a body-to-inertial quaternion (R = Rz Ry Rx), the controller's angles.
  static Vec3<T> euler_from_quaternion(const Vec4<T>& q) {
    const T w = q[0], x = q[1], y = q[2], z = q[3];
    const T phi = math::atan2(T(2) * (w * x + y * z), T(1) - T(2) * (x * x + y * y));
    const T theta = math::asin(math::clamp(T(2) * (w * y - z * x), T(-1), T(1)));
    const T psi = math::atan2(T(2) * (w * z + x * y), T(1) - T(2) * (y * y + z * z));
    return Vec3<T>(phi, theta, psi);
  }

  /// Body-to-inertial rotation matrix of a unit quaternion.
  static Mat3<T> rotation(const Vec4<T>& q) {
    const T w = q[0], x = q[1], y = q[2], z = q[3];
    Mat3<T> r;
    r << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),
        T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),
        T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
    return r;
  }

  static Vec4<T> multiply(const Vec4<T>& a, const Vec4<T>& b) {
    return Vec4<T>(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                   a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                   a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                   a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
  }

 private:
  struct BufferedImu {
    Vec3<T> gyro_rad_s = Vec3<T>::Zero();
    Vec3<T> specific_force_m_s2 = Vec3<T>::Zero();
  };

  static Mat3<T> skew(const Vec3<T>& v) {
    Mat3<T> s;
    s << T(0), -v[2], v[1], v[2], T(0), -v[0], -v[1], v[0], T(0);
    return s;
  }

  /// q * dq(theta), dq the rotation by the small rotation vector theta (second order), renormalised.
  static Vec4<T> rotate_by(const Vec4<T>& q, const Vec3<T>& theta) {
    const T half_sq = T(0.25) * theta.squaredNorm();
    const Vec4<T> dq(T(1) - T(0.5) * half_sq, T(0.5) * theta[0], T(0.5) * theta[1], T(0.5) * theta[2]);
    Vec4<T> out = multiply(q, dq);
    return out / math::sqrt(out.squaredNorm());
  }

  ImuSample<T> accept_imu(const ImuSample<T>& in) {
    bool ok = in.valid;
    bool saturated = false;
    for (std::size_t i = 0; i < 3 && ok; ++i) {
      ok = math::is_finite(in.gyro_rad_s[i]) && math::is_finite(in.specific_force_m_s2[i]);
      saturated = saturated || math::abs(in.gyro_rad_s[i]) >= params_.gyro_range_rad_s ||
                  math::abs(in.specific_force_m_s2[i]) >= params_.accel_range_m_s2;
    }
    if (!ok) ++counters_.imu_invalid;
    if (ok && saturated) ++counters_.imu_saturated;
    health_.imu = ok && !saturated;
    if (health_.imu) {
      last_good_imu_ = in;
      have_good_imu_ = true;
      return in;
    }
    // Held: the last good sample is the best guess of a rate that cannot jump in 1 ms; with
    // none yet, a vehicle at rest.
    if (have_good_imu_) return last_good_imu_;
    ImuSample<T> rest;
    rest.specific_force_m_s2 = {T(0), T(0), -params_.gravity_m_s2};
    rest.valid = true;
    return rest;
  }

  void push(const ImuSample<T>& s) {
    BufferedImu& b = buffer_[buffer_head_];
    for (int i = 0; i < 3; ++i) {
      b.gyro_rad_s[i] = s.gyro_rad_s[static_cast<std::size_t>(i)];
      b.specific_force_m_s2[i] = s.specific_force_m_s2[static_cast<std::size_t>(i)];
    }
    buffer_head_ = (buffer_head_ + 1) % kBufferSize;
    if (buffer_count_ < kBufferSize) ++buffer_count_;
  }

  /// The sample pushed `age` ticks before the newest (age 0: this tick's).
  const BufferedImu& buffered(std::size_t age) const {
    return buffer_[(buffer_head_ + kBufferSize - 1 - age) % kBufferSize];
  }

  static bool fix_finite(const PoseFix<T>& fix) {
    for (T v : fix.position_m) {
      if (!math::is_finite(v)) return false;
    }
    T norm_sq = T(0);
    for (T v : fix.attitude_wxyz) {
      if (!math::is_finite(v)) return false;
      norm_sq += v * v;
    }
    return math::abs(norm_sq - T(1)) < T(1e-2);
  }

  static Vec4<T> quaternion_of(const PoseFix<T>& fix) {
    Vec4<T> q(fix.attitude_wxyz[0], fix.attitude_wxyz[1], fix.attitude_wxyz[2], fix.attitude_wxyz[3]);
    return q / math::sqrt(q.squaredNorm());
  }

  bool initialize(const PoseFix<T>& fix) {
    q_ = quaternion_of(fix);
    gyro_bias_.setZero();
    accel_bias_.setZero();
    for (int i = 0; i < 3; ++i) p_[i] = fix.position_m[static_cast<std::size_t>(i)];
    v_.setZero();
    attitude_P_.setZero();
    attitude_P_.template topLeftCorner<3, 3>() = Mat3<T>::Identity() * math::square(params_.pose_attitude_sigma_rad);
    attitude_P_.template bottomRightCorner<3, 3>() =
        Mat3<T>::Identity() * math::square(params_.gyro_bias_initial_sigma_rad_s);
    for (Mat3<T>& P : translation_P_) {
      P.setZero();
      P(0, 0) = math::square(params_.pose_position_sigma_m);
      P(1, 1) = math::square(params_.initial_velocity_sigma_m_s);
      P(2, 2) = math::square(params_.accel_bias_initial_sigma_m_s2);
    }
    initialized_ = true;
    last_accepted_tick_ = tick_;
    ++counters_.fixes_used;
    return true;
  }

  /// One strapdown step over [t_j, t_j + dt] from the samples at its two ends (trapezoidal
  /// mean rate and specific force; the force rotated with the attitude at mid-step), the
  /// state's own biases removed.
  void propagate_strapdown(const BufferedImu& start, const BufferedImu& end, Vec4<T>& q, Vec3<T>& p,
                           Vec3<T>& v) const {
    const T dt = params_.dt_s;
    const Vec3<T> theta = (T(0.5) * (start.gyro_rad_s + end.gyro_rad_s) - gyro_bias_) * dt;
    const Vec3<T> f = T(0.5) * (start.specific_force_m_s2 + end.specific_force_m_s2);
    // a = R_mid f + g e_z - b_a, R_mid = R (I + [theta/2 x]): specific force to the inertial
    // kinematic acceleration (z down).
    Vec3<T> a = rotation(q) * (f + T(0.5) * theta.cross(f)) - accel_bias_;
    a[2] += params_.gravity_m_s2;
    p += v * dt + a * (T(0.5) * dt * dt);
    v += a * dt;
    q = rotate_by(q, theta);
  }

  void propagate_fusion(const BufferedImu& start, const BufferedImu& end) {
    const T dt = params_.dt_s;
    const Vec3<T> omega = T(0.5) * (start.gyro_rad_s + end.gyro_rad_s) - gyro_bias_;
    const Vec3<T> specific_force = T(0.5) * (start.specific_force_m_s2 + end.specific_force_m_s2);
    propagate_strapdown(start, end, q_, p_, v_);
    // Attitude error: dtheta' = -[omega x] dtheta - db_g + n_g, db_g' = n_b; Phi by blocks.
    const Mat3<T> A = Mat3<T>::Identity() - skew(omega) * dt;
    const Mat3<T> P11 = attitude_P_.template topLeftCorner<3, 3>();
    const Mat3<T> P12 = attitude_P_.template topRightCorner<3, 3>();
    const Mat3<T> P22 = attitude_P_.template bottomRightCorner<3, 3>();
    const Mat3<T> AP12 = A * P12;
    Mat3<T> n11 = A * P11 * A.transpose() - dt * (AP12 + AP12.transpose()) + (dt * dt) * P22;
    // Gyro white noise, plus the unmodelled scale-factor and cross-axis errors as white noise
    // of the equivalent density (sigma_s |omega|)^2 2 tau_s (docs/estimation.md, "Tuning").
    const T q_gyro = (math::square(params_.gyro_noise_density) +
                      math::square(params_.gyro_scale_error_sigma) * omega.squaredNorm() * T(2) *
                          params_.gyro_scale_error_correlation_s) *
                     dt;
    n11.diagonal().array() += q_gyro;
    const Mat3<T> n12 = AP12 - dt * P22;
    Mat3<T> n22 = P22;
    n22.diagonal().array() += math::square(params_.gyro_bias_random_walk) * dt;
    attitude_P_.template topLeftCorner<3, 3>() = T(0.5) * (n11 + n11.transpose());
    attitude_P_.template topRightCorner<3, 3>() = n12;
    attitude_P_.template bottomLeftCorner<3, 3>() = n12.transpose();
    attitude_P_.template bottomRightCorner<3, 3>() = n22;
    // Translation, per axis: x = (p, v, b_a), Phi = [1 dt -dt^2/2; 0 1 -dt; 0 0 1].
    // The attitude error enters the acceleration as R (dtheta x f) = -R [f x] dtheta: per
    // inertial axis a variance diag(M P_theta M^T), M = R [f x], taken as white noise of the
    // equivalent density (that variance times 2 tau, tau its correlation time).
    const Mat3<T> M = rotation(q_) * skew(specific_force);
    const Vec3<T> accel_error_var = (M * P11 * M.transpose()).diagonal();
    const T q_accel = math::square(params_.accel_noise_density);
    const T coupling = T(2) * params_.attitude_error_correlation_s;
    const T q_b = (math::square(params_.accel_bias_random_walk) +
                   omega.squaredNorm() * math::square(params_.accel_body_bias_sigma_m_s2)) *
                  dt;
    Mat3<T> phi = Mat3<T>::Identity();
    phi(0, 1) = dt;
    phi(0, 2) = T(-0.5) * dt * dt;
    phi(1, 2) = -dt;
    for (int i = 0; i < 3; ++i) {
      Mat3<T>& P = translation_P_[static_cast<std::size_t>(i)];
      Mat3<T> n = phi * P * phi.transpose();
      n(1, 1) += (q_accel + accel_error_var[i] * coupling) * dt;
      n(2, 2) += q_b;
      P = T(0.5) * (n + n.transpose());
    }
  }

  bool correct(const PoseFix<T>& fix) {
    if (!fix_finite(fix)) {
      ++counters_.pose_invalid;
      return false;
    }
    const bool att = correct_attitude(quaternion_of(fix));
    const bool pos = correct_position(fix);
    if (att || pos) {
      last_accepted_tick_ = tick_;
      ++counters_.fixes_used;
    }
    return att || pos;
  }

  bool correct_attitude(const Vec4<T>& q_fix) {
    // Innovation: the rotation vector (small angle) from the estimate to the fix, body axes.
    Vec4<T> d = multiply(Vec4<T>(q_[0], -q_[1], -q_[2], -q_[3]), q_fix);
    if (d[0] < T(0)) d = -d;
    const Vec3<T> r = T(2) * d.template tail<3>();
    Mat3<T> S = attitude_P_.template topLeftCorner<3, 3>();
    S.diagonal().array() += math::square(params_.pose_attitude_sigma_rad);
    const Mat3<T> S_inv = S.inverse();
    const T nis = r.dot(S_inv * r);
    if (!(nis <= params_.attitude_gate_chi2)) {
      ++counters_.attitude_gated;
      if (++attitude_rejections_ < params_.reset_after_rejections) return false;
      // Persistently refused: the fix is right and the estimate is not; re-anchor on it.
      ++counters_.attitude_resets;
      attitude_rejections_ = 0;
      q_ = q_fix;
      attitude_P_.template topLeftCorner<3, 3>() =
          Mat3<T>::Identity() * math::square(params_.pose_attitude_sigma_rad);
      attitude_P_.template topRightCorner<3, 3>().setZero();
      attitude_P_.template bottomLeftCorner<3, 3>().setZero();
      attitude_updated_ = true;
      return true;
    }
    attitude_rejections_ = 0;
    const Eigen::Matrix<T, 6, 3> PHt = attitude_P_.template leftCols<3>();
    const Eigen::Matrix<T, 6, 3> K = PHt * S_inv;
    const Eigen::Matrix<T, 6, 1> dx = K * r;
    q_ = rotate_by(q_, dx.template head<3>());
    gyro_bias_ += dx.template tail<3>();
    const Mat6 P = attitude_P_ - K * PHt.transpose();
    attitude_P_ = T(0.5) * (P + P.transpose());
    attitude_updated_ = true;
    return true;
  }

  bool correct_position(const PoseFix<T>& fix) {
    T nis = T(0);
    for (int i = 0; i < 3; ++i) {
      position_innovation_[i] = fix.position_m[static_cast<std::size_t>(i)] - p_[i];
      position_innovation_var_[i] = translation_P_[static_cast<std::size_t>(i)](0, 0) + math::square(params_.pose_position_sigma_m);
      nis += math::square(position_innovation_[i]) / position_innovation_var_[i];
    }
    if (!(nis <= params_.position_gate_chi2)) {
      ++counters_.position_gated;
      if (++position_rejections_ < params_.reset_after_rejections) return false;
      ++counters_.position_resets;
      position_rejections_ = 0;
      for (int i = 0; i < 3; ++i) {
        p_[i] = fix.position_m[static_cast<std::size_t>(i)];
        Mat3<T>& P = translation_P_[static_cast<std::size_t>(i)];
        P.row(0).setZero();
        P.col(0).setZero();
        P(0, 0) = math::square(params_.pose_position_sigma_m);
        P(1, 1) += math::square(params_.initial_velocity_sigma_m_s);
      }
      position_updated_ = true;
      return true;
    }
    position_rejections_ = 0;
    for (int i = 0; i < 3; ++i) {
      Mat3<T>& P = translation_P_[static_cast<std::size_t>(i)];
      const Vec3<T> ph = P.col(0);
      const Vec3<T> k = ph / position_innovation_var_[i];
      p_[i] += k[0] * position_innovation_[i];
      v_[i] += k[1] * position_innovation_[i];
      accel_bias_[i] += k[2] * position_innovation_[i];
      const Mat3<T> n = P - k * ph.transpose();
      P = T(0.5) * (n + n.transpose());
    }
    position_updated_ = true;
    return true;
  }

  /// The output: the fusion state carried through the `lag` samples since the horizon.
  void replay_output(std::size_t lag) {
    output_q_ = q_;
    output_p_ = p_;
    output_v_ = v_;
    const std::size_t n = lag + 1 < buffer_count_ ? lag : buffer_count_ - 1;
    for (std::size_t age = n; age > 0; --age) {
      propagate_strapdown(buffered(age), buffered(age - 1), output_q_, output_p_, output_v_);
    }
  }

  VehicleState<T> estimate(const ImuSample<T>& imu) const {
    VehicleState<T> s;
    if (!initialized_) {
      const T nan = std::numeric_limits<T>::quiet_NaN();
      s.position_m.fill(nan);
      s.velocity_m_s.fill(nan);
      s.euler_rad.fill(nan);
      s.body_rate_rad_s.fill(nan);
      return s;
    }
    const Vec3<T> euler = euler_from_quaternion(output_q_);
    for (std::size_t i = 0; i < 3; ++i) {
      const int j = static_cast<int>(i);
      s.position_m[i] = output_p_[j];
      s.velocity_m_s[i] = output_v_[j];
      s.euler_rad[i] = euler[j];
      s.body_rate_rad_s[i] = imu.gyro_rad_s[i] - gyro_bias_[j];
    }
    return s;
  }

  static constexpr std::size_t kBufferSize = kMaxDelayTicks + 2;

  Params params_{};
  bool initialized_ = false;
  // Fusion horizon.
  Vec4<T> q_ = Vec4<T>(T(1), T(0), T(0), T(0));
  Vec3<T> gyro_bias_ = Vec3<T>::Zero();
  Vec3<T> p_ = Vec3<T>::Zero();
  Vec3<T> v_ = Vec3<T>::Zero();
  Vec3<T> accel_bias_ = Vec3<T>::Zero();
  Mat6 attitude_P_ = Mat6::Identity();
  std::array<Mat3<T>, 3> translation_P_{Mat3<T>::Identity(), Mat3<T>::Identity(), Mat3<T>::Identity()};
  // Present time.
  Vec4<T> output_q_ = Vec4<T>(T(1), T(0), T(0), T(0));
  Vec3<T> output_p_ = Vec3<T>::Zero();
  Vec3<T> output_v_ = Vec3<T>::Zero();
  // IMU buffer (kBufferSize newest samples) and bookkeeping.
  std::array<BufferedImu, kBufferSize> buffer_{};
  std::size_t buffer_count_ = 0;
  std::size_t buffer_head_ = 0;
  ImuSample<T> last_good_imu_{};
  bool have_good_imu_ = false;
  std::uint64_t tick_ = 0;
  std::uint64_t last_accepted_tick_ = 0;
  std::uint32_t position_rejections_ = 0;
  std::uint32_t attitude_rejections_ = 0;
  Counters counters_{};
  Health health_{};
  bool position_updated_ = false;
  bool attitude_updated_ = false;
  Vec3<T> position_innovation_ = Vec3<T>::Zero();
  Vec3<T> position_innovation_var_ = Vec3<T>::Zero();
};

}  // namespace fc

// Compiled once in fc_core (core_instantiations.cpp; why: firmware/CMakeLists.txt).
#if defined(FC_EXTERN_CORE_INSTANTIATIONS)
namespace fc {
extern template class InertialNavigationFilter<float>;
extern template class InertialNavigationFilter<double>;
}  // namespace fc
#endif
