// What a campaign is: how many draws from which profile, seeded how, flown by which
// controllers in which configurations, and which slice of the draws this process flies.
// Everything here (and nothing else) determines the campaign's summary.json.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app/flight_controller_config.hpp"
#include "sil/experiment/flight_spec.hpp"

namespace sil::campaign {

/// Where the draws come from (docs/campaign.md, "Profiles").
enum class DrawProfile { kRealistic, kIdeal };

inline const char* draw_profile_name(DrawProfile p) { return p == DrawProfile::kRealistic ? "realistic" : "ideal"; }

/// The K-th (1-based) of N disjoint slices of the draws: draw i belongs to slice (i mod N) + 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool owns(std::size_t draw_index) const {
    return static_cast<int>(draw_index % static_cast<std::size_t>(count)) == index - 1;
  }
  bool whole() const { return count == 1; }
};

struct CampaignSpec {
  std::size_t runs = 100;
  std::uint64_t seed = 1;
  DrawProfile profile = DrawProfile::kRealistic;
  std::vector<fc::PositionLawKind> controllers{fc::kAllPositionLaws.begin(), fc::kAllPositionLaws.end()};
  std::vector<ControllerProfile> configs{ControllerProfile::kPaper, ControllerProfile::kFlight};
  Precision precision = Precision::kFloat;
  /// What every flight's controller is fed: the (sensed) truth or the onboard estimator.
  StateSource state_source = StateSource::kTruth;
  bool position_loop_deferred = false;  ///< --schedule position-deferred: the flight image's order
  double duration_s = 30.0;
  Shard shard{};
};

}  // namespace sil::campaign
