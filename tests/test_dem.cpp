// DEM case files and the fluid coupling's pieces, against physical laws: Stokes' drag on a lone
// sphere, a sphere moving with the water feels only buoyancy, the film flow of a water column
// (no grains) is the half-parabola, and the case schema refuses what LIGGGHTS would.
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/dem/dem_case.hpp"
#include "gwflow/dem/fluid_coupling.hpp"
#include "gwflow/dem/liggghts_input.hpp"

namespace dem = gwflow::dem;

namespace {
const char* kCase = R"(
[scene]
slope_deg = 24.0
base = "rough"
[grains]
diameter = 0.002
density = 2500.0
count = 500
[contact]
youngs_modulus = 5e6
restitution = 0.8
friction = 0.5
)";
}

// A sphere carried at the water's velocity: no drag, only the hydrostatic pressure's push
// V ρf g cosθ normal to the bed (Archimedes in the bed's frame).
TEST(FluidForces, ParticleMovingWithTheWaterFeelsOnlyBuoyancy) {
  const dem::FluidProperties water{1000.0, 1e-3};
  const double d = 2e-3, V = M_PI * d * d * d / 6, theta = 12 * M_PI / 180;
  for (double alpha : {1e-4, 0.1, 0.3, 0.58}) {
    const auto f = dem::particle_fluid_force(V, d, alpha, 0.37, {0.37, 0.0, 0.0}, water, 9.81 * std::cos(theta));
    EXPECT_EQ(f[0], 0.0);
    EXPECT_EQ(f[1], 0.0);
    EXPECT_DOUBLE_EQ(f[2], V * 1000.0 * 9.81 * std::cos(theta));
  }
}

// A lone sphere at small Reynolds number: the drag is Stokes' 3π μ d v (the Wen–Yu factors
// αf^−1.65 and 1 + 0.15 Re^0.687 tend to 1), opposite to the slip, in every direction.
TEST(FluidForces, LoneSphereFeelsStokesDrag) {
  const dem::FluidProperties glycerol{1260.0, 1.0};
  const double d = 1e-3, V = M_PI * d * d * d / 6;
  const std::array<double, 3> v{2e-5, -1e-5, 3e-5};
  const auto f = dem::particle_fluid_force(V, d, 1e-9, 0.0, v, glycerol, 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], -3 * M_PI * 1.0 * d * v[k], 1e-3 * std::abs(3 * M_PI * d * v[k])) << k;
}

// No grains: the water column relaxes to the film flow u = (ρ g sinθ/μ)(h z − z²/2); the cell
// scheme is second order (error × 4 smaller at twice the cells).
TEST(FluidColumn, ReachesTheFilmFlowAtSecondOrder) {
  const dem::FluidProperties water{1000.0, 1e-3};
  const double h = 0.01, theta = 2 * M_PI / 180, g = 9.81;
  double previous = 0.0;
  for (int cells : {10, 20, 40}) {
    dem::FluidColumn col(h, cells, water, g, theta);
    std::vector<double> alpha(cells, 0.0), source(cells, 0.0);
    for (int k = 0; k < 200; ++k) col.step(10.0, alpha, source);  // steps far beyond h²ρ/μ = 100 s
    double worst = 0.0;
    const double scale = water.density * g * std::sin(theta) / water.viscosity;
    for (int j = 0; j < cells; ++j) {
      const double z = col.grid().center(j);
      worst = std::max(worst, std::abs(col.velocity()[j] - scale * (h * z - 0.5 * z * z)));
    }
    worst /= scale * 0.5 * h * h;
    if (previous > 0) {
      EXPECT_NEAR(previous / worst, 4.0, 0.4) << cells;
    }
    EXPECT_LT(worst, 0.02);
    previous = worst;
  }
}

// The source is momentum: a uniform source S in still water with no viscosity losses yet raises
// ∫ρ αf u dz by S h Δt in one step (implicit diffusion conserves momentum inside the column).
TEST(FluidColumn, SourceAddsItsMomentum) {
  const dem::FluidProperties water{1000.0, 1e-3};
  const double h = 0.02;
  const int n = 20;
  dem::FluidColumn col(h, n, water, 9.81, 0.0);
  std::vector<double> alpha(n, 0.3), source(n, 0.0);
  source[n / 2] = 50.0;  // away from the floor, so no wall friction yet
  const double dt = 1e-5;
  col.step(dt, alpha, source);
  EXPECT_NEAR(col.momentum(alpha), 50.0 * h / n * dt, 1e-9 * 50.0 * h / n * dt);
}

TEST(DemCase, ParsesAndDerivesTheGeometry) {
  const auto c = dem::parse_dem_case(kCase, "small.toml");
  EXPECT_EQ(c.name, "small");
  const auto g = dem::dem_geometry(c);
  EXPECT_EQ(g.count, 500);
  EXPECT_NEAR(g.lx, 0.016, 1e-15);
  // Δt resolves the contact: at most a twentieth of the Hertz contact time.
  EXPECT_LE(g.timestep, g.contact_time / 20 * (1 + 1e-12));
  EXPECT_LE(g.timestep, g.rayleigh_time / 5 * (1 + 1e-12));
  // Hertz contact time of two 2 mm spheres at √(g h): 2.87 (m*²/(R* E*² v))^(1/5), by hand 3.0e-4 s.
  EXPECT_NEAR(g.contact_time, 3.06e-4, 0.1e-4);
  // The depth form: grains.depth at solid fraction 0.58.
  const auto by_depth = dem::parse_dem_case(kCase, "small.toml", {"grains.count=0", "grains.depth=0.02"});
  EXPECT_NEAR(dem::dem_geometry(by_depth).flow_depth, 0.02, 0.02 / dem::dem_geometry(by_depth).count);
}

TEST(DemCase, RefusesWhatLiggghtsWould) {
  auto refused = [](std::vector<std::string> sets, const std::string& says) {
    try {
      dem::parse_dem_case(kCase, "small.toml", sets);
      ADD_FAILURE() << "accepted " << sets.front();
    } catch (const gwflow::CaseError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({"scene.slop_deg=20"}, "valid keys in [scene]");
  refused({"run.seed=15485864"}, "prime");
  refused({"grains.count=0"}, "grains.depth");
  refused({"contact.restitution=0"}, "contact.restitution");
  refused({"run.timestep=1e-4"}, "contact time");
  refused({"scene.base=\"lattice\""}, "rough | flat");
  refused({"scene.fluid=\"water\"", "fluid.density=3000"}, "fluid.density");
}

// The generated input names the pieces the runner feeds LIGGGHTS; seeds are distinct primes.
TEST(DemCase, InputHasTheNamedPieces) {
  const auto c = dem::parse_dem_case(kCase, "small.toml");
  const auto text = dem::input_file_text(c, dem::dem_geometry(c), 1000, 1000);
  for (const char* s : {"processors * * 1", "fix gravi all gravity 9.81 vector", "pair_style gran model hertz tangential history",
                        "particles_in_region 500", "fix integrate grains nve/sphere", "dump dc all local", "c_pgl[35]"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
  EXPECT_EQ(dem::next_prime(10000), 10007);
}
