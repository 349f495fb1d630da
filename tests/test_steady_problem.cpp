// The steady problem on the paper's two Table 1 cases: convergence from a cold start, exact
// discrete conservation (inventory, normal balance, momentum of each phase and of the mixture,
// Θ energy), grid convergence with the observed order, independence from the regularisation
// widths, the profile features of the paper's Fig. 2 as docs/model.md reads them, dry columns,
// warm starts, the summary's profile diagnostics, and the Jacobian against differences of the
// residual.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <ostream>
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
  // A static bed under a yielded layer (docs/model.md: ~20 mm at W = 0.08 m).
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

// A ten times smaller regularisation or blend width changes the Table 1 profiles by less than
// 1e-3 (relative RMS, worst field): Ŝ_r of Eq. 18, the C¹ clip of Eq. 11, the smooth sign of the
// sidewall friction. The profiles are the model's, not the regularisations'.
struct Regularisation {
  const char* case_file;
  const char* setting;
};

void PrintTo(const Regularisation& r, std::ostream* os) { *os << r.case_file << " with " << r.setting; }

// e.g. erodible_strain_rate_regularisation: the case's bed and the key after "numerics.".
std::string regularisation_test_name(const ::testing::TestParamInfo<Regularisation>& p) {
  const std::string bed = p.param.case_file;
  const std::string key = p.param.setting;
  return bed.substr(0, bed.find('_')) + "_" + key.substr(9, key.find('=') - 9);
}

class RegularisationTenTimesSmaller : public ::testing::TestWithParam<Regularisation> {};

TEST_P(RegularisationTenTimesSmaller, ChangesTheProfilesLittle) {
  const Regularisation& r = GetParam();
  const Solved& a = cached(r.case_file);
  const Solved b = solve(r.case_file, {r.setting}, &a.x);
  ASSERT_TRUE(b.report.converged) << r.setting << ": " << b.report.message;
  const double d = profile_difference(b, a);
  std::printf("%s, %s: relative profile change %.3e\n", r.case_file, r.setting, d);
  EXPECT_LT(d, 1e-3) << r.setting;
}

INSTANTIATE_TEST_SUITE_P(
    TableOne, RegularisationTenTimesSmaller,
    ::testing::Values(Regularisation{"erodible_bed.toml", "numerics.strain_rate_regularisation=1e-4"},
                      Regularisation{"erodible_bed.toml", "numerics.restitution_clip_width=0.002"},
                      Regularisation{"erodible_bed.toml", "numerics.sign_velocity=1e-5"},
                      Regularisation{"rigid_bed.toml", "numerics.strain_rate_regularisation=1e-4"},
                      Regularisation{"rigid_bed.toml", "numerics.restitution_clip_width=0.002"},
                      Regularisation{"rigid_bed.toml", "numerics.sign_velocity=1e-5"}),
    regularisation_test_name);

// The dry column's yield criterion (dry_column_stands): tan θ ≤ sin φ inside (Eq. 18), tan θ ≤ tan φ_w
// at a rigid bed (Eq. 20); expected values by hand from the case's φ = 20° (sin φ = 0.342, i.e.
// θ ≤ 18.88°; μ(I)'s tan φ: θ ≤ 20°); a wet scene never stands; and a scene below yield has no steady flow to find.
TEST(SteadyErodible, DryColumnBelowYieldStandsAndHasNoSteadyFlow) {
  auto scene = [](std::vector<std::string> sets) {
    sets.push_back("numerics.cells=50");
    return load_case(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml", sets);
  };
  ASSERT_NEAR(scene({}).friction.friction_angle, 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.8"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.95"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.slope_deg=5"})));  // wet
  // Schaeffer's viscosity yields as Eq. 18 does; μ(I) at μ_s = tan φ (θ ≤ 20°); JohnsonJackson's has no yield.
  EXPECT_TRUE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.8", "closures.frictional_stress=johnson_jackson_schaeffer"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=18.95", "closures.frictional_stress=johnson_jackson_schaeffer"})));
  EXPECT_TRUE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=19.9", "closures.frictional_stress=mu_i"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=20.1", "closures.frictional_stress=mu_i"})));
  EXPECT_FALSE(dry_column_stands(scene({"scene.fluid=none", "scene.slope_deg=10", "closures.frictional_stress=johnson_jackson"})));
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

