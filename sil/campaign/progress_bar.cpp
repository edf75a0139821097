#include "sil/campaign/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace sil::campaign {

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::advance() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  draw_locked();
}

void ProgressBar::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (terminal_) std::fputc('\n', stderr);
}

void ProgressBar::draw_locked() {
  const std::size_t tenth = total_ == 0 ? 10 : done_ * 10 / total_;
  if (!terminal_ && tenth == last_tenth_ && done_ != total_) return;
  last_tenth_ = tenth;
  constexpr std::size_t kWidth = 40;
  const std::size_t filled = total_ == 0 ? kWidth : done_ * kWidth / total_;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta_s = done_ == 0 ? 0.0 : elapsed_s * static_cast<double>(total_ - done_) / static_cast<double>(done_);
  std::fprintf(stderr, "%s%s [%s] %zu/%zu flights, %.0f s, eta %.0f s%s", terminal_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done_, total_, elapsed_s, eta_s, terminal_ ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace sil::campaign
