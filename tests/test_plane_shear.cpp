// Plane shear between two Johnson–Jackson walls (scene.kind = plane_shear; docs/model.md, "Plane
// shear"), against what the equations imply whatever the closures:
//  - with no body force along or across the gap, x-momentum (Eq. 4 with ∂/∂x = 0) makes the shear
//    stress uniform, so the walls carry the same stress, and the normal balance makes P uniform;
//  - the walls move at ∓U/2 with the same conditions, so the solution is antisymmetric in u and
//    symmetric in αs and Θ about the mid-gap;
//  - the two ways of holding the gap (volume control: the inventory; pressure control: P at the
//    upper wall) give the same state when σ_n is the volume-controlled state's P;
//  - the transient column from rest between the moving walls settles on the steady solution.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/transient/column.hpp"

namespace gwflow {
namespace {

const std::string kCase = std::string(GWFLOW_CASES_DIR) + "/plane_shear.toml";

Grid grid_of(const Scene& s) { return Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement); }

struct Solved {
  Scene scene;
  std::unique_ptr<SteadyProblem> problem;
  Vector x;
  SolveReport report;
};

Solved solve(const Scene& s) {
  Solved out{s, std::make_unique<SteadyProblem>(s, grid_of(s)), {}, {}};
  out.report = solve_steady(*out.problem, out.x);
  return out;
}

// The case's own scene, dry, and the same in water (the water's density and viscosity at 20 °C).
const std::vector<std::string> kWater = {"scene.fluid=water", "fluid.density=1000", "fluid.viscosity=1e-3"};

TEST(PlaneShear, WallsCarryTheSameStressAndTheBudgetsClose) {
  for (const auto& sets : {std::vector<std::string>{}, kWater}) {
    const Solved s = solve(load_case(kCase, sets));
    ASSERT_TRUE(s.report.converged) << s.report.message;
    const SteadyBudgets b = budgets(*s.problem, s.x);
    const double lower = b.solid_bed_stress + b.fluid_bed_stress, upper = b.solid_top_stress + b.fluid_top_stress;
    EXPECT_GT(lower, 0.0);
    EXPECT_NEAR(upper / lower, 1.0, 1e-9);
    EXPECT_LT(budget_residual(*s.problem, s.x), kBudgetTolerance);
    // Without gravity the grains' pressure is the same on every face.
    const int N = s.problem->grid().cells();
    for (int f = 0; f <= N; ++f)
      EXPECT_NEAR(s.x[s.problem->index_log_pressure(f)], s.x[s.problem->index_log_pressure(0)], 1e-9) << "face " << f;
    EXPECT_NEAR(b.solid_fraction_integral / (s.scene.mean_solid_fraction * s.scene.depth), 1.0, 1e-9);
    // Dry, the grains' own shear stress is the same everywhere: the profiles' τ is the walls'.
    if (!s.scene.has_fluid()) {
      const Profiles p = steady_profiles(*s.problem, s.x);
      for (double tau : p.get("tau")) EXPECT_NEAR(tau / lower, 1.0, 1e-9);
    }
  }
}

TEST(PlaneShear, SolutionIsAntisymmetricAboutTheMidGap) {
  const Solved s = solve(load_case(kCase, kWater));
  ASSERT_TRUE(s.report.converged) << s.report.message;
  const auto c = s.problem->cell_states(s.x);
  const int N = static_cast<int>(c.size());
  const double U = s.scene.shear.wall_speed;
  for (int i = 0; i < N / 2; ++i) {
    const auto &lo = c[i], &hi = c[N - 1 - i];
    EXPECT_NEAR(lo.us, -hi.us, 1e-9 * U) << "cell " << i;
    EXPECT_NEAR(lo.uf, -hi.uf, 1e-9 * U) << "cell " << i;
    EXPECT_NEAR(lo.alpha, hi.alpha, 1e-9) << "cell " << i;
    EXPECT_NEAR(lo.theta / hi.theta, 1.0, 1e-8) << "cell " << i;
  }
  EXPECT_NEAR(s.x[s.problem->index_wall_slip()], -s.x[s.problem->index_upper_wall_slip()], 1e-9 * U);
}

TEST(PlaneShear, PressureControlAtTheVolumeControlledPressureGivesItsState) {
  const Solved volume = solve(load_case(kCase));
  ASSERT_TRUE(volume.report.converged) << volume.report.message;
  const double sigma = std::exp(volume.x[volume.problem->index_log_pressure(volume.problem->grid().cells())]);
  // The same case with the upper wall holding σ_n (the inventory is then not a key).
  const std::string text = read_case_text(kCase);
  std::string pressure_text;
  for (size_t at = 0, next; at < text.size(); at = next + 1) {
    next = text.find('\n', at);
    if (next == std::string::npos) next = text.size();
    const std::string line = text.substr(at, next - at);
    if (line.rfind("mean_solid_fraction", 0) == 0) continue;
    pressure_text += line.rfind("control", 0) == 0 ? "control = \"pressure\"\nnormal_stress = " + std::to_string(sigma) : line;
    pressure_text += "\n";
  }
  const Solved pressure = solve(parse_case(pressure_text, "plane_shear_pressure"));
  ASSERT_TRUE(pressure.report.converged) << pressure.report.message;
  const SteadySummary a = summarize(*volume.problem, volume.x), b = summarize(*pressure.problem, pressure.x);
  // std::to_string keeps 6 decimals of σ_n (~26 Pa): 2e-8 relative, which moves αs by less than 1e-7.
  EXPECT_NEAR(b.mean_solid_fraction, volume.scene.mean_solid_fraction, 1e-7);
  EXPECT_NEAR(b.plane_shear->shear_stress / a.plane_shear->shear_stress, 1.0, 1e-6);
  EXPECT_NEAR(b.plane_shear->normal_stress, sigma, 1e-6 * sigma);
}

TEST(PlaneShear, TransientFromRestSettlesOnTheSteadyState) {
  const Scene scene = load_case(kCase, {"numerics.cells=50"});
  const Solved steady = solve(scene);
  ASSERT_TRUE(steady.report.converged) << steady.report.message;
  TransientProblem tp(scene, grid_of(scene));
  Vector y = tp.state_at_rest(tp.rest_temperature());
  TransientOptions opt;
  opt.until = 5.0;  // ~100 h/U: the shear spreads across the gap in a few tens of h/U
  opt.output_interval = 5.0;
  const TransientReport r = integrate_transient(tp, y, opt);
  ASSERT_TRUE(r.completed) << r.message;
  const auto a = steady.problem->cell_states(steady.x);
  const auto b = tp.cell_states(y.data());
  const double U = scene.shear.wall_speed;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(b[i].us, a[i].us, 1e-6 * U) << "cell " << i;
    EXPECT_NEAR(b[i].alpha, a[i].alpha, 1e-6) << "cell " << i;
    EXPECT_NEAR(b[i].theta / a[i].theta, 1.0, 1e-5) << "cell " << i;
  }
  // The inventory is the transient's by construction; the walls' slips are the steady ones.
  EXPECT_NEAR(y[tp.index_upper_wall_slip()], steady.x[steady.problem->index_upper_wall_slip()], 1e-6 * U);
}

