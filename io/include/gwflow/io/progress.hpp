#pragma once
// A one-line progress bar on stderr for long runs (coarse-graining big dumps, transient runs):
// drawn only when stderr is a terminal, at most every 0.2 s, with the rate and the time left.
#include <chrono>
#include <string>

namespace gwflow {

class ProgressBar {
 public:
  // `unit`: what `done` counts ("MB", "s simulated"); `total` in the same unit.
  ProgressBar(std::string label, double total, std::string unit);
  ~ProgressBar();
  void update(double done);
  void finish();
  static bool enabled();  // stderr is a terminal

 private:
  std::string label_, unit_;
  double total_;
  bool active_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace gwflow
