# The Monte Carlo campaign and the one-factor sweeps over the in-process flight
# (docs/campaign.md). Host only: threads, files, the standard library's containers.
find_package(Threads REQUIRED)
add_library(sil_campaign STATIC
  campaign_draw.cpp
  campaign_options.cpp
  campaign_report.cpp
  campaign_results.cpp
  campaign_runner.cpp
  campaign_statistics.cpp
  flight_executor.cpp
  progress_bar.cpp
  shard_file.cpp
  sweep.cpp
  sweep_factors.cpp
)
target_link_libraries(sil_campaign PUBLIC sil_experiment Threads::Threads PRIVATE fc_warnings)

add_executable(campaign campaign_main.cpp)
target_link_libraries(campaign PRIVATE sil_campaign fc_warnings)
