#pragma once
// The method that solves the steady problem (docs/solver.md): Newton's method from a warm start,
// else the cold path — Newton on an easy member of a family of scenes, pseudo-arclength
// continuation to the scene asked for, and the last starts where that fails.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/problem.hpp"

namespace gwflow {

struct SolveOptions {
  bool verbose = false;
  std::optional<Vector> initial;  // warm start on the same grid
  bool skip_unneeded_closures = true;  // warm start: no frictional closure where αs < α_min throughout
  // false: a warm start that does not converge ends the solve (its caller has a better path than
  // the cold one, e.g. a continuation from the flow it started from).
  bool cold_path = true;
  // The front-following start (numerics.front_following_start) may run: off in the solves the
  // coarse start and the front-following start make themselves, so that it runs once, last.
  bool front_following_start = true;
};

struct SolveReport {
  bool converged = false;
  int newton_iterations = 0;      // all Newton and corrector iterations
  int continuation_steps = 0;
  int folds = 0;
  double residual_norm = 0.0;
  double wall_seconds = 0.0;
  bool warm_start = false;
  bool frictional_skipped = false;  // warm start solved without Eqs. 18–19 (αs < α_min throughout; verified)
  bool viscous_start = false;       // cold path: the easy scene needed the 1000× viscous water
  bool resolved_atmosphere = false; // cold path: the easy scene needed the resolved atmosphere (initial_guess)
  bool transient_start = false;     // cold path: solved from where the transient column from rest settled
  double transient_time = NAN;      // … after this long simulated [s]
  bool depth_start = false;        // cold path: continued in depth from a column 20 ds deep
  bool homotopy_start = false;     // cold path: Newton's homotopy from where the transient column stopped
  bool resumed_column = false;     // cold path: the transient column, resumed where its steps ran out
  bool coarse_start = false;       // cold path: the scene solved on coarse_start_cells and carried here
  int coarse_start_cells = 0;
  // cold path: the water's viscosity reached from 100× it on a grid whose faces followed αs's
  // jumps (regridded this many times); the answer, and the problem, are on that grid.
  bool front_following_start = false;
  int regrids = 0;
  // … the path's start: "100× the water's viscosity", or "grains of 2650 kg/m³" (its second path)
  std::string front_following_from;
  // A failure whose coarse start found a steady state on a coarser grid and could not carry it
  // here: that flow and its cells (N/2, or N/4 where N/2 had no flow of its own and its coarse
  // start found one there); 0 / empty otherwise. Its depth-only spectrum (depth_stability) tells
  // whether the scene's flow, if it has one, is one a column would stay in.
  int uncarried_flow_cells = 0;
  Vector uncarried_flow;
  double path_parameter = NAN;  // cold path: λ ∈ [0, 2] where it stopped (2 = the scene itself)
  // When the transient start ran and no start converged: what its column from rest was doing
  // where it stopped, judged from its mean u_s over the last third of the run (column_verdict) —
  // accelerating (a rise larger than its swings), unsettled (swings above 1 % of it), settled (it
  // had settled, and Newton failed from there) — and the inverted layers of its last state.
  // unjudged / −1: not run.
  ColumnMotion transient_column = ColumnMotion::unjudged;
  int transient_inverted_layers = -1;
  // When every start of the cold path failed: each start tried, in order, and why it failed, in
  // a clause short enough for a line of `gwflow solve`'s error (the whole account is `message`).
  struct FailedStart {
    std::string start;  // "the path from the easy scene", "the transient start", "the depth start", …
    std::string why;
  };
  std::vector<FailedStart> failed_starts;
  std::string message;

  // Adds a sub-solve's or a continuation's work (Newton and corrector iterations, continuation
  // steps, folds) to this solve's.
  void add_counts(const SolveReport& r) {
    newton_iterations += r.newton_iterations;
    continuation_steps += r.continuation_steps;
    folds += r.folds;
  }
  void add_counts(const ContinuationReport& c) {
    newton_iterations += c.total_corrector_iterations;
    continuation_steps += c.steps;
    folds += c.folds;
  }
};

// Solve the scene on its grid. From a cold start: Newton (globalised by pseudo-transient
// continuation) on the easy member of the family (homotopy_scene at λ = 0), then pseudo-arclength
// continuation to the scene itself (λ = 2), the first part on coarser grids when
// numerics.grid_sequencing is on. From a warm start: Newton with a little pseudo time, falling
// back to the cold path if that fails.
SolveReport solve_steady(SteadyProblem& problem, Vector& x, const SolveOptions& options = {});

// The cold path's last start alone, which solve_steady runs where every other fails (a wet scene
// only): the scene at 100× the water's viscosity, then continued down to it on a grid whose faces
// follow αs's jumps, regridded every 20 steps (docs/solver.md says how and why). On success
// `problem` is on that grid, of its cells (SolveReport::front_following_start, regrids).
SolveReport solve_on_following_grid(SteadyProblem& problem, Vector& x, const SolveOptions& options = {});

// The family of scenes the cold path follows: λ = 0 easy, λ = 2 the target. `keep_yield`: the
// easy scene keeps the (smoothly regularised) Coulomb yield stress and the sidewall friction —
// the fallback for scenes whose easy member has no steady state without them (deep or steep
// columns accelerate). `viscous_start`: the easy scene's water is 1000× more viscous, and λ ∈ [0, 1]
// brings it to the target's — the fallback for wet scenes whose easy member has no guess near it.
Scene homotopy_scene(const Scene& target, double lambda, bool keep_yield = false, bool viscous_start = false);

}  // namespace gwflow
