// The steady solver's cold path (docs/solver.md): the easy starts and the last starts on scenes of
// the stress sweep that each needs one of them (tests/data/stress_sweep_scenes.toml). The slow ones are in
// test_cold_path_regression.cpp, under the CTest label `regression`.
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

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/long_wave.hpp"
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/sweep.hpp"
#include "gwflow/continuum/transient/column.hpp"

#include "steady_support.hpp"

using namespace gwflow;
using namespace gwflow::testing_support;

namespace {

// Regression (the stress sweep\'s case 402): dilute grains settled under ~8 cm of clear laminar water at 5°.
// From the water's own viscosity no easy scene converges (the film runs at m/s, no guess is near);
// the cold path's fallback starts from water 1000× more viscous and brings it down on the way. The
// solution must be a converged one whose momentum budgets close (as the sweep checks them).
TEST(SteadyErodible, ClearWaterOverSettledGrainsNeedsTheViscousStart) {
  const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml",
                            {"numerics.cells=100", "scene.slope_deg=4.98496", "scene.depth=0.1086", "grains.diameter=0.00434392",
                             "grains.density=2106.49", "scene.mean_solid_fraction=0.227438", "grains.restitution_dry=0.565891",
                             "grains.friction_angle_deg=21.2484", "scene.channel_width=0.118759"});
  SteadyProblem p(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
  Vector x;
  const SolveReport r = solve_steady(p, x);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.viscous_start) << r.message;
  const SteadyBudgets b = budgets(p, x);
  const double drive = b.solid_gravity + b.fluid_gravity;
  EXPECT_LT(std::abs(b.solid_gravity + b.drag_on_solid - b.sidewall - b.solid_bed_stress) / drive, 1e-6);
  EXPECT_LT(std::abs(b.fluid_gravity - b.drag_on_solid - b.fluid_bed_stress) / drive, 1e-6);
}