TEST(PlaneShear, ChuteKeysAndMissingWallsAreRefusedByName) {
  const std::string text = read_case_text(kCase);
  auto refused = [&](const std::string& extra_key, const std::string& must_name) {
    try {
      parse_case(text, "plane_shear", {extra_key});
      ADD_FAILURE() << extra_key << " was accepted";
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find(must_name), std::string::npos) << e.what();
    }
  };
  refused("scene.slope_deg=10", "scene.slope_deg");
  refused("scene.bed=rigid", "scene.bed");
  refused("scene.gravity=9.81", "scene.gravity");
  refused("grains.sidewall_friction=0.1", "grains.sidewall_friction");
  refused("shear.control=pressure", "shear.normal_stress");  // pressure control needs σ_n …
  refused("shear.wall_speed=0", "shear.wall_speed");
  // … and takes no inventory.
  try {
    parse_case(text, "plane_shear", {"shear.control=pressure", "shear.normal_stress=10"});
    ADD_FAILURE() << "scene.mean_solid_fraction with pressure control was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.mean_solid_fraction"), std::string::npos) << e.what();
  }
  // The walls' keys are required without scene.bed to require them.
  std::string no_wall;
  for (size_t at = 0, next; at < text.size(); at = next + 1) {
    next = text.find('\n', at);
    if (next == std::string::npos) next = text.size();
    const std::string line = text.substr(at, next - at);
    if (line.rfind("specularity", 0) != 0) no_wall += line + "\n";
  }
  try {
    parse_case(no_wall, "plane_shear");
    ADD_FAILURE() << "a plane shear without wall.specularity was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("wall.specularity"), std::string::npos) << e.what();
  }
  // A chute takes no [shear] keys.
  try {
    load_case(std::string(GWFLOW_CASES_DIR) + "/rigid_bed.toml", {"shear.wall_speed=1"});
    ADD_FAILURE() << "shear.wall_speed in a chute was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("shear.wall_speed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gwflow
