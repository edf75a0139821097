// A progress bar on stderr: redrawn in place on a terminal, a line per tenth otherwise
// (so that a log file stays short). Thread-safe.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace sil::campaign {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total);
  void advance();  ///< one more item done
  void finish();

 private:
  void draw_locked();

  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t last_tenth_ = 0;
  bool terminal_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace sil::campaign
