// Grids and moving a steady state between them: equidistribution, resampling, the grid that
// follows αs's jumps, a depth continuation coming back to its grid to the bit, the grid sequence
// of the cold path, and carry_to_grid.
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
// must not depend on the path the depth took (a grid scaled step by step ends some ulps off, and
// whether Newton from a fast column's state converges can turn on those ulps).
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

TEST(SteadyColdStart, GridSequencingAndTheDirectPathFindTheSameSolution) {
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    const Solved& a = cached(file);
    const Solved b = solve(file, {"numerics.grid_sequencing=false"});
    ASSERT_TRUE(b.report.converged) << b.report.message;
    EXPECT_LT(profile_difference(a, b, true), 1e-6) << file;
  }
}

TEST(SteadyColdStart, GridSequencingCarriesBothCasesToFineGrids) {
  // The sequence must not fall back to the direct path (3× slower at N = 800): a change of the
  // cold guess once made it do so silently for the rigid case at N ≥ 400, and at N = 800 the
  // rigid case's carry stagnates at its plug's round-off (1e-9), which the carry must accept as
  // the solver accepts an end point.
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    for (const char* cells : {"400", "800"}) {
      const Solved s = solve(file, {std::string("numerics.cells=") + cells});
      ASSERT_TRUE(s.report.converged) << s.report.message;
      const std::string levels = std::string("grid sequence 50 → 100 → 200 → 400") + (cells[0] == '8' ? " → 800" : "");
      EXPECT_NE(s.report.message.find(levels), std::string::npos) << file << " on " << cells << ": " << s.report.message;
    }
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

}  // namespace
