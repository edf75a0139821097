// A seeded flight for the estimator's tests: the flight configuration flies the plant on
// the TRUE state (so what is judged is the estimator, not the loop it would close), while
// the estimator runs beside it on the plant's raw IMU and pose fix. Every tick's truth, the
// estimate and the fusion horizon's state and covariance are kept for the statistics.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "firmware/app/flight_controller.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "firmware/guidance/reference_trajectory.hpp"
#include "sil/plant/inertial_sensor_models.hpp"
#include "sil/plant/quadrotor_plant.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace fc::estimation_test {

using Filter = InertialNavigationFilter<double>;

struct TickRecord {
  VehicleState<double> truth;     ///< at this tick
  VehicleState<double> estimate;  ///< the filter's output at this tick
  Vec4<double> output_q;
  std::array<double, 3> true_gyro_bias{};
  // The fusion horizon (this tick minus the configured latency).
  Vec4<double> fusion_q;
  Vec3<double> fusion_p, fusion_v, gyro_bias;
  Filter::Mat6 attitude_P;
  std::array<Mat3<double>, 3> translation_P;
  bool position_updated = false;
  Vec3<double> position_innovation, position_innovation_var;
};

struct FlightRecord {
  std::vector<TickRecord> ticks;
  Filter::Counters counters;
  std::size_t latency_ticks = 0;
};

inline Filter::Params default_filter_params(const sil::VehicleScenario& s) {
  Filter::Params p{};
  p.pose_latency_ticks = static_cast<std::size_t>(std::llround(s.pose.latency_s / 1e-3));
  return p;
}

/// reference: hover or the paper's helix; duration in s.
inline FlightRecord fly_with_estimator(const sil::VehicleScenario& scenario, const Filter::Params& filter_params,
                                       ReferenceKind reference, double duration_s) {
  auto controller = std::make_unique<FlightController<double>>();
  FlightControllerConfig<double> config = FlightControllerConfig<double>::flight();
  config.set_decay_rates(FlightControllerConfig<double>::kFeasibleDecayRates);
  controller->configure(config);
  const VehicleState<double> start = sil::QuadrotorPlant::paper_initial_state();
  ReferenceTrajectory<double> ref;
  ReferenceTrajectory<double>::Params rp{};
  rp.kind = reference;
  rp.start_position_m = Vec3<double>(start.position_m[0], start.position_m[1], start.position_m[2]);
  ref.configure(rp);
  sil::VehicleSimulation vehicle(scenario, start);
  auto filter = std::make_unique<Filter>();
  filter->configure(filter_params);
  FlightRecord rec;
  rec.latency_ticks = filter_params.pose_latency_ticks;
  const auto ticks = static_cast<std::uint64_t>(std::llround(duration_s / 1e-3));
  rec.ticks.reserve(ticks);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const VehicleState<double> truth = vehicle.truth();
    TickRecord r;
    r.truth = truth;
    r.estimate = filter->update(vehicle.imu_sample(), vehicle.pose_fix());
    r.output_q = filter->output_attitude_wxyz();
    r.true_gyro_bias = vehicle.imu_model().gyro_bias_rad_s();
    r.fusion_q = filter->fusion_attitude_wxyz();
    r.fusion_p = filter->fusion_position_m();
    r.fusion_v = filter->fusion_velocity_m_s();
    r.gyro_bias = filter->gyro_bias_rad_s();
    r.attitude_P = filter->attitude_covariance();
    for (std::size_t i = 0; i < 3; ++i) r.translation_P[i] = filter->translation_covariance(i);
    r.position_updated = filter->position_updated();
    r.position_innovation = filter->position_innovation_m();
    r.position_innovation_var = filter->position_innovation_variance_m2();
    rec.ticks.push_back(r);
    const RotorCommand<double> cmd = controller->tick(truth, ref.sample(static_cast<double>(k) * 1e-3));
    vehicle.step(cmd);
  }
  rec.counters = filter->counters();
  return rec;
}

inline Vec4<double> quaternion(const VehicleState<double>& s) {
  const std::array<double, 4> q = sil::quaternion_from_euler(s.euler_rad);
  return Vec4<double>(q[0], q[1], q[2], q[3]);
}

/// Rotation vector of q_est^-1 q_true (body axes): the MEKF's attitude error convention.
inline Vec3<double> attitude_error(const Vec4<double>& q_est, const Vec4<double>& q_true) {
  Vec4<double> d = Filter::multiply(Vec4<double>(q_est[0], -q_est[1], -q_est[2], -q_est[3]), q_true);
  if (d[0] < 0.0) d = -d;
  return 2.0 * d.tail<3>();
}

/// Wilson-Hilferty quantile of the chi-square distribution with k degrees of freedom at the
/// standard-normal quantile z (accurate to well under 1 % for k >= 10).
inline double chi_square_quantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  const double t = 1.0 - c + z * std::sqrt(c);
  return k * t * t * t;
}

}  // namespace fc::estimation_test
