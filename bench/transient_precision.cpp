// Work–precision of the transient column over IDA's tolerance: the error of the profiles at the end
// of a run from rest against a reference run at tolerance 1e-11 on the same grid (the time
// integration's error; the grid's is the steady diagram's), against the median wall time of three
// runs. Three scenes: the rigid case wet (to its steady state's neighbourhood, 3 s), the rigid case
// dry without sidewalls (1 s), the erodible case wet (2 s, on its limit cycle). N = 100.
// Writes CSV; tools/plot_work_precision.py draws it. Run: build/bench/transient_precision [OUT_DIR]
#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/transient/column.hpp"

using namespace gwflow;

namespace {
struct SceneSpec {
  std::string label, file;
  std::vector<std::string> sets;
  double until;
};

struct Run {
  Profiles profiles;
  double seconds;
  long steps;
  bool completed;
};

Run run_once(const SceneSpec& sp, double tol) {
  auto sets = sp.sets;
  sets.push_back("numerics.cells=100");
  sets.push_back("numerics.strain_rate_regularisation=0.1");
  const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/" + sp.file, sets);
  TransientProblem tp(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
  Vector y = tp.state_at_rest(1e-4 * s.gravity * s.grains.diameter);
  TransientOptions o;
  o.until = sp.until;
  o.output_interval = sp.until;
  o.tolerance = tol;
  const TransientReport r = integrate_transient(tp, y, o);
  return {tp.profiles(y.data()), r.wall_seconds, r.steps, r.completed};
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "out/bench";
  std::filesystem::create_directories(out);
  const std::vector<SceneSpec> scenes = {
      {"rigid (wet), 3 s", "rigid_bed.toml", {}, 3.0},
      {"rigid (dry, W = inf), 1 s", "rigid_bed.toml", {"scene.fluid=none", "scene.channel_width=inf"}, 1.0},
      {"erodible (wet), 2 s", "erodible_bed.toml", {}, 2.0},
  };
  const std::vector<std::string> fields = {"alpha_s", "u_s", "u_f", "theta"};
  auto csv = fmt::output_file((out / "transient_precision.csv").string());
  csv.print("scene,tolerance,seconds,steps,completed,error_rms,error_max,worst_field\n");
  for (const auto& sp : scenes) {
    const Run ref = run_once(sp, 1e-11);
    fmt::print("{}: reference (tolerance 1e-11) in {:.2f} s, {} steps{}\n", sp.label, ref.seconds, ref.steps,
               ref.completed ? "" : " NOT completed");
    std::fflush(stdout);
    for (double tol : {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
      std::vector<double> times;
      Run r;
      for (int k = 0; k < 3; ++k) {
        r = run_once(sp, tol);
        times.push_back(r.seconds);
      }
      std::sort(times.begin(), times.end());
      const auto rms = relative_difference(r.profiles, ref.profiles, fields);
      const auto mx = relative_difference(r.profiles, ref.profiles, fields, true);
      if (r.completed)
        csv.print("\"{}\",{:.0e},{:.6f},{},1,{:.6e},{:.6e},{}\n", sp.label, tol, times[1], r.steps, rms.worst, mx.worst,
                  rms.worst_field);
      else  // a failed run: kept in the CSV, left out of the diagram
        csv.print("\"{}\",{:.0e},{:.6f},{},0,,,\n", sp.label, tol, times[1], r.steps);
      fmt::print("  tol {:.0e}: {:7.3f} s, {:6d} steps, RMS error {:.2e} ({}), max {:.2e}{}\n", tol, times[1], r.steps,
                 rms.worst, rms.worst_field, mx.worst, r.completed ? "" : "  NOT completed");
      std::fflush(stdout);
    }
  }
  fmt::print("wrote {}\n", (out / "transient_precision.csv").string());
}
