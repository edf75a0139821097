# The in-process experiment: the firmware's FlightController against the plant.
add_library(sil_experiment STATIC
  closed_loop_flight.cpp
  flight_log.cpp
  run_metrics.cpp
  scenario_options.cpp
  summary_report.cpp
)
target_link_libraries(sil_experiment PUBLIC fc_core sil_plant PRIVATE fc_protocol fc_warnings)
fc_hot_library(sil_experiment)

add_executable(helix_experiment helix_experiment_main.cpp)
target_link_libraries(helix_experiment PRIVATE sil_experiment fc_warnings)
