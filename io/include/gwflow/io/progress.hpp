#pragma once
// Progress on stderr for long runs (coarse-graining big dumps, transient runs, sweeps): on a
// terminal a one-line bar at most every 0.2 s, with the rate and the time left; off one (a log, a
// pipe) a plain line after 10 s and every 30 s after. StatusLine does the same for a run with no
// known end (a steady solve, a fit) from the solvers' heartbeat.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "gwflow/io/heartbeat.hpp"

namespace gwflow {

class ProgressBar {
 public:
  // `unit`: what `done` counts ("MB", "s simulated"); `total` in the same unit.
  ProgressBar(std::string label, double total, std::string unit);
  ~ProgressBar();
  void update(double done);
  void finish();
  static bool enabled();  // stderr is a terminal (and the run is not quiet)
  // -q/--quiet: no bar and no progress line for the rest of the process.
  static void silence();

 private:
  std::string label_, unit_;
  double total_;
  bool active_, terminal_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// A run with no known end (an iterative solve, a fit): its label, the latest beat of each stage
// that beat since the last line (heartbeat.hpp: "continuation 14 (λ 1.23) · Newton 3 (|r| 2.1e-04)")
// and the time it has run — no ETA, since nothing says how many iterations are left. It listens to
// this thread's heartbeat while it lives; it prints nothing where ProgressBar would not (-q) and
// nothing before its first wait: on a terminal one line redrawn at most every 0.2 s once the run
// has taken 1 s, off one a line after 10 s and every 30 s.
class StatusLine {
 public:
  struct Timing {
    double first_s, every_s;
  };
  explicit StatusLine(std::string label);
  // To a given stream, as on a terminal or not, with given waits (the tests').
  StatusLine(std::string label, std::FILE* out, bool terminal, Timing timing);
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

 private:
  struct Stage {
    std::string stage, measure;
    int count;
    double value;
    bool fresh;  // beat since the last line
  };
  void on_beat(const Beat& beat);
  std::string label_;
  std::FILE* out_;
  bool terminal_;
  Timing timing_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::vector<Stage> stages_;
  std::optional<HeartbeatScope> listening_;
};

}  // namespace gwflow
