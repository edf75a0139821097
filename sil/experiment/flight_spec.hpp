// What one experiment run is: which controller, in which precision, against which
// envelope, on which plant scenario.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "firmware/app/flight_controller_config.hpp"
#include "firmware/guidance/reference_kind.hpp"
#include "sil/plant/disturbances.hpp"
#include "sil/plant/vehicle_scenario.hpp"

namespace sil {

enum class Precision { kDouble, kFloat, kFixed };  ///< kFixed: Q31.32 (docs/fixed-point.md)
enum class EnvelopeChoice { kPaper, kFeasible };
/// Which configuration of the four laws flies: the paper's, the flight configuration that
/// survives sensing noise, rotor lag and model error (docs/derivation.md, section 21), or
/// that configuration with the position observers decoupled from the attitude loop's lag
/// (FlightControllerConfig::flight_decoupled(), section 21.7).
enum class ControllerProfile { kPaper, kFlight, kFlightDecoupled };
/// What the controller flies on: the sensing chain's state (the truth, or the truth through
/// SensorModel's noisy-state profile), or the onboard estimator fed by the raw IMU and the
/// motion-capture pose fix (docs/estimation.md).
enum class StateSource { kTruth, kEstimator };

inline const char* precision_name(Precision p) {
  return p == Precision::kDouble ? "double" : (p == Precision::kFloat ? "float" : "fixed");
}
inline const char* envelope_name(EnvelopeChoice e) { return e == EnvelopeChoice::kPaper ? "paper" : "feasible"; }
inline const char* profile_name(ControllerProfile p) {
  switch (p) {
    case ControllerProfile::kPaper: return "paper";
    case ControllerProfile::kFlight: return "flight";
    case ControllerProfile::kFlightDecoupled: return "flight-decoupled";
  }
  return "paper";
}
/// The inverse of profile_name(); false (p unchanged) for any other name.
inline bool parse_profile_name(std::string_view name, ControllerProfile& p) {
  for (ControllerProfile k : {ControllerProfile::kPaper, ControllerProfile::kFlight, ControllerProfile::kFlightDecoupled}) {
    if (name == profile_name(k)) {
      p = k;
      return true;
    }
  }
  return false;
}
inline const char* state_source_name(StateSource s) { return s == StateSource::kTruth ? "truth" : "estimator"; }

struct FlightSpec {
  fc::PositionLawKind controller = fc::PositionLawKind::kPpcNdicHdo;
  Precision precision = Precision::kFloat;
  EnvelopeChoice envelope = EnvelopeChoice::kFeasible;
  std::array<double, 3> decay_rates_1_s{0.25, 0.6, 0.7};  ///< h of the chosen envelope.
  double duration_s = 30.0;
  double tilt_limit_deg = 45.0;
  double plant_step_s = 0.25e-3;
  ControllerProfile profile = ControllerProfile::kPaper;
  /// The paper's helix (fixed in space), or a reference that starts from rest where the
  /// vehicle starts (the paper's initial position, before the scenario's offset).
  fc::ReferenceKind reference = fc::ReferenceKind::kPaperHelix;
  /// The vehicle, its rotors, disturbances, wind, sensing, faults and initial offset; the
  /// default is the paper's experiment.
  VehicleScenario scenario{};
  int log_every_ticks = 5;         ///< CSV decimation (1 = every 1 kHz tick); 0 = no CSV.
  /// Pass the state and the rotor commands through the CAN protocol's encoders and
  /// decoders, as the SIL does (quantisation included, no bus): the in-process twin of
  /// the SIL flight, which it must reproduce.
  bool through_can_codec = false;
  /// With through_can_codec: the classic three-frame state transfer instead of the
  /// single-frame CAN FD one (the SIL's default).
  bool classic_state_codec = false;
  /// The flight image's order of a position tick (FlightController::tick_position_deferred():
  /// the attitude loop first, the new setpoint from the next tick) instead of tick()'s.
  bool position_loop_deferred = false;
  std::string csv_path;            ///< empty = no CSV.
  StateSource state_source = StateSource::kTruth;
  /// The pose latency the estimator compensates, ms; < 0: the pose model's own (a
  /// characterised installation). 0 with a real latency is the uncompensated comparison.
  double estimator_pose_latency_ms = -1.0;
};

}  // namespace sil
