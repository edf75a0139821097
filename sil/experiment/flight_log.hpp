// The per-run CSV log (one row every `every_ticks` 1 kHz ticks). Its columns are the
// contract with tools/plot_helix.py; see docs/experiment.md.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/position_reference.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "sil/experiment/host_scalar.hpp"
#include "sil/experiment/run_metrics.hpp"

namespace sil {

class FlightLog {
 public:
  /// Which columns a process can fill: the in-process run knows the controller's status;
  /// the SIL plant knows only the truth (no attitude-command or estimate columns at all,
  /// rather than zeros; run_sil adds them from fc_node's controller log).
  enum class Columns { kTruthAndController, kTruthOnly };
  /// An empty path or every_ticks <= 0 makes a log that writes nothing.
  FlightLog(const std::string& path, int every_ticks, Columns columns = Columns::kTruthAndController);
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  template <typename T>
  void add(std::uint64_t tick, double t_s, const fc::VehicleState<double>& truth,
           const fc::PositionReference<double>& ref, const EnvelopeSpec& envelope,
           const fc::FlightControllerStatus<T>& status, const std::array<double, 4>& rotor_speed_rad_s,
           const std::array<double, 3>& disturbance_true_N) {
    if (file_ == nullptr || tick % every_ticks_ != 0) return;
    Row row{};
    row.t_s = t_s;
    for (std::size_t i = 0; i < 3; ++i) {
      const int j = static_cast<int>(i);
      row.position_m[i] = truth.position_m[i];
      row.reference_m[i] = ref.position_m[j];
      row.error_m[i] = truth.position_m[i] - ref.position_m[j];
      row.rho_m[i] = envelope.rho_m(i, t_s);
      row.euler_rad[i] = truth.euler_rad[i];
      row.euler_ref_rad[i] = to_host_double(status.attitude_command_rad[j]);
      row.body_rate_rad_s[i] = truth.body_rate_rad_s[i];
      row.disturbance_true_N[i] = disturbance_true_N[i];
      row.disturbance_est_N[i] = to_host_double(status.disturbance_force_estimate_N[j]);
    }
    row.rotor_speed_rad_s = rotor_speed_rad_s;
    write(row);
  }

 private:
  struct Row {
    double t_s;
    std::array<double, 3> position_m, reference_m, error_m, rho_m, euler_rad, euler_ref_rad, body_rate_rad_s;
    std::array<double, 4> rotor_speed_rad_s;
    std::array<double, 3> disturbance_true_N, disturbance_est_N;
  };
  void write(const Row& row);

  std::FILE* file_ = nullptr;
  std::uint64_t every_ticks_ = 1;
  Columns columns_ = Columns::kTruthAndController;
};

}  // namespace sil
