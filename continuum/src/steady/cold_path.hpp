#pragma once
// What the parts of the steady solver's cold path share inside the library (docs/solver.md): the
// acceptance of an end point, the widths and budgets several starts use, and the last starts —
// each with one signature, tried in the order of kLastStarts where every easy start's path fails.
#include <optional>
#include <string>

#include "gwflow/continuum/numerics/nonlinear.hpp"
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "steady/starts/column_from_rest.hpp"

namespace gwflow::cold_path {

// The depth start's column [ds]; it runs on scenes deeper than 1.5× it.
inline constexpr double kDepthStartGrains = 20.0;
// The transient start's IDA steps; the resumed column's in all are the scene's numerics.column_steps.
inline constexpr long kTransientStartSteps = 40000;
// The drag's switch at αs = 0.2 (Eq. 6, and OpenFOAM's GidaspowErgunWenYu) is smoothed over ±0.05
// in αs where a path moves the profile a long way: the easy scenes' physics half, the depth
// start's continuation in depth, the front-following paths and the carry's last resort.
inline constexpr double kEasyDragSwitchWidth = 0.05;
// The coarse start's coarsest grid.
inline constexpr int kCoarsestCoarseStart = 25;
// The carry's pseudo-transient route, in iterations, where a last start can afford it (the coarse
// start, the front-following start's regrids); the grid check, run on every steady flow, does not.
inline constexpr int kCoarseStartPseudoTransientIterations = 2000;

// The steady solver's acceptance of an end point, at the problem's scene: its scaled residual
// finite and below the square root of the tolerance (where Newton stagnated on a frictional plug's
// round-off). `residual_norm` receives the residual's max norm.
bool accepted_steady_state(const SteadyProblem& problem, const Vector& x, double& residual_norm);

// What every last start is handed: the problem on the scene's grid, the scene, the solve's options
// and methods, the report it adds its counts to, and the transient start's column from rest,
// which the starts after it (Newton's homotopy, the column resumed) take up where it stopped.
struct StartContext {
  SteadyProblem& problem;
  const Scene& target;
  const SolveOptions& options;
  const NewtonOptions& newton;
  const ContinuationOptions& copt;
  SolveReport& report;
  std::optional<ColumnFromRest> column;
};

// A last start's outcome: on success, what solved it (for SolveReport::message); on failure, why,
// and the same in one clause for SolveReport::failed_starts (empty: `why` is short already).
struct StartOutcome {
  std::string solved_by;
  std::string why, why_short;
};

// One last start: its name in a failure's account, whether it runs on this scene, the start
// itself (true with the steady state in x), and the report's flag it sets on success.
struct LastStart {
  const char* name;
  bool (*applies)(const StartContext&);
  bool (*run)(StartContext&, Vector& x, StartOutcome&);
  bool SolveReport::*solved_flag;
};

// The physical path: the transient column from rest, run until Newton converges from its state.
bool transient_start_applies(const StartContext&);
bool transient_start(StartContext&, Vector& x, StartOutcome&);
// Slow or fast deep columns the column from rest does not settle to in its time: a column 20 ds
// deep continued in depth.
bool depth_start_applies(const StartContext&);
bool depth_start(StartContext&, Vector& x, StartOutcome&);
// Where Newton from the column's last state meets a fold of the residual: Newton's homotopy.
bool homotopy_start_applies(const StartContext&);
bool homotopy_start(StartContext&, Vector& x, StartOutcome&);
// Deep wet columns still gaining speed when the transient start's steps ran out: the column resumed.
bool resumed_column_applies(const StartContext&);
bool resumed_column(StartContext&, Vector& x, StartOutcome&);
// Flows whose dense bands move a cell at a time along every path on this grid: the scene on half
// the cells, carried here.
bool coarse_start_applies(const StartContext&);
bool coarse_start(StartContext&, Vector& x, StartOutcome&);
// Wet flows whose paths fold where αs's jump crosses a cell face: the path in μf on a grid whose
// faces follow the jumps (the answer is on that grid).
bool front_following_start_applies(const StartContext&);
bool front_following_start(StartContext&, Vector& x, StartOutcome&);

// The last starts in the order tried.
inline constexpr LastStart kLastStarts[] = {
    {"the transient start", transient_start_applies, transient_start, &SolveReport::transient_start},
    {"the depth start", depth_start_applies, depth_start, &SolveReport::depth_start},
    {"Newton's homotopy from the column's last state", homotopy_start_applies, homotopy_start,
     &SolveReport::homotopy_start},
    {"the column resumed", resumed_column_applies, resumed_column, &SolveReport::resumed_column},
    {"the coarse start", coarse_start_applies, coarse_start, &SolveReport::coarse_start},
    {"the front-following start", front_following_start_applies, front_following_start,
     &SolveReport::front_following_start},
};

}  // namespace gwflow::cold_path
