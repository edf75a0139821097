// Faults injected at chosen times (docs/plant-realism.md, "Faults"): on what the controller
// measures (a one-sample glitch, a dropout during which every sample is invalid) and on
// the vehicle itself (a velocity kick).
#pragma once

#include <array>

namespace sil {

struct FaultSchedule {
  double glitch_time_s = -1.0;                     ///< < 0: none
  std::array<double, 3> glitch_position_m{0.5, 0.5, 0.5};  ///< added to one position sample
  double dropout_start_s = -1.0;                   ///< < 0: none
  double dropout_length_s = 0.0;                   ///< samples are NaN over [start, start + length)
  double kick_time_s = -1.0;                       ///< < 0: none
  std::array<double, 3> kick_m_s{0.5, 0.0, 0.0};   ///< velocity change applied to the vehicle
};

}  // namespace sil
