#include "sil/campaign/campaign_runner.hpp"

#include <chrono>

#include "sil/campaign/flight_executor.hpp"

namespace sil::campaign {

CampaignResults fly_campaign(const CampaignSpec& spec, unsigned jobs, CampaignTiming& timing) {
  const auto start = std::chrono::steady_clock::now();
  CampaignResults results = empty_results(spec);
  std::vector<std::size_t> slots;
  std::vector<FlightSpec> flights;
  for (std::size_t d = 0; d < spec.runs; ++d) {
    if (!spec.shard.owns(d)) continue;
    for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
      for (std::size_t k = 0; k < spec.configs.size(); ++k) {
        slots.push_back(results.slot(d, c, k));
        flights.push_back(flight_spec_for(spec, results.draws[d], spec.controllers[c], spec.configs[k]));
      }
    }
  }
  const std::vector<RunSummary> flown = fly_all(flights, jobs, "campaign");
  timing.flight_wall_sum_s = 0.0;
  for (std::size_t i = 0; i < flown.size(); ++i) {
    results.flights[slots[i]] = outcome_of(flown[i]);
    timing.flight_wall_sum_s += flown[i].wall_time_s;
  }
  timing.flights = flown.size();
  timing.jobs = jobs;
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

}  // namespace sil::campaign
