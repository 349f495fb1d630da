// The front-following start, the cold path's last (wet scenes, once per solve; docs/solver.md): the scene at
// kFrontViscosityFactor × the water's viscosity, solved by the easy starts alone, then legs of
// kFrontLegSteps pseudo-arclength steps in m, μf = μ F^(1 − m), down to the water's, on the drag
// switch at ±kEasyDragSwitchWidth. After each leg the faces move kFrontMove of the way toward
// those that follow αs's jumps (Grid::following), a move Newton cannot solve from is halved down
// to kFrontSmallestMove, and where none converges the grid is kept; last, the drag switch is
// sharpened to the scene's. The answer is on that grid, and `problem` is moved to it.
// Why: deep wet columns that no other start solves are steady at 100× the water's viscosity, and
// on the scene's uniform grid their paths in μf fold where αs's jump at the granular surface
// (0.60 → 0.06 within one cell, a cell being a grain wide) passes from one cell to the next; the
// folds move with N. With the faces following the jump, the path reaches the water's viscosity, at
// a steady state that the uniform grid does not carry.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "steady/cold_path.hpp"

namespace gwflow::cold_path {
namespace {
constexpr double kFrontViscosityFactor = 100.0;
constexpr int kFrontLegSteps = 20;
constexpr double kFrontMove = 0.5;
constexpr double kFrontSmallestMove = 1.0 / 16.0;
constexpr int kFrontSmoothingPasses = 4;
// αs's scale in the density: ρ = 1 + h |dαs/dz| / 0.6, so a jump of a dense layer to a dilute one
// (Δαs ≈ 0.6) draws about as many cells as the rest of the column.
constexpr double kFrontSolidFractionScale = 0.6;
// From m > kFrontDirect on (on the path in μf, within 1.1× the water's viscosity), Newton tries the
// scene itself straight from each leg's end, in at most kFrontDirectIterations (then kFrontDirectPseudoIterations
// of the pseudo-transient).
constexpr double kFrontDirect = 0.98;
constexpr int kFrontDirectIterations = 60, kFrontDirectPseudoIterations = 500;
// A path that stops above kFrontLastTry (in μf, within 1.2× the water's) gets one such try at its end.
constexpr double kFrontLastTry = 0.96;
// A path whose m gains less than kFrontStallGain over kFrontStallLegs legs has stalled.
constexpr int kFrontStallLegs = 50;
constexpr double kFrontStallGain = 1e-3;
// Where a leg takes no step, Newton at m + each of kFrontNudgeSizes in turn, at most kFrontNudges
// times a path.
constexpr int kFrontNudges = 8;
constexpr double kFrontNudgeSizes[] = {1e-3, -1e-3, 1e-2, -1e-2};

// One path of the front-following start: the scenes m ∈ [0, 1] it follows, the scene itself at
// m = 1 (with the drag switch widened on the way), and how it names a member.
struct FrontPath {
  std::function<Scene(double)> scene_at;
  std::string from;                           // its start, in a message: "100× the water's viscosity"
  std::function<std::string(double)> where;   // a member, in a message: "μf = 0.0119 Pa s"
  bool easy_starts_only;                      // solve its start by the easy starts alone
};

bool front_following_path(SteadyProblem& problem, const Scene& target, const FrontPath& path, Vector& x,
                          SolveReport& report, const ContinuationOptions& copt, const SolveOptions& options,
                          std::string& why) {
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const auto& scene_at = path.scene_at;
  const int regrids_before = report.regrids;
  auto add = [&](int iterations, int steps, int folds) {
    report.newton_iterations += iterations;
    report.continuation_steps += steps;
    report.folds += folds;
  };
  // The path's start; the viscous scene by the easy starts only: the other last starts are for
  // scenes that one is not (the scene of heavy grains needs them: 964's, the transient start).
  Scene first = scene_at(0.0);
  if (path.easy_starts_only)
    first.numerics.transient_start = first.numerics.depth_start = first.numerics.coarse_start = false;
  const Grid base = problem.grid();
  auto p = std::make_unique<SteadyProblem>(first, base);
  Vector xp;
  SolveOptions sub;
  sub.verbose = options.verbose;
  sub.front_following_start = false;
  const SolveReport r = solve_steady(*p, xp, sub);
  add(r.newton_iterations, r.continuation_steps, r.folds);
  if (!r.converged) {
    why = fmt::format("at {}: {}", path.from, r.message);
    return false;
  }
  NewtonOptions newton;
  newton.tolerance = target.numerics.tolerance;
  newton.max_iterations = target.numerics.max_iterations;
  newton.initial_pseudo_time = 1e4;
  newton.verbose = options.verbose;
  NewtonOptions pseudo = newton;  // the carry's pseudo-transient route (carry_to_grid)
  pseudo.initial_pseudo_time = 0.1;
  pseudo.max_iterations = kCoarseStartPseudoTransientIterations;
  double m = 0.0;
  // Move p's faces toward those that follow xp's αs, solved at m.
  auto regrid = [&] {
    std::vector<double> alpha;
    for (const auto& c : p->cell_states(xp)) alpha.push_back(c.alpha);
    const Grid aim = p->grid().following(alpha, kFrontSolidFractionScale, base, kFrontSmoothingPasses);
    for (double move = kFrontMove; move >= kFrontSmallestMove; move *= 0.5) {
      std::vector<double> faces = p->grid().faces;
      for (size_t k = 0; k < faces.size(); ++k) faces[k] += move * (aim.faces[k] - faces[k]);
      auto q = std::make_unique<SteadyProblem>(scene_at(m), Grid::from_faces(std::move(faces)));
      Vector y = q->interpolate_from(*p, xp);
      NewtonReport nr = newton_solve(*q, y, newton);
      add(nr.iterations, 0, 0);
      if (!nr.converged) {
        y = q->interpolate_from(*p, xp);
        nr = newton_solve(*q, y, pseudo);
        add(nr.iterations, 0, 0);
      }
      if (nr.converged) {
        p = std::move(q);
        xp = std::move(y);
        ++report.regrids;
        return;
      }
    }
  };
  // Newton on p (at the scene itself) from y: its own steps, then the pseudo-transient.
  auto direct_to_scene = [&](Vector& y) {
    const Vector from = y;
    NewtonOptions direct = newton;
    direct.max_iterations = kFrontDirectIterations;
    NewtonReport nr = newton_solve(*p, y, direct);
    add(nr.iterations, 0, 0);
    if (!nr.converged) {
      y = from;
      direct = pseudo;
      direct.max_iterations = kFrontDirectPseudoIterations;
      nr = newton_solve(*p, y, direct);
      add(nr.iterations, 0, 0);
    }
    return nr.converged;
  };
  // Newton at m a little on either side (kFrontNudges), from a point a leg could not leave: true
  // with xp and m there.
  auto nudge = [&] {
    for (const double dm : kFrontNudgeSizes) {
      Vector y = xp;
      p->set_scene(scene_at(m + dm));
      const NewtonReport nr = newton_solve(*p, y, newton);
      add(nr.iterations, 0, 0);
      if (nr.converged) {
        xp = std::move(y);
        m += dm;
        return true;
      }
    }
    p->set_scene(scene_at(m));
    return false;
  };
  regrid();
  ContinuationOptions leg = copt;
  leg.initial_step = 0.01;
  leg.max_step = 0.05;
  leg.max_steps = kFrontLegSteps;
  std::vector<double> after_leg;
  const int legs = target.numerics.front_following_legs;
  int nudges = 0;  // kFrontNudges
  std::string stopped = fmt::format("{} legs (numerics.front_following_legs) ran out", legs);
  for (int k = 0; k < legs && m < 1.0; ++k) {
    double last = m;
    Vector x_last = xp;
    const ContinuationReport c =
        arclength_continuation(ParameterFamily{p.get(), [&](double v) { p->set_scene(scene_at(v)); }}, xp, m, 1.0, leg,
                               [&](const BranchPoint& b) {
                                 last = b.parameter;
                                 x_last = b.state;
                               });
    add(c.total_corrector_iterations, c.steps, c.folds);
    if (c.reached) {
      m = 1.0;
      break;
    }
    if (c.steps == 0) {
      // A leg that takes no step starts where the regridded branch folds (the corrector fails for
      // every step size from it); Newton a little to one side moves the start off the fold.
      xp = std::move(x_last);
      if (nudges < kFrontNudges && nudge()) {
        ++nudges;
        continue;
      }
      stopped = "a leg took no step: " + c.message;
      break;
    }
    m = last;
    xp = std::move(x_last);
    p->set_scene(scene_at(m));
    after_leg.push_back(m);
    if (after_leg.size() > kFrontStallLegs && m - after_leg[after_leg.size() - 1 - kFrontStallLegs] < kFrontStallGain) {
      stopped = fmt::format("the path stalled (m gained < {:g} in {} legs)", kFrontStallGain, kFrontStallLegs);
      break;
    }
    regrid();
    if (m > kFrontDirect) {
      Vector y = xp;
      p->set_scene(scene_at(1.0));
      if (direct_to_scene(y)) {
        xp = std::move(y);
        m = 1.0;
        break;
      }
      p->set_scene(scene_at(m));
    }
  }
  if (m < 1.0 && m > kFrontLastTry) {
    // Where the path stopped near the scene, Newton tries it straight once.
    Vector y = xp;
    p->set_scene(scene_at(1.0));
    if (direct_to_scene(y)) {
      xp = std::move(y);
      m = 1.0;
    } else {
      p->set_scene(scene_at(m));
    }
  }
  if (m < 1.0) {
    // The state where the path ended, stacked in dense and dilute layers, is the usual cause.
    std::vector<double> alpha;
    for (const auto& c : p->cell_states(xp)) alpha.push_back(c.alpha);
    why = fmt::format("{}, at {} (from {}), after {} regrids; its last state has {} dense layer(s) lying on dilute ones",
                      stopped, path.where(m), path.where(0.0), report.regrids - regrids_before, inverted_layers(alpha));
    return false;
  }
  if (wide != target.numerics.drag_switch_width) {
    ContinuationOptions sharpen = copt;
    sharpen.accept_stagnated_end = true;
    const ContinuationReport c = arclength_continuation(
        ParameterFamily{p.get(),
                        [&](double q) {
                          Scene s = target;
                          s.numerics.drag_switch_width = wide + (target.numerics.drag_switch_width - wide) * q;
                          p->set_scene(s);
                        }},
        xp, 0.0, 1.0, sharpen);
    add(c.total_corrector_iterations, c.steps, c.folds);
    if (!c.reached) {
      why = fmt::format("reached {} after {} regrids, but sharpening the drag switch from ±{:g} failed: {}",
                        path.where(1.0), report.regrids - regrids_before, wide, c.message);
      return false;
    }
  }
  problem.set_scene(target);
  problem.set_grid(p->grid());
  x = std::move(xp);
  return true;
}

// The front-following start: the path in μf, then, where it fails on grains lighter than
// numerics.front_following_grain_density, the path in ρs from grains that dense down to the
// scene's, at the water's viscosity. Why the second: a column of light grains whose path in μf
// stalls, every leg passing a fold whatever its grid does, can reach its flow from heavier grains.
bool follow_front(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                           const ContinuationOptions& copt, const SolveOptions& options, std::string& why) {
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const double water = target.fluid_properties.viscosity;
  const FrontPath viscosity{[=](double m) {
                              Scene s = target;
                              s.fluid_properties.viscosity = water * std::pow(kFrontViscosityFactor, 1.0 - m);
                              s.numerics.drag_switch_width = wide;
                              return s;
                            },
                            fmt::format("{:g}× the water's viscosity", kFrontViscosityFactor),
                            [=](double m) {
                              return fmt::format("μf = {:.3g} Pa s", water * std::pow(kFrontViscosityFactor, 1.0 - m));
                            },
                            true};
  const int regrids = report.regrids;
  std::string why_viscosity;
  report.front_following_from = viscosity.from;
  if (front_following_path(problem, target, viscosity, x, report, copt, options, why_viscosity)) return true;
  const double dense = target.numerics.front_following_grain_density;
  const double grains = target.grains.density;
  if (!(dense > grains)) {
    why = why_viscosity;
    return false;
  }
  // The regrids a solve reports are those of the path that answers.
  report.regrids = regrids;
  problem.set_scene(target);
  const FrontPath density{[=](double m) {
                            Scene s = target;
                            s.grains.density = dense + (grains - dense) * m;
                            s.numerics.drag_switch_width = wide;
                            return s;
                          },
                          fmt::format("grains of {:g} kg/m³", dense),
                          [=](double m) { return fmt::format("ρs = {:.4g} kg/m³", dense + (grains - dense) * m); },
                          false};
  std::string why_density;
  report.front_following_from = density.from;
  if (front_following_path(problem, target, density, x, report, copt, options, why_density)) return true;
  report.front_following_from.clear();
  why = fmt::format("in μf: {}; in ρs: {}", why_viscosity, why_density);
  return false;
}
}  // namespace

bool front_following_start_applies(const StartContext& c) {
  // Its path lightens grains that a chute's water leaves behind; plane shear has no clear water layer.
  return c.target.numerics.front_following_start && c.options.front_following_start && c.target.has_fluid() &&
         !c.target.is_plane_shear();
}

bool front_following_start(StartContext& c, Vector& x, StartOutcome& out) {
  if (!follow_front(c.problem, c.target, x, c.report, c.copt, c.options, out.why)) {
    c.problem.set_scene(c.target);
    return false;
  }
  const auto [narrow, broad] = std::minmax_element(c.problem.grid().widths.begin(), c.problem.grid().widths.end());
  out.solved_by = fmt::format("on a grid following αs's jumps (cells {:.3g}–{:.3g} mm, {} regrids), from {}",
                              1e3 * *narrow, 1e3 * *broad, c.report.regrids, c.report.front_following_from);
  return true;
}

}  // namespace gwflow::cold_path

namespace gwflow {

SolveReport solve_on_following_grid(SteadyProblem& problem, Vector& x, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = problem.scene();
  SolveReport report;
  if (!target.has_fluid()) throw std::invalid_argument("the front-following start needs a wet scene (it continues in μf)");
  ContinuationOptions copt;
  copt.final_tolerance = target.numerics.tolerance;
  copt.verbose = options.verbose;
  std::string why;
  report.front_following_start = cold_path::follow_front(problem, target, x, report, copt, options, why);
  problem.set_scene(target);
  if (report.front_following_start) report.converged = cold_path::accepted_steady_state(problem, x, report.residual_norm);
  report.path_parameter = report.converged ? 2.0 : NAN;
  report.message = report.converged ? fmt::format("converged on a grid following αs's jumps ({} regrids, from {})",
                                                  report.regrids, report.front_following_from)
                                    : "the front-following start failed: " + why;
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace gwflow
