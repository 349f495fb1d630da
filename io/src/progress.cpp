#include "gwflow/io/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gwflow {

bool ProgressBar::enabled() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, double total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), active_(enabled() && total > 0.0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double done) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = std::clamp(done / total_, 0.0, 1.0);
  const int width = 30, filled = static_cast<int>(frac * width);
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const double left = rate > 0.0 ? (total_ - done) / rate : 0.0;
  fmt::print(stderr, "\r{} [{}{}] {:5.1f}%  {:.3g}/{:.3g} {}  {:.3g} {}/s  ETA {:.0f} s   ", label_, std::string(filled, '#'),
             std::string(width - filled, '.'), 100.0 * frac, done, total_, unit_, rate, unit_, left);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (active_ && drawn_) fmt::print(stderr, "\n");
  active_ = false;
}

}  // namespace gwflow
