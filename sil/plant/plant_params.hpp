// Physical parameters of the simulated quadrotor (the plant), SI units in every field name.
//
// Source: the paper's "Simulation Setup" parameter table (nominal and perturbed columns).
// The arm length r, gravity g and the rotor speed limit are not given by the paper; they
// are the project's documented engineering constants (see shared/seed/ERRATA.md).
//
// The plant is the truth the controller is judged against, so it simulates the PERTURBED
// column; the controller is designed with the nominal one.
#pragma once

#include <array>

namespace sil {

struct PlantParams {
  double mass_kg = 0.0;                    ///< m
  double drag_coeff_kg_s = 0.0;            ///< eta: drag force = -eta * velocity (N per m/s)
  double lift_coeff_N_s2 = 0.0;            ///< C_L: rotor lift = C_L w^2 (w in rad/s), Eq. 1
  double yaw_torque_coeff_N_m_s2 = 0.0;    ///< b: rotor anti-torque = b w^2, Eq. 1
  std::array<double, 3> inertia_kg_m2{};   ///< diagonal inertia Ix, Iy, Iz (body axes)
  double arm_length_m = 0.0;               ///< r: rotor centre to centre of mass, Eq. 1
  double gravity_m_s2 = 0.0;               ///< g, acting along +z (z points down)
  double rotor_speed_max_rad_s = 0.0;      ///< commands are clamped to [0, this]
  // Effects the paper leaves out (docs/plant-realism.md); zero is the paper's ideal rotor.
  double rotor_time_constant_s = 0.0;      ///< first-order lag of each rotor's speed (0: ideal)
  double rotor_accel_limit_rad_s2 = 0.0;   ///< |d omega/dt| bound of each rotor (0: unbounded)
  double lift_decay_per_s = 0.0;           ///< C_L(t) = C_L (1 - this t): battery sag (>= 0)

  /// The paper's perturbed column (what the plant simulates) plus the project constants.
  static constexpr PlantParams paper_perturbed() {
    PlantParams p = with_project_constants();
    p.mass_kg = 0.8;
    p.drag_coeff_kg_s = 0.0972;              // eta, 8 % above nominal
    p.lift_coeff_N_s2 = 2.831e-5;            // C_L, 5 % below nominal
    p.yaw_torque_coeff_N_m_s2 = 2.1e-6;      // b, 5 % above nominal
    p.inertia_kg_m2 = {0.0059895, 0.0049005, 0.0117612};  // +10 %, -10 %, +8 %
    return p;
  }

  /// The paper's nominal column plus the same project constants.
  static constexpr PlantParams paper_nominal() {
    PlantParams p = with_project_constants();
    p.mass_kg = 0.8;
    p.drag_coeff_kg_s = 0.09;
    p.lift_coeff_N_s2 = 2.98e-5;
    p.yaw_torque_coeff_N_m_s2 = 2.0e-6;
    p.inertia_kg_m2 = {0.005445, 0.005445, 0.01089};
    return p;
  }

 private:
  // Constants the paper does not give (ERRATA: "a documented engineering choice").
  static constexpr PlantParams with_project_constants() {
    PlantParams p;
    p.arm_length_m = 0.2;
    p.gravity_m_s2 = 9.81;
    p.rotor_speed_max_rad_s = 500.0;
    return p;
  }
};

}  // namespace sil
