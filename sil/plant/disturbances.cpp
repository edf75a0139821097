#include "sil/plant/disturbances.hpp"

#include <cmath>
#include <cstddef>

namespace sil {

std::array<double, 3> disturbance_force_N(const DisturbanceConfig& config, double time_s) {
  std::array<double, 3> force{};
  if (!config.enabled) {
    return force;
  }
  // Paper, "Simulation Setup": F_d = (-1.6, 1.6, -0.8) sin(0.3 pi t), in N.
  const double s = std::sin(config.force_frequency_scale * kForceDisturbanceFrequency_rad_s * time_s);
  for (std::size_t i = 0; i < 3; ++i) {
    force[i] = config.force_scale * kForceDisturbanceAmplitude_N[i] * s;
  }
  return force;
}

std::array<double, 3> disturbance_torque_term(const DisturbanceConfig& config,
                                              const std::array<double, 3>& inertia_kg_m2,
                                              double time_s) {
  std::array<double, 3> term{};
  if (!config.enabled) {
    return term;
  }
  // Paper, "Simulation Setup": tau_d = (-Ix, -Iy, -2 Iz) sin(0.2 pi t), with the plant's
  // own (perturbed) inertias.
  const double s = std::sin(config.torque_frequency_scale * kTorqueDisturbanceFrequency_rad_s * time_s);
  for (std::size_t i = 0; i < 3; ++i) {
    term[i] = config.torque_scale * kTorqueDisturbancePerInertia[i] * inertia_kg_m2[i] * s;
  }
  return term;
}

std::array<double, 3> disturbance_torque_N_m(const DisturbanceConfig& config,
                                             const std::array<double, 3>& inertia_kg_m2,
                                             double time_s) {
  std::array<double, 3> torque = disturbance_torque_term(config, inertia_kg_m2, time_s);
  if (config.torque_reading == TorqueDisturbanceReading::kAngularAcceleration) {
    // Printed reading: the term is an angular acceleration added after the 1/I bracket;
    // the torque that would produce it is I times it.
    for (std::size_t i = 0; i < 3; ++i) {
      torque[i] *= inertia_kg_m2[i];
    }
  }
  return torque;
}

std::array<double, 3> disturbance_angular_acceleration_rad_s2(
    const DisturbanceConfig& config, const std::array<double, 3>& inertia_kg_m2,
    double time_s) {
  std::array<double, 3> accel = disturbance_torque_term(config, inertia_kg_m2, time_s);
  if (config.torque_reading == TorqueDisturbanceReading::kTorque) {
    // Torque reading (ERRATA default): the term enters inside I^-1 (tau + tau_d - ...), so
    // its contribution to omega_dot is tau_d / I.
    for (std::size_t i = 0; i < 3; ++i) {
      accel[i] /= inertia_kg_m2[i];
    }
  }
  return accel;
}

}  // namespace sil
