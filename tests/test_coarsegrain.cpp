// Coarse-graining against exact answers: kernel identities, lattice solid fractions, mass
// conservation, shear without leakage into Θ, contact stresses of a single contact and of a chain,
// dump reading (text, LAMMPS binary layout, corrupted and truncated files), block averaging of a
// correlated series with a known standard error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

#include "gwflow/coarsegrain/block_average.hpp"
#include "gwflow/coarsegrain/coarse_grain.hpp"
#include "gwflow/coarsegrain/dump.hpp"
#include "gwflow/coarsegrain/fields.hpp"
#include "gwflow/coarsegrain/kernel_view.hpp"
#include "gwflow/coarsegrain/kernels.hpp"

namespace cg = gwflow::cg;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kColumns{"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz"};

struct P {
  int type;
  double r, m, x, y, z, vx, vy, vz;
};

cg::Table particle_table(const std::vector<P>& ps, const cg::Box& box, std::int64_t step = 0) {
  cg::Table t;
  t.timestep = step;
  t.box = box;
  t.columns = kColumns;
  int id = 1;
  for (const auto& p : ps) t.values.insert(t.values.end(), {double(id++), double(p.type), p.r, p.m, p.x, p.y, p.z, p.vx, p.vy, p.vz});
  return t;
}

cg::Box periodic_box(double lx, double ly, double lz) {
  cg::Box b;
  b.lo = {0, 0, 0};
  b.hi = {lx, ly, lz};
  b.periodic = {true, true, false};
  return b;
}

double field(const std::vector<double>& f, int which, int cells, int i) { return f[static_cast<std::size_t>(which) * cells + i]; }

std::vector<cg::KernelShape> all_shapes() {
  return {cg::KernelShape::gauss, cg::KernelShape::lucy, cg::KernelShape::heaviside, cg::KernelShape::exact};
}

// A simple cubic lattice of spheres, spacing a, radius r, `layers` layers from z = a/2.
std::vector<P> lattice(double a, double r, int nx, int ny, int layers, double shear = 0.0, double fluct = 0.0) {
  std::vector<P> ps;
  const double m = 2500.0 * 4.0 / 3.0 * M_PI * r * r * r;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const double z = (k + 0.5) * a;
        // Fluctuations of exactly zero mean, zero covariance and variance fluct² per component in
        // every layer (nx, ny even).
        const double sx = (i % 2 ? 1.0 : -1.0), sy = (j % 2 ? 1.0 : -1.0);
        ps.push_back({1, r, m, (i + 0.5) * a, (j + 0.5) * a, z, shear * z + fluct * sx, fluct * sy, fluct * sx * sy});
      }
  return ps;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Kernel identities: Φ rises from 0 to 1 over the support, Φ(s) + Φ(−s) = 1, Ψ′ = Φ, Ψ(c) = c,
// and the Gaussian's density matches the closed form exp(−s²/2w²)/(√(2π) w erf(3/√2)).
TEST(Kernels, CumulativeAndItsIntegralAreConsistent) {
  const double w = 1.3e-3;
  auto check = [&](const auto& k, const char* name) {
    SCOPED_TRACE(name);
    const double c = k.cutoff();
    EXPECT_EQ(k.cdf(-c * 1.0001), 0.0);
    EXPECT_EQ(k.cdf(c * 1.0001), 1.0);
    double prev = -1.0;
    for (int i = 0; i <= 200; ++i) {
      const double s = -c + 2.0 * c * i / 200.0;
      const double v = k.cdf(s);
      EXPECT_GE(v, prev - 1e-15);
      prev = v;
      EXPECT_NEAR(k.cdf(s) + k.cdf(-s), 1.0, 1e-14);
      const double h = 1e-8;
      EXPECT_NEAR((k.cdf_integral(s + h) - k.cdf_integral(s - h)) / (2 * h), k.cdf(s), 1e-6);
    }
    EXPECT_NEAR(k.cdf_integral(c), c, 1e-15);
    EXPECT_NEAR(k.cdf_integral(2 * c), 2 * c, 1e-15);
  };
  check(cg::GaussKernel{w}, "gauss");
  check(cg::LucyKernel{w}, "lucy");
  check(cg::HeavisideKernel{w}, "heaviside");
  const cg::GaussKernel g{w};
  const double norm = std::sqrt(2 * M_PI) * w * std::erf(3 / std::sqrt(2.0));
  for (double s : {-2.5 * w, -w, 0.0, 0.4 * w, 2.9 * w}) {
    const double h = 1e-9;
    EXPECT_NEAR((g.cdf(s + h) - g.cdf(s - h)) / (2 * h), std::exp(-0.5 * s * s / (w * w)) / norm, 1e-4 / w);
  }
  // Sphere: the fraction below the centre plane is ½, below s = R/2 it is 1/2 + 3/8 − 1/32.
  EXPECT_DOUBLE_EQ(cg::SphereKernel{1.0}.cdf(0.0), 0.5);
  EXPECT_DOUBLE_EQ(cg::SphereKernel{1.0}.cdf(0.5), 0.5 + 0.375 - 0.25 * 0.125);
}

