#pragma once
// Moving a steady state between grids of the same scene: the grid sequence's levels, the coarse
// start, the grid check.
#include <memory>

#include "gwflow/continuum/steady/solve.hpp"

namespace gwflow {

// The scene's steady problem on `cells` cells of the grid its numerics ask for (kind, bed
// refinement): the grid sequence's levels, the coarse start's grids and the grid check's.
std::unique_ptr<SteadyProblem> steady_problem_on(const Scene& scene, int cells);

// The steady state x of `coarse` carried to `fine`, the same scene on another grid, as the same
// branch's state there (no cold path: that could land on another of the scene's steady states).
// Newton from x interpolated first; where that fails (a sharp yield front does not survive
// interpolation), the yield regularisation is softened by continuation on `coarse`, the state
// interpolated and solved on `fine`, and sharpened back there by continuation. Where that fails
// too and pseudo_transient_iterations > 0 (the coarse start's last resorts), a wet scene's drag
// switch is widened to ±0.05 the same way, and last a pseudo-transient Newton (Δτ₀ = 0.1) of at
// most that many iterations runs from the interpolated state.
inline constexpr const char* kCarriedByNewton = "carried by Newton from the interpolated state";  // its message
SolveReport carry_to_grid(SteadyProblem& coarse, const Vector& x, SteadyProblem& fine, Vector& x_fine,
                          bool verbose = false, int pseudo_transient_iterations = 0);

}  // namespace gwflow
