// The steady solver on the paper's two cases: convergence from a cold start, exact discrete
// conservation (inventory, normal balance, momentum of each phase and of the mixture, Θ energy),
// grid convergence with the observed order, independence from the regularisation widths, and
// the profile features of the paper's Fig. 2 as NOTES.md reads them.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/long_wave.hpp"
#include "gwflow/continuum/stability.hpp"
#include "gwflow/continuum/steady1d.hpp"
#include "gwflow/continuum/steady_profiles.hpp"
#include "gwflow/continuum/sweep.hpp"
#include "gwflow/continuum/transient1d.hpp"

using namespace gwflow;

namespace {

struct Solved {
  Scene scene;
  std::unique_ptr<SteadyProblem> problem;
  Vector x;
  SolveReport report;
};

Solved solve(const std::string& file, std::vector<std::string> sets = {}, const Vector* warm = nullptr,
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

const Solved& cached(const std::string& file) {
  static std::map<std::string, Solved> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, solve(file)).first;
  return it->second;
}

std::vector<CellState<double>> states(const Solved& s) { return s.problem->cell_states(s.x); }

// Relative difference of the profiles (αs, u_s, u_f, Θ) of a interpolated onto b's centres: the
// worst field's RMS (or max-norm) change, by the library's comparison.
double profile_difference(const Solved& a, const Solved& b, bool max_norm = false) {
  return relative_difference(steady_profiles(*a.problem, a.x), steady_profiles(*b.problem, b.x), steady_fields(),
                             max_norm)
      .worst;
}

void expect_exact_budgets(const Solved& s) {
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


// The dry column's yield criterion (dry_column_stands): tan θ ≤ sin φ inside (Eq. 18), tan θ ≤ tan φ_w
// at a rigid bed (Eq. 20); expected values by hand from the case's φ = 20° (sin φ = 0.342, i.e.
// θ ≤ 18.88°); a wet scene never stands; and a scene below yield has no steady flow to find.
TEST(SteadyErodible, DryColumnBelowYieldStandsAndHasNoSteadyFlow) {
  auto scene = [](std::vector<std::string> sets) {
    sets.push_back("numerics.cells=50");
    return load_case(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml", sets);
  };
  ASSERT_NEAR(scene({}).friction.friction_angle, 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.8"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.95"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.slope_deg=5"})));  // wet
  const Scene rigid = load_case(std::string(GWFLOW_CASES_DIR) + "/rigid_bed.toml",
                                {"scene.fluid=none", "scene.slope_deg=10", "wall.friction_angle_deg=9"});
  EXPECT_FALSE(dry_column_stands(rigid));  // slides on the wall: tan 10° > tan 9°
  const Scene below = scene({"scene.fluid=none", "scene.slope_deg=10"});
  ASSERT_TRUE(dry_column_stands(below));
  SteadyProblem p(below, Grid::make(below.depth, below.numerics.cells, below.numerics.grid, below.numerics.bed_refinement));
  Vector x;
  const SolveReport r = solve_steady(p, x);
  // Either no flowing state is found, or what is found only creeps (the regularised law's creep).
  EXPECT_TRUE(!r.converged || summarize(p, x).jammed) << r.message;
}


// Skip what a scene does not need: a dilute scene (rigid case, α0 = 0.1 at 30°, e_d = 0.95: αs ≤ 0.37
// < α_min = 0.5) warm-started at 30.1° from 30° is solved without the frictional closure, and the result
// is the one with it in (the verification against the full residual, and an independent solve
// with the skip turned off, agree to the Newton tolerance). A dense scene (Table 1 rigid) keeps it.
TEST(SteadyRigid, DiluteWarmStartSkipsTheFrictionalClosureExactly) {
  auto solve = [](const std::string& file, std::vector<std::string> sets, double slope, const Vector* warm, bool skip,
                  SolveReport* rep) {
    sets.push_back("numerics.cells=50");
    sets.push_back(fmt::format("scene.slope_deg={}", slope));
    const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, sets);
    SteadyProblem p(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
    Vector x;
    SolveOptions o;
    if (warm) o.initial = *warm;
    o.skip_unneeded_closures = skip;
    *rep = solve_steady(p, x, o);
    return x;
  };
  const std::vector<std::string> dilute = {"scene.mean_solid_fraction=0.1", "grains.restitution_dry=0.95"};
  SolveReport r0, r1, r2;
  const Vector x0 = solve("rigid_bed.toml", dilute, 30.0, nullptr, true, &r0);
  ASSERT_TRUE(r0.converged) << r0.message;
  const Vector skipped = solve("rigid_bed.toml", dilute, 30.1, &x0, true, &r1);
  const Vector full = solve("rigid_bed.toml", dilute, 30.1, &x0, false, &r2);
  ASSERT_TRUE(r1.converged && r2.converged) << r1.message << " / " << r2.message;
  EXPECT_TRUE(r1.frictional_skipped);
  EXPECT_FALSE(r2.frictional_skipped);
  EXPECT_LT((skipped - full).cwiseAbs().maxCoeff(), 1e-7 * full.cwiseAbs().maxCoeff());
  const Vector d0 = solve("rigid_bed.toml", {}, 22.0, nullptr, true, &r0);
  ASSERT_TRUE(r0.converged) << r0.message;
  solve("rigid_bed.toml", {}, 22.1, &d0, true, &r1);
  EXPECT_TRUE(r1.converged);
  EXPECT_FALSE(r1.frictional_skipped);  // its bed is above α_min
}


// Regression (stress sweep case 402): dilute grains settled under ~8 cm of clear laminar water at 5°.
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

// Regression (stress sweep case 661): a dilute dry column (α0 = 0.22, 1 mm grains, 5 cm deep) on a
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

// A continuation in scene.depth (gwflow solve --continue scene.depth=a:b) must end on the solution
// that a cold solve at b gives: the grid follows the depth. Before, it kept the first depth and
// only the inventory α0 h changed, so the continued state was a different column.
TEST(SteadyRigid, ContinuationInDepthEndsOnTheDirectSolution) {
  const Solved& base = cached("rigid_bed.toml");
  ASSERT_TRUE(base.report.converged);
  const double h0 = base.scene.depth, h1 = 1.1 * h0;
  SteadyProblem p(base.scene, base.problem->grid());
  Vector x = base.x;
  ParameterFamily family{&p, [&](double h) {
                           Scene s = base.scene;
                           s.depth = h;
                           p.set_scene(s);
                         }};
  ContinuationOptions copt;
  copt.final_tolerance = base.scene.numerics.tolerance;
  const ContinuationReport c = arclength_continuation(family, x, h0, h1, copt);
  ASSERT_TRUE(c.reached) << c.message;
  EXPECT_NEAR(p.grid().faces.back(), h1, 1e-12 * h1);
  const Solved direct = solve("rigid_bed.toml", {fmt::format("scene.depth={:.17g}", h1)});
  ASSERT_TRUE(direct.report.converged) << direct.report.message;
  Solved continued;
  continued.scene = p.scene();
  continued.problem = std::make_unique<SteadyProblem>(p.scene(), p.grid());
  continued.x = x;
  EXPECT_LT(profile_difference(continued, direct, true), 1e-6);
}

// Grid::equidistributing against what it promises, checked by integrating the density afresh.
// The density is linear between the given faces, so Simpson's rule on each piece between the
// grids' faces is exact; the expected share of every cell is the total over N.
double integral_of_linear_density(const Grid& over, const std::vector<double>& rho, double a, double b) {
  auto at = [&](double z) {
    const int j = std::clamp(static_cast<int>(std::upper_bound(over.faces.begin(), over.faces.end(), z) - over.faces.begin()) - 1, 0,
                             over.cells() - 1);
    const double t = (z - over.faces[j]) / over.widths[j];
    return (1.0 - t) * rho[j] + t * rho[j + 1];
  };
  std::vector<double> cuts{a, b};
  for (double f : over.faces)
    if (f > a && f < b) cuts.push_back(f);
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k)
    sum += (cuts[k + 1] - cuts[k]) / 6.0 * (at(cuts[k]) + 4.0 * at(0.5 * (cuts[k] + cuts[k + 1])) + at(cuts[k + 1]));
  return sum;
}

TEST(Grid, EquidistributingAUniformDensityGivesUniformCells) {
  const Grid over = Grid::make(0.05, 37, GridKind::bed_refined, 4.0);
  const Grid g = Grid::equidistributing(over, std::vector<double>(38, 2.5), 20);
  ASSERT_EQ(g.cells(), 20);
  for (double w : g.widths) EXPECT_NEAR(w, 0.05 / 20, 1e-15);
  EXPECT_EQ(g.faces.back(), 0.05);
}

TEST(Grid, EquidistributingPutsTheSameIntegralInEveryCell) {
  // A bed-refined grid and a density peaked at a front at 30 mm of 50 (as αs's jump at a granular
  // surface makes a monitor |dαs/dz| peak), 1 + 200 exp(−((z − z0)/1 mm)²).
  const Grid over = Grid::make(0.05, 100, GridKind::bed_refined, 4.0);
  std::vector<double> rho;
  for (double z : over.faces) rho.push_back(1.0 + 200.0 * std::exp(-std::pow((z - 0.03) / 0.001, 2)));
  const Grid g = Grid::equidistributing(over, rho, 60);
  const double total = integral_of_linear_density(over, rho, 0.0, 0.05);
  for (int i = 0; i < g.cells(); ++i)
    EXPECT_NEAR(integral_of_linear_density(over, rho, g.faces[i], g.faces[i + 1]), total / 60, 1e-12 * total) << "cell " << i;
  // The cells crowd at the front: the one holding it is over 30× narrower than the bed's.
  const int at_front = static_cast<int>(std::upper_bound(g.faces.begin(), g.faces.end(), 0.03) - g.faces.begin()) - 1;
  EXPECT_LT(30.0 * g.widths[at_front], g.widths[0]);
}

TEST(Grid, FacesThatDoNotIncreaseAreRefused) {
  EXPECT_THROW(Grid::from_faces({0.0, 0.01, 0.01, 0.02, 0.03}), std::invalid_argument);
  EXPECT_THROW(Grid::from_faces({0.001, 0.01, 0.015, 0.02, 0.03}), std::invalid_argument);
  EXPECT_THROW(Grid::equidistributing(Grid::make(0.05, 10, GridKind::uniform, 1.0), std::vector<double>(11, -1.0), 10),
               std::invalid_argument);
  EXPECT_THROW(Grid::equidistributing(Grid::make(0.05, 10, GridKind::uniform, 1.0), std::vector<double>(11, 1.0), -1),
               std::invalid_argument);  // checked before any face is written
  EXPECT_NO_THROW(Grid::from_faces({0.0, 0.01, 0.015, 0.02, 0.03}));
}

// A grid resampled to twice its cells keeps its point density: on a geometric grid (ratio r per
// cell) each cell's ∫ρ, with ρ at a face the mean of its cells' 1/Δz, is (r + 2 + 1/r)/4 = 1 + 2e-4
// for r = 4^(1/49), so every second new face falls on an old one to within 1e-2 of a cell's width
// (the drift summed over 50 cells). A uniform grid stays uniform.
TEST(Grid, ResampledKeepsAGridsPointDensity) {
  const Grid g = Grid::make(0.05, 50, GridKind::bed_refined, 4.0);
  const Grid fine = g.resampled(100);
  ASSERT_EQ(fine.cells(), 100);
  EXPECT_EQ(fine.faces.back(), 0.05);
  for (int j = 0; j <= 50; ++j)
    EXPECT_NEAR(fine.faces[2 * j], g.faces[j], 1e-2 * g.widths[std::min(j, 49)]) << "face " << j;
  const Grid uniform = Grid::make(0.05, 40, GridKind::uniform, 1.0).resampled(20);
  for (double w : uniform.widths) EXPECT_NEAR(w, 0.05 / 20, 1e-15);
}

// A jump of 0.54 in αs at one face of a uniform 100-cell grid over 50 mm (at 30 mm, as a dense
// layer's surface over a dilute one): |dαs/dz| there, smoothed by 4 passes of [¼ ½ ¼], spreads
// over the faces 28–32 mm and keeps its sum, so ∫ρ = h + (h/0.6) 0.54 = 1.9 h, of which
// 4 mm + 0.9 h = 49 mm lies within 28–32 mm: 100 × 49/95 = 51.6 of the cells.
TEST(Grid, FollowingPutsTheCellsAJumpDrawsIntoIt) {
  const Grid g = Grid::make(0.05, 100, GridKind::uniform, 1.0);
  std::vector<double> alpha(100, 0.06);
  std::fill(alpha.begin(), alpha.begin() + 60, 0.6);
  const Grid f = g.following(alpha, 0.6, g, 4);
  ASSERT_EQ(f.cells(), 100);
  EXPECT_EQ(f.faces.back(), 0.05);
  int inside = 0;
  for (double z : f.centres) inside += z > 0.028 && z < 0.032;
  EXPECT_GE(inside, 51);
  EXPECT_LE(inside, 52);
  // No field gradient: the base grid's own density, the same grid back.
  const Grid same = g.following(std::vector<double>(100, 0.3), 0.6, g, 4);
  for (int i = 0; i <= 100; ++i) EXPECT_NEAR(same.faces[i], g.faces[i], 1e-15);
  EXPECT_THROW(g.following(alpha, 0.0, g, 4), std::invalid_argument);
}

// A depth continuation that comes back to the scene's depth (the depth start: from 20 ds down the
// column to the scene's h; a long-wave neighbour continued to and back) must come back to the
// grid the problem was built with, to the bit, and so to the same residual: the solve after it
// must not depend on the path the depth took. Before, each change of depth scaled the last grid,
// which ended some ulps off (and sweep case 106's last start converged or not by that).
TEST(SteadyRigid, DepthComesBackToItsGridToTheBit) {
  const Solved& base = cached("rigid_bed.toml");
  ASSERT_TRUE(base.report.converged);
  SteadyProblem p(base.scene, base.problem->grid());
  const Grid built = p.grid();
  Vector r0, r1;
  p.residual(base.x, r0);
  // The depth start's path, coarsely: geometric from 0.3 h up to h in 37 steps.
  for (int k = 0; k <= 37; ++k) {
    Scene s = base.scene;
    s.depth = base.scene.depth * std::pow(0.3, 1.0 - k / 37.0);
    p.set_scene(s);
  }
  p.set_scene(base.scene);
  for (size_t i = 0; i < built.faces.size(); ++i) ASSERT_EQ(p.grid().faces[i], built.faces[i]) << "face " << i;
  for (size_t i = 0; i < built.centres.size(); ++i) {
    ASSERT_EQ(p.grid().centres[i], built.centres[i]) << "centre " << i;
    ASSERT_EQ(p.grid().widths[i], built.widths[i]) << "width " << i;
  }
  p.residual(base.x, r1);
  EXPECT_EQ((r1 - r0).cwiseAbs().maxCoeff(), 0.0);
}

// A stress-sweep case (docs/sweep.csv) from its row's inputs, on the sweep's 100 cells.
std::unique_ptr<SteadyProblem> sweep_case(const std::string& bed, std::vector<std::string> sets) {
  sets.push_back("numerics.cells=100");
  const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/" + bed + "_bed.toml", sets);
  return std::make_unique<SteadyProblem>(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
}

// Case `index` of the stress sweep (cases/sweeps/stress.toml, docs/sweep.csv) as the sweep runs
// it: the sampled scene itself, so its inputs are the sweep's to the bit.
std::unique_ptr<SteadyProblem> stress_sweep_case(int index) {
  static const std::vector<SweepCase> sample =
      latin_hypercube(load_sweep_spec(std::string(GWFLOW_CASES_DIR) + "/sweeps/stress.toml"));
  const SweepCase& c = sample.at(index);
  if (c.index != index) throw std::logic_error("the stress sweep's sample is not in index order");
  const Scene& s = c.scene;
  return std::make_unique<SteadyProblem>(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
}

// Solves a sweep case that only the transient start reaches; the solution must close its budgets
// (both phases' momentum and Θ's energy, budget_residual).
SolveReport expect_transient_start_solves(SteadyProblem& p, Vector& x) {
  const SolveReport rep = solve_steady(p, x);
  EXPECT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.transient_start) << rep.message;
  if (rep.converged) {
    EXPECT_LT(budget_residual(p, x), kBudgetTolerance);
  }
  return rep;
}

// Stress-sweep case 808 (a failure class: no easy scene converges from any start): a dry column
// 155 mm deep of 7.7 mm grains on a rigid bed at 28.3°, steeper than its φ = 25.6°, between walls
// 36 mm apart. The cold path's last start runs the transient column from rest; it settles to a
// sidewall-held flow, and Newton and the sharpening of the regularisation finish from there.
// Without that start the solve fails. Its momentum budget is exact: gravity = sidewall + bed
// stress.
TEST(SteadyRigid, TransientStartSolvesWhatNoEasySceneReaches) {
  const auto p = stress_sweep_case(808);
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
  Scene s = stress_sweep_case(808)->scene();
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

// Sweep case 607: 49 mm of 0.73 mm grains on a dry rigid bed at 34.4°, φ = 24.3°. No easy scene
// converges, and the column from rest is still speeding up at 200 √(h/g) = 14 s (Newton from
// there fails: the transient start before 0cbb7ad gave up). Newton converges from its state
// later, so the transient start must have gone on past its first stretch (measured: from the
// column at 250 √(h/g) = 17.6 s, one of the tries every 50 √(h/g); at the 600 √(h/g) checkpoint
// before the grains' face flux of a nearly empty cell vanished with it). Its momentum budget is
// exact: gravity = sidewall + bed stress.
TEST(SteadyRigid, TransientStartGoesOnUntilTheColumnSettles) {
  const auto p = sweep_case(
      "rigid",
      {"scene.slope_deg=34.3754", "scene.depth=0.0486525", "grains.diameter=0.000729838", "grains.density=1432.11",
       "scene.mean_solid_fraction=0.603941", "grains.restitution_dry=0.504463", "grains.friction_angle_deg=24.2622",
       "wall.friction_angle_deg=24.2622", "scene.channel_width=3.66905", "scene.fluid=none"});
  Vector x;
  const SolveReport rep = expect_transient_start_solves(*p, x);
  ASSERT_TRUE(rep.converged);
  const double T = std::sqrt(0.0486525 / p->scene().gravity);
  EXPECT_GT(rep.transient_time, 200.0 * T) << rep.message;  // past its first stretch
  const SteadyBudgets b = budgets(*p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
}

// Sweep case 812: 198 mm of 1.3 mm grains in water on a rigid bed at 33.6°, between walls 34 mm
// apart. The column from rest runs 40,000 IDA steps to 23 s; from its state the pseudo-transient
// Newton (first Δτ = 0.1) walks away from the steady state, and Newton with Δτ = 1e4 from the
// first step converges (measured: the former alone fails from the same state). The times were
// measured on the CSV's 6-digit inputs; the test runs the sweep's own (the sweep's row: 21.3 s).
TEST(SteadyRigid, TransientStartTriesNewtonsOwnStepFirst) {
  const auto p = stress_sweep_case(812);
  Vector x;
  expect_transient_start_solves(*p, x);
}

// Sweep case 578: 125 mm of 1.3 mm grains, dry, on an erodible bed at 20.5° (φ = 20.5°: it cannot
// stand) between walls 25 mm apart. No easy scene's path reaches it, and the transient start fails
// too (sharpening the regularisation from the column's state folds back). The depth start solves
// it: the column 27 mm (20 ds) deep, continued in depth. The result is a slow sidewall-held flow, a
// surface layer 3.4 mm thick at u_s ≈ 0.05 m/s over static grains (measured on the CSV's 6-digit
// inputs; the test runs the sweep's own). Its momentum budget is exact: gravity = sidewall + bed
// stress; all budgets close.
TEST(SteadyErodible, DepthStartReachesADeepSidewallHeldColumn) {
  const auto p = stress_sweep_case(578);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.depth_start) << rep.message;
  EXPECT_NEAR(p->grid().faces.back(), p->scene().depth, 1e-12);
  const SteadyBudgets b = budgets(*p, x);
  EXPECT_LT(std::abs(b.solid_gravity - b.sidewall - b.solid_bed_stress) / b.solid_gravity, 1e-6);
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
}

// Sweep case 2: 89 mm of 0.66 mm grains in water on a rigid bed at 7.9° (a failure class: the
// depth continuation stalls on the drag switch). Continued in depth on the scene's switch (±1e-3
// about αs = 0.2), the deepening column's dense bands slide their dilute layers (αs ≈ 0.2) across
// the switch, and the path stalls at 26.214 mm; the depth start continues on a ±0.05 switch and
// sharpens it at the scene's depth. The transient start is off: the claim is the depth start's.
// Independent checks: no cell lies within 0.01 of αs = 0.2, so the state solves Eq. 6 with the
// sharp switch as printed (its residual recomputed at width 0); its budgets close. (The depths
// were measured on the CSV's 6-digit inputs; the test runs the sweep's own.)
TEST(SteadyRigid, DepthStartCrossesTheDragSwitchOnAWideOne) {
  Scene s = stress_sweep_case(2)->scene();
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

// Sweep case 528: 127 mm of 1.1 mm grains in water on an erodible bed at 19° (φ = 17.9°). No
// easy scene converges, and the column from rest is still gaining speed when the transient start's
// 40,000 IDA steps run out at 52.6 s (460 √(h/g)); the depth start (on the wide drag switch)
// reaches a steady flow. Independent check: `gwflow run` (Ŝ_r = 0.1) takes the column from rest's
// mean u_s (solid discharge / solid volume) through 51.0 m/s at 76 s and 55.7 m/s at 88 s: the
// steady flow it is heading for is faster than 51 m/s (56.0 m/s measured; these on the CSV's
// 6-digit inputs, the test on the sweep's own).
TEST(SteadyErodible, DepthStartReachesTheFlowTheColumnFromRestIsStillGainingSpeedTowards) {
  const auto p = stress_sweep_case(528);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.depth_start) << rep.message;
  EXPECT_EQ(rep.transient_column, "accelerating") << rep.message;
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const SteadySummary sum = summarize(*p, x);
  EXPECT_GT(sum.solid_discharge / (sum.mean_solid_fraction * p->scene().depth), 51.0);
}

// Sweep case 32 (the sweep's exact inputs, from `gwflow sweep --print-cases`): 48 mm of 0.55 mm
// grains in water at α0 = 0.647, a dense plug sliding at 10.8 m/s on an erodible bed at 19.6°. Both
// its transient start and its depth start reached the scene, and both last legs' final Newton (the
// yield regularisation's sharpening; the drag switch's) stagnated at a scaled residual of 1.7e-8,
// the rows of the plug's top cells taking turns (1e4 above the residual's round-off level, the
// linear solve exact to 1e-23). The sweep counted it failed, though the steady solver itself
// accepts an end below √tolerance = 1e-5. A leg that ends at the scene now takes that rule
// (ContinuationOptions::accept_stagnated_end): the transient start's solves it. Independent of
// Newton's residual: the state must close its momentum and Θ budgets.
TEST(SteadyErodible, ALegEndingAtTheSceneTakesTheSolversFinalAcceptance) {
  const auto p = stress_sweep_case(32);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.transient_start) << rep.message;
  EXPECT_LT(rep.residual_norm, std::sqrt(p->scene().numerics.tolerance));
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  EXPECT_GT(summarize(*p, x).surface_solid_velocity, 10.0);  // the plug slides (measured 10.76 m/s)
  // Its long-wave neighbours stagnate alike (3e-8): continued to, they take the same rule.
  LongWaveOptions neighbours;
  neighbours.derivatives = FamilyDerivatives::differences;
  const LongWaveResult lw = long_wave_stability(*p, x, neighbours);
  EXPECT_GE(lw.continued_solves, 1);
  EXPECT_TRUE(std::isfinite(lw.max_growth_rate));
}

// Sweep case 858 (exact inputs): 137 mm of 0.68 mm grains (ρs = 2953 kg/m³) in water on an
// erodible bed at 20.5° (φ = 16.6°), in a 54 mm channel. Every start before the last fails: the
// easy scene, the transient start (Newton from its column, stopped after 40,000 IDA steps at
// 33.6 s) and the depth start. Newton's homotopy from the column's last state reaches the flow.
// Expected, independently: `gwflow run` on the same inputs (transient Ŝ_r = 0.1 1/s) is still
// gaining speed when its 500,000 IDA steps run out at 80 s: solid discharge 0.80 → 0.95 m²/s from
// 40 to 80 s, surface u_s swinging between 78 and 87 m/s. The steady flow must lie ahead of that
// column: surface u_s above its highest (86.74 m/s) and solid discharge above its last (0.949 m²/s)
// (measured: 92.00 m/s and 1.096 m²/s). Before, this test ran sweep case 72, which the transient
// start itself now solves (the same flow, solid discharge 0.2998 m²/s) since the grains' face flux
// of a nearly empty cell vanishes with it (transient1d.cpp).
TEST(SteadyErodible, NewtonsHomotopyFromTheColumnsLastStateReachesTheFlow) {
  const auto p = stress_sweep_case(858);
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

// Sweep case 136, from its exact inputs: 99 mm of 0.50 mm grains (ρs = 2071 kg/m³) in water on an
// erodible bed at 28.2° (φ = 37.6°), in a 21 mm channel. No start converges within the transient
// start's 40,000 IDA steps, the depth start's continuation and the homotopy's branch fail too; the
// column resumed past them, the cold path's last start, reaches its steady state (Newton from the
// column at 30.2 s), and its budgets close. Expected, independently: `gwflow run` on the same
// inputs (Ŝ_r = 0.1 1/s) overshoots (surface u_s 78.7 m/s at 20 s) and then swings about its
// steady state without settling, surface u_s 50.12–51.98 m/s from 35 s to 60 s, where its 500,000
// IDA steps run out (the flow is unstable in depth, 2.15 1/s in the sweep). The steady surface u_s
// must lie within 2 % of that range (the regularisation's share, as in Table 1's erodible case;
// measured 50.18 m/s). Before, this test ran sweep case 106, whose resumed column now ends at
// 32.7 s, short of the 33.7 s where Newton had converged, since the grains' face flux of a nearly
// empty cell vanishes with it (transient1d.cpp): it fails (the README's sweep, change 22).
TEST(SteadyErodible, ResumedColumnReachesTheFlowWhereItsStepsRanOut) {
  const auto p = stress_sweep_case(136);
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

// Sweep case 998, from its exact inputs but with the case files' budget for the column from rest
// (numerics.column_steps = 160,000; the sweep's 640,000 solves it, the next test): 176 mm of 1.1 mm
// grains in water on a rigid bed at 12.7° (φ = 24.6°). No start converges: the column from rest is
// still gaining speed when the transient start's steps run out and still when the resumed column's
// do (13 → 17.4 m/s over its last 17 s), and its coarse start's flow (solved on 25 cells) does not
// carry to 50. The failure must say what the column was doing, with a finite state, each start's
// attempt after it, and which key lets the column run on. (Case 135, this test's case before,
// converges since Eq. 7's switch is C¹, below; case 106 before it since the depth start's grid is
// exact.)
TEST(SteadyRigid, FailureSaysTheColumnFromRestWasStillGainingSpeed) {
  Scene s = stress_sweep_case(998)->scene();
  s.numerics.column_steps = 160000;
  s.numerics.front_following_start = false;  // the account ends with the coarse start, as it did
  const auto p = steady_problem_on(s, s.numerics.cells);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_FALSE(rep.converged) << rep.message;
  EXPECT_EQ(rep.transient_column, "accelerating") << rep.message;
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
// last checkpoint, 268 s) and Newton converges from it. A failure class of the sweep on 78068b4
// (one of its 9 failures; with 4× the steps, 2 of them converge, 998 and 716). Independent checks:
// the flow closes its budgets, it is the resumed column's (no later start ran), and its
// depth-only spectrum is stable (measured: leading Re λ = −0.020 1/s): a column from rest can
// settle only on a flow that small perturbations do not leave.
TEST(SteadyRigid, ColumnFromRestResumedToTheSweepsBudgetSettles) {
  const auto p = stress_sweep_case(998);
  ASSERT_EQ(p->scene().numerics.column_steps, 640000);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.resumed_column) << rep.message;
  EXPECT_FALSE(rep.coarse_start) << rep.message;
  EXPECT_GT(rep.transient_time, 100.0) << rep.message;  // 160,000 steps end at 53.4 s (docs/sweep.csv on 78068b4)
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  const DepthStability d = depth_stability(*p, x);
  EXPECT_EQ(d.verdict, "stable") << d.message;
}

// Sweep case 549, from its exact inputs (a failure class: a cell on Eq. 7's jump at Re = 1000):
// 145 mm of 1.7 mm grains in water on a rigid bed at 33.9°. Its steady state slips one cell of the
// dilute top at Re ≈ 1000, where Eq. 7 as printed makes K jump by 0.4 %; with that jump Newton
// stagnated at a scaled residual of 1.8e-2 on that cell's rows from every state of the column from
// rest, and every start failed (140 s). With the C¹ switch (numerics.reynolds_switch_width = 0.01)
// the transient start solves it. The solution must close its budgets and have a cell in the
// switch's window, and from it Newton on the sharp Eq. 7 must not converge (no discrete solution
// there with the jump).
TEST(SteadyRigid, ReynoldsSwitchGivesTheCellOnEq7sJumpASolution) {
  const auto p = stress_sweep_case(549);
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

// Sweep case 89 (exact inputs) on 50 cells, with the transient and depth starts off: 178 mm of
// 0.56 mm grains in water on an erodible bed at 9.5°. On 50 cells no easy scene converges from any
// start; on 25 the cold path's own path from the easy scene does (measured: 29 continuation steps).
// The coarse start solves it there and carries it to 50 cells. Independent checks: the flow closes
// its budgets on 50 cells, and carried back to 25 cells it is the 25-cell cold path's flow to 1e-6
// in every profile (the same branch, not another steady state); with the coarse start off the
// solve fails.
TEST(SteadyErodible, CoarseStartCarriesTheFlowACoarserGridReaches) {
  auto on_cells = [](int n, bool coarse_start) {
    Scene s = stress_sweep_case(89)->scene();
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

// Sweep case 433 (exact inputs), 127 mm of 0.84 mm dry grains on an erodible bed at 19.7°, a
// slow flow near yield: on 50 cells the cold path solves it (from a resolved atmosphere); carried to
// 100 cells, Newton's full steps and the soft route fail, and the pseudo-transient route of
// carry_to_grid (what the coarse start uses) carries it. The carried flow must close its budgets
// on 100 cells; carried back to 50 (by Newton's step) it must be the 50-cell flow again: profiles
// within 1e-3 (measured 4.2e-4, where another steady state of a banded scene differs by O(0.1):
// sweep case 443's two 25-cell states by 0.86 in αs). Its surface velocity is the grid's: 0.031 m/s on 100 cells against 0.094 on 50
// (the sweep's grid check says so too: 67 % from N/2). Before, this test ran sweep case 443 on 25
// and 50 cells, whose 25-cell flow came from the transient column from rest; the grains' face flux
// of a nearly empty cell (transient1d.cpp) moved where that column settles, to another 25-cell
// steady state that Newton carries.
TEST(SteadyCarry, PseudoTransientRouteCarriesWhatNewtonsStepsOvershoot) {
  auto on_cells = [](int n) {
    Solved out;
    out.scene = stress_sweep_case(433)->scene();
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

// Sweep case 700 (exact inputs), 68 mm of 0.80 mm grains in water on a rigid bed at 13.8°: the
// cold path solves it on 50 cells (from a resolved atmosphere) and on no finer grid, and its
// 50-cell flow has bands of αs near the drag's switch at 0.2 (Eq. 6). Carried to 100 cells, Newton
// from the interpolated state and the soft route both fail (the grid check's carry, without the
// last resorts); the coarse start's carry gets there by its wide drag switch: widened to ±0.05 on
// 50 cells, solved on 100 and sharpened back there. Before that route the sweep counted the case a
// numerical failure (d412cc2's docs/sweep.csv). The carried flow must close its budgets on 100
// cells, and its surface velocity must lie within 2 % of the 50-cell flow's (measured: 40.813
// against 41.413 m/s; on the sweep's 188 steady wet flows deeper than 50 ds that the grid check
// carried to half their cells, docs/sweep.csv's median change of u_s is 2.7 %).
TEST(SteadyCarry, WideDragSwitchRouteCarriesWhatTheSharpSwitchStops) {
  const Scene s = stress_sweep_case(700)->scene();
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

// ‖(∂F/∂y + λ ∂F/∂y') v‖ / ‖∂F/∂y v‖ of the leading mode of `st` (linear_stability with its
// eigenvector), with ∂F/∂y v by central differences along v's real and imaginary parts and
// ∂F/∂y' v exactly (F is linear in y'): the eigenpair checked against the linearised residual
// itself, not the QZ that found it.
double eigenpair_residual(const TransientProblem& tp, const StabilityResult& st) {
  const std::complex<double> lambda = st.modes.at(0).rate;
  const int n = tp.size();
  const std::vector<double> sc = tp.scales();
  const Eigen::VectorXcd& v = st.modes[0].vector;
  double vmax = 0.0;
  for (int k = 0; k < n; ++k) vmax = std::max(vmax, std::abs(v[k]) / sc[k]);
  const double eps = 1e-7 / vmax;
  const Vector& y = st.equilibrium;
  const Vector zero = Vector::Zero(n);
  auto apply = [&](const Vector& dir, Vector& jv, Vector& mv) {
    Vector fp(n), fm(n), f0(n), fv(n);
    const Vector yp = y + eps * dir, ym = y - eps * dir;
    if (!tp.residual(yp.data(), zero.data(), fp.data()) || !tp.residual(ym.data(), zero.data(), fm.data()) ||
        !tp.residual(y.data(), zero.data(), f0.data()) || !tp.residual(y.data(), dir.data(), fv.data()))
      throw std::runtime_error("eigenpair_residual: a perturbed state is not admissible");
    jv = (fp - fm) / (2.0 * eps);
    mv = fv - f0;
  };
  Vector jr, mr, ji, mi;
  apply(v.real(), jr, mr);
  apply(v.imag(), ji, mi);
  const std::complex<double> i(0.0, 1.0);
  const Eigen::VectorXcd jv = jr.cast<std::complex<double>>() + i * ji.cast<std::complex<double>>();
  const Eigen::VectorXcd mv = mr.cast<std::complex<double>>() + i * mi.cast<std::complex<double>>();
  return (jv + lambda * mv).norm() / jv.norm();
}

// A stress-sweep case's steady flow, and the same state as the transient column's equilibrium.
struct SweepEquilibrium {
  std::unique_ptr<SteadyProblem> problem;
  Vector x;
  std::unique_ptr<TransientProblem> transient;
  Vector y;
};
SweepEquilibrium sweep_equilibrium(int index) {
  SweepEquilibrium e;
  e.problem = stress_sweep_case(index);
  const SolveReport rep = solve_steady(*e.problem, e.x);
  if (!rep.converged) throw std::runtime_error(fmt::format("sweep case {} did not converge: {}", index, rep.message));
  e.transient = std::make_unique<TransientProblem>(e.problem->scene(), e.problem->grid());
  e.y = e.transient->from_steady(*e.problem, e.x);
  return e;
}

// The componentwise backward error of the leading mode of `st` as an eigenpair of the pencil
// linear_stability solves (∂F/∂y by central differences at kStabilityJacobianStep of each
// unknown's scale, ∂F/∂y' exactly): max_i |(A v + λ B v)_i| / (|A| |v| + |λ| |B| |v|)_i, which no
// scaling of rows or columns changes (Oettli–Prager).
double pencil_backward_error(const TransientProblem& tp, const StabilityResult& st) {
  const int n = tp.size();
  const std::vector<double> sc = tp.scales();
  const Vector& y = st.equilibrium;
  const Vector zero = Vector::Zero(n);
  Eigen::MatrixXd A(n, n), B(n, n);
  Vector fp(n), fm(n), f0(n);
  tp.residual(y.data(), zero.data(), f0.data());
  for (int j = 0; j < n; ++j) {
    Vector y1 = y;
    const double e = kStabilityJacobianStep * sc[j];
    y1[j] += e;
    tp.residual(y1.data(), zero.data(), fp.data());
    y1[j] -= 2.0 * e;
    tp.residual(y1.data(), zero.data(), fm.data());
    A.col(j) = (fp - fm) / (2.0 * e);
    Vector e_j = zero;
    e_j[j] = 1.0;
    tp.residual(y.data(), e_j.data(), fp.data());
    B.col(j) = fp - f0;
  }
  const std::complex<double> lambda = st.modes.at(0).rate;
  const Eigen::VectorXcd& v = st.modes[0].vector;
  const Eigen::VectorXcd r = A.cast<std::complex<double>>() * v + lambda * (B.cast<std::complex<double>>() * v);
  const Eigen::VectorXd bound = A.cwiseAbs() * v.cwiseAbs() + std::abs(lambda) * (B.cwiseAbs() * v.cwiseAbs());
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
    if (bound[i] > 0) worst = std::max(worst, std::abs(r[i]) / bound[i]);
  return worst;
}

// Sweep case 89 (exact inputs) on the sweep's 100 cells, the transient and depth starts off (so
// that it fails in seconds, as the full cold path does in 234 s): the coarse start solves it on 50
// cells (from 25) and cannot carry that flow to 100. The failure must hand the 50-cell flow back
// (SolveReport::uncarried_flow): a steady state of the scene on 50 cells, its budgets closed. Its
// depth-only spectrum (depth_stability) says whether it is a flow that could be seen: it is
// unstable (measured: 6 growing modes, the fastest at 23.8 1/s, oscillating at 321 1/s). The
// leading eigenpair is checked against the linearised transient residual itself, by finite
// differences and not the QZ: ‖(∂F/∂y + λ ∂F/∂y') v‖ ≪ ‖∂F/∂y v‖.
TEST(SteadyErodible, FailureHandsBackTheUncarriedCoarseFlowAndItsSpectrum) {
  Scene s = stress_sweep_case(89)->scene();
  s.numerics.transient_start = s.numerics.depth_start = s.numerics.front_following_start = false;
  auto fine = steady_problem_on(s, 100);
  Vector x;
  const SolveReport rep = solve_steady(*fine, x);
  ASSERT_FALSE(rep.converged);
  ASSERT_EQ(rep.uncarried_flow_cells, 50) << rep.message;
  const auto coarse = steady_problem_on(s, 50);
  ASSERT_EQ(rep.uncarried_flow.size(), coarse->size());
  EXPECT_LT(budget_residual(*coarse, rep.uncarried_flow), kBudgetTolerance);
  const DepthStability d = depth_stability(*coarse, rep.uncarried_flow);
  ASSERT_EQ(d.verdict, "unstable") << d.message;
  EXPECT_EQ(d.cells, 50);
  EXPECT_GT(d.unstable_modes, 0);
  EXPECT_GT(d.max_growth_rate, 0.0);
  // The same leading eigenvalue with its eigenvector computed (depth_stability skips it).
  const TransientProblem tp(coarse->scene(), coarse->grid());
  const StabilityResult st = linear_stability(tp, tp.from_steady(*coarse, rep.uncarried_flow), 1);
  ASSERT_EQ(st.modes.size(), 1u);
  const std::complex<double> lambda = st.modes[0].rate;
  EXPECT_NEAR(lambda.real(), d.max_growth_rate, 1e-8 * std::abs(lambda));
  EXPECT_NEAR(std::abs(lambda.imag()), d.angular_frequency, 1e-8 * std::abs(lambda));
  const double relative = eigenpair_residual(tp, st);
  EXPECT_LT(relative, 1e-4);
  // The plain pencil (what linear_stability solved before it balanced every pencil), where its QZ
  // converges: the same leading eigenvalue, and its eigenvector an eigenvector of the linearisation,
  // so the balanced one's, scaled back, is right.
  const StabilityResult plain = linear_stability(tp, tp.from_steady(*coarse, rep.uncarried_flow), 1, false);
  ASSERT_EQ(plain.modes.size(), 1u);
  EXPECT_TRUE(st.balanced);
  EXPECT_FALSE(plain.balanced);
  const std::complex<double> b = plain.modes[0].rate;  // of a complex pair, either may come first
  EXPECT_NEAR(std::min(std::abs(b - lambda), std::abs(b - std::conj(lambda))), 0.0, 1e-8 * std::abs(lambda));
  EXPECT_EQ(plain.unstable, st.unstable);
  EXPECT_LT(eigenpair_residual(tp, plain), 1e-4);
  std::printf("case 89: the uncarried 50-cell flow (surface u_s %.3f m/s): %d growing depth-only modes, the fastest "
              "λ = %.4g %+.4gi 1/s; eigenpair residual %.1e\n",
              summarize(*coarse, rep.uncarried_flow).surface_solid_velocity, d.unstable_modes, lambda.real(),
              lambda.imag(), relative);
}

// Sweep case 10 (exact inputs), 103 mm of dry grains on an erodible bed at 29.8°, with an
// atmosphere down to αs ~ 1e-33 and Θ ~ 5e-14: its spectrum's pencil has rows and columns some 30
// decades apart. linear_stability balances every pencil by powers of 2; on this one the plain QZ
// loses eigenvalues (measured: 307 finite of the pencil's 398, the atmosphere's β below the
// 1e-10 cut; on other dry columns, 101, 891 and 525, it does not converge at all). The balanced
// pencil must have as many finite eigenvalues as ∂F/∂y' has nonzero rows: the transient's
// unknowns less its algebraic rows (the bed conditions), counted here from ∂F/∂y' itself, which
// the residual gives exactly (F is linear in y'). That the balanced pencil's eigenvalues and
// eigenvectors, scaled back, are right is checked where both converge, on case 89's 50-cell flow
// (FailureHandsBackTheUncarriedCoarseFlowAndItsSpectrum).
// depth_stability's verdict from its two spectra (the Jacobian differenced at 1e-7 and 1e-6 of
// each unknown's scale): leading with positive growth rates within 10 % of each other is
// unstable, even where one spectrum's round-off bound counts no growing mode; growing in neither
// is stable, whatever the leading rates (both within round-off of 0); anything else says the
// spectrum's lead is the difference quotient's, not the flow's. The values are the measured ones
// of sweep cases 756 (0.034356 at both steps), 300 (0.178867 and 0.178124), 126 (7.34416 and
// 7.30099, no growing mode counted at 1e-7), 524 (749,141 and 5.8552, 11 counted at 1e-7) and of
// the stable case 234 (6.86e-6 and 5.22e-6, within round-off), all with the plain QZ and its old
// 1e-10 |λ|max bound; then balanced, with the n ε |λ|max bound: 524 (14,306 and 0.0018746, 14 and
// 1 counted) and 644 (0.199634 at both, 67 counted at both); the other pairs are made up.
TEST(DepthStability, VerdictNeedsBothSpectraToAgree) {
  EXPECT_EQ(depth_verdict(2, 0.034356, 2, 0.034356), "unstable");
  EXPECT_EQ(depth_verdict(1, 0.178867, 1, 0.178124), "unstable");
  EXPECT_EQ(depth_verdict(0, 7.34416, 2, 7.30099), "unstable");
  EXPECT_EQ(depth_verdict(11, 749141.0, 3, 5.8552), "unresolved");
  EXPECT_EQ(depth_verdict(0, 6.86e-6, 0, 5.22e-6), "stable");
  EXPECT_EQ(depth_verdict(14, 14306.4, 1, 0.00187459), "unresolved");
  EXPECT_EQ(depth_verdict(67, 0.199634, 67, 0.199634), "unstable");
  EXPECT_EQ(depth_verdict(3, 1.0, 3, 1.2), "unresolved");   // 17 % apart
  EXPECT_EQ(depth_verdict(3, 1.0, 3, 1.09), "unstable");    // 8 % apart
  EXPECT_EQ(depth_verdict(2, 0.2, 0, -0.1), "unresolved");  // grows in one only
  EXPECT_EQ(depth_verdict(0, -0.1, 2, 0.2), "unresolved");
}

TEST(SteadyErodible, DepthSpectrumOfADryColumnUnderAnAtmosphereNeedsTheBalancedPencil) {
  auto p = stress_sweep_case(10);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  const TransientProblem tp(p->scene(), p->grid());
  const Vector y = tp.from_steady(*p, x);
  const int n = tp.size();
  const Vector zero = Vector::Zero(n);
  Vector f0(n), f1(n);
  ASSERT_TRUE(tp.residual(y.data(), zero.data(), f0.data()));
  std::vector<bool> differential(n, false);
  for (int j = 0; j < n; ++j) {
    Vector e = zero;
    e[j] = 1.0;
    tp.residual(y.data(), e.data(), f1.data());
    for (int i = 0; i < n; ++i)
      if (f1[i] != f0[i]) differential[i] = true;
  }
  const int rows = static_cast<int>(std::count(differential.begin(), differential.end(), true));
  const StabilityResult st = linear_stability(tp, y, 0);
  EXPECT_TRUE(st.balanced);
  EXPECT_EQ(static_cast<int>(st.eigenvalues.size()), rows);
  EXPECT_LT(rows, n);  // the bed conditions are algebraic
  const DepthStability d = depth_stability(*p, x);
  ASSERT_NE(d.verdict, "error") << d.message;
  std::printf("case 10: %d finite eigenvalues of %d unknowns (%d differential rows); %s, %d growing modes, leading "
              "λ = %.4g %+.4gi 1/s; equilibrium residual %.1e\n",
              static_cast<int>(st.eigenvalues.size()), n, rows, d.verdict.c_str(), d.unstable_modes, d.max_growth_rate,
              d.angular_frequency, d.equilibrium_residual);
}

// Sweep case 644 (exact inputs), 131 mm of 1.1 mm dry grains on a rigid bed at 29.5° (φ = 38.6°),
// most of it a plug creeping at the regularisation's rate. Its depth-only spectrum has a band of
// growing modes (measured: 67, at 0.18–0.20 1/s) that the plain QZ's round-off bound hid; they lie
// in the plug (the leading mode wholly in its cells sheared below 10 Ŝ_r) and grow faster as Ŝ_r falls
// (measured, the flow solved at each: 0.10, 0.11, 0.20, 0.48 and 1.23 1/s at Ŝ_r = 1e-2, 3e-3,
// 1e-3, 3e-4 and 1e-4): the Coulomb limit of the regularised plug has no bounded growth rate. Sweep
// case 126 (rigid, wet, 7.34 1/s), the other way: its leading mode is in the sheared layer and the
// same at the sharper Ŝ_r to 1e-3 (measured: 7.34416 and 7.34438 1/s). The plug band's eigenvectors
// are ill-conditioned (644's leading one: componentwise backward error 0.05 even refined, 0.27 as
// the QZ gives it); its eigenvalue is not (σ_min of the balanced A + λB at it: 0 to round-off,
// against 1.3e-5 at λ/2, measured).
TEST(DepthStability, PlugModesGrowAsTheRegularisationSharpensAndTheFlowsDoNot) {
  // The sweep's depth-only answer for its steady flow, printed.
  auto unstable_case = [](int index) {
    auto p = stress_sweep_case(index);
    Vector x;
    EXPECT_TRUE(solve_steady(*p, x).converged);
    const DepthStability d = depth_stability(*p, x);
    EXPECT_EQ(d.verdict, "unstable") << d.message;
    EXPECT_TRUE(std::isfinite(d.sharper_growth_rate)) << d.message;
    std::printf("case %d: %d growing, leading %.5g 1/s (%.3f weakly sheared), %.5g 1/s at Ŝ_r / √10\n", index,
                d.unstable_modes, d.max_growth_rate, d.mode_in_weak_shear, d.sharper_growth_rate);
    return d;
  };
  const DepthStability plug = unstable_case(644);
  EXPECT_GT(plug.unstable_modes, 10);
  EXPECT_NEAR(plug.check_growth_rate, plug.max_growth_rate, 1e-4 * plug.max_growth_rate);
  EXPECT_GT(plug.mode_in_weak_shear, 0.99);
  EXPECT_GT(plug.sharper_growth_rate, 1.5 * plug.max_growth_rate);
  const DepthStability flow = unstable_case(126);
  EXPECT_LT(flow.mode_in_weak_shear, 0.5);
  EXPECT_NEAR(flow.sharper_growth_rate, flow.max_growth_rate, 1e-3 * flow.max_growth_rate);
}

// Sweep case 135 (rigid, wet): the plain QZ's spectrum led with 2.22 ± 5.71i 1/s at both difference
// steps; the balanced one leads with 118.5 ± 626i 1/s at both, a pair the plain spectrum does not
// have. Both pairs satisfy the pencil (componentwise backward errors, measured: 4.4e-9 balanced,
// 2.9e-7 plain, each refined), so the plain QZ lost an eigenvalue, not found a wrong one. The QZ's
// own eigenvector of the 118.5 pair does not satisfy it (4.2e-3, measured); two steps of inverse
// iteration (linear_stability) make it.
TEST(DepthStability, BalancedPencilHasTheModeThePlainQzLost) {
  const SweepEquilibrium e = sweep_equilibrium(135);
  const TransientProblem& tp = *e.transient;
  const Vector& y = e.y;
  const StabilityResult balanced = linear_stability(tp, y, 1);
  const StabilityResult plain = linear_stability(tp, y, 1, false);
  const std::complex<double> lead = balanced.modes.at(0).rate;
  EXPECT_GT(lead.real(), 100.0);
  double nearest = INFINITY;
  for (const auto& l : plain.eigenvalues) nearest = std::min(nearest, std::min(std::abs(l - lead), std::abs(l - std::conj(lead))));
  EXPECT_GT(nearest, 0.01 * std::abs(lead));
  const double error = pencil_backward_error(tp, balanced), plain_error = pencil_backward_error(tp, plain);
  EXPECT_LT(error, 1e-6);
  EXPECT_LT(plain_error, 1e-4);
  std::printf("case 135: balanced leads with %.5g %+.5gi 1/s (backward error %.1e), plain with %.5g %+.5gi (%.1e); "
              "the plain spectrum's nearest to the balanced lead %.3g 1/s away\n",
              lead.real(), lead.imag(), error, plain.modes[0].rate.real(), plain.modes[0].rate.imag(), plain_error, nearest);
}

// Sweep case 808 (rigid, dry, 155 mm of 7.7 mm grains at 28.3°): the plain QZ led its spectrum with
// 5.2, 0.055 and 1.7 1/s at difference steps 1e-7, 3e-8 and 1e-8 and with −2.3e-5 at 1e-6 (the
// sweep called it unstable, then unresolved). Balanced, it must be stable at every step from 1e-5
// to 1e-8: no growth rate above the QZ's round-off (measured: leading −2.3e-5 … −1.0e-5 1/s).
TEST(DepthStability, BalancedPencilOfARigidDryColumnIsStableAtEveryDifferenceStep) {
  const SweepEquilibrium e = sweep_equilibrium(808);
  const TransientProblem& tp = *e.transient;
  const Vector& y = e.y;
  for (double step : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const StabilityResult st = linear_stability(tp, y, 0, true, step);
    EXPECT_EQ(st.unstable, 0) << "step " << step << ": leading " << st.eigenvalues.front().real();
    std::printf("case 808, step %g: leading %.4g 1/s (|λ|max %.3g)\n", step, st.eigenvalues.front().real(), st.largest_rate);
  }
  EXPECT_EQ(depth_stability(*e.problem, e.x).verdict, "stable");
}

}  // namespace

// inverted_layers on profiles whose count is read off by eye (bed first).
TEST(SteadySummary, InvertedLayersCountsDenseLayersOnDiluteOnes) {
  // A settled column: αs falls to its surface.
  EXPECT_EQ(inverted_layers({0.6, 0.58, 0.5, 0.4, 0.2, 0.05, 0.01}), 0);
  // Swings smaller than the contrast (0.15) are not layers.
  EXPECT_EQ(inverted_layers({0.5, 0.42, 0.52, 0.4, 0.5, 0.38}), 0);
  // Sweep case 199's column from rest at 30 s (every fourth cell of N = 100): a static bed, a hot
  // dilute layer, a thin denser band (αs 0.28) and a dense lid (0.61) at the surface.
  EXPECT_EQ(inverted_layers({0.646, 0.646, 0.645, 0.644, 0.643, 0.642, 0.641, 0.64, 0.638, 0.634, 0.146, 0.085, 0.071,
                             0.066, 0.067, 0.075, 0.095, 0.145, 0.283, 0.186, 0.101, 0.093, 0.164, 0.612, 0.606}),
            2);
  // Sweep case 2 (rigid, wet) solved 26.2 mm deep, cells 60–99 of N = 100: four dense bands
  // (αs 0.45–0.6) on dilute layers (0.2–0.25); the same four at N = 200.
  EXPECT_EQ(inverted_layers({0.185, 0.197, 0.216, 0.243, 0.288, 0.365, 0.469, 0.565, 0.599, 0.586, 0.499, 0.378, 0.282, 0.233, 0.213,
                             0.207, 0.211, 0.227, 0.266, 0.356, 0.48, 0.546, 0.481, 0.346, 0.251, 0.224,
                             0.238, 0.308, 0.441, 0.514, 0.426, 0.287, 0.232, 0.262, 0.366, 0.452,
                             0.386, 0.268, 0.252, 0.199}),
            4);
}

// column_verdict on series whose answer is known by construction: a steady mean, a ramp, a swing
// about a mean (a limit cycle), and a decay onto a steady mean within 1 % over the last third.
TEST(SteadySummary, ColumnVerdictTellsSettledFromAcceleratingFromSwinging) {
  auto series = [](auto f) {
    std::vector<std::pair<double, double>> s;
    for (int k = 0; k <= 60; ++k) s.emplace_back(k, f(double(k)));
    return s;
  };
  EXPECT_EQ(column_verdict(series([](double) { return 3.0; })).verdict, "settled");
  const ColumnVerdict ramp = column_verdict(series([](double t) { return 1.0 + 0.1 * t; }));
  EXPECT_EQ(ramp.verdict, "accelerating");
  EXPECT_DOUBLE_EQ(ramp.window_start, 40.0);  // the last third of 0…60
  EXPECT_DOUBLE_EQ(ramp.first, 5.0);
  EXPECT_DOUBLE_EQ(ramp.last, 7.0);
  EXPECT_EQ(column_verdict(series([](double t) { return 10.0 + 0.6 * std::sin(2 * M_PI * t / 7.0); })).verdict,
            "unsettled");
  EXPECT_EQ(column_verdict(series([](double t) { return 5.0 - 4.0 * std::exp(-t / 4.0); })).verdict, "settled");
  EXPECT_EQ(column_verdict({{0.0, 1.0}, {1.0, 2.0}}).verdict, "");  // too few samples to judge
}

TEST(SteadyErodible, ConvergesFromColdStartWithExactBudgets) {
  const Solved& s = cached("erodible_bed.toml");
  ASSERT_TRUE(s.report.converged) << s.report.message;
  EXPECT_LT(s.report.residual_norm, 1e-10);
  expect_exact_budgets(s);
}

TEST(SteadyRigid, ConvergesFromColdStartWithExactBudgets) {
  const Solved& s = cached("rigid_bed.toml");
  ASSERT_TRUE(s.report.converged) << s.report.message;
  expect_exact_budgets(s);
}

TEST(SteadyErodible, ProfilesHaveThePapersFeatures) {
  const Solved& s = cached("erodible_bed.toml");
  ASSERT_TRUE(s.report.converged);
  const auto c = states(s);
  const auto& z = s.problem->grid().centres;
  const SteadySummary sum = summarize(*s.problem, s.x);
  // Concentration decreases monotonically upward from near packing at the bed.
  for (size_t i = 1; i < c.size(); ++i) EXPECT_LE(c[i].alpha, c[i - 1].alpha + 1e-12) << "z=" << z[i];
  EXPECT_GT(c.front().alpha, 0.6);
  // Θ near zero at the bed (a static layer), largest near the surface.
  const auto top = std::max_element(c.begin(), c.end(), [](auto& a, auto& b) { return a.theta < b.theta; });
  EXPECT_LT(c.front().theta, 1e-4 * top->theta);
  EXPECT_GT(z[top - c.begin()], 0.9 * s.scene.depth);
  // A static bed under a yielded layer (NOTES.md: ~20 mm at W = 0.08 m).
  EXPECT_LT(c.front().us, 1e-3 * sum.surface_solid_velocity);
  EXPECT_GT(sum.flowing_layer_thickness, 0.010);
  EXPECT_LT(sum.flowing_layer_thickness, 0.030);
  // Convex velocity: the largest solid shear rate is in the upper half of the flowing layer.
  size_t imax = 1;
  for (size_t i = 1; i < c.size(); ++i)
    if ((c[i].us - c[i - 1].us) > (c[imax].us - c[imax - 1].us)) imax = i;
  EXPECT_GT(z[imax], s.scene.depth - 0.5 * sum.flowing_layer_thickness);
}

TEST(SteadyRigid, ProfilesHaveThePapersFeatures) {
  const Solved& s = cached("rigid_bed.toml");
  ASSERT_TRUE(s.report.converged);
  const auto c = states(s);
  // Concentration: minimum at the bed, maximum inside, lower again at the surface.
  const auto amax = std::max_element(c.begin(), c.end(), [](auto& a, auto& b) { return a.alpha < b.alpha; });
  const auto amin = std::min_element(c.begin(), c.end(), [](auto& a, auto& b) { return a.alpha < b.alpha; });
  // (the minimum and the Θ peak sit within the lowest 5 % of the depth, a fraction of a grain
  // above the wall, not in the wall cell itself)
  const auto& z = s.problem->grid().centres;
  const double near_bed = 0.05 * s.scene.depth;
  EXPECT_LT(z[amin - c.begin()], near_bed);
  EXPECT_GT(amax - c.begin(), 0);
  EXPECT_LT(amax - c.begin(), static_cast<long>(c.size()) - 1);
  EXPECT_LT(c.back().alpha, amax->alpha);
  // Θ largest at the bed and falling toward the surface.
  const auto tmax = std::max_element(c.begin(), c.end(), [](auto& a, auto& b) { return a.theta < b.theta; });
  EXPECT_LT(z[tmax - c.begin()], near_bed);
  EXPECT_LT(c.back().theta, 1e-2 * tmax->theta);
  // Steepest velocity near the bed, the grains slip at the wall.
  EXPECT_GT(s.x[s.problem->index_wall_slip()], 0.0);
  // (measured: the largest shear rate, 213 1/s, at z = 0.35 mm)
  double rate_max = 0, z_rate_max = 0;
  for (size_t i = 1; i < c.size(); ++i) {
    const double rate = (c[i].us - c[i - 1].us) / (z[i] - z[i - 1]);
    if (rate > rate_max) {
      rate_max = rate;
      z_rate_max = 0.5 * (z[i] + z[i - 1]);
    }
  }
  EXPECT_LT(z_rate_max, 0.1 * s.scene.depth);
}

// N = 50 … 800, each warm-started from the previous grid's solution; returns the relative RMS
// profile change between consecutive grids.
std::vector<double> grid_study(const std::string& file, std::vector<std::string> sets) {
  std::vector<Solved> runs;
  for (int n : {50, 100, 200, 400, 800}) {
    const Solved* prev = runs.empty() ? nullptr : &runs.back();
    auto s = sets;
    s.push_back("numerics.cells=" + std::to_string(n));
    runs.push_back(solve(file, s, prev ? &prev->x : nullptr, prev ? prev->problem.get() : nullptr));
    EXPECT_TRUE(runs.back().report.converged) << n << ": " << runs.back().report.message;
  }
  std::vector<double> d;
  for (size_t k = 0; k + 1 < runs.size(); ++k) d.push_back(profile_difference(runs[k], runs[k + 1]));
  for (size_t k = 0; k < d.size(); ++k)
    std::printf("%s N=%d→%d: relative RMS profile change %.3e (max-norm %.3e)\n", file.c_str(), 50 << k, 100 << k,
                d[k], profile_difference(runs[k], runs[k + 1], true));
  for (size_t k = 0; k + 1 < d.size(); ++k) std::printf("observed order %.2f\n", std::log2(d[k] / d[k + 1]));
  return d;
}

TEST(SteadyRigid, GridConvergesAtSecondOrder) {
  // Bed-refined grid of the case file (the water's wall layer is ~0.2 mm). Measured RMS changes:
  // 5.4e-3, 1.2e-3, 4.1e-4, 1.4e-4 — order 2.2, 1.5, 1.5.
  const auto d = grid_study("rigid_bed.toml", {});
  EXPECT_LT(d.back(), 1e-3);
  EXPECT_GT(std::log2(d[1] / d[3]) / 2, 1.3);
}

TEST(SteadyErodible, GridConvergesWithTheBlendedDrag) {
  // With the smooth drag the finest pair differs by < 1e-3 (measured RMS changes 4.7e-2, 1.0e-2,
  // 4.4e-3, 8.6e-4: order 2.2, 1.2, 2.4).
  const auto d = grid_study("erodible_bed.toml", {"closures.drag=blended"});
  EXPECT_LT(d.back(), 1e-3);
  EXPECT_GT(std::log2(d[2] / d[3]), 1.5);
}

TEST(SteadyErodible, GridConvergenceWithThePapersDragJumpIsSlow) {
  // The paper's Eq. 6 jumps by ×2–3 at αs = 0.2, which the erodible column crosses just below its
  // surface; the kink in u_f moves with the grid. Measured RMS changes 5.6e-2, 1.9e-2, 1.3e-2,
  // 5.3e-3: about first order, and the issue's < 1e-3 between the finest grids is NOT met with
  // the paper's drag. This pins that behaviour (a regression shows) without hiding it.
  const auto d = grid_study("erodible_bed.toml", {});
  EXPECT_LT(d.back(), 1e-2);
  EXPECT_GT(std::log2(d[1] / d.back()) / 2, 0.7);
}

TEST(SteadyErodible, RegularisationTenTimesSmallerChangesLittle) {
  const Solved& a = cached("erodible_bed.toml");
  const Solved b = solve("erodible_bed.toml", {"numerics.strain_rate_regularisation=1e-4"}, &a.x);
  ASSERT_TRUE(b.report.converged) << b.report.message;
  EXPECT_LT(profile_difference(b, a), 1e-3);
  // The other blend widths, ten times smaller: the C¹ clip of Eq. 11 and the smooth sign of
  // the sidewall friction.
  for (const char* set : {"numerics.restitution_clip_width=0.002", "numerics.sign_velocity=1e-5"}) {
    const Solved c = solve("erodible_bed.toml", {set}, &a.x);
    ASSERT_TRUE(c.report.converged) << set << ": " << c.report.message;
    const double d = profile_difference(c, a);
    std::printf("%s: relative profile change %.3e\n", set, d);
    EXPECT_LT(d, 1e-3) << set;
  }
}

TEST(SteadyRigid, RegularisationTenTimesSmallerChangesLittle) {
  const Solved& a = cached("rigid_bed.toml");
  for (const char* set : {"numerics.strain_rate_regularisation=1e-4", "numerics.restitution_clip_width=0.002",
                          "numerics.sign_velocity=1e-5"}) {
    const Solved b = solve("rigid_bed.toml", {set}, &a.x);
    ASSERT_TRUE(b.report.converged) << set << ": " << b.report.message;
    const double d = profile_difference(b, a);
    std::printf("%s: relative profile change %.3e\n", set, d);
    EXPECT_LT(d, 1e-3) << set;
  }
}

TEST(SteadyColdStart, GridSequencingAndTheDirectPathFindTheSameSolution) {
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    const Solved& a = cached(file);
    const Solved b = solve(file, {"numerics.grid_sequencing=false"});
    ASSERT_TRUE(b.report.converged) << b.report.message;
    EXPECT_LT(profile_difference(a, b, true), 1e-6) << file;
  }
}

TEST(SteadyColdStart, GridSequencingCarriesBothCasesToFineGrids) {
  // The sequence must not fall back to the direct path (3x slower at N = 800, measured) — a
  // change of the cold guess once made it do so silently for the rigid case at N ≥ 400.
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    const Solved s = solve(file, {"numerics.cells=400"});
    ASSERT_TRUE(s.report.converged) << s.report.message;
    EXPECT_NE(s.report.message.find("grid sequence 50 → 100 → 200 → 400"), std::string::npos) << file << ": " << s.report.message;
  }
}

// carry_to_grid (check_on_grid: the sweep's grid check, `gwflow solve --grid-check`) carries a steady flow to
// another grid as the same branch's state: on both Table 1 cases, at their N = 200 carried to 100
// and to 400, it must land on the flow the cold path finds on that grid (independently: from the easy
// scene), to 1e-6 in every profile. On the rigid case the change of the surface velocity must
// shrink under refinement at better than first order (measured: 4.8e-4 for 100 → 200, 7.2e-5 for
// 200 → 400, ratio 6.6). The erodible case's does not (measured 6.4e-4, then 1.6e-3): Eq. 6's jump
// at αs = 0.2 just below its surface moves with the grid (GridConvergenceWithThePapersDragJumpIsSlow),
// which is what a grid check on one flow can show and a single grid cannot.
TEST(SteadyCarry, CarriedFlowIsTheColdPathsOnTheOtherGrid) {
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    const Solved& a = cached(file);
    ASSERT_EQ(a.problem->grid().cells(), 200);
    const double u = summarize(*a.problem, a.x).surface_solid_velocity;
    double change[2] = {};
    int k = 0;
    for (int n : {100, 400}) {
      Solved cold = solve(file, {"numerics.cells=" + std::to_string(n)});
      ASSERT_TRUE(cold.report.converged) << file << " " << n << ": " << cold.report.message;
      SteadyProblem from(a.scene, a.problem->grid());
      Solved carried;
      carried.scene = cold.scene;
      carried.problem = std::make_unique<SteadyProblem>(cold.scene, cold.problem->grid());
      carried.report = carry_to_grid(from, a.x, *carried.problem, carried.x);
      ASSERT_TRUE(carried.report.converged) << file << " " << n << ": " << carried.report.message;
      EXPECT_LT(profile_difference(carried, cold, true), 1e-6) << file << " " << n;
      // check_on_grid (what the front ends report) on the same carry: the cold flow's velocity.
      const GridCheck g = check_on_grid(*a.problem, a.x, n);
      ASSERT_TRUE(g.converged) << g.message;
      const double un = summarize(*cold.problem, cold.x).surface_solid_velocity;
      EXPECT_NEAR(g.surface_solid_velocity, un, 1e-6 * std::abs(un)) << file << " " << n;
      EXPECT_NEAR(g.relative_change, std::abs(un - u) / std::max(std::abs(un), std::abs(u)), 1e-5 * g.relative_change);
      change[k++] = g.relative_change;
    }
    std::printf("%s: surface u_s change 100→200 %.3e, 200→400 %.3e (ratio %.2f)\n", file, change[0], change[1],
                change[0] / change[1]);
    if (std::string(file) == "rigid_bed.toml") {
      EXPECT_GT(change[0], 2.0 * change[1]);
    }
  }
}

TEST(SteadyWarmStart, NeighbouringSolutionConvergesInAFewIterations) {
  const Solved& a = cached("erodible_bed.toml");
  const Solved b = solve("erodible_bed.toml", {"scene.slope_deg=8.1"}, &a.x);
  ASSERT_TRUE(b.report.converged);
  EXPECT_TRUE(b.report.warm_start);
  // Measured: 9 Newton iterations for a 0.1° change; a cold start takes ~210 over 31 continuation
  // steps.
  EXPECT_LE(b.report.newton_iterations, 12);
}

TEST(SteadyDry, RigidBedDryColumnConverges) {
  // NOTES.md: a dry rigid-bed column at 22° needs the frictional stress and jams at W = 0.08 m;
  // without sidewalls it has a steady flow.
  const Solved s = solve("rigid_bed.toml", {"scene.fluid=none", "scene.channel_width=inf", "numerics.cells=100"});
  ASSERT_TRUE(s.report.converged) << s.report.message;
  EXPECT_EQ(s.problem->vars_per_cell(), 3);  // no fluid unknowns are assembled
  expect_exact_budgets(s);
  EXPECT_FALSE(summarize(*s.problem, s.x).jammed);
}

TEST(SteadyDry, RigidBedDryColumnJamsWithSidewalls) {
  // NOTES.md: with W = 0.08 m no column-filling steady flow was found (it jams). The solver finds
  // the jammed state: the grains creep at the regularisation's rate only, and it says so.
  const Solved s = solve("rigid_bed.toml", {"scene.fluid=none", "numerics.cells=100"});
  ASSERT_TRUE(s.report.converged) << s.report.message;
  const SteadySummary sum = summarize(*s.problem, s.x);
  EXPECT_TRUE(sum.jammed);
  EXPECT_LT(sum.surface_solid_velocity, 100 * s.scene.numerics.strain_rate_regularisation * s.scene.depth);
}

// r(x, λ) = λ − x(1 − x): one unknown, a fold at (x, λ) = (½, ¼), known analytically.
struct FoldingParabola : NonlinearProblem {
  double lambda = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    r[0] = lambda - x[0] * (1.0 - x[0]);
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = 2.0 * x[0] - 1.0;
  }
};

// Pseudo-arclength continuation on a branch that folds back: r(x, λ) = λ − x(1 − x) rises from
// (0, 0) to its fold at (x, λ) = (½, ¼) and returns through λ = 0 at x = 1 — the target λ = 1 is
// not on it. Before the stop at a tenth of the span past the start, such a path ran on to
// λ → −∞ (in the homotopy, whose scene is clamped below λ = 0, to −1,900 after 2,000 steps).
// Expected: the path passes the fold (one fold counted) and stops soon after crossing λ = −0.1.
TEST(Continuation, StopsWhenTheBranchTurnsBackPastItsStart) {
  FoldingParabola p;
  Vector x(1);
  x[0] = 0.0;
  ContinuationOptions o;
  const ContinuationReport rep =
      arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o);
  EXPECT_FALSE(rep.reached);
  EXPECT_EQ(rep.folds, 1);
  EXPECT_NE(rep.message.find("turned back"), std::string::npos) << rep.message;
  EXPECT_LT(rep.last_parameter, -0.1);
  EXPECT_GT(rep.last_parameter, -0.1 - o.max_step);  // one step past the line at most
  EXPECT_LT(rep.steps, 200);
  EXPECT_GT(x[0], 1.0);  // on the returning side of the fold
}

// A residual with a floor Newton cannot get under: r = x − λ ± δ (+ from x = λ on), a jump of 2δ
// where its root would be, with the Jacobian taken as 1 (the jump left out, as a closure's switch
// sharper than the Jacobian resolves would be), so |r| ≥ δ everywhere. With
// δ = 1e-7 the corrector (1e-5) follows the path, the final Newton (1e-10) stagnates, and the end
// is accepted only with accept_stagnated_end, the steady solver's own final rule (|r| < √tolerance
// = 1e-5); with δ = 1e-4 (corrector 1e-3) it is above that and refused even then.
struct SteppedLine : NonlinearProblem {
  double lambda = 0.0, jump = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    const double d = x[0] - lambda;
    r[0] = d + (d >= 0.0 ? jump : -jump);
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = 1.0;
  }
};

TEST(Continuation, AStagnatedEndIsAcceptedOnlyOnRequestAndBelowTheRootOfTheTolerance) {
  auto run = [](double jump, bool accept, double corrector) {
    SteppedLine p;
    p.jump = jump;
    Vector x = Vector::Zero(1);  // on the path at λ = 0
    ContinuationOptions o;
    o.tolerance = corrector;
    o.accept_stagnated_end = accept;
    return arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o);
  };
  const ContinuationReport strict = run(1e-7, false, 1e-5);
  EXPECT_FALSE(strict.reached);
  EXPECT_NE(strict.message.find("final Newton at the target failed"), std::string::npos) << strict.message;
  const ContinuationReport accepted = run(1e-7, true, 1e-5);
  EXPECT_TRUE(accepted.reached) << accepted.message;
  EXPECT_NE(accepted.message.find("stagnated"), std::string::npos) << accepted.message;
  const ContinuationReport above = run(1e-4, true, 1e-3);
  EXPECT_FALSE(above.reached) << above.message;
  EXPECT_NE(above.message.find("final Newton at the target failed"), std::string::npos) << above.message;
}

// The same parabola λ = x (1 − x) (its fold at λ = 1/4, analytically) from λ = 0.12 on its lower
// limb toward 1, with the family's members declared to exist only above λ = 0.06 (the depth start
// stops a depth leg at half its first depth): the path passes the fold, comes back down the upper
// limb, and ends once below 0.06, before the generic guard (a tenth of the span below the start,
// 0.032) would stop it.
TEST(Continuation, EndsBelowTheFamilysLowestParameter) {
  FoldingParabola p;
  Vector x(1);
  x[0] = 0.5 * (1.0 - std::sqrt(1.0 - 4.0 * 0.12));
  ContinuationOptions o;
  o.lowest_parameter = 0.06;
  o.initial_step = o.max_step = 0.01;  // steps short enough to tell the two guards apart
  const ContinuationReport rep =
      arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.12, 1.0, o);
  EXPECT_FALSE(rep.reached);
  EXPECT_EQ(rep.folds, 1);
  EXPECT_NE(rep.message.find("turned back below 0.06"), std::string::npos) << rep.message;
  EXPECT_LT(rep.last_parameter, 0.06);
  EXPECT_GT(rep.last_parameter, 0.12 - 0.1 * 0.88);
  EXPECT_GT(x[0], 0.5);  // on the upper limb, past the fold
}

// The singular points of the two branches above, where they are known analytically: the
// parabola's fold at λ = 1/4, and the pitchfork r(x, λ) = x (λ − x²) + δ, whose trivial branch
// x = 0 (δ = 0) crosses the parabola λ = x² at the branch point (0, 0). The fold changes only
// sign det J (2x − 1: −1 below, +1 above); the branch point changes the bordered determinant's
// sign too. With δ = 0.01 the pitchfork is broken: the branch through (0.0099, −1) is
// λ = x² − δ/x, monotone in x (dλ/dx = 2x + δ/x² > 0), and has no singular point at all.
struct Pitchfork : NonlinearProblem {
  double lambda = 0.0, imperfection = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    r[0] = x[0] * (lambda - x[0] * x[0]) + imperfection;
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = lambda - 3.0 * x[0] * x[0];
  }
};

TEST(Continuation, LocatesFoldsAndBranchPointsByTheSignsOfItsDeterminants) {
  ContinuationOptions o;
  o.locate_singular_points = true;
  auto brackets = [](const SingularPoint& p, double at) {  // a branch point lies between its neighbours
    return std::min(p.parameter_before, p.parameter_after) <= at && at <= std::max(p.parameter_before, p.parameter_after);
  };
  {
    FoldingParabola p;
    Vector x = Vector::Zero(1);
    int points = 0, signs_right = 0;
    const ContinuationReport rep = arclength_continuation(
        ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o, [&](const BranchPoint& b) {
          ++points;
          signs_right += b.jacobian_sign == (b.state[0] > 0.5 ? 1 : -1);
        });
    EXPECT_EQ(signs_right, points);  // sign det J = sign(2x − 1) at every point
    ASSERT_EQ(rep.singular_points.size(), 1u);
    EXPECT_EQ(rep.singular_points[0].kind, "fold");
    // λ turns at the fold: both neighbours lie below 1/4, within a step of it.
    const SingularPoint& f = rep.singular_points[0];
    EXPECT_LT(std::max(f.parameter_before, f.parameter_after), 0.25);
    EXPECT_GT(std::min(f.parameter_before, f.parameter_after), 0.25 - o.max_step);
  }
  {
    Pitchfork p;
    Vector x = Vector::Zero(1);
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, -1.0, 1.0, o);
    EXPECT_TRUE(rep.reached) << rep.message;
    EXPECT_NEAR(x[0], 0.0, 1e-12);  // through the branch point on the trivial branch
    ASSERT_EQ(rep.singular_points.size(), 1u);
    EXPECT_EQ(rep.singular_points[0].kind, "branch point");
    EXPECT_TRUE(brackets(rep.singular_points[0], 0.0));
  }
  {
    Pitchfork p;
    p.imperfection = 0.01;
    p.lambda = -1.0;
    Vector x = Vector::Constant(1, 0.0099);
    const NewtonReport n = newton_solve(p, x, NewtonOptions{});
    ASSERT_TRUE(n.converged) << n.message;
    // Steps short enough to stay on the branch where it bends round (0, δ^(1/3)): with the default
    // (up to half the span) the path jumps to the branch x ≈ −δ/λ near the broken crossing.
    ContinuationOptions fine = o;
    fine.initial_step = fine.max_step = 0.01;
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, -1.0, 1.0, fine);
    EXPECT_TRUE(rep.reached) << rep.message;
    EXPECT_GT(x[0], 1.0);  // on the upper limb: x² − 0.01/x = 1
    EXPECT_TRUE(rep.singular_points.empty());
  }
  // Not asked for, nothing is located.
  {
    FoldingParabola p;
    Vector x = Vector::Zero(1);
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, ContinuationOptions{});
    EXPECT_TRUE(rep.singular_points.empty());
  }
}