TEST(SteadyWarmStart, NeighbouringSolutionConvergesInAFewIterations) {
  const Solved& a = cached("erodible_bed.toml");
  const Solved b = solve("erodible_bed.toml", {"scene.slope_deg=8.1"}, &a.x);
  ASSERT_TRUE(b.report.converged);
  EXPECT_TRUE(b.report.warm_start);
  // Measured: 9 Newton iterations for a 0.1° change; a cold start takes ~210 over 31 continuation
  // steps.
  EXPECT_LE(b.report.newton_iterations, 12);
}

// The Jacobian (forward-mode AD; each interior face's flux differentiated once and shared by
// its two cells, or over each block where the rows need the neighbours: extended kinetic theory's
// γ̇², alpha_only's Θ on faces) against central differences of the residual, column by column,
// at a state off any solution (the first guess with every unknown nudged). Independent of the
// AD: the residual alone. The difference's own error is O(h²) until round-off / h takes over: an
// exact Jacobian leaves a gap that falls 100× from h = 1e-6 to 1e-7 of the unknown (measured
// 1.7e-5 → 1.7e-7 of a column's largest entry on the erodible case), a wrong entry one that does not.
TEST(SteadyJacobian, MatchesDifferencesOfTheResidualOnEveryPath) {
  const std::vector<std::pair<const char*, std::vector<std::string>>> scenes{
      {"erodible_bed.toml", {}},
      {"rigid_bed.toml", {}},
      {"rigid_bed.toml", {"scene.fluid=none"}},
      {"rigid_bed.toml", {"closures.dissipation=jenkins_extended"}},
      {"erodible_bed.toml", {"closures.granular_pressure_gradient=alpha_only"}},
  };
  for (const auto& [file, sets] : scenes) {
    std::vector<std::string> with = sets;
    with.push_back("numerics.cells=40");
    const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, with);
    const SteadyProblem p(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
    Vector x = p.initial_guess(), r, rp, rm;
    for (Eigen::Index k = 0; k < x.size(); ++k) x[k] += 1e-2 * std::sin(1.0 + 3.0 * k) * (1.0 + std::abs(x[k]));
    SparseMatrix J;
    p.jacobian(x, r, J);
    p.residual(x, rp);
    // The same residual both ways, to round-off (the jets' αs is the inversion's last Newton
    // correction, the residual's the inversion itself).
    EXPECT_LT((r - rp).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + rp.cwiseAbs().maxCoeff())) << file;
    const Eigen::MatrixXd dense = Eigen::MatrixXd(J);
    auto worst_at = [&](double relative_step) {
      double worst = 0.0;
      for (Eigen::Index j = 0; j < x.size(); ++j) {
        const double h = relative_step * (1.0 + std::abs(x[j]));
        Vector xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        p.residual(xp, rp);
        p.residual(xm, rm);
        const Vector fd = (rp - rm) / (2.0 * h);
        const double scale = std::max(dense.col(j).cwiseAbs().maxCoeff(), fd.cwiseAbs().maxCoeff());
        if (scale > 0.0) worst = std::max(worst, (dense.col(j) - fd).cwiseAbs().maxCoeff() / scale);
      }
      return worst;
    };
    const double coarse = worst_at(1e-6), worst = worst_at(1e-7);
    std::printf("%s %s: worst column difference %.2e (h = 1e-6), %.2e (h = 1e-7) of its largest entry\n", file,
                sets.empty() ? "" : sets.front().c_str(), coarse, worst);
    EXPECT_GT(coarse / worst, 30.0) << file << " " << (sets.empty() ? "" : sets.front());  // O(h²): 100
    EXPECT_LT(worst, 1e-6) << file << " " << (sets.empty() ? "" : sets.front());
  }
}

