// The campaign's outputs (schema in docs/campaign.md): summary.json (statistics per
// controller and configuration, then one record per draw), the CSV (one row per draw x
// controller x configuration) and timing.json. summary.json and the CSV hold no wall time,
// so the same seed writes them byte for byte again.
#pragma once

#include <string>

#include "sil/campaign/campaign_results.hpp"

namespace sil::campaign {

bool write_summary_json(const std::string& path, const CampaignResults& results);
bool write_flights_csv(const std::string& path, const CampaignResults& results);

struct CampaignTiming {
  double wall_s = 0.0;
  std::size_t flights = 0;
  unsigned jobs = 1;
  double flight_wall_sum_s = 0.0;  ///< sum of each flight's own wall time (CPU-bound: ~ CPU time)
};
bool write_timing_json(const std::string& path, const CampaignSpec& spec, const CampaignTiming& timing);

/// The statistics as a terminal table.
void print_statistics_table(const CampaignResults& results);

}  // namespace sil::campaign
