// Closure checks on profiles the solver made with the same closures: the closures must agree
// with them and the fits must return the case's own constants. τ is not a solver output; in a dry
// steady column without sidewalls it is the weight above, τ(z) = ∫_z^h αs ρs g sinθ dz (the
// x-momentum balance), integrated here by the midpoint rule; the shear rate by central
// differences. Both carry O(Δz²) errors, which bound the shear and budget tolerances.
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/calibrate/closure_check.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/steady/profiles.hpp"

using namespace gwflow;

TEST(ClosureCheck, SolverProfilesSatisfyTheirOwnClosures) {
  const std::vector<std::string> dry{"scene.fluid=none",        "scene.slope_deg=24",          "scene.depth=0.032",
                                     "scene.mean_solid_fraction=0.5", "grains.diameter=0.002",   "grains.density=2500",
                                     "grains.restitution_dry=0.8",    "grains.friction_angle_deg=25", "scene.channel_width=inf",
                                     "numerics.cells=400"};
  const Scene scene = load_case(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml", dry);
  SteadyProblem problem(scene, Grid::make(scene.depth, 400, scene.numerics.grid, scene.numerics.bed_refinement));
  Vector x;
  ASSERT_TRUE(solve_steady(problem, x).converged);
  Profiles p = steady_profiles(problem, x);
  const auto& z = p.z;
  const auto& a = p.get("alpha_s");
  const auto& u = p.get("u_s");
  const std::size_t n = z.size();
  std::vector<double> tau(n), shear(n, NAN);
  double above = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    const double top = k + 1 < n ? 0.5 * (z[k] + z[k + 1]) : scene.depth;
    const double bottom = k > 0 ? 0.5 * (z[k] + z[k - 1]) : 0.0;
    const double w = a[k] * scene.grains.density * scene.gravity * std::sin(scene.slope);
    tau[k] = above + w * (top - z[k]);
    above += w * (top - bottom);
  }
  for (std::size_t k = 1; k + 1 < n; ++k) shear[k] = (u[k + 1] - u[k - 1]) / (z[k + 1] - z[k - 1]);
  p.add("tau", tau);
  p.add("shear_rate", shear);
  const ClosureCheck c = check_closures(p, scene);
  ASSERT_EQ(c.closures.size(), 3u);
  EXPECT_GT(c.points, 300);
  for (const auto& k : c.closures)
    std::printf("%-13s rms %.2e (case) %.2e (fitted)  %s = %.6g ± %.2g (case %.6g)\n", k.name.c_str(), k.rms_relative_case,
                k.rms_relative_fitted, k.fitted_constant.c_str(), k.fitted_value, k.fitted_error, k.case_value);
  const auto& pressure = c.closures[0];
  const auto& shear_stress = c.closures[1];
  const auto& budget = c.closures[2];
  // The solver's p_s is Eqs. 10 + 19 at its own αs and Θ: exact up to round-off.
  EXPECT_LT(pressure.rms_relative_case, 1e-9);
  EXPECT_NEAR(pressure.fitted_value, 4e-4, 4e-6);
  // τ and γ̇ from the profiles: second-order errors at N = 400 (measured 2.5e-5 and 2.2e-6).
  EXPECT_LT(shear_stress.rms_relative_case, 1e-3);
  EXPECT_NEAR(shear_stress.fitted_value, 25.0, 0.1);
  EXPECT_LT(budget.rms_relative_case, 1e-3);
  EXPECT_NEAR(budget.fitted_value, 0.8, 2e-3);
}