// The Gaussian's table against erf itself (GaussKernel::cdf): within 2e-13 everywhere in the
// support, its end intervals at the cut ±3w included (their derivative is the support side's,
// where the truncated density jumps to 0; taken from outside, Φ was 1.8e-6 off there). And the
// cell weights the coarse-graining uses (nodes aligned with the cells, fields.cpp), as fractions
// of the particle in each cell, within 1e-12 of erf's differences, at random heights and near
// the grid's ends (mirrored).
TEST(Kernels, TabulatedGaussianAndItsCellWeightsMatchErf) {
  const double w = 1.3e-3, c = 3 * w;
  const cg::GaussKernel exact{w};
  const cg::Tabulated<cg::GaussKernel> table(exact);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> in(-c, c);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double s = in(rng);
    worst = std::max(worst, std::abs(table.cdf(s) - exact.cdf(s)));
  }
  for (double s : {-c + 1e-12, -c + 1e-7, c - 1e-7, c - 1e-12}) worst = std::max(worst, std::abs(table.cdf(s) - exact.cdf(s)));
  EXPECT_LT(worst, 2e-13);
  const cg::Grid grid{0.0, 0.04, 123};  // cells of 0.25 w
  const double dz = grid.dz();
  std::uniform_real_distribution<double> height(0.0, 0.04);
  std::vector<double> heights{1e-5, 0.5 * w, 0.04 - 0.3 * w, 0.04 - 1e-6};
  for (int k = 0; k < 2000; ++k) heights.push_back(height(rng));
  double worst_weight = 0.0;
  std::vector<cg::CellWeight> got;
  for (double z : heights) {
    got.clear();
    cg::particle_weights(cg::KernelShape::gauss, w, 0.0, z, grid, got);
    std::vector<double> mine(grid.cells, 0.0), theirs(grid.cells, 0.0);
    for (const auto& [cell, weight] : got) mine[cell] += weight * dz;
    for (int i = 0; i < grid.cells; ++i) {
      const double lo = grid.z_lo + i * dz, hi = lo + dz;
      theirs[i] = exact.cdf(hi - z) - exact.cdf(lo - z);                                // the particle
      theirs[i] += exact.cdf(hi - (2 * grid.z_lo - z)) - exact.cdf(lo - (2 * grid.z_lo - z));  // its images
      theirs[i] += exact.cdf(hi - (2 * grid.z_hi - z)) - exact.cdf(lo - (2 * grid.z_hi - z));
    }
    for (int i = 0; i < grid.cells; ++i) worst_weight = std::max(worst_weight, std::abs(mine[i] - theirs[i]));
  }
  EXPECT_LT(worst_weight, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Solid fraction of a lattice. Exact kernel, bins one spacing wide centred on the layers: every
// bin holds one whole sphere per lattice column, αs = (4/3)πr³/a³ to round-off. Bins a quarter
// spacing wide: each holds a sphere–slab segment whose volume is integrated here independently
// (Simpson's rule on πr²(s)).
TEST(CoarseGrain, LatticeSolidFractionExactKernel) {
  const double a = 2e-3, r = 0.9e-3;
  const int layers = 6;
  const auto box = periodic_box(4 * a, 4 * a, layers * a);
  const auto t = particle_table(lattice(a, r, 4, 4, layers), box);
  cg::CoarseGrainSettings s;
  s.shape = cg::KernelShape::exact;
  s.grid = {0.0, layers * a, layers};
  cg::FrameStats st;
  auto f = cg::coarse_grain_frame(t, nullptr, s, st);
  const double alpha = 4.0 / 3.0 * M_PI * r * r * r / (a * a * a);
  for (int i = 0; i < layers; ++i) EXPECT_NEAR(field(f, cg::kVolume, layers, i), alpha, 1e-14);

  s.grid.cells = 4 * layers;
  st = {};
  f = cg::coarse_grain_frame(t, nullptr, s, st);
  auto slab = [&](double lo, double hi) {  // sphere volume between lo and hi (centre at 0)
    lo = std::max(lo, -r);
    hi = std::min(hi, r);
    if (hi <= lo) return 0.0;
    const int n = 200;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double z = lo + (hi - lo) * k / n;
      const double wgt = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sum += wgt * M_PI * (r * r - z * z);
    }
    return sum * (hi - lo) / (3 * n);
  };
  for (int i = 0; i < 4 * layers; ++i) {
    const double lo = i * a / 4, hi = (i + 1) * a / 4;
    double vol = 0.0;
    for (int k = 0; k < layers; ++k) vol += slab(lo - (k + 0.5) * a, hi - (k + 0.5) * a);
    EXPECT_NEAR(field(f, cg::kVolume, 4 * layers, i), vol / (a * a * (a / 4)), 1e-10) << "cell " << i;
  }
}

// With every kernel ∫ρ dz over the grid is the mass per unit area to round-off (cell averages are
// differences of Φ, and kernel mass beyond the ends is mirrored back).
TEST(CoarseGrain, MassIsConservedWithEveryKernel) {
  const double a = 2e-3, r = 0.9e-3;
  const int layers = 7;
  auto ps = lattice(a, r, 4, 4, layers);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3 * a, 0.3 * a);
  for (auto& p : ps) p.z += jitter(rng);
  const auto t = particle_table(ps, periodic_box(4 * a, 4 * a, layers * a));
  double mass = 0.0;
  for (const auto& p : ps) mass += p.m;
  for (auto shape : all_shapes())
    for (double w : {0.5 * a, 1.0 * a, 1.5 * a}) {  // exact while the support fits the grid
      cg::CoarseGrainSettings s;
      s.shape = shape;
      s.width = w;
      s.grid = {0.0, layers * a, 37};
      cg::FrameStats st;
      const auto f = cg::coarse_grain_frame(t, nullptr, s, st);
      double integral = 0.0;
      for (int i = 0; i < s.grid.cells; ++i) integral += field(f, cg::kRho, s.grid.cells, i) * s.grid.dz();
      EXPECT_NEAR(integral / (mass / (16 * a * a)), 1.0, 1e-13) << cg::kernel_name(shape) << " w=" << w;
    }
}

