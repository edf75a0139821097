// Flies a campaign's slice: every draw of the shard, by every controller in every
// configuration (the same draws for all of them).
#pragma once

#include "sil/campaign/campaign_report.hpp"
#include "sil/campaign/campaign_results.hpp"

namespace sil::campaign {

CampaignResults fly_campaign(const CampaignSpec& spec, unsigned jobs, CampaignTiming& timing);

}  // namespace sil::campaign