// Freudenstein and Roth's function (Moré, Garbow & Hillstrom 1981, problem 2): its one root is
// (5, 4), and from (0.5, −2) and (15, −2) Newton runs into the local minimum of |r| near
// (11.41, −0.8968), where the Jacobian is singular; damped and pseudo-transient iterations stall
// there. Newton's homotopy from the same starts passes two folds, dipping to λ ≈ −0.69 on the way
// (measured), and ends at (5, 4); with the default turn-back guard (a tenth of the span) it stops.
struct FreudensteinRoth : NonlinearProblem {
  int size() const override { return 2; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(2);
    r[0] = -13.0 + x[0] + ((5.0 - x[1]) * x[1] - 2.0) * x[1];
    r[1] = -29.0 + x[0] + ((x[1] + 1.0) * x[1] - 14.0) * x[1];
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(2, 2);
    J.insert(0, 0) = 1.0;
    J.insert(0, 1) = 10.0 * x[1] - 3.0 * x[1] * x[1] - 2.0;
    J.insert(1, 0) = 1.0;
    J.insert(1, 1) = 3.0 * x[1] * x[1] + 2.0 * x[1] - 14.0;
  }
};

TEST(Continuation, NewtonsHomotopyPassesTheFoldsWhereNewtonStalls) {
  const FreudensteinRoth p;
  for (const auto& [a, b] : {std::pair{0.5, -2.0}, std::pair{15.0, -2.0}}) {
    Vector x(2);
    x << a, b;
    EXPECT_FALSE(newton_solve(p, x, NewtonOptions{}).converged);
    x << a, b;
    ContinuationOptions guarded;
    EXPECT_FALSE(newton_homotopy(p, x, guarded).reached);
    x << a, b;
    ContinuationOptions o;
    o.turn_back_span = 1.0;
    double lowest = 0.0;
    const ContinuationReport rep =
        newton_homotopy(p, x, o, [&](const BranchPoint& point) { lowest = std::min(lowest, point.parameter); });
    ASSERT_TRUE(rep.reached) << rep.message;
    EXPECT_EQ(rep.folds, 2);
    EXPECT_LT(lowest, -0.5);
    EXPECT_NEAR(x[0], 5.0, 1e-9);
    EXPECT_NEAR(x[1], 4.0, 1e-9);
  }
}