// The cell averages equal an independent quadrature of Σ m φ(z − z_p)/A over each cell
// (the kernel densities written out here, not through Φ).
TEST(CoarseGrain, CellAveragesMatchQuadratureOfTheKernelSum) {
  const double a = 2e-3, r = 0.9e-3, w = 1.7e-3;
  auto ps = lattice(a, r, 2, 2, 5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.4 * a, 0.4 * a);
  for (auto& p : ps) p.z += jitter(rng) + 3 * w;  // keep clear of the bottom mirror
  const double lz = 5 * a + 6 * w;
  const auto t = particle_table(ps, periodic_box(2 * a, 2 * a, lz));
  const double norm = std::sqrt(2 * M_PI) * w * std::erf(3 / std::sqrt(2.0));
  auto gauss = [&](double s) { return std::abs(s) < 3 * w ? std::exp(-0.5 * s * s / (w * w)) / norm : 0.0; };
  auto lucy = [&](double s) {
    const double u = std::abs(s) / w;
    return u < 1 ? 5.0 / (4 * w) * (1 + 3 * u) * std::pow(1 - u, 3) : 0.0;
  };
  for (auto [shape, phi] : {std::pair{cg::KernelShape::gauss, std::function<double(double)>(gauss)},
                            std::pair{cg::KernelShape::lucy, std::function<double(double)>(lucy)}}) {
    cg::CoarseGrainSettings s;
    s.shape = shape;
    s.width = w;
    s.grid = {0.0, lz, 40};
    cg::FrameStats st;
    const auto f = cg::coarse_grain_frame(t, nullptr, s, st);
    for (int i = 0; i < s.grid.cells; ++i) {
      const double lo = i * s.grid.dz();
      const int n = 2000;  // midpoint rule; the kernels' kinks at the cutoff bound the error
      double sum = 0.0;
      for (int k = 0; k < n; ++k) {
        const double z = lo + (k + 0.5) * s.grid.dz() / n;
        for (const auto& p : ps) sum += p.m * phi(z - p.z);
      }
      const double expect = sum / n / (4 * a * a);
      EXPECT_NEAR(field(f, cg::kRho, s.grid.cells, i), expect, 2e-6 * 2500) << cg::kernel_name(shape) << " cell " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Uniform shear u = γ̇ z plus fluctuations of known variance s² (zero mean and zero covariance in
// every layer). Fluctuations taken about a bin mean, or about V at the field point, would add
// about γ̇²w² = s² to Θ here; gwflow takes them about V(z_p), at the particle.
//  - Heaviside of half-width one spacing, cell edges on the layers: every window holds two whole
//    layers, so ρ is uniform, V at a particle is γ̇ z_p exactly and Θ = s² to round-off.
//  - Gaussian (cut at 3w) and Lucy: on a lattice the kernel sum is not exactly uniform (the
//    Gaussian's cut leaves a jump of φ(3w) ≈ 0.0044/w, sampled at the lattice spacing), so V
//    between layers carries a comb error, measured 1e-2 γ̇a for w = 2a (Gaussian) and 1e-4 γ̇a for
//    Lucy of radius 6a. The lattice and the cells are mirror-symmetric about every layer, so that
//    error vanishes at the layers, where the particles are: Θ = s² to round-off with every kernel.
TEST(CoarseGrain, ShearDoesNotLeakIntoGranularTemperature) {
  const double a = 1e-3, r = 0.4e-3, w = 2 * a;
  const int layers = 60;
  const double shear = 50.0, s_fluct = shear * w;
  const auto t = particle_table(lattice(a, r, 4, 4, layers, shear, s_fluct), periodic_box(4 * a, 4 * a, layers * a));
  struct Case {
    cg::KernelShape shape;
    double width, velocity_tol, theta_tol;
  };
  for (const Case& k : {Case{cg::KernelShape::heaviside, a, 1e-12, 1e-12}, Case{cg::KernelShape::gauss, w, 2e-2, 1e-12},
                        Case{cg::KernelShape::lucy, 3 * w, 2e-4, 1e-12}}) {
    cg::CoarseGrainSettings s;
    s.shape = k.shape;
    s.width = k.width;
    s.grid = {0.0, layers * a, 4 * layers};
    cg::FrameStats st;
    const auto f = cg::coarse_grain_frame(t, nullptr, s, st);
    const int n = s.grid.cells;
    const double reach = k.shape == cg::KernelShape::gauss ? 3 * k.width : k.width;
    double worst_u = 0, worst_theta = 0, worst_cross = 0;
    for (int i = 0; i < n; ++i) {
      const double z = s.grid.center(i);
      if (z < 2 * reach + a || z > layers * a - 2 * reach - a) continue;  // mirror images bend V near the ends
      const double rho = field(f, cg::kRho, n, i);
      // Heaviside: V in a cell is γ̇ × the mid-point of the two layers its windows hold.
      const double layer_mid = (std::floor(z / a - 0.5) + 1.0) * a;
      const double expect_u = k.shape == cg::KernelShape::heaviside ? shear * layer_mid : shear * z;
      worst_u = std::max(worst_u, std::abs(field(f, cg::kMomX, n, i) / rho - expect_u));
      for (int c : {cg::kKinXX, cg::kKinYY, cg::kKinZZ})
        worst_theta = std::max(worst_theta, std::abs(field(f, c, n, i) / rho - s_fluct * s_fluct));
      for (int c : {cg::kKinXY, cg::kKinXZ, cg::kKinYZ}) worst_cross = std::max(worst_cross, std::abs(field(f, c, n, i) / rho));
    }
    SCOPED_TRACE(cg::kernel_name(k.shape));
    EXPECT_LE(worst_u, k.velocity_tol * shear * a);
    EXPECT_LE(worst_theta, k.theta_tol * s_fluct * s_fluct);
    EXPECT_LE(worst_cross, k.theta_tol * s_fluct * s_fluct);
    std::printf("%-9s  max |u − γ̇z| = %.2e γ̇a, max |Θ_ii − s²| = %.2e s², max |Θ_ij| = %.2e s²\n",
                cg::kernel_name(k.shape).c_str(), worst_u / (shear * a), worst_theta / (s_fluct * s_fluct),
                worst_cross / (s_fluct * s_fluct));
  }
}

// ---------------------------------------------------------------------------------------------
namespace {
cg::Table contact_table(const cg::Box& box, const std::vector<std::array<double, 11>>& rows, std::int64_t step = 0) {
  // rows: x1 y1 z1 x2 y2 z2 id1 id2 fx fy fz
  cg::Table c;
  c.timestep = step;
  c.box = box;
  c.columns = {"x1", "y1", "z1", "x2", "y2", "z2", "id1", "id2", "periodic", "fx", "fy", "fz"};
  for (const auto& r : rows) c.values.insert(c.values.end(), {r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], 0.0, r[8], r[9], r[10]});
  return c;
}
double integral(const std::vector<double>& f, int which, const cg::Grid& g) {
  double s = 0.0;
  for (int i = 0; i < g.cells; ++i) s += field(f, which, g.cells, i) * g.dz();
  return s;
}
}  // namespace

// One contact: ∫σ_ab dz = f_a r_b / A with every kernel (the branch-line weight integrates to 1);
// with the exact (Dirac) line kernel the stress is f_a r_b/(A |r_z|) in every cell the branch
// fully crosses. Across the periodic x side the branch is the minimum image.
TEST(CoarseGrain, SingleContactStress) {
  const double L = 0.01, R = 1e-3;
  const auto box = periodic_box(L, L, 0.02);
  const std::vector<P> ps{{1, R, 1e-5, 0.0005, 0.005, 0.0110, 0, 0, 0}, {1, R, 1e-5, L - 0.0008, 0.0052, 0.0094, 0, 0, 0}};
  const auto t = particle_table(ps, box);
  const double f[3] = {0.3, -0.2, 1.1};
  const double r[3] = {0.0005 - (-0.0008), 0.005 - 0.0052, 0.0110 - 0.0094};  // pos1 − image of pos2
  const auto c = contact_table(box, {{ps[0].x, ps[0].y, ps[0].z, ps[1].x, ps[1].y, ps[1].z, 1, 2, f[0], f[1], f[2]}});
  const double A = L * L;
  for (auto shape : all_shapes()) {
    cg::CoarseGrainSettings s;
    s.shape = shape;
    s.width = 1.5e-3;
    s.grid = {0.0, 0.02, 50};
    cg::FrameStats st;
    const auto out = cg::coarse_grain_frame(t, &c, s, st);
    SCOPED_TRACE(cg::kernel_name(shape));
    EXPECT_NEAR(integral(out, cg::kConXX, s.grid), f[0] * r[0] / A, 1e-12);
    EXPECT_NEAR(integral(out, cg::kConYY, s.grid), f[1] * r[1] / A, 1e-12);
    EXPECT_NEAR(integral(out, cg::kConZZ, s.grid), f[2] * r[2] / A, 1e-12);
    EXPECT_NEAR(integral(out, cg::kConXZ, s.grid), f[0] * r[2] / A, 1e-12);
    EXPECT_NEAR(integral(out, cg::kConYZ, s.grid), f[1] * r[2] / A, 1e-12);
    EXPECT_NEAR(integral(out, cg::kConXY, s.grid), f[0] * r[1] / A, 1e-12);
    if (shape == cg::KernelShape::exact) {
      for (int i = 0; i < s.grid.cells; ++i) {
        const double lo = i * s.grid.dz(), hi = lo + s.grid.dz();
        if (lo >= 0.0094 && hi <= 0.0110) {
          EXPECT_NEAR(field(out, cg::kConZZ, 50, i), f[2] * r[2] / (A * r[2]), 1e-9);
        }
        if (hi <= 0.0094 || lo >= 0.0110) {
          EXPECT_EQ(field(out, cg::kConZZ, 50, i), 0.0);
        }
      }
    }
  }
}

// A contact with a frozen base particle counts from the flowing centre to the contact point,
// at r₁ − δ/2 from particle 1 along the branch; the order of the pair does not matter.
TEST(CoarseGrain, ContactWithFrozenParticleCountsToTheContactPoint) {
  const double L = 0.01, R1 = 1e-3, R2 = 1.5e-3;
  const auto box = periodic_box(L, L, 0.02);
  const std::vector<P> ps{{2, R1, 1e-5, 0.005, 0.005, 0.0060, 0, 0, 0}, {1, R2, 1e-5, 0.0052, 0.005, 0.0036, 0, 0, 0}};
  const auto t = particle_table(ps, box);
  const double br[3] = {0.005 - 0.0052, 0.0, 0.0060 - 0.0036};
  const double dist = std::sqrt(br[0] * br[0] + br[2] * br[2]);
  const double overlap = R1 + R2 - dist;
  const double arm_z = br[2] * (R1 - overlap / 2) / dist;
  const double f[3] = {0.1, 0.0, 0.7};
  cg::CoarseGrainSettings s;
  s.shape = cg::KernelShape::gauss;
  s.width = 1e-3;
  s.grid = {0.0, 0.02, 80};
  s.frozen_types = {1};
  for (bool swapped : {false, true}) {
    const auto c = swapped ? contact_table(box, {{ps[1].x, ps[1].y, ps[1].z, ps[0].x, ps[0].y, ps[0].z, 2, 1, -f[0], -f[1], -f[2]}})
                           : contact_table(box, {{ps[0].x, ps[0].y, ps[0].z, ps[1].x, ps[1].y, ps[1].z, 1, 2, f[0], f[1], f[2]}});
    cg::FrameStats st;
    const auto out = cg::coarse_grain_frame(t, &c, s, st);
    EXPECT_NEAR(integral(out, cg::kConZZ, s.grid), f[2] * arm_z / (L * L), 1e-12) << swapped;
    EXPECT_NEAR(integral(out, cg::kConXZ, s.grid), f[0] * arm_z / (L * L), 1e-12) << swapped;
    EXPECT_EQ(st.frozen, 1);
    EXPECT_NEAR(integral(out, cg::kRho, s.grid), 1e-5 / (L * L), 1e-15) << "the frozen particle is not in ρ";
  }
}

// A vertical chain under a compressive force F per contact: σ_zz = F/A, uniform between the end
// centres, with every kernel (away from the ends by the kernel's reach), σ_xz = 0.
TEST(CoarseGrain, ChainOfContactsCarriesUniformStress) {
  const double L = 0.01, R = 1e-3, F = 2.5;
  const auto box = periodic_box(L, L, 0.05);
  std::vector<P> ps;
  std::vector<std::array<double, 11>> contacts;
  const int n = 16;
  for (int k = 0; k < n; ++k) ps.push_back({1, R, 1e-5, 0.005, 0.005, 0.005 + k * 1.99e-3, 0, 0, 0});
  for (int k = 1; k < n; ++k)  // force on the upper particle, pushed up by the one below
    contacts.push_back({ps[k].x, ps[k].y, ps[k].z, ps[k - 1].x, ps[k - 1].y, ps[k - 1].z, double(k + 1), double(k), 0, 0, F});
  const auto t = particle_table(ps, box);
  const auto c = contact_table(box, contacts);
  for (auto shape : all_shapes()) {
    cg::CoarseGrainSettings s;
    s.shape = shape;
    s.width = 1.2e-3;
    s.grid = {0.0, 0.05, 100};
    cg::FrameStats st;
    const auto out = cg::coarse_grain_frame(t, &c, s, st);
    const double reach = shape == cg::KernelShape::gauss ? 3 * s.width : s.width;
    for (int i = 0; i < s.grid.cells; ++i) {
      const double lo = i * s.grid.dz(), hi = lo + s.grid.dz();
      if (lo < ps.front().z + reach || hi > ps.back().z - reach) continue;
      EXPECT_NEAR(field(out, cg::kConZZ, 100, i), F / (L * L), 1e-9 * F / (L * L)) << cg::kernel_name(shape) << " cell " << i;
      EXPECT_EQ(field(out, cg::kConXZ, 100, i), 0.0);
    }
  }
}

// ---------------------------------------------------------------------------------------------
namespace {
struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / fs::path("gwflow_cg_" + std::to_string(::getpid()) + "_" +
                                                         std::to_string(std::random_device{}()))) {
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void write_text_frame(std::ofstream& out, const cg::Table& t) {
  out << "ITEM: TIMESTEP\n" << t.timestep << "\nITEM: NUMBER OF ATOMS\n" << t.rows() << "\nITEM: BOX BOUNDS pp pp ff\n";
  char buf[64];
  for (int d = 0; d < 3; ++d) out << t.box.lo[d] << " " << t.box.hi[d] << "\n";
  out << "ITEM: ATOMS";
  for (const auto& c : t.columns) out << " " << c;
  out << "\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", t.values[r * t.columns.size() + c]);
      out << (c ? " " : "") << buf;
    }
    out << "\n";
  }
}

// The layout of LIGGGHTS' dump_custom.cpp header_binary + write_binary (one chunk).
void write_binary_frame(std::FILE* fp, const cg::Table& t) {
  const std::int64_t step = t.timestep, n = static_cast<std::int64_t>(t.rows());
  const int triclinic = 0, boundary[6] = {0, 0, 0, 0, 1, 1}, size_one = static_cast<int>(t.columns.size()), nchunk = 1;
  std::fwrite(&step, 8, 1, fp);
  std::fwrite(&n, 8, 1, fp);
  std::fwrite(&triclinic, 4, 1, fp);
  std::fwrite(boundary, 4, 6, fp);
  for (int d = 0; d < 3; ++d) {
    std::fwrite(&t.box.lo[d], 8, 1, fp);
    std::fwrite(&t.box.hi[d], 8, 1, fp);
  }
  std::fwrite(&size_one, 4, 1, fp);
  std::fwrite(&nchunk, 4, 1, fp);
  const int count = static_cast<int>(t.values.size());
  std::fwrite(&count, 4, 1, fp);
  std::fwrite(t.values.data(), 8, t.values.size(), fp);
}

std::vector<cg::Table> moving_frames(int count) {
  std::vector<cg::Table> frames;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int k = 0; k < count; ++k) {
    auto ps = lattice(2e-3, 0.9e-3, 4, 4, 6, 20.0, 0.0);
    for (auto& p : ps) {
      p.vx += noise(rng);
      p.vy += noise(rng);
      p.vz += noise(rng);
    }
    frames.push_back(particle_table(ps, periodic_box(8e-3, 8e-3, 12e-3), 1000 * (k + 1)));
  }
  return frames;
}

