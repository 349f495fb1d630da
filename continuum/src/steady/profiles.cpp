#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"

#include <algorithm>
#include <cmath>

#include "gwflow/continuum/case_file.hpp"

namespace gwflow {
namespace {
template <class Get>
std::vector<double> column(const std::vector<CellState<double>>& cells, Get get) {
  std::vector<double> v(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) v[i] = get(cells[i]);
  return v;
}
}  // namespace

Profiles steady_profiles(const SteadyProblem& problem, const Vector& x, bool closure_fields) {
  const auto cells = problem.cell_states(x);
  Profiles p;
  p.z = problem.grid().centres;
  const bool wet = problem.terms().fluid_phase;
  p.add("alpha_s", column(cells, [](const auto& c) { return c.alpha; }));
  p.add("u_s", column(cells, [](const auto& c) { return c.us; }));
  p.add("u_f", column(cells, [wet](const auto& c) { return wet ? c.uf : NAN; }));
  p.add("theta", column(cells, [](const auto& c) { return c.theta; }));
  p.add("p_s", column(cells, [](const auto& c) { return c.pressure; }));
  // The grains' stresses as the coarse-graining names them (compressive positive, τ = −σ_xz): the
  // normal stress is p_s (steady simple shear has no normal deviator), τ the mean of the cell's
  // two faces' (what gwflow calibrate --fields sigma_zz,tau fits against the DEM's).
  p.add("sigma_zz", column(cells, [](const auto& c) { return c.pressure; }));
  {
    const SteadyFaceFluxes faces = steady_face_fluxes(problem, x, cells);
    std::vector<double> tau(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) tau[i] = 0.5 * (faces.flux[i].solid_stress + faces.flux[i + 1].solid_stress);
    p.add("tau", std::move(tau));
  }
  if (closure_fields) {
    p.add("restitution", column(cells, [](const auto& c) { return c.restitution; }));
    p.add("p_s_frictional", column(cells, [](const auto& c) { return c.p_f; }));
    p.add("mu_s_collisional", column(cells, [](const auto& c) { return c.mu_c; }));
    p.add("kappa_s", column(cells, [](const auto& c) { return c.kappa; }));
    p.add("drag_K", column(cells, [](const auto& c) { return c.drag_K; }));
  }
  for (const auto& kv : resolved_parameters(problem.scene())) p.attributes.push_back(kv);
  return p;
}

GridCheck check_on_grid(const SteadyProblem& problem, const Vector& x, int cells, bool verbose) {
  GridCheck g;
  g.cells = cells;
  // The same kind of grid: the scene's, or where the answer lies on a grid of its own (the
  // front-following start's), that grid's point density on `cells` cells.
  const Scene& scene = problem.scene();
  const bool scene_grid =
      problem.grid().faces ==
      Grid::make(scene.depth, problem.grid().cells(), scene.numerics.grid, scene.numerics.bed_refinement).faces;
  Scene on_cells = scene;
  on_cells.numerics.cells = cells;
  const std::unique_ptr<SteadyProblem> other =
      scene_grid ? steady_problem_on(scene, cells)
                 : std::make_unique<SteadyProblem>(on_cells, problem.grid().resampled(cells));
  SteadyProblem from(problem.scene(), problem.grid());  // carry_to_grid re-sets its scene on the way
  Vector xo;
  const SolveReport rep = carry_to_grid(from, x, *other, xo, verbose);
  g.converged = rep.converged;
  g.message = rep.message;
  g.wall_seconds = rep.wall_seconds;
  if (!rep.converged) return g;
  const double u = summarize(problem, x).surface_solid_velocity;
  g.surface_solid_velocity = summarize(*other, xo).surface_solid_velocity;
  g.relative_change = std::abs(g.surface_solid_velocity - u) / std::max(std::abs(g.surface_solid_velocity), std::abs(u));
  const ProfileDifference d = relative_difference(steady_profiles(*other, xo), steady_profiles(problem, x), steady_fields());
  g.profile_relative_change = d.worst;
  g.profile_worst_field = d.worst_field;
  return g;
}

}  // namespace gwflow
