// The depth start (docs/solver.md): the scene at a depth of 20 ds, where the cold path converges
// on shallow columns, followed by pseudo-arclength continuation in the depth (the grid scales with
// it) to the scene's, then in the drag switch's width to the scene's. It finds slow steady states
// of deep columns that the column from rest does not settle to in its time, and fast ones that it
// would reach only after hundreds of seconds.
//
// The depth is continued with the drag switch at ±kEasyDragSwitchWidth, not the scene's ±1e-3: a
// deep wet column on its way forms dense bands on dilute layers whose αs lies near 0.2, and as the
// column deepens the layers slide across the switch. On the scene's narrow switch each crossing is
// a near-jump of the drag (2× for Eq. 6 as printed) on which the corrector stalls; a wide switch
// sharpened at the end leaves the deep state's surface velocity within 1e-4 where no cell of it
// lies near αs = 0.2.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "steady/cold_path.hpp"

namespace gwflow::cold_path {

bool depth_start_applies(const StartContext& ctx) {
  const Scene& t = ctx.target;
  const bool deep = t.depth > 1.5 * kDepthStartGrains * t.grains.diameter;
  return t.numerics.depth_start && deep && !dry_column_stands(t) && !t.is_plane_shear();  // plane shear's gap is the scene
}

bool depth_start(StartContext& ctx, Vector& x, StartOutcome& out) {
  SteadyProblem& problem = ctx.problem;
  const Scene& target = ctx.target;
  SolveReport& report = ctx.report;
  const ContinuationOptions& copt = ctx.copt;
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const bool sharpen = wide > target.numerics.drag_switch_width && target.has_fluid();
  Scene shallow = target;
  shallow.depth = kDepthStartGrains * target.grains.diameter;
  // The shallow column may take the transient start (cheap at 20 ds: √(h/g) is short), but not
  // this start again.
  shallow.numerics.depth_start = false;
  if (sharpen) shallow.numerics.drag_switch_width = wide;
  problem.set_scene(shallow);
  Vector xs;
  SolveOptions sub;
  sub.front_following_start = false;  // it would move this problem's grid; the scene's start runs it
  const SolveReport r = solve_steady(problem, xs, sub);
  report.add_counts(r);
  if (!r.converged) {
    out.why = fmt::format("the column {:.3g} mm deep did not converge: {}", 1e3 * shallow.depth, r.message);
    return false;
  }
  auto follow = [&](const std::function<void(Scene&, double)>& member, double from, double to, bool polish,
                    double lowest) {
    ParameterFamily family{&problem, [&](double p) {
                             Scene s = target;
                             member(s, p);
                             problem.set_scene(s);
                           }};
    // The depth leg's end is polished by the sharpening's own continuation, so the depth leg
    // ends at the corrector's tolerance (a final Newton on the wide switch can stagnate above
    // the solver's).
    ContinuationOptions o = copt;
    if (!polish) o.final_tolerance = std::max(copt.final_tolerance, copt.tolerance);
    o.accept_stagnated_end = polish;  // the leg that ends at the scene
    o.lowest_parameter = lowest;
    const ContinuationReport c = arclength_continuation(family, xs, from, to, o);
    report.add_counts(c);
    return c;
  };
  const ContinuationReport c = follow(
      [&](Scene& s, double h) {
        s.depth = h;
        s.numerics.drag_switch_width = shallow.numerics.drag_switch_width;
      },
      // A branch that folds back toward shallower columns would otherwise run on down past its
      // start toward h → 0 (the continuation's own guard allows a tenth of the span, which is
      // more than 20 ds for a column deeper than 220 ds): it ends at half the shallow column's depth.
      shallow.depth, target.depth, !sharpen, 0.5 * shallow.depth);
  if (!c.reached) {
    problem.set_scene(target);
    out.why = fmt::format("continued from {:.3g} mm deep{}: {}", 1e3 * shallow.depth,
                      sharpen ? fmt::format(" (drag switch ±{:g})", wide) : "", c.message);
    return false;
  }
  if (sharpen) {
    const ContinuationReport cs = follow(
        [&](Scene& s, double m) {
          s.numerics.drag_switch_width = wide + (target.numerics.drag_switch_width - wide) * m;
        },
        0.0, 1.0, true, -INFINITY);
    if (!cs.reached) {
      problem.set_scene(target);
      out.why = fmt::format("reached the scene's depth with the drag switch at ±{:g}, but sharpening it to ±{:g} "
                        "failed: {}",
                        wide, target.numerics.drag_switch_width, cs.message);
      return false;
    }
  }
  problem.set_scene(target);
  x = xs;
  out.solved_by = fmt::format("continued in depth from a column {:.3g} mm deep", 1e3 * shallow.depth);
  return true;
}

}  // namespace gwflow::cold_path