cg::CoarseGrainOptions options_for(const std::vector<std::string>& files) {
  cg::CoarseGrainOptions o;
  o.particle_files = files;
  o.cells = 24;
  o.threads = 2;
  return o;
}
}  // namespace

// Text and LAMMPS-binary dumps of the same frames give the same profiles; a glob's files are
// read in the order of the step number in their names.
TEST(DumpReading, TextBinaryAndSplitFilesAgree) {
  TempDir dir;
  const auto frames = moving_frames(6);
  {
    std::ofstream out(dir.path / "all.txt");
    for (const auto& f : frames) write_text_frame(out, f);
    std::FILE* fp = std::fopen((dir.path / "all.bin").c_str(), "wb");
    for (const auto& f : frames) write_binary_frame(fp, f);
    std::fclose(fp);
    for (const auto& f : frames) {
      std::ofstream one(dir.path / ("dump." + std::to_string(f.timestep) + ".txt"));
      write_text_frame(one, f);
    }
  }
  const auto text = cg::coarse_grain(options_for({(dir.path / "all.txt").string()}));
  auto ob = options_for({(dir.path / "all.bin").string()});
  ob.particle_columns = kColumns;
  const auto binary = cg::coarse_grain(ob);
  const auto split_files = cg::expand_glob((dir.path / "dump.*.txt").string());
  ASSERT_EQ(split_files.size(), 6u);
  EXPECT_NE(split_files[0].find("dump.1000.txt"), std::string::npos);
  EXPECT_NE(split_files[5].find("dump.6000.txt"), std::string::npos);
  const auto split = cg::coarse_grain(options_for(split_files));
  EXPECT_EQ(text.frames_used, 6);
  EXPECT_EQ(binary.frames_used, 6);
  for (const auto& name : {"alpha_s", "u_s", "theta", "u_s_se"}) {
    const auto& a = text.profiles.get(name);
    const auto& b = binary.profiles.get(name);
    const auto& c = split.profiles.get(name);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (std::isnan(a[i])) continue;
      EXPECT_DOUBLE_EQ(a[i], b[i]) << name;
      EXPECT_DOUBLE_EQ(a[i], c[i]) << name;
    }
  }
}

