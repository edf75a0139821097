// The campaign program's command line (usage text in campaign_options.cpp).
#pragma once

#include <string>
#include <vector>

#include "sil/campaign/campaign_spec.hpp"

namespace sil::campaign {

struct CampaignOptions {
  CampaignSpec spec;
  unsigned jobs = 0;  ///< 0: every core
  std::string out_dir = "out/campaign";
  std::vector<std::string> merge_dirs;  ///< --merge DIR...: combine shard files, fly nothing
  std::string sweep;                    ///< --sweep PARAM|all
};

void print_campaign_usage();

/// False (with a message on stderr) on an unknown option, a missing or bad value.
bool parse_campaign_options(int argc, char** argv, CampaignOptions& options);

}  // namespace sil::campaign
