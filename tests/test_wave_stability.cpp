// Downslope waves in the full model (wave_stability.hpp), checked against what it must reproduce:
// at k = 0 the depth-only spectrum of linear_stability (the same rows, but assembled by another
// route and solved by the real QZ, not the complex Schur form) plus two neutral modes, the
// column's grain and water volumes; at k → 0 those two are neutral to first order in k and travel
// at the kinematic wave speeds ∂q/∂m of the steady family — computed independently by the
// depth-averaged reduction (long_wave.hpp) from the steady problem's tangent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/long_wave.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/waves.hpp"

namespace gwflow {
namespace {

struct Column {
  Scene scene;
  std::unique_ptr<SteadyProblem> steady;
  Vector x;
  std::unique_ptr<TransientProblem> transient;
  StabilityResult depth;  // its equilibrium is the polished base state
};

// A Table 1 case on a uniform grid of `cells` (the steady solver's own regularisation).
Column column(const std::string& file, int cells, std::vector<std::string> sets = {}) {
  sets.push_back("numerics.grid=uniform");
  sets.push_back("numerics.cells=" + std::to_string(cells));
  Column c{load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, sets), nullptr, {}, nullptr, {}};
  c.steady = std::make_unique<SteadyProblem>(c.scene, Grid::make(c.scene.depth, cells, GridKind::uniform, 1.0));
  const SolveReport r = solve_steady(*c.steady, c.x);
  EXPECT_TRUE(r.converged) << r.message;
  c.transient = std::make_unique<TransientProblem>(c.scene, c.steady->grid());
  c.depth = linear_stability(*c.transient, c.transient->from_steady(*c.steady, c.x), 0);
  return c;
}

// The two eigenvalues nearest 0: the neutral volume modes at small k.
std::vector<std::complex<double>> slowest_two(const WaveSpectrum& w) {
  std::vector<std::complex<double>> e = w.eigenvalues;
  std::sort(e.begin(), e.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  e.resize(2);
  std::sort(e.begin(), e.end(), [](auto a, auto b) { return a.imag() > b.imag(); });  // slower first (−Im λ/k)
  return e;
}

TEST(WaveStability, AtZeroWavenumberIsTheDepthOnlySpectrumAndTwoNeutralVolumes) {
  const Column c = column("rigid_bed.toml", 50);
  const WaveSpectrum w = wave_spectrum(wave_operator(*c.transient, c.depth.equilibrium, 0.0));
  ASSERT_EQ(w.eigenvalues.size(), c.depth.eigenvalues.size() + 2);
  // Two more, nearer 0 than a hundredth of the depth-only spectrum's slowest (measured: 0 exactly).
  double slowest = INFINITY;
  for (const auto& l : c.depth.eigenvalues) slowest = std::min(slowest, std::abs(l));
  int neutral = 0;
  for (const auto& l : w.eigenvalues) neutral += std::abs(l) < 0.01 * slowest;
  EXPECT_EQ(neutral, 2) << "slowest depth-only |λ| = " << slowest;
  // Each of the 20 leading depth-only eigenvalues is in the k = 0 spectrum (measured: to ~1e-9 relative).
  double worst = 0.0;
  for (int q = 0; q < 20; ++q) {
    const auto l = c.depth.eigenvalues[q];
    double nearest = INFINITY;
    for (const auto& m : w.eigenvalues) nearest = std::min(nearest, std::abs(m - l));
    EXPECT_LT(nearest, 1e-7 * std::abs(l) + 1e-12 * w.largest_rate) << "depth-only λ = " << l;
    worst = std::max(worst, nearest / std::abs(l));
  }
  std::printf("the 20 leading depth-only eigenvalues found to %.2g relative\n", worst);
}

TEST(WaveStability, LongWavesTravelAtTheKinematicSpeedsOfTheSteadyFamily) {
  const Column c = column("rigid_bed.toml", 50);
  const LongWaveResult lw = long_wave_stability(*c.steady, c.x);
  ASSERT_EQ(lw.kinematic.size(), 2u);
  const double h = c.scene.depth;
  const double k = 1e-6 / h;
  const auto slow = slowest_two(wave_spectrum(wave_operator(*c.transient, c.depth.equilibrium, k)));
  const auto slow2 = slowest_two(wave_spectrum(wave_operator(*c.transient, c.depth.equilibrium, 2.0 * k)));
  for (int m = 0; m < 2; ++m) {
    const double speed = -slow[m].imag() / k, kinematic = lw.kinematic[m].real();
    // Both compute ∂q/∂m of the same family on the same cells, the reduction by the steady
    // problem's tangent on a grid scaled with the depth, the full model by its k = 0 null vectors
    // with the added depth at the top: the two discretisations differ at O(Δz) (measured 0.42 % and
    // 0.16 % here, 0.28 % and 0.02 % on 100 cells).
    EXPECT_NEAR(speed, kinematic, 0.01 * std::abs(kinematic)) << "mode " << m;
    // Neutral to first order: Re λ is even in k (λ(−k) = conj λ(k)), so O(k²), and its next term,
    // O(k⁴), is (kh)² ~ 1e-12 of it here (measured: 4.0000 for both).
    EXPECT_LT(std::abs(slow[m].real()), 1e-3 * k * std::abs(kinematic)) << "mode " << m;
    EXPECT_NEAR(slow2[m].real() / slow[m].real(), 4.0, 0.01) << "mode " << m;
    std::printf("mode %d: %.5g m/s against the reduction's %.5g; Re λ(2k) / Re λ(k) = %.4f\n", m, speed, kinematic,
                slow2[m].real() / slow[m].real());
  }
}

// The erodible bed: the grains' surface is a jump in αs inside the column, resolved to a cell, and
// the two computations of ∂q/∂m meet only at first order in Δz (measured: the gaps are 0.080 and
// 0.20 m/s on 100 cells, 0.037 and 0.11 on 200, 0.019 and 0.060 on 400).
TEST(WaveStability, ErodibleBedKinematicSpeedsConvergeAtFirstOrder) {
  std::vector<double> gap[2];
  for (int cells : {100, 200}) {
    const Column c = column("erodible_bed.toml", cells);
    const LongWaveResult lw = long_wave_stability(*c.steady, c.x);
    const double k = 1e-7 / c.scene.depth;
    const auto slow = slowest_two(wave_spectrum(wave_operator(*c.transient, c.depth.equilibrium, k)));
    for (int m = 0; m < 2; ++m) gap[m].push_back(std::abs(-slow[m].imag() / k - lw.kinematic[m].real()));
  }
  for (int m = 0; m < 2; ++m) {
    const double ratio = gap[m][1] / gap[m][0];
    EXPECT_GT(ratio, 0.35) << "mode " << m;
    EXPECT_LT(ratio, 0.70) << "mode " << m;
  }
}

TEST(WaveStability, RefusesADryColumnAndANegativeWavenumber) {
  const Column dry = column("rigid_bed.toml", 40, {"scene.fluid=none", "scene.channel_width=inf"});
  try {
    wave_operator(*dry.transient, dry.depth.equilibrium, 1.0);
    FAIL() << "a dry column was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dry column has no free surface"), std::string::npos) << e.what();
  }
  const Column wet = column("rigid_bed.toml", 40);
  EXPECT_THROW(wave_operator(*wet.transient, wet.depth.equilibrium, -1.0), std::invalid_argument);
  EXPECT_THROW(wave_operator(*wet.transient, wet.depth.equilibrium, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace gwflow