// The front-following start alone on the paper's Table 1 erodible case (wet, the case's own 200
// uniform cells), whose ordinary cold path converges: it must find the same flow, on its own grid
// of as many cells. The reference is the same case on 400 uniform cells. The grid that follows
// αs's jumps puts its cells where the profile bends most (the granular surface), so its surface
// velocity must lie nearer the reference than the uniform 200 cells' does (measured: 5.0e-5
// relative against 1.6e-3, 17 regrids; below half of it is asserted). The uniform grids are not in
// the second-order range here (README: 6.4e-4 from 100 to 200 cells, 1.6e-3 from 200 to 400), so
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

// The failure class the front-following start leaves (stress-sweep cases 89 and 964, README's stress
// section): a wet column 155 mm deep of 0.50 mm grains of 1127 kg/m³ on a rigid bed at 9.5°, whose
// path from 100× the water's viscosity rides the viscous fluid's laminar flow (u_s ≈ 190 m/s =
// g sinθ h² / 2ν at 0.1 Pa s) down to about 0.046 Pa s and stalls there, every leg passing a fold,
// m going back and forth (measured: 20 s, 72 regrids; the same stall at 0.045 Pa s on 50 cells and
// at 0.044–0.046 with the slope smoothed over a grain; on 200 cells a leg with no step at 0.030).
// It must say so, in the start's terms, and leave the caller's problem on its own grid; where a
// change carries it on, this test says which. Where it stalls the column is one front, not a stack
// of layers (measured from the state there: αs falls 0.52 → 0.10 within 0.1 mm, across cells of
// 3–30 µm, and goes up nowhere by more than 0.05 above a low, short of inverted_layers' 0.15), so
// its message counts no dense layer on a dilute one; sweep case 322 ends on 9 (README).
TEST(SteadyFront, DeepColumnOfFineLightGrainsStallsAndSaysWhere) {
  const auto p = stress_sweep_case(964);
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