// A corrupted token, a short frame (the next header comes early) and a truncated last frame are
// each reported with file and line, skipped and counted; the average is that of the good frames.
TEST(DumpReading, BadFramesAreReportedSkippedAndCounted) {
  TempDir dir;
  const auto frames = moving_frames(5);
  const fs::path bad = dir.path / "bad.txt", good = dir.path / "good.txt";
  {
    std::ofstream out(bad), ok(good);
    write_text_frame(out, frames[0]);
    write_text_frame(ok, frames[0]);
    // Frame 2: a token that is not a number in its 3rd row.
    std::ostringstream s;
    {
      std::ofstream tmp(dir.path / "f2.txt");
      write_text_frame(tmp, frames[1]);
    }
    std::ifstream in(dir.path / "f2.txt");
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      if (++n == 12) line.replace(line.find(' '), 1, " 1.0e-3x ");
      out << line << "\n";
    }
    write_text_frame(out, frames[2]);
    write_text_frame(ok, frames[2]);
    // Frame 4: only 10 of its rows before the next header.
    {
      std::ofstream tmp(dir.path / "f4.txt");
      write_text_frame(tmp, frames[3]);
    }
    std::ifstream in4(dir.path / "f4.txt");
    n = 0;
    while (std::getline(in4, line) && ++n <= 19) out << line << "\n";
    write_text_frame(out, frames[4]);
    write_text_frame(ok, frames[4]);
    // A truncated frame at the end of the file.
    std::ifstream in5(dir.path / "f4.txt");
    n = 0;
    while (std::getline(in5, line) && ++n <= 30) out << line << "\n";
  }
  const auto r = cg::coarse_grain(options_for({bad.string()}));
  const auto ref = cg::coarse_grain(options_for({good.string()}));
  EXPECT_EQ(r.frames_used, 3);
  EXPECT_EQ(r.frames_skipped, 3);
  ASSERT_EQ(r.problems.size(), 3u);
  const std::size_t rows = frames[0].rows();
  const std::size_t frame_lines = 9 + rows;
  // The corrupted token sits on line frame_lines + 12 of the file.
  EXPECT_NE(r.problems[0].find("bad.txt:" + std::to_string(frame_lines + 12) + ":"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[0].find("not a number"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[1].find("has 10 rows"), std::string::npos) << r.problems[1];
  EXPECT_NE(r.problems[2].find("truncated"), std::string::npos) << r.problems[2];
  for (const auto& name : {"alpha_s", "u_s", "theta"}) {
    const auto& a = r.profiles.get(name);
    const auto& b = ref.profiles.get(name);
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!std::isnan(b[i])) {
        EXPECT_DOUBLE_EQ(a[i], b[i]) << name;
      }
  }
}

