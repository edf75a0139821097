// The factors a one-factor-at-a-time sweep can vary (docs/campaign.md, "Sweeps"): each
// from its nominal value outward, in fixed steps (or by a fixed ratio), in one or both
// directions, up to a limit where the sweep gives up.
#pragma once

#include <string_view>
#include <vector>

#include "sil/experiment/flight_spec.hpp"

namespace sil::campaign {

struct SweepFactor {
  const char* name;  ///< as given to --sweep
  const char* unit;
  double (*nominal)(const FlightSpec& base);  ///< the base vehicle's value (sweep_base_spec)
  double step;       ///< added per step, or the ratio per step when geometric
  bool geometric;
  bool both_directions;  ///< false: upward only
  double low_limit;
  double high_limit;
  /// Sets the factor in a spec through the same options helix_experiment takes, so that
  /// the sweep's command lines reproduce each step; false if the option refuses the value
  /// (the spec is then left as it was).
  bool (*apply)(FlightSpec& spec, double value);
};

const std::vector<SweepFactor>& sweep_factors();
const SweepFactor* find_sweep_factor(std::string_view name);

/// The value of the n-th step from nominal in a direction (+1 up, -1 down).
double sweep_value(const SweepFactor& factor, double nominal, int direction, int n);

}  // namespace sil::campaign