TEST(SteadyDry, RigidBedDryColumnConverges) {
  // docs/model.md: a dry rigid-bed column at 22° needs the frictional stress and jams at W = 0.08 m;
  // without sidewalls it has a steady flow.
  const Solved s = solve("rigid_bed.toml", {"scene.fluid=none", "scene.channel_width=inf", "numerics.cells=100"});
  ASSERT_TRUE(s.report.converged) << s.report.message;
  EXPECT_EQ(s.problem->vars_per_cell(), 3);  // no fluid unknowns are assembled
  expect_exact_budgets(s);
  EXPECT_FALSE(summarize(*s.problem, s.x).jammed);
}

TEST(SteadyDry, RigidBedDryColumnJamsWithSidewalls) {
  // docs/model.md: with W = 0.08 m no column-filling steady flow was found (it jams). The solver finds
  // the jammed state: the grains creep at the regularisation's rate only, and it says so.
  const Solved s = solve("rigid_bed.toml", {"scene.fluid=none", "numerics.cells=100"});
  ASSERT_TRUE(s.report.converged) << s.report.message;
  const SteadySummary sum = summarize(*s.problem, s.x);
  EXPECT_TRUE(sum.jammed);
  EXPECT_LT(sum.surface_solid_velocity, 100 * s.scene.numerics.strain_rate_regularisation * s.scene.depth);
}

// inverted_layers on profiles whose count is read off by eye (bed first).
TEST(SteadySummary, InvertedLayersCountsDenseLayersOnDiluteOnes) {
  // A settled column: αs falls to its surface.
  EXPECT_EQ(inverted_layers({0.6, 0.58, 0.5, 0.4, 0.2, 0.05, 0.01}), 0);
  // Swings smaller than the contrast (0.15) are not layers.
  EXPECT_EQ(inverted_layers({0.5, 0.42, 0.52, 0.4, 0.5, 0.38}), 0);
  // A dry column from rest after 30 s (every fourth cell of N = 100): a static bed, a hot dilute
  // layer, a thin denser band (αs 0.28) and a dense lid (0.61) at the surface.
  EXPECT_EQ(inverted_layers({0.646, 0.646, 0.645, 0.644, 0.643, 0.642, 0.641, 0.64, 0.638, 0.634, 0.146, 0.085, 0.071,
                             0.066, 0.067, 0.075, 0.095, 0.145, 0.283, 0.186, 0.101, 0.093, 0.164, 0.612, 0.606}),
            2);
  // A wet rigid-bed steady state 26.2 mm deep, cells 60–99 of N = 100: four dense bands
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
  EXPECT_EQ(column_verdict(series([](double) { return 3.0; })).verdict, ColumnMotion::settled);
  const ColumnVerdict ramp = column_verdict(series([](double t) { return 1.0 + 0.1 * t; }));
  EXPECT_EQ(ramp.verdict, ColumnMotion::accelerating);
  EXPECT_DOUBLE_EQ(ramp.window_start, 40.0);  // the last third of 0…60
  EXPECT_DOUBLE_EQ(ramp.first, 5.0);
  EXPECT_DOUBLE_EQ(ramp.last, 7.0);
  EXPECT_EQ(column_verdict(series([](double t) { return 10.0 + 0.6 * std::sin(2 * M_PI * t / 7.0); })).verdict,
            ColumnMotion::unsettled);
  EXPECT_EQ(column_verdict(series([](double t) { return 5.0 - 4.0 * std::exp(-t / 4.0); })).verdict, ColumnMotion::settled);
  EXPECT_EQ(column_verdict({{0.0, 1.0}, {1.0, 2.0}}).verdict, ColumnMotion::unjudged);  // too few samples to judge
}

}  // namespace
