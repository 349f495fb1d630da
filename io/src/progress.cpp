#include "gwflow/io/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gwflow {

namespace {
bool silenced = false;
}

bool ProgressBar::enabled() { return !silenced && ::isatty(STDERR_FILENO) == 1; }
void ProgressBar::silence() { silenced = true; }

ProgressBar::ProgressBar(std::string label, double total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), active_(total > 0.0 && !silenced), terminal_(enabled()),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double done) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Off a terminal (a log, a pipe, CI) a plain line after 10 s and then every 30 s: a short run
  // stays silent, a long one says it is alive. On one, the bar every 200 ms.
  if (terminal_ ? drawn_ && now - last_ < std::chrono::milliseconds(200)
                : elapsed < 10.0 || (drawn_ && now - last_ < std::chrono::seconds(30)))
    return;
  last_ = now;
  drawn_ = true;
  const double frac = std::clamp(done / total_, 0.0, 1.0);
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  // The rate of the first moments says little of the rest (a column from rest takes its smallest
  // steps first): no ETA before 2 s and 1 % done.
  const std::string eta = rate > 0.0 && elapsed >= 2.0 && frac >= 0.01 ? fmt::format("{:.0f} s", (total_ - done) / rate) : "–";
  if (!terminal_) {
    fmt::print(stderr, "{}: {:.1f}% ({:.3g}/{:.3g} {}), {:.0f} s elapsed, ETA {}\n", label_, 100.0 * frac, done, total_, unit_,
               elapsed, eta);
    return;
  }
  const int width = 30, filled = static_cast<int>(frac * width);
  fmt::print(stderr, "\r{} [{}{}] {:5.1f}%  {:.3g}/{:.3g} {}  {:.3g} {}/s  ETA {}   ", label_, std::string(filled, '#'),
             std::string(width - filled, '.'), 100.0 * frac, done, total_, unit_, rate, unit_, eta);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (active_ && drawn_ && terminal_) fmt::print(stderr, "\n");
  active_ = false;
}

StatusLine::StatusLine(std::string label)
    : StatusLine(std::move(label), stderr, ProgressBar::enabled(),
                 ProgressBar::enabled() ? Timing{1.0, 0.2} : Timing{10.0, 30.0}) {}

StatusLine::StatusLine(std::string label, std::FILE* out, bool terminal, Timing timing)
    : label_(std::move(label)), out_(out), terminal_(terminal), timing_(timing), start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (!silenced) listening_.emplace([this](const Beat& b) { on_beat(b); });
}

StatusLine::~StatusLine() {
  listening_.reset();
  if (drawn_ && terminal_) fmt::print(out_, "\n");
}

void StatusLine::on_beat(const Beat& beat) {
  auto it = std::find_if(stages_.begin(), stages_.end(), [&](const Stage& s) { return s.stage == beat.stage; });
  if (it == stages_.end()) it = stages_.insert(stages_.end(), Stage{beat.stage, beat.measure, 0, 0.0, false});
  it->count = beat.count;
  it->measure = beat.measure;
  it->value = beat.value;
  it->fresh = true;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < timing_.first_s || (drawn_ && std::chrono::duration<double>(now - last_).count() < timing_.every_s))
    return;
  last_ = now;
  drawn_ = true;
  std::string line = label_ + ":";
  const char* sep = " ";
  for (Stage& s : stages_) {
    if (!s.fresh) continue;
    line += fmt::format("{}{} {} ({} {:.3g})", sep, s.stage, s.count, s.measure, s.value);
    sep = " · ";
    s.fresh = false;
  }
  line += fmt::format(", {:.0f} s elapsed", elapsed);
  if (terminal_) {
    fmt::print(out_, "\r{:<100}", line);
    std::fflush(out_);
  } else {
    fmt::print(out_, "{}\n", line);
  }
}

}  // namespace gwflow
