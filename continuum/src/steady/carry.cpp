#include "gwflow/continuum/steady/carry.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>

#include "steady/cold_path.hpp"

namespace gwflow {

std::unique_ptr<SteadyProblem> steady_problem_on(const Scene& scene, int cells) {
  Scene s = scene;
  s.numerics.cells = cells;
  return std::make_unique<SteadyProblem>(s, Grid::make(s.depth, cells, s.numerics.grid, s.numerics.bed_refinement));
}

SolveReport carry_to_grid(SteadyProblem& coarse, const Vector& x, SteadyProblem& fine, Vector& x_fine, bool verbose,
                          int pseudo_transient_iterations) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = fine.scene(), coarse_target = coarse.scene();
  SolveReport report;
  auto finish = [&]() {
    coarse.set_scene(coarse_target);
    fine.set_scene(target);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  };
  // Accepted as the steady solver accepts its end point: below the tolerance, or below its square
  // root where Newton stagnated (a frictional plug's round-off).
  auto accept = [&](const Vector& xf, const NewtonReport& r) {
    double norm;
    return r.converged || cold_path::accepted_steady_state(fine, xf, norm);
  };
  NewtonOptions carry;
  carry.tolerance = target.numerics.tolerance;
  carry.max_iterations = 200;
  carry.initial_pseudo_time = 1e4;  // as the warm start (solve_steady)
  carry.verbose = verbose;
  x_fine = fine.interpolate_from(coarse, x, true);
  const NewtonReport r0 = newton_solve(fine, x_fine, carry);
  report.newton_iterations += r0.iterations;
  if (accept(x_fine, r0)) {
    report.converged = true;
    report.residual_norm = r0.residual_norm;
    report.message = kCarriedByNewton;
    return finish();
  }
  // The soft route, at the grid sequence's hand-off (λ = 1.3 of homotopy_scene: the regularisation
  // 10^2.1 ≈ 126× the scene's), where the cold path carries states between grids.
  constexpr double kSoftening = 125.89254117941673;  // 10^2.1
  ContinuationOptions copt;
  copt.final_tolerance = target.numerics.tolerance;
  copt.verbose = verbose;
  auto regularised = [](const Scene& base, double m) {
    Scene s = base;
    s.numerics.strain_rate_regularisation = base.numerics.strain_rate_regularisation * std::pow(kSoftening, m);
    return s;
  };
  // `member(m)`: the scene at m along the leg.
  auto leg = [&](SteadyProblem& p, const std::function<Scene(double)>& member, Vector& xp, double from, double to) {
    ParameterFamily family{&p, [&](double m) { p.set_scene(member(m)); }};
    ContinuationOptions o = copt;
    o.accept_stagnated_end = to == 0.0;
    const ContinuationReport c = arclength_continuation(family, xp, from, to, o);
    report.add_counts(c);
    return c;
  };
  // A route through a relaxed member of the scene (`relaxed(base, m)`, the base at m = 0): relaxed
  // by continuation on `coarse` to m = 1, the state interpolated and solved on `fine` at m = 1, and
  // taken back to m = 0 by continuation there. "" when it carried the flow, else why not, in the
  // words `relaxing` ("softening the regularisation"), `at` and `what` ("the regularisation").
  auto relaxed_route = [&](const std::function<Scene(const Scene&, double)>& relaxed, const std::string& relaxing,
                           const std::string& at, const std::string& what) -> std::string {
    Vector xc = x;
    if (const auto c = leg(coarse, [&](double m) { return relaxed(coarse_target, m); }, xc, 0.0, 1.0); !c.reached)
      return relaxing + " on the coarse grid failed: " + c.message;
    fine.set_scene(relaxed(target, 1.0));
    x_fine = fine.interpolate_from(coarse, xc, true);
    const NewtonReport r = newton_solve(fine, x_fine, carry);
    report.newton_iterations += r.iterations;
    if (!accept(x_fine, r)) return at + ": " + r.message;
    if (const auto c = leg(fine, [&](double m) { return relaxed(target, m); }, x_fine, 1.0, 0.0); !c.reached)
      return "sharpening " + what + " on the fine grid failed: " + c.message;
    fine.set_scene(target);
    if (cold_path::accepted_steady_state(fine, x_fine, report.residual_norm)) return "";
    return what + " sharpened back, the final residual above tolerance";
  };
  std::string why = "Newton from the interpolated state: " + r0.message;
  const std::string soft = relaxed_route(regularised, "softening the regularisation", "at the softened regularisation",
                                         "the regularisation");
  if (soft.empty()) {
    report.converged = true;
    report.message = "carried at a softened yield regularisation";
    return finish();
  }
  why += "; " + soft;
  // The last resorts (pseudo_transient_iterations > 0, the coarse start's): first the wide drag
  // switch of the depth start (±kEasyDragSwitchWidth about αs = 0.2), widened by continuation on
  // `coarse`, the state interpolated and solved on `fine`, and sharpened back there. A deep wet
  // flow's bands of αs near 0.2 sit on the scene's ±1e-3 switch, a near-jump of the drag that a
  // band's interpolated edge lands on.
  if (pseudo_transient_iterations > 0 && target.has_fluid() && target.numerics.drag_switch_width < cold_path::kEasyDragSwitchWidth) {
    auto switched = [](const Scene& base, double m) {
      Scene s = base;
      s.numerics.drag_switch_width = base.numerics.drag_switch_width +
                                     (cold_path::kEasyDragSwitchWidth - base.numerics.drag_switch_width) * m;
      return s;
    };
    const std::string wide = relaxed_route(switched, "widening the drag switch",
                                           fmt::format("at the drag switch ±{:g}", cold_path::kEasyDragSwitchWidth), "the drag switch");
    if (wide.empty()) {
      report.converged = true;
      report.message = fmt::format("carried at the drag switch ±{:g}", cold_path::kEasyDragSwitchWidth);
      return finish();
    }
    why += "; " + wide;
  }
  // Last, a pseudo-transient from the interpolated state (Δτ₀ = 0.1, as the cold path's Newton):
  // its small first steps relax the interpolation's error where the full steps overshoot (a
  // thousand or more iterations on deep banded flows).
  if (pseudo_transient_iterations > 0) {
    fine.set_scene(target);
    x_fine = fine.interpolate_from(coarse, x, true);
    NewtonOptions relax = carry;
    relax.initial_pseudo_time = 0.1;
    relax.max_iterations = pseudo_transient_iterations;
    const NewtonReport r = newton_solve(fine, x_fine, relax);
    report.newton_iterations += r.iterations;
    if (accept(x_fine, r)) {
      report.converged = true;
      report.residual_norm = r.residual_norm;
      report.message = "carried by a pseudo-transient from the interpolated state";
      return finish();
    }
    why += "; the pseudo-transient from it: " + r.message;
  }
  report.message = why;
  return finish();
}

}  // namespace gwflow