// Particle ids map to rows in memory proportional to the particles: ids scaled by 1e12 (a dense
// table would need 8 TB) give the same profiles. A particle whose z is not a number, or an id that
// appears twice, makes its frame skipped and said, not the particle silently dropped (which
// changed the mass without a word).
TEST(DumpReading, SparseIdsAndUnreadableParticlesAreHandledAndSaid) {
  TempDir dir;
  auto frames = moving_frames(4);
  {
    std::ofstream ok(dir.path / "ok.txt");
    for (const auto& f : frames) write_text_frame(ok, f);
  }
  auto column = [](const cg::Table& t, const std::string& name) {
    return static_cast<std::size_t>(std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin());
  };
  auto sparse = frames;
  for (auto& f : sparse) {
    const std::size_t id = column(f, "id");
    for (std::size_t r = 0; r < f.rows(); ++r) f.values[r * f.columns.size() + id] *= 1e12;
  }
  auto bad = frames;
  bad[1].values[3 * bad[1].columns.size() + column(bad[1], "z")] = NAN;                      // a particle's z
  bad[2].values[5 * bad[2].columns.size() + column(bad[2], "id")] = bad[2].values[column(bad[2], "id")];  // id twice
  {
    std::ofstream s(dir.path / "sparse.txt"), b(dir.path / "bad.txt");
    for (const auto& f : sparse) write_text_frame(s, f);
    for (const auto& f : bad) write_text_frame(b, f);
  }
  const auto ref = cg::coarse_grain(options_for({(dir.path / "ok.txt").string()}));
  const auto sp = cg::coarse_grain(options_for({(dir.path / "sparse.txt").string()}));
  EXPECT_EQ(sp.frames_used, 4);
  for (const auto& name : {"alpha_s", "u_s", "theta"}) {
    const auto& a = sp.profiles.get(name);
    const auto& b = ref.profiles.get(name);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!std::isnan(b[i])) {
        EXPECT_DOUBLE_EQ(a[i], b[i]) << name;
      }
    }
  }
  const auto r = cg::coarse_grain(options_for({(dir.path / "bad.txt").string()}));
  EXPECT_EQ(r.frames_used, 2);
  EXPECT_EQ(r.frames_skipped, 2);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_NE(r.problems[0].find("not a finite number"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[1].find("appears twice"), std::string::npos) << r.problems[1];
}

