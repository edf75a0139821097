// One closed-loop flight in process: the firmware's FlightController<T> against the
// plant, 1 kHz ticks with a zero-order hold on the rotor commands, the plant integrated
// with RK4 between ticks. The plant runs in double whatever T is; the state is rounded
// to T on its way to the controller, as a float flight computer would receive it.
#pragma once

#include "sil/experiment/flight_spec.hpp"
#include "sil/experiment/run_metrics.hpp"

namespace sil {

/// Runs the flight the spec describes, writes its CSV if asked, returns its summary.
RunSummary fly(const FlightSpec& spec);

/// The envelope of a spec (the paper's rho_0 and rho_inf, the spec's decay rates).
EnvelopeSpec envelope_of(const FlightSpec& spec);

/// Window of the paper's zoomed figure, where the +-0.01 m band is judged.
inline constexpr double kWindowStart_s = 18.0;
inline constexpr double kWindowEnd_s = 22.0;
/// The second judging window: the last 10 s of the flight, whatever its reference.
inline constexpr double kFinalWindowLength_s = 10.0;

}  // namespace sil
