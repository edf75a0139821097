// Flies a list of independent flights on J threads: a shared index is the whole work queue
// (fly() is self-contained: each flight owns its FlightController and its plant). The
// results come back in the order of the specs, whatever J, so nothing downstream depends
// on the scheduling.
#pragma once

#include <string>
#include <vector>

#include "sil/experiment/flight_spec.hpp"
#include "sil/experiment/run_metrics.hpp"

namespace sil::campaign {

std::vector<RunSummary> fly_all(const std::vector<FlightSpec>& specs, unsigned jobs, const std::string& label);

/// The default job count: every core the machine reports (at least 1).
unsigned default_job_count();

}  // namespace sil::campaign
