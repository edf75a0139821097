#include "sil/plant/quadrotor_plant.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace {
// The host build throws (tests check it); the emulated Cortex-M images are built without
// exceptions, where a misuse of the plant stops the run instead.
[[noreturn]] void fail_invalid_argument(const char* what) {
#if defined(__cpp_exceptions)
  throw std::invalid_argument(what);
#else
  (void)what;
  __builtin_trap();  // not abort(): newlib's abort() pulls in signal() and malloc
#endif
}
}  // namespace

namespace sil {
namespace {

// Packed state: [x y z | x_dot y_dot z_dot | phi theta psi | omega_x omega_y omega_z].
using StateVector = Eigen::Matrix<double, 12, 1>;
constexpr Eigen::Index kPos = 0;
constexpr Eigen::Index kVel = 3;
constexpr Eigen::Index kEuler = 6;
constexpr Eigen::Index kRate = 9;
static_assert(QuadrotorPlant::kStateSize == 12);

// Total lift and body torques of the four rotors (paper, Eq. 1). They depend only on the
// held rotor command, so they are computed once per advance() rather than per RK4 stage.
struct RotorLoads {
  double lift_N = 0.0;
  Eigen::Vector3d torque_N_m = Eigen::Vector3d::Zero();  // tau_phi, tau_theta, tau_psi
  std::array<double, 3> external_force_N{};               // wind, held like the rotors
};

RotorLoads rotor_loads(const PlantParams& p, double lift_coeff_N_s2, const fc::RotorCommand<double>& command) {
  const auto& w = command.rotor_speed_rad_s;
  const double w1 = w[0] * w[0];
  const double w2 = w[1] * w[1];
  const double w3 = w[2] * w[2];
  const double w4 = w[3] * w[3];
  RotorLoads loads;
  // Eq. 1: Y_L = C_L (w1^2 + w2^2 + w3^2 + w4^2), along -Z_b (the body z axis points down).
  loads.lift_N = lift_coeff_N_s2 * (w1 + w2 + w3 + w4);
  // Eq. 1: tau_phi = r C_L (w2^2 - w4^2): rotors 2 and 4 sit on the body y axis.
  loads.torque_N_m.x() = p.arm_length_m * lift_coeff_N_s2 * (w2 - w4);
  // Eq. 1: tau_theta = r C_L (-w1^2 + w3^2): rotors 1 and 3 sit on the body x axis.
  loads.torque_N_m.y() = p.arm_length_m * lift_coeff_N_s2 * (w3 - w1);
  // Eq. 1: tau_psi = b (w1^2 - w2^2 + w3^2 - w4^2): rotors 1, 3 and 2, 4 spin in opposite
  // directions, so their reaction torques have opposite signs. Battery sag lowers the
  // rotors' speed for a given command alike, so b decays with C_L.
  loads.torque_N_m.z() = p.yaw_torque_coeff_N_m_s2 * (lift_coeff_N_s2 / p.lift_coeff_N_s2) * (w1 - w2 + w3 - w4);
  return loads;
}

// Position dynamics (paper, "Position dynamics"): thrust along -Z_b rotated into the
// inertial frame, linear drag -eta v, gravity +g along z (z down), disturbance F_d.
Eigen::Vector3d translational_acceleration(const PlantParams& p, const DisturbanceConfig& d,
                                           const RotorLoads& loads, double t,
                                           const StateVector& x) {
  const double phi = x(kEuler + 0);
  const double theta = x(kEuler + 1);
  const double psi = x(kEuler + 2);
  const double s_phi = std::sin(phi);
  const double c_phi = std::cos(phi);
  const double s_theta = std::sin(theta);
  const double c_theta = std::cos(theta);
  const double s_psi = std::sin(psi);
  const double c_psi = std::cos(psi);

  const std::array<double, 3> f_d = disturbance_force_N(d, t);
  const double m = p.mass_kg;
  const double lift_per_mass = loads.lift_N / m;
  const double eta_per_mass = p.drag_coeff_kg_s / m;

  Eigen::Vector3d a;
  // The bracketed factors are the third column of R = Rz(psi) Ry(theta) Rx(phi), i.e. the
  // body z axis in the inertial frame; the lift pushes against it.
  a.x() = -lift_per_mass * (c_phi * s_theta * c_psi + s_phi * s_psi) -
          eta_per_mass * x(kVel + 0) + (f_d[0] + loads.external_force_N[0]) / m;
  a.y() = -lift_per_mass * (c_phi * s_theta * s_psi - s_phi * c_psi) -
          eta_per_mass * x(kVel + 1) + (f_d[1] + loads.external_force_N[1]) / m;
  // z points down, so gravity enters with + sign.
  a.z() = -lift_per_mass * c_phi * c_theta + p.gravity_m_s2 - eta_per_mass * x(kVel + 2) +
          (f_d[2] + loads.external_force_N[2]) / m;
  return a;
}

// Right-hand side of the paper's 6-DOF model at time t, for the held rotor loads.
StateVector derivative(const PlantParams& p, const DisturbanceConfig& d,
                       const RotorLoads& loads, double t, const StateVector& x) {
  StateVector dx;

  // Position kinematics: the state carries the inertial velocity directly.
  dx.segment<3>(kPos) = x.segment<3>(kVel);
  dx.segment<3>(kVel) = translational_acceleration(p, d, loads, t, x);

  // Attitude kinematics (paper, "Attitude kinematics"): Euler-angle rates from body
  // rates, Theta_dot = W(phi, theta) Omega. Singular at theta = +-pi/2, as the model is.
  const double phi = x(kEuler + 0);
  const double theta = x(kEuler + 1);
  const double s_phi = std::sin(phi);
  const double c_phi = std::cos(phi);
  const double c_theta = std::cos(theta);
  const double t_theta = std::tan(theta);
  const double wx = x(kRate + 0);
  const double wy = x(kRate + 1);
  const double wz = x(kRate + 2);
  dx(kEuler + 0) = wx + wy * s_phi * t_theta + wz * c_phi * t_theta;
  dx(kEuler + 1) = wy * c_phi - wz * s_phi;
  dx(kEuler + 2) = (wy * s_phi + wz * c_phi) / c_theta;

  // Attitude dynamics (paper, "Attitude dynamics"), Euler's equations for a diagonal
  // inertia: I Omega_dot = tau - Omega x (I Omega); the (I_j - I_k) w_j w_k terms are the
  // components of -Omega x (I Omega).
  const double ix = p.inertia_kg_m2[0];
  const double iy = p.inertia_kg_m2[1];
  const double iz = p.inertia_kg_m2[2];
  Eigen::Vector3d bracket;  // tau - Omega x (I Omega), N m
  bracket.x() = (iy - iz) * wy * wz + loads.torque_N_m.x();
  bracket.y() = (iz - ix) * wx * wz + loads.torque_N_m.y();
  bracket.z() = (ix - iy) * wy * wx + loads.torque_N_m.z();

  const std::array<double, 3> tau_d = disturbance_torque_term(d, p.inertia_kg_m2, t);
  if (d.torque_reading == TorqueDisturbanceReading::kTorque) {
    // ERRATA default: tau_d is a torque (N m) inside the bracket,
    // omega_dot = I^-1 (tau + tau_d - Omega x (I Omega)).
    dx(kRate + 0) = (bracket.x() + tau_d[0]) / ix;
    dx(kRate + 1) = (bracket.y() + tau_d[1]) / iy;
    dx(kRate + 2) = (bracket.z() + tau_d[2]) / iz;
  } else {
    // As printed: tau_d added after the 1/I bracket, i.e. as an angular acceleration.
    dx(kRate + 0) = bracket.x() / ix + tau_d[0];
    dx(kRate + 1) = bracket.y() / iy + tau_d[1];
    dx(kRate + 2) = bracket.z() / iz + tau_d[2];
  }
  return dx;
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

QuadrotorPlant::QuadrotorPlant(const PlantParams& params, const DisturbanceConfig& disturbances,
                               double max_step_s)
    : params_(params), disturbances_(disturbances), max_step_s_(max_step_s) {
  const bool inertia_ok = std::all_of(params.inertia_kg_m2.begin(), params.inertia_kg_m2.end(),
                                      positive_finite);
  if (!positive_finite(params.mass_kg) || !inertia_ok ||
      !positive_finite(params.lift_coeff_N_s2) ||
      !positive_finite(params.rotor_speed_max_rad_s) || !positive_finite(max_step_s) ||
      !std::isfinite(params.drag_coeff_kg_s) || params.drag_coeff_kg_s < 0.0 ||
      !std::isfinite(params.yaw_torque_coeff_N_m_s2) || !std::isfinite(params.arm_length_m) ||
      !std::isfinite(params.gravity_m_s2) || !std::isfinite(params.rotor_time_constant_s) ||
      params.rotor_time_constant_s < 0.0 || !std::isfinite(params.rotor_accel_limit_rad_s2) ||
      params.rotor_accel_limit_rad_s2 < 0.0 || !std::isfinite(params.lift_decay_per_s) ||
      params.lift_decay_per_s < 0.0) {
    fail_invalid_argument("QuadrotorPlant: non-physical parameters or step");
  }
  reset(fc::VehicleState<double>{}, 0.0);
}

void QuadrotorPlant::reset(const fc::VehicleState<double>& initial, double time_s) {
  for (std::size_t i = 0; i < 3; ++i) {
    x_[0 + i] = initial.position_m[i];
    x_[3 + i] = initial.velocity_m_s[i];
    x_[6 + i] = initial.euler_rad[i];
    x_[9 + i] = initial.body_rate_rad_s[i];
  }
  time_s_ = time_s;
  applied_ = fc::RotorCommand<double>{};  // rotors stopped until the first command
  rotor_speed_ = applied_;
  external_force_N_ = {};
  rejected_count_ = 0;
  clamped_count_ = 0;
}

void QuadrotorPlant::set_rotor_speeds(const fc::RotorCommand<double>& command) {
  const double w_max = params_.rotor_speed_max_rad_s;
  for (std::size_t i = 0; i < fc::kRotorCount; ++i) {
    const double w = command.rotor_speed_rad_s[i];
    double applied = w;
    if (std::isnan(w)) {
      // A NaN command carries no speed: the motor controller would stop the rotor.
      applied = 0.0;
      ++rejected_count_;
    } else if (w < 0.0 || w > w_max) {
      // A real motor neither reverses (the model's lift is C_L w^2 >= 0 only for w >= 0
      // spinning the right way) nor exceeds its top speed. -inf / +inf land on 0 / max.
      applied = std::clamp(w, 0.0, w_max);
      ++clamped_count_;
    }
    applied_.rotor_speed_rad_s[i] = applied;
  }
  if (!has_rotor_dynamics()) rotor_speed_ = applied_;
}

void QuadrotorPlant::spin_rotors_at(const fc::RotorCommand<double>& speeds) {
  set_rotor_speeds(speeds);
  rotor_speed_ = applied_;
}

void QuadrotorPlant::set_external_force_N(const std::array<double, 3>& force_N) {
  for (std::size_t i = 0; i < 3; ++i) external_force_N_[i] = std::isfinite(force_N[i]) ? force_N[i] : 0.0;
}

void QuadrotorPlant::apply_velocity_change(const std::array<double, 3>& delta_v_m_s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::isfinite(delta_v_m_s[i])) x_[3 + i] += delta_v_m_s[i];
  }
}

bool QuadrotorPlant::rest_on_ground(double ground_z_m) {
  // Packed state: position 0..2, velocity 3..5, Euler angles 6..8, body rates 9..11.
  if (!(x_[2] >= ground_z_m) || x_[5] < 0.0) return false;  // above it, or climbing off it
  x_[2] = ground_z_m;
  x_[3] = x_[4] = x_[5] = 0.0;
  x_[6] = x_[7] = 0.0;
  x_[9] = x_[10] = x_[11] = 0.0;
  return true;
}

bool QuadrotorPlant::has_rotor_dynamics() const {
  return params_.rotor_time_constant_s > 0.0 || params_.rotor_accel_limit_rad_s2 > 0.0;
}

double QuadrotorPlant::lift_coeff_at(double time_s) const {
  // Linear sag, floored so a long run with a large rate never reverses the lift.
  const double factor = std::max(0.05, 1.0 - params_.lift_decay_per_s * time_s);
  return params_.lift_decay_per_s > 0.0 ? params_.lift_coeff_N_s2 * factor : params_.lift_coeff_N_s2;
}

void QuadrotorPlant::advance_rotors(double h_s) {
  // Exact discretisation of w' = (w_cmd - w) / T over h, then the acceleration bound.
  const double blend = params_.rotor_time_constant_s > 0.0 ? 1.0 - std::exp(-h_s / params_.rotor_time_constant_s) : 1.0;
  const double max_change = params_.rotor_accel_limit_rad_s2 > 0.0 ? params_.rotor_accel_limit_rad_s2 * h_s : 0.0;
  for (std::size_t i = 0; i < fc::kRotorCount; ++i) {
    double change = blend * (applied_.rotor_speed_rad_s[i] - rotor_speed_.rotor_speed_rad_s[i]);
    if (max_change > 0.0) change = std::clamp(change, -max_change, max_change);
    rotor_speed_.rotor_speed_rad_s[i] += change;
  }
}

void QuadrotorPlant::advance(double duration_s) {
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    fail_invalid_argument("QuadrotorPlant::advance: duration must be finite and >= 0");
  }
  if (duration_s == 0.0) {
    return;
  }
  // Equal steps no larger than max_step_s. The (1 - 1e-12) factor keeps an exact multiple
  // (e.g. 1 ms / 0.25 ms) from rounding up to one extra step.
  const double ratio = duration_s / max_step_s_;
  const double steps_real = std::max(1.0, std::ceil(ratio * (1.0 - 1e-12)));
  const auto steps = static_cast<std::size_t>(steps_real);
  const double h = duration_s / steps_real;

