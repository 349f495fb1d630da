// Work–precision of the steady solver: the error of a cold-start solve against a reference at
// N = 6400, against its wall time (median of repeated runs), over N for three scenes — the two
// Table 1 cases (wet) and the rigid case dry without sidewalls. Writes CSV; tools/plot_work_precision.py
// draws it. Run: build/bench/work_precision [OUT_DIR]   (about 2 minutes on one core)
#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/steady/profiles.hpp"

using namespace gwflow;

namespace {
struct SceneSpec {
  std::string label, file;
  std::vector<std::string> sets;
};

Scene scene_of(const SceneSpec& sp, int cells) {
  auto sets = sp.sets;
  sets.push_back("numerics.cells=" + std::to_string(cells));
  return load_case(std::string(GWFLOW_CASES_DIR) + "/" + sp.file, sets);
}

struct Run {
  Profiles profiles;
  double seconds;
  int iterations;
  bool converged;
};

Run solve_once(const Scene& s) {
  SteadyProblem p(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
  Vector x;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveReport r = solve_steady(p, x);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {steady_profiles(p, x), dt, r.newton_iterations, r.converged};
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "out/bench";
  std::filesystem::create_directories(out);
  const std::vector<SceneSpec> scenes = {
      {"erodible (wet)", "erodible_bed.toml", {}},
      {"rigid (wet)", "rigid_bed.toml", {}},
      {"rigid (dry, W = inf)", "rigid_bed.toml", {"scene.fluid=none", "scene.channel_width=inf"}},
  };
  auto csv = fmt::output_file((out / "work_precision.csv").string());
  csv.print("scene,cells,seconds,iterations,error_rms,error_max,worst_field\n");
  for (const auto& sp : scenes) {
    const Run ref = solve_once(scene_of(sp, 6400));
    fmt::print("{}: reference N = 6400 in {:.1f} s ({})\n", sp.label, ref.seconds, ref.converged ? "converged" : "NOT converged");
    for (int n : {25, 50, 100, 200, 400, 800, 1600}) {
      const int repeats = n <= 200 ? 5 : (n <= 800 ? 3 : 1);
      std::vector<double> times;
      Run r;
      for (int k = 0; k < repeats; ++k) {
        r = solve_once(scene_of(sp, n));
        times.push_back(r.seconds);
      }
      std::sort(times.begin(), times.end());
      const double median = times[times.size() / 2];
      const auto rms = relative_difference(r.profiles, ref.profiles, steady_fields());
      const auto mx = relative_difference(r.profiles, ref.profiles, steady_fields(), true);
      csv.print("\"{}\",{},{:.6f},{},{:.6e},{:.6e},{}\n", sp.label, n, median, r.iterations, rms.worst, mx.worst,
                rms.worst_field);
      fmt::print("  N = {:4d}: {:8.1f} ms, RMS error {:.2e} ({}), max {:.2e}{}\n", n, 1e3 * median, rms.worst,
                 rms.worst_field, mx.worst, r.converged ? "" : "  NOT converged");
    }
  }
  fmt::print("wrote {}\n", (out / "work_precision.csv").string());
}
