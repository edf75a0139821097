#include "sil/campaign/flight_executor.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

#include "sil/campaign/progress_bar.hpp"
#include "sil/experiment/closed_loop_flight.hpp"

namespace sil::campaign {

unsigned default_job_count() { return std::max(1U, std::thread::hardware_concurrency()); }

std::vector<RunSummary> fly_all(const std::vector<FlightSpec>& specs, unsigned jobs, const std::string& label) {
  std::vector<RunSummary> results(specs.size());
  ProgressBar progress(label, specs.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next.fetch_add(1); i < specs.size(); i = next.fetch_add(1)) {
      results[i] = fly(specs[i]);
      progress.advance();
    }
  };
  const unsigned threads = std::max(1U, std::min<unsigned>(jobs, static_cast<unsigned>(specs.size())));
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  progress.finish();
  return results;
}

}  // namespace sil::campaign