// Regression (the stress sweep\'s case 661): a dilute dry column (α0 = 0.22, 1 mm grains, 5 cm deep) on a
// rigid bed at 24.7°. The settled start's atmosphere has a scale height of 0.02 ds (Θ0 / g cosθ),
// 0.02 mm against cells of 0.5 mm: the discrete normal balance starts hundreds of e-folds from any
// Newton step. The resolved atmosphere (scale height half a cell, at its own Θ) starts a million
// times closer; the cold path tries it second and must converge from it with the momentum budget
// closed.
TEST(SteadyRigid, DiluteDryColumnNeedsTheResolvedAtmosphere) {
  const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/rigid_bed.toml",
                            {"numerics.cells=100", "scene.slope_deg=24.6719", "scene.depth=0.0507309",
                             "grains.diameter=0.000969612", "grains.density=1624.07", "scene.mean_solid_fraction=0.219129",
                             "grains.restitution_dry=0.855678", "grains.friction_angle_deg=15.9178",
                             "wall.friction_angle_deg=15.9178", "scene.channel_width=0.0699961", "scene.fluid=none"});
  SteadyProblem p(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
  Vector r;
  p.set_scene(homotopy_scene(s, 0.0, false, false));
  p.residual(p.initial_guess(false), r);
  const double settled = r.cwiseAbs().maxCoeff();
  p.residual(p.initial_guess(true), r);
  const double resolved = r.cwiseAbs().maxCoeff();
  std::printf("initial max scaled residual: settled %.3g, resolved %.3g\n", settled, resolved);
  // Measured 2.5e10 and 68: the settled start's rows carry e-folds per cell, the resolved one's the
  // Θ step at the layer's top.
  EXPECT_LT(resolved, 1e-6 * settled);
  p.set_scene(s);
  Vector x;
  const SolveReport rep = solve_steady(p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.resolved_atmosphere) << rep.message;
  const SteadyBudgets b = budgets(p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
}

// The stress sweep's case_808 (tests/data/stress_sweep_scenes.toml) (a failure class: no easy scene converges from any start): a dry column
// 155 mm deep of 7.7 mm grains on a rigid bed at 28.3°, steeper than its φ = 25.6°, between walls
// 36 mm apart. The cold path's last start runs the transient column from rest; it settles to a
// sidewall-held flow, and Newton and the sharpening of the regularisation finish from there.
// Without that start the solve fails. Its momentum budget is exact: gravity = sidewall + bed
// stress.
TEST(SteadyRigid, TransientStartSolvesWhatNoEasySceneReaches) {
  const auto p = stress_sweep_scene("case_808");
  Vector x;
  ASSERT_TRUE(expect_transient_start_solves(*p, x).converged);
  const SteadyBudgets b = budgets(*p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
  Scene without = p->scene();
  // The claim is the transient start's.
  without.numerics.transient_start = without.numerics.depth_start = without.numerics.coarse_start = false;
  without.numerics.front_following_start = false;
  const auto q = steady_problem_on(without, without.numerics.cells);
  Vector y;
  EXPECT_FALSE(solve_steady(*q, y).converged);
}

// The same case 808 with a budget the transient start spends whole (numerics.column_steps = 50,
// below its own 40,000, so nothing is resumed) and the depth and coarse starts off: the solve
// fails, and the transient start's clause must say the budget ran out and name the key.
TEST(SteadyRigid, TransientStartSpendingTheWholeBudgetNamesIt) {
  Scene s = stress_sweep_scene("case_808")->scene();
  s.numerics.column_steps = 50;
  s.numerics.depth_start = s.numerics.coarse_start = s.numerics.front_following_start = false;
  const auto p = steady_problem_on(s, s.numerics.cells);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_FALSE(rep.converged) << rep.message;
  ASSERT_GE(rep.failed_starts.size(), 2u) << rep.message;
  EXPECT_EQ(rep.failed_starts[1].start, "the transient start");
  EXPECT_NE(rep.failed_starts[1].why.find("(numerics.column_steps = 50 ran out; a larger one lets the column run on)"),
            std::string::npos)
      << rep.message;
  EXPECT_EQ(rep.message.find("the column resumed"), std::string::npos) << rep.message;
}

// The stress sweep's case 607 as the sweep's CSV prints it: 49 mm of 0.73 mm grains on a dry rigid bed at
// 34.4°, φ = 24.3°. No easy scene converges, and the column from rest is still speeding up at
// 200 √(h/g) = 14 s, where Newton fails. Newton converges from its state later, so the transient
// start must have gone on past its first stretch (from the column at 250 √(h/g) = 17.6 s when the
// test was written, one of the tries every 50 √(h/g)). Its momentum budget is
// exact: gravity = sidewall + bed stress.
TEST(SteadyRigid, TransientStartGoesOnUntilTheColumnSettles) {
  const auto p = stress_sweep_scene("case_607_printed");
  Vector x;
  const SolveReport rep = expect_transient_start_solves(*p, x);
  ASSERT_TRUE(rep.converged);
  const double T = std::sqrt(p->scene().depth / p->scene().gravity);
  EXPECT_GT(rep.transient_time, 200.0 * T) << rep.message;  // past its first stretch
  const SteadyBudgets b = budgets(*p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
}

// The stress sweep's case_578: 125 mm of 1.3 mm grains, dry, on an erodible bed at 20.5° (φ = 20.5°: it cannot
// stand) between walls 25 mm apart. No easy scene's path reaches it, and the transient start fails
// too (sharpening the regularisation from the column's state folds back). The depth start solves
// it: the column 27 mm (20 ds) deep, continued in depth. The result is a slow sidewall-held flow, a
// surface layer 3.4 mm thick at u_s ≈ 0.05 m/s over static grains. Its momentum budget is exact: gravity = sidewall + bed
// stress; all budgets close.
TEST(SteadyErodible, DepthStartReachesADeepSidewallHeldColumn) {
  const auto p = stress_sweep_scene("case_578");
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.depth_start) << rep.message;
  EXPECT_NEAR(p->grid().faces.back(), p->scene().depth, 1e-12);
  const SteadyBudgets b = budgets(*p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
}

// The stress sweep's case_2: 89 mm of 0.66 mm grains in water on a rigid bed at 7.9° (a failure class: the
// depth continuation stalls on the drag switch). Continued in depth on the scene's switch (±1e-3
// about αs = 0.2), the deepening column's dense bands slide their dilute layers (αs ≈ 0.2) across
// the switch, and the path stalls at 26.214 mm; the depth start continues on a ±0.05 switch and
// sharpens it at the scene's depth. The transient start is off: the claim is the depth start's.
// Independent checks: no cell lies within 0.01 of αs = 0.2, so the state solves Eq. 6 with the
// sharp switch as printed (its residual recomputed at width 0); its budgets close.
TEST(SteadyRigid, DepthStartCrossesTheDragSwitchOnAWideOne) {
  Scene s = stress_sweep_scene("case_2")->scene();
  s.numerics.transient_start = false;
  const auto p = steady_problem_on(s, s.numerics.cells);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.depth_start) << rep.message;
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  double nearest = INFINITY;
  for (const auto& c : p->cell_states(x)) nearest = std::min(nearest, std::abs(c.alpha - 0.2));
  EXPECT_GT(nearest, 0.01);
  s.numerics.drag_switch_width = 0.0;
  const auto sharp = steady_problem_on(s, s.numerics.cells);
  Vector r;
  sharp->residual(x, r);
  EXPECT_LT(r.cwiseAbs().maxCoeff(), std::sqrt(p->scene().numerics.tolerance));
}

// The stress sweep's case_528: 127 mm of 1.1 mm grains in water on an erodible bed at 19° (φ = 17.9°). No
// easy scene converges, and the column from rest is still gaining speed when the transient start's
// 40,000 IDA steps run out at 52.6 s (460 √(h/g)); the depth start (on the wide drag switch)
// reaches a steady flow. Independent check: `gwflow run` (Ŝ_r = 0.1) takes the column from rest's
// mean u_s (solid discharge / solid volume) through 51.0 m/s at 76 s and 55.7 m/s at 88 s: the
// steady flow it is heading for is faster than 51 m/s (56.0 m/s measured; these on the CSV's
// 6-digit inputs, the test on the sweep's own).
TEST(SteadyErodible, DepthStartReachesTheFlowTheColumnFromRestIsStillGainingSpeedTowards) {
  const auto p = stress_sweep_scene("case_528");
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.depth_start) << rep.message;
  EXPECT_EQ(rep.transient_column, ColumnMotion::accelerating) << rep.message;
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const SteadySummary sum = summarize(*p, x);
  EXPECT_GT(sum.solid_discharge / (sum.mean_solid_fraction * p->scene().depth), 51.0);
}

// The stress sweep's case_89 (exact inputs) on 50 cells, with the transient and depth starts off: 178 mm of
// 0.56 mm grains in water on an erodible bed at 9.5°. On 50 cells no easy scene converges from any
// start; on 25 the cold path's own path from the easy scene does (measured: 29 continuation steps).
// The coarse start solves it there and carries it to 50 cells. Independent checks: the flow closes
// its budgets on 50 cells, and carried back to 25 cells it is the 25-cell cold path's flow to 1e-6
// in every profile (the same branch, not another steady state); with the coarse start off the
// solve fails.
TEST(SteadyErodible, CoarseStartCarriesTheFlowACoarserGridReaches) {
  auto on_cells = [](int n, bool coarse_start) {
    Scene s = stress_sweep_scene("case_89")->scene();
    s.numerics.cells = n;
    s.numerics.transient_start = s.numerics.depth_start = s.numerics.front_following_start = false;
    s.numerics.coarse_start = coarse_start;
    Solved out;
    out.scene = s;
    out.problem = std::make_unique<SteadyProblem>(s, Grid::make(s.depth, n, s.numerics.grid, s.numerics.bed_refinement));
    out.report = solve_steady(*out.problem, out.x);
    return out;
  };
  const Solved fine = on_cells(50, true);
  ASSERT_TRUE(fine.report.converged) << fine.report.message;
  EXPECT_TRUE(fine.report.coarse_start) << fine.report.message;
  EXPECT_EQ(fine.report.coarse_start_cells, 25);
  EXPECT_LT(budget_residual(*fine.problem, fine.x), kBudgetTolerance);
  const Solved coarse = on_cells(25, false);
  ASSERT_TRUE(coarse.report.converged) << coarse.report.message;
  Solved back;
  back.scene = coarse.scene;
  back.problem = std::make_unique<SteadyProblem>(coarse.scene, coarse.problem->grid());
  back.report = carry_to_grid(*fine.problem, fine.x, *back.problem, back.x);
  ASSERT_TRUE(back.report.converged) << back.report.message;
  const double back_difference = profile_difference(back, coarse, true);
  EXPECT_LT(back_difference, 1e-6);
  std::printf("case 89: surface u_s %.4f m/s on 25 cells, %.4f on 50; carried back, max profile difference %.2e\n",
              summarize(*coarse.problem, coarse.x).surface_solid_velocity,
              summarize(*fine.problem, fine.x).surface_solid_velocity, back_difference);
  EXPECT_FALSE(on_cells(50, false).report.converged);
}

// The stress sweep's case_433 (exact inputs), 127 mm of 0.84 mm dry grains on an erodible bed at 19.7°, a
// slow flow near yield: on 50 cells the cold path solves it (from a resolved atmosphere); carried to
// 100 cells, Newton's full steps and the soft route fail, and the pseudo-transient route of
// carry_to_grid (what the coarse start uses) carries it. The carried flow must close its budgets
// on 100 cells; carried back to 50 (by Newton's step) it must be the 50-cell flow again: profiles
// within 1e-3 (measured 4.2e-4, where another steady state of a banded scene differs by O(0.1):
// the stress sweep's case 443: its two 25-cell states differ by 0.86 in αs). Its surface velocity is the grid's: 0.031 m/s on 100 cells against 0.094 on 50
// (the sweep's grid check says so too: 67 % from N/2).
TEST(SteadyCarry, PseudoTransientRouteCarriesWhatNewtonsStepsOvershoot) {
  auto on_cells = [](int n) {
    Solved out;
    out.scene = stress_sweep_scene("case_433")->scene();
    out.scene.numerics.cells = n;
    out.problem = std::make_unique<SteadyProblem>(
        out.scene, Grid::make(out.scene.depth, n, out.scene.numerics.grid, out.scene.numerics.bed_refinement));
    return out;
  };
  Solved coarse = on_cells(50);
  coarse.report = solve_steady(*coarse.problem, coarse.x);
  ASSERT_TRUE(coarse.report.converged) << coarse.report.message;
  EXPECT_FALSE(coarse.report.transient_start);
  Solved fine = on_cells(100);
  EXPECT_FALSE(carry_to_grid(*coarse.problem, coarse.x, *fine.problem, fine.x).converged);
  fine.report = carry_to_grid(*coarse.problem, coarse.x, *fine.problem, fine.x, false, 2000);
  ASSERT_TRUE(fine.report.converged) << fine.report.message;
  EXPECT_EQ(fine.report.message, "carried by a pseudo-transient from the interpolated state");
  EXPECT_LT(budget_residual(*fine.problem, fine.x), kBudgetTolerance);
  Solved back = on_cells(50);
  back.report = carry_to_grid(*fine.problem, fine.x, *back.problem, back.x);
  ASSERT_TRUE(back.report.converged) << back.report.message;
  EXPECT_LT(profile_difference(back, coarse, true), 1e-3);
  std::printf("case 433: surface u_s %.4f m/s on 50 cells, %.4f on 100 (%d iterations); carried back, profiles %.2e apart\n",
              summarize(*coarse.problem, coarse.x).surface_solid_velocity,
              summarize(*fine.problem, fine.x).surface_solid_velocity, fine.report.newton_iterations,
              profile_difference(back, coarse, true));
}

// The stress sweep's case_700 (exact inputs), 68 mm of 0.80 mm grains in water on a rigid bed at 13.8°: the
// cold path solves it on 50 cells (from a resolved atmosphere) and on no finer grid, and its
// 50-cell flow has bands of αs near the drag's switch at 0.2 (Eq. 6). Carried to 100 cells, Newton
// from the interpolated state and the soft route both fail (the grid check's carry, without the
// last resorts); the coarse start's carry gets there by its wide drag switch: widened to ±0.05 on
// 50 cells, solved on 100 and sharpened back there. The carried flow must close its budgets on 100
// cells, and its surface velocity must lie within 2 % of the 50-cell flow's (measured: 40.813
// against 41.413 m/s; on the sweep's 188 steady wet flows deeper than 50 ds that the grid check
// carried to half their cells, docs/data/sweep.csv's median change of u_s is 2.7 %).
TEST(SteadyCarry, WideDragSwitchRouteCarriesWhatTheSharpSwitchStops) {
  const Scene s = stress_sweep_scene("case_700")->scene();
  auto coarse = steady_problem_on(s, 50);
  Vector xc;
  const SolveReport r = solve_steady(*coarse, xc);
  ASSERT_TRUE(r.converged) << r.message;
  auto fine = steady_problem_on(s, 100);
  Vector x;
  const SolveReport plain = carry_to_grid(*coarse, xc, *fine, x);
  EXPECT_FALSE(plain.converged);
  EXPECT_EQ(plain.message.find("drag switch"), std::string::npos) << plain.message;
  const SolveReport wide = carry_to_grid(*coarse, xc, *fine, x, false, 2000);
  ASSERT_TRUE(wide.converged) << wide.message;
  EXPECT_EQ(wide.message, "carried at the drag switch ±0.05");
  EXPECT_EQ(fine->scene().numerics.drag_switch_width, s.numerics.drag_switch_width);
  EXPECT_LT(budget_residual(*fine, x), kBudgetTolerance);
  const double u_coarse = summarize(*coarse, xc).surface_solid_velocity;
  const double u_fine = summarize(*fine, x).surface_solid_velocity;
  EXPECT_NEAR(u_fine, u_coarse, 0.02 * u_coarse);
  std::printf("case 700: surface u_s %.3f m/s on 50 cells, %.3f carried to 100 at the wide switch (%d iterations)\n",
              u_coarse, u_fine, wide.newton_iterations);
}

}  // namespace
