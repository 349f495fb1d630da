// The steady solver's cold path on the stress sweep's slowest regression scenes (label
// `regression`: ctest -L regression, several minutes): the transient start's Newton order, Newton's
// homotopy, the column resumed, a failure's account of its column from rest, Eq. 7's switch, and
// the front-following start.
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

// The stress sweep's case_812: 198 mm of 1.3 mm grains in water on a rigid bed at 33.6°, between walls 34 mm
// apart. The column from rest runs 40,000 IDA steps to 23 s; from its state the pseudo-transient
// Newton (first Δτ = 0.1) walks away from the steady state, and Newton with Δτ = 1e4 from the
// first step converges (the former alone fails from the same state).
TEST(SteadyRigid, TransientStartTriesNewtonsOwnStepFirst) {
  const auto p = stress_sweep_scene("case_812");
  Vector x;
  expect_transient_start_solves(*p, x);
}

// The stress sweep's case_858 (exact inputs): 137 mm of 0.68 mm grains (ρs = 2953 kg/m³) in water on an
// erodible bed at 20.5° (φ = 16.6°), in a 54 mm channel. Every start before the last fails: the
// easy scene, the transient start (Newton from its column, stopped after 40,000 IDA steps at
// 33.6 s) and the depth start. Newton's homotopy from the column's last state reaches the flow.
// Expected, independently: `gwflow run` on the same inputs (transient Ŝ_r = 0.1 1/s) is still
// gaining speed when its 500,000 IDA steps run out at 80 s: solid discharge 0.80 → 0.95 m²/s from
// 40 to 80 s, surface u_s swinging between 78 and 87 m/s. The steady flow must lie ahead of that
// column: surface u_s above its highest (86.74 m/s) and solid discharge above its last (0.949 m²/s)
// (92.00 m/s and 1.096 m²/s when the test was written).
TEST(SteadyErodible, NewtonsHomotopyFromTheColumnsLastStateReachesTheFlow) {
  const auto p = stress_sweep_scene("case_858");
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.homotopy_start) << rep.message;
  EXPECT_FALSE(rep.transient_start || rep.depth_start) << rep.message;
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const SteadySummary sum = summarize(*p, x);
  EXPECT_GT(sum.surface_solid_velocity, 86.74);
  EXPECT_GT(sum.solid_discharge, 0.949);
}

// The stress sweep's case_136, from its exact inputs: 99 mm of 0.50 mm grains (ρs = 2071 kg/m³) in water on an
// erodible bed at 28.2° (φ = 37.6°), in a 21 mm channel. No start converges within the transient
// start's 40,000 IDA steps, the depth start's continuation and the homotopy's branch fail too; the
// column resumed past them, the cold path's last start, reaches its steady state (Newton from the
// column at 30.2 s), and its budgets close. Expected, independently: `gwflow run` on the same
// inputs (Ŝ_r = 0.1 1/s) overshoots (surface u_s 78.7 m/s at 20 s) and then swings about its
// steady state without settling, surface u_s 50.12–51.98 m/s from 35 s to 60 s, where its 500,000
// IDA steps run out (the flow is unstable in depth, 2.15 1/s in the sweep). The steady surface u_s
// must lie within 2 % of that range (the regularisation's share, as in Table 1's erodible case;
// 50.18 m/s when the test was written).
TEST(SteadyErodible, ResumedColumnReachesTheFlowWhereItsStepsRanOut) {
  const auto p = stress_sweep_scene("case_136");
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.resumed_column) << rep.message;
  EXPECT_FALSE(rep.transient_start || rep.depth_start || rep.homotopy_start) << rep.message;
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const SteadySummary sum = summarize(*p, x);
  EXPECT_GT(sum.surface_solid_velocity, 0.98 * 50.12);
  EXPECT_LT(sum.surface_solid_velocity, 1.02 * 51.98);
}

