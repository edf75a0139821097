// One factor at a time: from the base vehicle's value outward in steps, per controller x
// configuration and direction, until the envelope breaks (the first step with a violation)
// and on until the vehicle tumbles, or the factor's limit.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sil/campaign/campaign_results.hpp"
#include "sil/campaign/sweep_factors.hpp"

namespace sil::campaign {

/// The vehicle a sweep starts from: `ideal`, the paper's experiment; `realistic`, mocap
/// sensing (seeded with the campaign seed) and the typical 20 ms rotor lag, all else nominal.
FlightSpec sweep_base_spec(const CampaignSpec& campaign, fc::PositionLawKind controller, ControllerProfile config);

struct SweepStep {
  double value = 0.0;
  FlightOutcome outcome{};
};

struct SweepWalk {
  std::size_t controller = 0;  ///< index into the campaign's controllers
  std::size_t config = 0;      ///< index into its configs
  int direction = 1;           ///< +1 up, -1 down
  std::vector<SweepStep> steps;
  std::optional<double> breaks_at;  ///< first value with an envelope violation (or a non-finite run)
  std::optional<double> tumbles_at; ///< first value at which it tumbled (or went non-finite)
  bool ended = false;               ///< a step's value was refused by the factor's option
};

struct SweepResult {
  const SweepFactor* factor = nullptr;
  double nominal = 0.0;
  std::vector<SweepWalk> walks;
};

SweepResult run_sweep(const CampaignSpec& campaign, const SweepFactor& factor, unsigned jobs);

bool write_sweep_json(const std::string& path, const CampaignSpec& campaign, const SweepResult& result);
void print_sweep_table(const CampaignSpec& campaign, const SweepResult& result);

}  // namespace sil::campaign
