// The (x, z) box's own linear waves (plane2d/linear_waves.hpp) against the wave analysis of the
// full model (stability/waves.hpp), derived apart: the box's rows differenced on its grid, the
// analysis's by hand with the closures' jets. Under the lid (WaveTop::lid; the box has every
// x-term of the analysis) the box's eigenvalues at one wavenumber must tend to the
// analysis's as Δx → 0 at its downslope scheme's order: 1 upwind, 2 with van Albada's
// reconstruction (plane2d/reconstruction.hpp; its centred differences are second order).
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/plane2d/linear_waves.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/steady/solve.hpp"

namespace gwflow {
namespace {

struct Box {
  Scene scene;
  std::unique_ptr<PlaneProblem> problem;
  Vector equilibrium;  // the column's, polished
};

// A Table 1 case on 12 cells (the transient's Ŝ_r) in a box of 6 columns of width dx: the box's
// linearised rows do not depend on its length, only on Δx.
Box box(const std::string& file, double dx, const std::string& scheme = "van_albada") {
  Box b;
  b.scene = load_case(std::string(GWFLOW_CASES_DIR) + "/" + file,
                      {"numerics.cells=12", "numerics.strain_rate_regularisation=0.1", "domain.model=\"plane2d\"",
                       fmt::format("domain.length={:.17g}", 6 * dx), "domain.cells_x=6",
                       fmt::format("domain.downslope_scheme=\"{}\"", scheme)});
  const Grid g = Grid::make(b.scene.depth, b.scene.numerics.cells, b.scene.numerics.grid, b.scene.numerics.bed_refinement);
  SteadyProblem sp(b.scene, g);
  Vector x;
  EXPECT_TRUE(solve_steady(sp, x).converged);
  b.problem = std::make_unique<PlaneProblem>(b.scene, g);
  double given = 0.0, residual = 0.0;
  b.equilibrium = polished_equilibrium(b.problem->column(), b.problem->column().from_steady(sp, x), given, residual);
  EXPECT_LT(residual, 1e-12);
  return b;
}

std::complex<double> nearest(const WaveSpectrum& w, std::complex<double> to) {
  std::complex<double> best = w.eigenvalues.front();
  for (const auto& l : w.eigenvalues)
    if (std::abs(l - to) < std::abs(best - to)) best = l;
  return best;
}

// Both Table 1 cases at kh = 0.54 (one wavelength of 0.36 m, the rigid case's most unstable with
// a free surface), Δx = L/48 … L/384, both downslope schemes: the two least damped eigenvalues of
// the analysis, each met by the box's nearest. Expected: the error falls as Δx^p, p the scheme's
// order, over the two finest pairs (within ±0.15), and the Richardson value
// (2^p λ(Δx/2) − λ(Δx))/(2^p − 1) from the two finest lies within 2e-3 |λ| of the analysis's.
// The coarsest pair is printed, not tested: the erodible case's least damped mode has a small
// first-order error under the upwind scheme (0.12 1/s at L/48, against ~1 for the others), so
// its second-order part still shows there (order 1.15 from L/48 to L/96, then 1.07 and 1.03). A term the box and the
// analysis wrote differently would leave an O(1) gap that does not shrink with Δx.
TEST(PlaneWaves, BoxRatesTendToTheLidAnalysisAtTheSchemesOrder) {
  const double L = 0.36, k = 2.0 * M_PI / L;
  for (const char* scheme : {"upwind", "van_albada"})
  for (const char* file : {"rigid_bed.toml", "erodible_bed.toml"}) {
    SCOPED_TRACE(std::string(file) + " " + scheme);
    const double order = std::string(scheme) == "upwind" ? 1.0 : 2.0, r = std::exp2(order);
    const Box coarse = box(file, L / 48, scheme);
    const WaveSpectrum a =
        wave_spectrum(wave_operator(coarse.problem->column(), coarse.equilibrium, k, {WaveTop::lid, WaveTerms::full()}));
    std::vector<std::complex<double>> lambda[4];
    int q = 0;
    for (int nx : {48, 96, 192, 384}) {
      const Box b = box(file, L / nx, scheme);
      const WaveSpectrum w = wave_spectrum(plane_wave_operator(*b.problem, b.equilibrium, k));
      for (int m = 0; m < 2; ++m) lambda[q].push_back(nearest(w, a.eigenvalues[m]));
      ++q;
    }
    for (int m = 0; m < 2; ++m) {
      const std::complex<double> exact = a.eigenvalues[m];
      double e[4];
      for (int l = 0; l < 4; ++l) e[l] = std::abs(lambda[l][m] - exact);
      const std::complex<double> extrapolated = (r * lambda[3][m] - lambda[2][m]) / (r - 1.0);
      std::printf("%s, %s, mode %d: analysis %.6g %+.6gi; box errors %.3g %.3g %.3g %.3g (orders %.3f %.3f %.3f); "
                  "Richardson off by %.2e |λ|\n",
                  file, scheme, m, exact.real(), exact.imag(), e[0], e[1], e[2], e[3], std::log2(e[0] / e[1]),
                  std::log2(e[1] / e[2]), std::log2(e[2] / e[3]), std::abs(extrapolated - exact) / std::abs(exact));
      EXPECT_NEAR(std::log2(e[1] / e[2]), order, 0.15);
      EXPECT_NEAR(std::log2(e[2] / e[3]), order, 0.15);
      EXPECT_LT(std::abs(extrapolated - exact), 2e-3 * std::abs(exact));
    }
  }
}

// The lid's analysis at k = 0 is the free surface's: the lid's pressure acts on nothing and the
// top's conditions differ only by η, which k = 0 does not move (the two neutral volume modes stay).
// And the box's operator at k = 0 has the column's spectrum plus the box's own neutral volume mode.
TEST(PlaneWaves, AtZeroWavenumberTheLidChangesNothing) {
  const Box b = box("rigid_bed.toml", 0.36 / 48);
  const WaveSpectrum free = wave_spectrum(wave_operator(b.problem->column(), b.equilibrium, 0.0));
  const WaveSpectrum lid = wave_spectrum(wave_operator(b.problem->column(), b.equilibrium, 0.0, {WaveTop::lid, WaveTerms::full()}));
  ASSERT_EQ(lid.eigenvalues.size() + 1, free.eigenvalues.size());  // η's neutral mode is gone
  for (const auto& l : lid.eigenvalues) EXPECT_LT(std::abs(nearest(free, l) - l), 1e-8 * free.largest_rate);
}

TEST(PlaneWaves, RefusesAWavenumberPastTheGrid) {
  const Box b = box("rigid_bed.toml", 0.01);
  EXPECT_THROW(plane_wave_operator(*b.problem, b.equilibrium, 1.01 * M_PI / 0.01), std::invalid_argument);
  EXPECT_THROW(plane_wave_operator(*b.problem, b.equilibrium, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace gwflow
