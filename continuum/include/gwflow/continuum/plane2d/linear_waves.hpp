#pragma once
// The (x, z) box's own linear waves (docs/plane2d.md, "Linear waves"): its rows (problem.hpp)
// linearised about an x-invariant equilibrium and Fourier-transformed along x on its grid.
// The box's rows reach R = x_reach() columns each way, so about a state that is the same in every
// column the linearised rows of column i are Σ_m J_m δy_i+m, |m| ≤ R, with blocks J_m independent
// of i; a mode δy_i = v e^{i k x_i} then obeys (Σ_m J_m e^{i k m Δx} + λ M) v = 0, M = ∂F/∂y' (a
// column's own rates only). Its eigenvalues are the growth rates a small perturbation of
// wavenumber k has in the box, its downslope scheme's error included: as Δx → 0 they
// tend to the wave analysis's under the lid (stability/waves.hpp, WaveTop::lid), and a run of the box follows them while the perturbation is
// small.
#include <vector>

#include "gwflow/continuum/plane2d/problem.hpp"
#include "gwflow/continuum/stability/waves.hpp"

namespace gwflow {

// `column_state`: the transient column's equilibrium (polished: its rows ≤ 1e-12), which is every
// column's; `wavenumber` k ≥ 0 [1/m] (k Δx ≤ π on the grid). The operator's unknowns are one
// column's (PlaneProblem's dof); `algebraic` lists those with no rate. Throws
// std::invalid_argument where the state is not admissible or k is out of range.
WaveOperator plane_wave_operator(const PlaneProblem& problem, const Vector& column_state, double wavenumber,
                                 double jacobian_step = 1e-7);

}  // namespace gwflow