  // Zero-order hold: for ideal rotors the loads are constant over the whole advance; lagged
  // rotors move by one exact first-order step per RK4 step and hold over it (the step,
  // 0.25 ms, is far below any motor's time constant).
  const bool dynamic = has_rotor_dynamics() || params_.lift_decay_per_s > 0.0;
  RotorLoads loads = rotor_loads(params_, lift_coeff_at(time_s_), rotor_speed_);
  loads.external_force_N = external_force_N_;
  Eigen::Map<StateVector> x(x_.data());
  const double t0 = time_s_;
  for (std::size_t k = 0; k < steps; ++k) {
    // Time from the start rather than accumulated, so no drift builds up over many steps.
    const double t = t0 + static_cast<double>(k) * h;
    if (dynamic) {
      if (has_rotor_dynamics()) advance_rotors(h);
      loads = rotor_loads(params_, lift_coeff_at(t + 0.5 * h), rotor_speed_);
      loads.external_force_N = external_force_N_;
    }
    // Classic RK4 (Butcher tableau 0, 1/2, 1/2, 1; weights 1/6, 1/3, 1/3, 1/6).
    const StateVector k1 = derivative(params_, disturbances_, loads, t, x);
    const StateVector k2 =
        derivative(params_, disturbances_, loads, t + 0.5 * h, StateVector(x + 0.5 * h * k1));
    const StateVector k3 =
        derivative(params_, disturbances_, loads, t + 0.5 * h, StateVector(x + 0.5 * h * k2));
    const StateVector k4 =
        derivative(params_, disturbances_, loads, t + h, StateVector(x + h * k3));
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  time_s_ = t0 + duration_s;
}

fc::VehicleState<double> QuadrotorPlant::state() const {
  fc::VehicleState<double> s;
  for (std::size_t i = 0; i < 3; ++i) {
    s.position_m[i] = x_[0 + i];
    s.velocity_m_s[i] = x_[3 + i];
    s.euler_rad[i] = x_[6 + i];
    s.body_rate_rad_s[i] = x_[9 + i];
  }
  return s;
}

double QuadrotorPlant::time_s() const { return time_s_; }

fc::RotorCommand<double> QuadrotorPlant::applied_rotor_speeds() const { return applied_; }

fc::RotorCommand<double> QuadrotorPlant::rotor_speeds() const { return rotor_speed_; }

double QuadrotorPlant::lift_coeff_N_s2() const { return lift_coeff_at(time_s_); }

std::size_t QuadrotorPlant::rejected_command_count() const { return rejected_count_; }

std::size_t QuadrotorPlant::clamped_command_count() const { return clamped_count_; }

std::array<double, 3> QuadrotorPlant::disturbance_force_N() const {
  return sil::disturbance_force_N(disturbances_, time_s_);
}

std::array<double, 3> QuadrotorPlant::disturbance_torque_N_m() const {
  return sil::disturbance_torque_N_m(disturbances_, params_.inertia_kg_m2, time_s_);
}

std::array<double, 3> QuadrotorPlant::disturbance_angular_acceleration_rad_s2() const {
  return sil::disturbance_angular_acceleration_rad_s2(disturbances_, params_.inertia_kg_m2,
                                                      time_s_);
}

std::array<double, 3> QuadrotorPlant::acceleration_m_s2() const {
  const Eigen::Map<const StateVector> x(x_.data());
  RotorLoads loads = rotor_loads(params_, lift_coeff_at(time_s_), rotor_speed_);
  loads.external_force_N = external_force_N_;
  const Eigen::Vector3d a = translational_acceleration(params_, disturbances_, loads, time_s_, x);
  return {a.x(), a.y(), a.z()};
}

const PlantParams& QuadrotorPlant::params() const { return params_; }

const DisturbanceConfig& QuadrotorPlant::disturbance_config() const { return disturbances_; }

double QuadrotorPlant::max_step_s() const { return max_step_s_; }

fc::VehicleState<double> QuadrotorPlant::paper_initial_state() {
  // Paper, "Simulation Setup", initial-condition table.
  fc::VehicleState<double> s;
  s.position_m = {-3.0, -1.0, -2.5};
  return s;
}

}  // namespace sil