// What the fuzzing of the readers found (tests/fuzz): an id that is no whole number (4e303 made the
// cast to an integer undefined), a zero radius, a particle at z = 1e300 (its cell index overflowed
// int), a box of infinite height, a binary header announcing more atoms than the file holds (it
// was allocated first: 2e15 values). Each frame is skipped and said, or the file refused, and the rest is read.
TEST(DumpReading, ValuesTheFuzzerFoundAreRefusedOrSkipped) {
  TempDir dir;
  auto frames = moving_frames(5);
  auto column = [](const cg::Table& t, const std::string& name) {
    return static_cast<std::size_t>(std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin());
  };
  frames[1].values[2 * frames[1].columns.size() + column(frames[1], "id")] = 4e303;
  frames[2].values[4 * frames[2].columns.size() + column(frames[2], "id")] = 2.5;
  frames[3].values[1 * frames[3].columns.size() + column(frames[3], "radius")] = 0.0;
  {
    std::ofstream out(dir.path / "odd.txt");
    for (const auto& f : frames) write_text_frame(out, f);
  }
  const auto r = cg::coarse_grain(options_for({(dir.path / "odd.txt").string()}));
  EXPECT_EQ(r.frames_used, 2);
  ASSERT_EQ(r.problems.size(), 3u);
  EXPECT_NE(r.problems[0].find("is beyond 2^53"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[1].find("not a whole number"), std::string::npos) << r.problems[1];
  EXPECT_NE(r.problems[2].find("not positive"), std::string::npos) << r.problems[2];
  // A grain far above the box is weighed nowhere, not at an overflowed cell index.
  auto far = moving_frames(2);
  far[1].values[0 * far[1].columns.size() + column(far[1], "z")] = 1e300;
  {
    std::ofstream out(dir.path / "far.txt");
    for (const auto& f : far) write_text_frame(out, f);
  }
  EXPECT_EQ(cg::coarse_grain(options_for({(dir.path / "far.txt").string()})).frames_used, 2);
  // A first frame whose box has no finite height (its probe of the grains' size ran on a NaN kernel).
  auto tall = moving_frames(2);
  tall[0].box.hi[2] = INFINITY;
  {
    std::ofstream out(dir.path / "tall.txt");
    for (const auto& f : tall) write_text_frame(out, f);
  }
  const auto t = cg::coarse_grain(options_for({(dir.path / "tall.txt").string()}));
  EXPECT_EQ(t.frames_used, 1);  // the next frame sets the grid
  ASSERT_EQ(t.problems.size(), 1u);
  EXPECT_NE(t.problems[0].find("no finite height"), std::string::npos) << t.problems[0];
  // A binary frame whose header announces 1e15 atoms, in a file of a few kB.
  {
    std::FILE* fp = std::fopen((dir.path / "huge.bin").c_str(), "wb");
    auto big = moving_frames(1)[0];
    write_binary_frame(fp, big);
    const std::int64_t step = 2000, natoms = 1000000000000000;
    std::fwrite(&step, 8, 1, fp);
    std::fwrite(&natoms, 8, 1, fp);
    const int zeros[7] = {0, 0, 0, 0, 0, 1, 1};
    std::fwrite(zeros, 4, 7, fp);
    for (int d = 0; d < 3; ++d) std::fwrite(&big.box.lo[d], 8, 1, fp), std::fwrite(&big.box.hi[d], 8, 1, fp);
    const int size_one = static_cast<int>(big.columns.size()), nchunk = 1;
    std::fwrite(&size_one, 4, 1, fp);
    std::fwrite(&nchunk, 4, 1, fp);
    std::fclose(fp);
    auto o = options_for({(dir.path / "huge.bin").string()});
    o.particle_columns = big.columns;
    const auto h = cg::coarse_grain(o);
    EXPECT_EQ(h.frames_used, 1);
    ASSERT_EQ(h.problems.size(), 1u);
    EXPECT_NE(h.problems[0].find("more than the"), std::string::npos) << h.problems[0];
  }
}

// A missing column is named with the columns the frame does have; a binary dump without column
// names is refused before reading.
TEST(DumpReading, MissingColumnsAreNamed) {
  TempDir dir;
  auto frames = moving_frames(2);
  for (auto& f : frames) {
    f.columns[9] = "fz";  // no vz
  }
  {
    std::ofstream out(dir.path / "novz.txt");
    for (const auto& f : frames) write_text_frame(out, f);
  }
  try {
    cg::coarse_grain(options_for({(dir.path / "novz.txt").string()}));
    FAIL() << "expected an error";
  } catch (const cg::DumpError& e) {
    EXPECT_NE(std::string(e.what()).find("no 'vz' column"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fz"), std::string::npos) << e.what();
  }
  {
    std::FILE* fp = std::fopen((dir.path / "x.bin").c_str(), "wb");
    write_binary_frame(fp, frames[0]);
    std::fclose(fp);
  }
  EXPECT_THROW(cg::coarse_grain(options_for({(dir.path / "x.bin").string()})), cg::DumpError);
}

// The contact column layout of compute pair/gran/local with every keyword: 35 columns, force at
// 16–18 and contactPoint at 33–35 (1-based), as LIGGGHTS 3.8.0 writes them (checked on its output).
TEST(DumpReading, ContactColumnLayout) {
  const auto cols = cg::contact_columns(cg::all_contact_keywords());
  ASSERT_EQ(cols.size(), 35u);
  EXPECT_EQ(cols[12], "id1");
  EXPECT_EQ(cols[14], "periodic");
  EXPECT_EQ(cols[15], "fx");
  EXPECT_EQ(cols[30], "area");
  EXPECT_EQ(cols[31], "delta");
  EXPECT_EQ(cols[32], "cpx");
  EXPECT_EQ(cg::contact_columns({"force", "id", "pos"}).size(), 12u);
  EXPECT_THROW(cg::contact_columns({"pos", "velocity"}), cg::DumpError);
}

// ---------------------------------------------------------------------------------------------
// An AR(1) series x_t = φ x_{t−1} + ε_t has var(mean) → σ_ε²/((1−φ)² N): the blocking estimate
// agrees (averaged over 40 independent series, within 10%), where the naive σ/√N is 4.4× too small.
TEST(BlockAverage, CorrelatedSeriesStandardError) {
  const double phi = 0.9, sigma = 1.0;
  const std::size_t N = 1 << 14;
  std::mt19937 rng(7);
  std::normal_distribution<double> eps(0.0, sigma);
  double ratio_sum = 0.0;
  const int series = 40;
  for (int s = 0; s < series; ++s) {
    cg::BlockAverager b(1);
    double x = eps(rng) / std::sqrt(1 - phi * phi);
    for (std::size_t t = 0; t < N; ++t) {
      x = phi * x + eps(rng);
      b.add({x});
    }
    EXPECT_LE(b.blocks(), 256u);
    const auto e = b.estimate([](const std::vector<double>& m) { return m; });
    const double exact = sigma / (1 - phi) / std::sqrt(double(N));
    ratio_sum += e.error[0] / exact;
  }
  EXPECT_NEAR(ratio_sum / series, 1.0, 0.10);
}

// A derived ratio's jackknife error matches the delta method for independent samples.
TEST(BlockAverage, RatioErrorMatchesDeltaMethod) {
  std::mt19937 rng(9);
  std::normal_distribution<double> a(10.0, 1.0), b(5.0, 0.5);
  cg::BlockAverager avg(2);
  const int N = 20000;
  for (int t = 0; t < N; ++t) avg.add({a(rng), b(rng)});
  const auto e = avg.estimate([](const std::vector<double>& m) { return std::vector<double>{m[0] / m[1]}; });
  // var(a/b) ≈ (σa²/μb² + μa² σb²/μb⁴)/N
  const double delta = std::sqrt((1.0 / 25.0 + 100.0 * 0.25 / 625.0) / N);
  EXPECT_NEAR(e.error[0] / delta, 1.0, 0.15);
  EXPECT_NEAR(e.value[0], 2.0, 5 * delta);
}

// The continuum as the kernel sees it (kernel_view.hpp). Expected values from the kernel's
// symmetry and normalisation alone, not from its formula: a uniform column reads its own value
// wherever the kernel lies inside it; a step reads half its height at the step (any symmetric
// kernel); a linear velocity in a uniform column reads itself (the mass-weighted mean of a
// symmetric kernel about z is z); the bed and the surface read less (no grains outside [0, h]).
TEST(KernelView, ReproducesSymmetryAndNormalisationOfEachKernel) {
  const int n = 400;
  const double h = 0.04, dz = h / n, w = 0.002;
  gwflow::Profiles m;
  std::vector<double> alpha(n), u(n), step(n), theta(n, 1e-3);
  for (int i = 0; i < n; ++i) {
    m.z.push_back((i + 0.5) * dz);
    alpha[i] = 0.55;
    u[i] = 25.0 * m.z[i];                   // shear rate 25 1/s
    step[i] = m.z[i] < 0.02 ? 0.55 : 0.0;   // a sharp granular surface at a face, 10 w above the bed
  }
  m.add("alpha_s", alpha);
  m.add("u_s", u);
  m.add("theta", theta);
  m.add("u_f", u);
  for (const char* shape : {"gauss", "lucy", "heaviside"}) {
    std::ostringstream spec;
    spec << shape << ':' << w;  // "gauss:0.002": the width the comments' "10 w" counts in
    const cg::KernelSpec k = cg::parse_kernel_spec(spec.str());
    const gwflow::Profiles seen = cg::as_coarse_grained(m, k);
    const int mid = n / 2;  // z = h/2, 10 w from both ends
    EXPECT_NEAR(seen.get("alpha_s")[mid], 0.55, 1e-12) << shape;
    EXPECT_NEAR(seen.get("u_s")[mid], u[mid], 1e-12) << shape;
    EXPECT_NEAR(seen.get("theta")[mid], 1e-3, 1e-15) << shape;
    EXPECT_EQ(seen.get("u_f")[mid], u[mid]) << shape;           // not a particle field: as is
    EXPECT_LT(seen.get("alpha_s")[0], 0.55 * 0.75) << shape;     // half the kernel below the bed
    EXPECT_LT(seen.get("alpha_s")[n - 1], 0.55 * 0.75) << shape;
    gwflow::Profiles s;
    s.z = m.z;
    s.add("alpha_s", step);
    const auto seen_step = cg::as_coarse_grained(s, k).get("alpha_s");
    // The step lies on the face between cells n/2 − 1 and n/2: their mean reads half the step.
    EXPECT_NEAR(0.5 * (seen_step[n / 2 - 1] + seen_step[n / 2]), 0.275, 1e-12) << shape;
    EXPECT_NEAR(seen_step[n / 2 - 1 - 70], 0.55, 1e-12) << shape;  // 7 mm below: beyond every kernel's reach (3w)
    EXPECT_LT(seen_step[n / 2 - 1 - 10], 0.55) << shape;           // 1 mm below: the surface is seen spread
  }
  EXPECT_THROW(cg::parse_kernel_spec("gauss"), std::invalid_argument);
  EXPECT_THROW(cg::parse_kernel_spec("exact:0.002"), std::invalid_argument);
  EXPECT_THROW(cg::parse_kernel_spec("gauss:-1"), std::invalid_argument);
}
