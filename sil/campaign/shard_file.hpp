// A shard's partial result: the campaign's definition and the outcome of each flight the
// shard flew, numbers in C's hexadecimal float form (%a) so that they read back exactly.
// The draws are not stored: merging regenerates them from the seed, so a merged campaign
// writes the same summary.json, byte for byte, as the unsharded one.
#pragma once

#include <string>
#include <vector>

#include "sil/campaign/campaign_results.hpp"

namespace sil::campaign {

/// shard_K_of_N.txt
std::string shard_file_name(const Shard& shard);

bool write_shard_file(const std::string& path, const CampaignResults& results);

/// Reads the shard files (shard_*.txt) of every directory and combines them. Fails, with
/// the reason in `error`, when the files disagree on the campaign, a flight is there
/// twice, or a flight of the campaign is missing.
bool merge_shard_directories(const std::vector<std::string>& directories, CampaignResults& merged,
                             std::string& error);

}  // namespace sil::campaign
