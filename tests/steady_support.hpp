#pragma once
// What the steady solver's tests share: solving a case file (cached per file for the Table 1
// cases), the profile difference the grid and regularisation tests measure, the exact-budget
// check, and the stress sweep's scenes the cold-path tests are pinned to
// (tests/data/stress_sweep_scenes.toml says where each comes from).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/long_wave.hpp"
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/sweep.hpp"
#include "gwflow/continuum/transient/column.hpp"

namespace gwflow::testing_support {

struct Solved {
  Scene scene;
  std::unique_ptr<SteadyProblem> problem;
  Vector x;
  SolveReport report;
};

inline Solved solve(const std::string& file, std::vector<std::string> sets = {}, const Vector* warm = nullptr,
             const SteadyProblem* warm_problem = nullptr) {
  Solved s;
  s.scene = load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, sets);
  s.problem = std::make_unique<SteadyProblem>(
      s.scene, Grid::make(s.scene.depth, s.scene.numerics.cells, s.scene.numerics.grid, s.scene.numerics.bed_refinement));
  SolveOptions o;
  if (warm) o.initial = warm_problem ? s.problem->interpolate_from(*warm_problem, *warm) : *warm;
  s.report = solve_steady(*s.problem, s.x, o);
  return s;
}

inline const Solved& cached(const std::string& file) {
  static std::map<std::string, Solved> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, solve(file)).first;
  return it->second;
}

inline std::vector<CellState<double>> states(const Solved& s) { return s.problem->cell_states(s.x); }

// Relative difference of the profiles (αs, u_s, u_f, Θ) of a interpolated onto b's centres: the
// worst field's RMS (or max-norm) change, by the library's comparison.
inline double profile_difference(const Solved& a, const Solved& b, bool max_norm = false) {
  return relative_difference(steady_profiles(*a.problem, a.x), steady_profiles(*b.problem, b.x), steady_fields(),
                             max_norm)
      .worst;
}

inline void expect_exact_budgets(const Solved& s) {
  const SteadyBudgets b = budgets(*s.problem, s.x);
  const Scene& sc = s.scene;
  // Inventory Σ αs Δz = α0 h and the normal balance P_0 − P_N = (ρs−ρf) g cosθ α0 h, to round-off.
  EXPECT_NEAR(b.solid_fraction_integral / (sc.mean_solid_fraction * sc.depth), 1.0, 1e-12);
  EXPECT_NEAR(b.pressure_drop / (sc.normal_buoyant_weight() * sc.mean_solid_fraction * sc.depth), 1.0, 1e-12);
  // Momentum of each phase and of the mixture: what gravity pushes down the slope, the bed and
  // the sidewalls take (the top is shear free).
  const double solid = b.solid_gravity + b.drag_on_solid - b.sidewall - b.solid_bed_stress;
  const double fluid = b.fluid_gravity - b.drag_on_solid - b.fluid_bed_stress;
  const double scale = b.solid_gravity + b.fluid_gravity;
  EXPECT_LT(std::abs(solid) / scale, 1e-8);
  EXPECT_LT(std::abs(fluid) / scale, 1e-8);
  EXPECT_LT(std::abs(solid + fluid) / scale, 1e-8);
  // Θ energy: production + fluid exchange + bed flux = dissipation.
  const double theta = b.theta_production + b.theta_fluid + b.theta_bed_flux - b.theta_dissipation;
  EXPECT_LT(std::abs(theta) / (b.theta_production + b.theta_dissipation), 1e-8);
}

// A scene of the stress sweep by its name in tests/data/stress_sweep_scenes.toml (which says where
// each comes from): with `index`, the sweep's sampled scene itself, so its inputs are the sweep's to
// the bit; with `bed` and `set`, that bed's case file with the inputs as docs/data/sweep.csv prints
// them, on the sweep's 100 cells. A name the file does not list is an error.
inline Scene stress_sweep_scene_inputs(const std::string& name) {
  static const toml::table scenes = toml::parse_file(std::string(GWFLOW_TEST_DATA_DIR) + "/stress_sweep_scenes.toml");
  const toml::table* entry = scenes[name].as_table();
  if (!entry) throw std::invalid_argument("tests/data/stress_sweep_scenes.toml has no scene " + name);
  if (const auto index = (*entry)["index"].value<int64_t>()) {
    static const std::vector<SweepCase> sample =
        latin_hypercube(load_sweep_spec(std::string(GWFLOW_CASES_DIR) + "/sweeps/stress.toml"));
    const SweepCase& c = sample.at(static_cast<size_t>(*index));
    if (c.index != *index) throw std::logic_error("the stress sweep's sample is not in index order");
    return c.scene;
  }
  const auto bed = (*entry)["bed"].value<std::string>();
  const toml::array* set = (*entry)["set"].as_array();
  if (!bed || !set) throw std::invalid_argument("scene " + name + " needs `index`, or `bed` and `set`");
  std::vector<std::string> sets{"numerics.cells=100"};
  for (const auto& s : *set) sets.push_back(s.value<std::string>().value_or(""));
  return load_case(std::string(GWFLOW_CASES_DIR) + "/" + *bed + "_bed.toml", sets);
}

inline std::unique_ptr<SteadyProblem> stress_sweep_scene(const std::string& name) {
  const Scene s = stress_sweep_scene_inputs(name);
  return std::make_unique<SteadyProblem>(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
}

// Solves a sweep case that only the transient start reaches; the solution must close its budgets
// (both phases' momentum and Θ's energy, budget_residual).
inline SolveReport expect_transient_start_solves(SteadyProblem& p, Vector& x) {
  const SolveReport rep = solve_steady(p, x);
  EXPECT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.transient_start) << rep.message;
  if (rep.converged) {
    EXPECT_LT(budget_residual(p, x), kBudgetTolerance);
  }
  return rep;
}

}  // namespace gwflow::testing_support
