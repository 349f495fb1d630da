// The coarse start (docs/solver.md): the scene on half the cells, solved by its own cold path
// (every start, its own coarse start too, down to kCoarsestCoarseStart cells), then carried to this
// grid (carry_to_grid, with its pseudo-transient route), straight or through grids
// kCoarseStartCarryRatios apart. Deep columns of fine grains have a cell per grain or less at
// N = 100, and their dense bands on dilute layers move a cell at a time along every path there; on
// a coarser grid the paths meet fewer of those steps. What comes back is a steady state of this
// grid's discrete problem, its residual below the tolerance like any other start's. It need not be
// the coarse flow's branch: these scenes have several steady states, their bands arranged
// differently under nearly the same surface flow, and the pseudo-transient can walk from one to
// another (test SteadyCarry.PseudoTransientRouteCarriesWhatNewtonsStepsOvershoot).
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "steady/cold_path.hpp"

namespace gwflow::cold_path {
namespace {
// The chains of grids tried after the straight carry: √2 apart, then 2^(1/4)
// (50 → 59 → 70 → 83 → 99 → 100 for 100 cells); each carries flows the coarser chain does not.
constexpr double kCoarseStartCarryRatios[] = {1.4142135623730951, 1.189207115002721};
}  // namespace

bool coarse_start_applies(const StartContext& c) {
  return c.target.numerics.coarse_start && c.problem.grid().cells() >= 2 * kCoarsestCoarseStart;
}

namespace {
bool coarse_start_solves(StartContext& ctx, Vector& x, StartOutcome& out) {
  SteadyProblem& problem = ctx.problem;
  const Scene& target = ctx.target;
  SolveReport& report = ctx.report;
  const SolveOptions& options = ctx.options;
  const int cells = problem.grid().cells(), coarse_cells = (cells + 1) / 2;
  auto grid_problem = [&](int n) { return steady_problem_on(target, n); };
  auto add = [&](const SolveReport& r) { report.add_counts(r); };
  const auto coarse = grid_problem(coarse_cells);
  Vector xc;
  SolveOptions sub;
  sub.verbose = options.verbose;
  sub.front_following_start = false;  // the scene's own start runs it, once, last
  const SolveReport r = solve_steady(*coarse, xc, sub);
  add(r);
  if (!r.converged) {
    report.uncarried_flow_cells = r.uncarried_flow_cells;
    report.uncarried_flow = r.uncarried_flow;
    out.why = fmt::format("on {} cells: {}", coarse_cells, r.message);
    out.why_short = r.failed_starts.empty() ? fmt::format("on {} cells: {}", coarse_cells, r.message)
                : r.uncarried_flow_cells > 0
                    ? fmt::format("no start converged on {} cells either; {} cells had a flow that did not carry to {}",
                                  coarse_cells, r.uncarried_flow_cells, coarse_cells)
                    : fmt::format("no start converged on {} cells either", coarse_cells);
    return false;
  }
  // Straight to this grid first; where that fails, through finer grids in between (each way
  // carries flows the other does not).
  problem.set_scene(target);
  SolveReport c = carry_to_grid(*coarse, xc, problem, x, options.verbose, kCoarseStartPseudoTransientIterations);
  add(c);
  if (c.converged) {
    report.coarse_start_cells = coarse_cells;
    out.solved_by = fmt::format("from the flow on {} cells, carried to {}: {}", coarse_cells, cells, c.message);
    return true;
  }
  // Through grids `ratio` apart; "" when it carried the flow (in x), else why not.
  std::vector<std::string> steps;
  auto chain = [&](double ratio) -> std::string {
    steps.clear();
    std::unique_ptr<SteadyProblem> from = nullptr;
    for (int n = coarse_cells; n < cells;) {
      const int next = std::min(cells, std::max(n + 1, static_cast<int>(std::lround(n * ratio))));
      auto owned = next < cells ? grid_problem(next) : nullptr;
      SteadyProblem& to = owned ? *owned : problem;
      to.set_scene(target);
      Vector xn;
      const SolveReport k = carry_to_grid(from ? *from : *coarse, from ? x : xc, to, xn, options.verbose,
                                          kCoarseStartPseudoTransientIterations);
      add(k);
      if (!k.converged) return fmt::format("through {} cells → {}: {}", n, next, k.message);
      steps.push_back(fmt::format("to {} cells {}", next, k.message));
      x = std::move(xn);
      from = std::move(owned);
      n = next;
    }
    return "";
  };
  std::string failures = fmt::format("carrying it to {} cells failed: {}", cells, c.message);
  for (const double ratio : kCoarseStartCarryRatios) {
    const std::string failed = chain(ratio);
    if (failed.empty()) {
      report.coarse_start_cells = coarse_cells;
      out.solved_by = fmt::format("from the flow on {} cells, carried to {}: {}", coarse_cells, cells, fmt::join(steps, ", "));
      return true;
    }
    failures += "; and " + failed;
  }
  report.uncarried_flow_cells = coarse_cells;
  report.uncarried_flow = xc;
  out.why = fmt::format("solved on {} cells ({}), but {}", coarse_cells, r.message, failures);
  out.why_short = fmt::format("solved on {} cells, but no way tried carried it to {} (straight, and through grids in between)",
                          coarse_cells, cells);
  return false;
}
}  // namespace

bool coarse_start(StartContext& ctx, Vector& x, StartOutcome& out) {
  if (coarse_start_solves(ctx, x, out)) return true;
  ctx.problem.set_scene(ctx.target);
  return false;
}

}  // namespace gwflow::cold_path
