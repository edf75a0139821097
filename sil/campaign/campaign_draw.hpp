// The draw: campaign seed S and draw index i -> one vehicle scenario and reference, from
// the ranges of docs/campaign.md. Draw i takes its numbers from its own generator seeded
// with draw_seed(S, i), so it is the same draw whatever N, the shard or the job count.
#pragma once

#include <cstdint>
#include <string>

#include "sil/campaign/campaign_spec.hpp"
#include "sil/experiment/flight_spec.hpp"

namespace sil::campaign {

/// The references a draw chooses between (flown once the lead's --reference lands).
inline constexpr const char* kReferenceNames[4] = {"helix", "lemniscate", "hover", "waypoints"};

struct Draw {
  std::size_t index = 0;
  std::uint64_t seed = 0;  ///< draw_seed(S, index); also the scenario's (sensing, gusts) seed
  std::string reference = "helix";
  VehicleScenario scenario{};
};

/// The seed of draw i of campaign S: splitmix64-mixed, below 2^40 (helix_experiment's --seed
/// takes at most 2e12).
std::uint64_t draw_seed(std::uint64_t campaign_seed, std::size_t index);

/// Draw i of campaign S for a flight of duration_s (the wind step's time is drawn in it).
Draw draw_scenario(DrawProfile profile, std::uint64_t campaign_seed, std::size_t index, double duration_s);

/// The flight of one draw by one controller in one configuration (feasible envelope).
/// reference_applied reports whether the flight takes the draw's reference
/// (apply_scenario_option("--reference", ...) returned kTaken).
FlightSpec flight_spec_for(const CampaignSpec& campaign, const Draw& draw, fc::PositionLawKind controller,
                           ControllerProfile config, bool* reference_applied = nullptr);

/// helix_experiment's options that fly this draw in this configuration alone, for every
/// controller of the campaign.
std::string reproducing_command_line(const CampaignSpec& campaign, const Draw& draw, ControllerProfile config);

}  // namespace sil::campaign