// The stress sweep's case_998, from its exact inputs but with the case files' budget for the column from rest
// (numerics.column_steps = 160,000; the sweep's 640,000 solves it, the next test): 176 mm of 1.1 mm
// grains in water on a rigid bed at 12.7° (φ = 24.6°). No start converges: the column from rest is
// still gaining speed when the transient start's steps run out and still when the resumed column's
// do (13 → 17.4 m/s over its last 17 s), and its coarse start's flow (solved on 25 cells) does not
// carry to 50. The failure must say what the column was doing, with a finite state, each start's
// attempt after it, and which key lets the column run on.
TEST(SteadyRigid, FailureSaysTheColumnFromRestWasStillGainingSpeed) {
  Scene s = stress_sweep_scene("case_998")->scene();
  s.numerics.column_steps = 160000;
  s.numerics.front_following_start = false;  // the account ends with the coarse start, as it did
  const auto p = steady_problem_on(s, s.numerics.cells);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_FALSE(rep.converged) << rep.message;
  EXPECT_EQ(rep.transient_column, ColumnMotion::accelerating) << rep.message;
  EXPECT_NE(rep.message.find("the column was still gaining speed"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("(numerics.column_steps = 160000 ran out; a larger one lets the column run on)"),
            std::string::npos)
      << rep.message;
  EXPECT_NE(rep.message.find("the depth start"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("Newton's homotopy"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("the column resumed"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("the coarse start"), std::string::npos) << rep.message;
  EXPECT_TRUE(x.allFinite());
  // The same, a start to a line (gwflow solve's error): every start of the cold path, in the order
  // tried; each one's clause is the whole account's, but the coarse start's, which says in short
  // that the 50-cell solve failed too and its own coarse start's 25-cell flow did not carry.
  const std::vector<std::string> order = {"the path from the easy scene", "the transient start", "the depth start",
                                          "Newton's homotopy from the column's last state", "the column resumed",
                                          "the coarse start"};
  ASSERT_EQ(rep.failed_starts.size(), order.size()) << rep.message;
  for (size_t k = 0; k < order.size(); ++k) {
    EXPECT_EQ(rep.failed_starts[k].start, order[k]);
    if (k + 1 < order.size()) {
      EXPECT_NE(rep.message.find(rep.failed_starts[k].why), std::string::npos) << order[k];
    }
  }
  EXPECT_EQ(rep.failed_starts.back().why, "no start converged on 50 cells either; 25 cells had a flow that did not carry to 50");
}

// The same case 998 with the stress sweep's budget (numerics.column_steps = 640,000, its spec): the
// column from rest, resumed past its 160,000 steps, settles after about 150 s (2,000 √(h/g) is its
// last checkpoint, 268 s) and Newton converges from it. Independent checks:
// the flow closes its budgets, it is the resumed column's (no later start ran), and its
// depth-only spectrum is stable (leading Re λ = −0.020 1/s when the test was written): a column from rest can
// settle only on a flow that small perturbations do not leave.
TEST(SteadyRigid, ColumnFromRestResumedToTheSweepsBudgetSettles) {
  const auto p = stress_sweep_scene("case_998");
  ASSERT_EQ(p->scene().numerics.column_steps, 640000);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.resumed_column) << rep.message;
  EXPECT_FALSE(rep.coarse_start) << rep.message;
  EXPECT_GT(rep.transient_time, 100.0) << rep.message;  // 160,000 steps end near 53 s
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const DepthStability d = depth_stability(*p, x);
  EXPECT_EQ(d.verdict, StabilityVerdict::stable) << d.message;
}

// The stress sweep's case_549, from its exact inputs (a failure class: a cell on Eq. 7's jump at Re = 1000):
// 145 mm of 1.7 mm grains in water on a rigid bed at 33.9°. Its steady state slips one cell of the
// dilute top at Re ≈ 1000, where Eq. 7 as printed makes K jump by 0.4 %; with that jump Newton
// stagnated at a scaled residual of 1.8e-2 on that cell's rows from every state of the column from
// rest, and every start failed (140 s). With the C¹ switch (numerics.reynolds_switch_width = 0.01)
// the transient start solves it. The solution must close its budgets and have a cell in the
// switch's window, and from it Newton on the sharp Eq. 7 must not converge (no discrete solution
// there with the jump).
TEST(SteadyRigid, ReynoldsSwitchGivesTheCellOnEq7sJumpASolution) {
  const auto p = stress_sweep_scene("case_549");
  Vector x;
  const SolveReport rep = expect_transient_start_solves(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  const Scene& s = p->scene();
  int in_window = 0;
  for (const auto& c : p->cell_states(x)) {
    const double re = closures::particle_reynolds_number(std::abs(c.slip), ClosureParams::of(s).drag);
    if (std::abs(re - 1000.0) <= 1000.0 * s.numerics.reynolds_switch_width) ++in_window;
  }
  EXPECT_GE(in_window, 1);
  Scene sharp = s;
  sharp.numerics.reynolds_switch_width = 0.0;
  p->set_scene(sharp);
  NewtonOptions newton;
  newton.tolerance = s.numerics.tolerance;
  newton.initial_pseudo_time = 1e4;
  Vector xs = x;
  const NewtonReport r = newton_solve(*p, xs, newton);
  EXPECT_FALSE(r.converged) << "the sharp Eq. 7 has a solution by this one: " << r.message;
}

// The front-following start alone on the paper's Table 1 erodible case (wet, the case's own 200
// uniform cells), whose ordinary cold path converges: it must find the same flow, on its own grid
// of as many cells. The reference is the same case on 400 uniform cells. The grid that follows
// αs's jumps puts its cells where the profile bends most (the granular surface), so its surface
// velocity must lie nearer the reference than the uniform 200 cells' does (measured: 5.0e-5
// relative against 1.6e-3, 17 regrids; below half of it is asserted). The uniform grids are not in
// the second-order range here (docs/validation.md: 6.4e-4 from 100 to 200 cells, 1.6e-3 from 200 to 400), so
// the reference's own error is not known; what is asserted is that the following grid lands nearer
// the finer grid's flow, and that its own grid check (the same kind of grid on 2N cells) changes
// it less than the uniform grid's doubling does.
TEST(SteadyFront, FollowingGridFindsTheTableOneFlow) {
  const Solved& uniform = cached("erodible_bed.toml");
  ASSERT_TRUE(uniform.report.converged);
  const int cells = uniform.problem->grid().cells();
  const Solved fine = solve("erodible_bed.toml", {fmt::format("numerics.cells={}", 2 * cells)});
  ASSERT_TRUE(fine.report.converged);
  SteadyProblem p(uniform.scene, uniform.problem->grid());
  Vector x;
  const SolveReport r = solve_on_following_grid(p, x);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_EQ(p.grid().cells(), cells);
  const double u = summarize(p, x).surface_solid_velocity,
               u_uniform = summarize(*uniform.problem, uniform.x).surface_solid_velocity,
               u_fine = summarize(*fine.problem, fine.x).surface_solid_velocity;
  const auto [narrow, broad] = std::minmax_element(p.grid().widths.begin(), p.grid().widths.end());
  EXPECT_GT(r.regrids, 0);
  EXPECT_LT(*narrow, 0.5 * p.grid().faces.back() / cells);
  EXPECT_LT(std::abs(u - u_fine), 0.5 * std::abs(u_uniform - u_fine));
  EXPECT_LT(budget_residual(p, x), kBudgetTolerance);
  EXPECT_NEAR(summarize(p, x).mean_solid_fraction, uniform.scene.mean_solid_fraction, 1e-9);
  const GridCheck g = check_on_grid(p, x, 2 * cells);
  ASSERT_TRUE(g.converged) << g.message;
  EXPECT_LT(g.relative_change, std::abs(u_uniform - u_fine) / u_fine);
  std::printf("following grid: u_s %.8g (uniform %.8g, 2N uniform %.8g); its check on 2N cells: %.3g\n", u, u_uniform,
              u_fine, g.relative_change);
  // The column moved onto that grid (cli/run.cpp's steady_state, for gwflow run --from-steady and
  // gwflow stability) rests there: the transient's residual at y' = 0 is the uniform column's
  // round-off, IDA over 20 √(h/g) keeps u_s and (conservation) the solid inventory, and the depth
  // spectrum has the uniform grid's unstable modes. The leading rate moves with the grid (measured:
  // 0.55 1/s here, 0.52 on the uniform 200 cells, 0.57 on 400, 0.63 on 100, and 0.28 on the grid
  // that follows the 100-cell flow), so only the count is asserted.
  TransientProblem on_following(p.scene(), p.grid());
  const TransientProblem on_uniform(uniform.scene, uniform.problem->grid());
  Vector y = on_following.from_steady(p, x);
  const StabilityResult sf = linear_stability(on_following, y, 1);
  const StabilityResult su = linear_stability(on_uniform, on_uniform.from_steady(*uniform.problem, uniform.x), 1);
  EXPECT_LT(sf.equilibrium_residual, 10.0 * su.equilibrium_residual);
  EXPECT_EQ(sf.unstable, su.unstable);
  std::printf("leading growth rate: %.4g 1/s on the following grid, %.4g on the uniform one\n",
              sf.eigenvalues.front().real(), su.eigenvalues.front().real());
  TransientOptions o;
  o.until = 20.0 * std::sqrt(p.scene().depth / p.scene().gravity);
  o.output_interval = o.until;
  const TransientHistory before = history_of(on_following, 0.0, y.data());
  const TransientReport tr = integrate_transient(on_following, y, o);
  ASSERT_TRUE(tr.completed) << tr.message;
  const TransientHistory after = history_of(on_following, tr.end_time, y.data());
  EXPECT_NEAR(after.surface_velocity, before.surface_velocity, 1e-9 * before.surface_velocity);
  EXPECT_NEAR(after.solid_volume, before.solid_volume, 1e-12 * before.solid_volume);
}

// The failure class the front-following start leaves on 100 cells with its path in μf alone
// (docs/stress-sweep.md): a wet column 155 mm deep of 0.50 mm grains of 1127 kg/m³ on a rigid bed at 9.5°, whose
// path from 100× the water's viscosity rides the viscous fluid's laminar flow (u_s ≈ 190 m/s =
// g sinθ h² / 2ν at 0.1 Pa s) down to about 0.046 Pa s and stalls there, every leg passing a fold,
// m going back and forth (measured: 20 s, 72 regrids; the same stall at 0.045 Pa s on 50 cells and
// at 0.044–0.046 with the slope smoothed over a grain; on 200 cells a leg with no step at 0.030).
// It must say so, in the start's terms, and leave the caller's problem on its own grid; where a
// change carries it on, this test says which. Where it stalls the column is one front, not a stack
// of layers (measured from the state there: αs falls 0.52 → 0.10 within 0.1 mm, across cells of
// 3–30 µm, and goes up nowhere by more than 0.05 above a low, short of inverted_layers' 0.15), so
// its message counts no dense layer on a dilute one (case 322's path in the sweep ends on 9: docs/stress-sweep.md).
TEST(SteadyFront, DeepColumnOfFineLightGrainsStallsAndSaysWhere) {
  const auto p = stress_sweep_scene("case_964");
  // The path in μf alone: the start's second path, in ρs, answers this case (long.front_following_density).
  Scene viscosity_only = p->scene();
  viscosity_only.numerics.front_following_grain_density = 0.0;
  p->set_scene(viscosity_only);
  const Grid scene_grid = p->grid();
  Vector x;
  const SolveReport r = solve_on_following_grid(*p, x);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("the path stalled"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("at μf = 0.04"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("its last state has 0 dense layer(s) lying on dilute ones"), std::string::npos)
      << r.message;
  EXPECT_GT(r.regrids, 0);
  EXPECT_EQ(p->grid().faces, scene_grid.faces);
}

}  // namespace
