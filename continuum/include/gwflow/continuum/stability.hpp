#pragma once
// Linear stability of an equilibrium of the transient column (issue 3, depth-only perturbations):
// with F(y', y) = 0 linearised about (0, y*), a perturbation e^{λt} v satisfies the generalised
// eigenproblem  ∂F/∂y v = −λ ∂F/∂y' v. The algebraic rows (the bed conditions) make ∂F/∂y'
// singular; their infinite eigenvalues are dropped. The state given (the steady solver's solution)
// is first polished by Newton's method on F(0, y) = 0: the transient's floors of αs and Θ move its
// equilibrium by ~1e-10 from the steady one, which an unstable mode would amplify.
#include <Eigen/Core>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "gwflow/continuum/transient1d.hpp"

namespace gwflow {

struct StabilityMode {
  std::complex<double> rate;  // λ [1/s]: growth rate (real part) and angular frequency (imaginary)
  Profiles shape;             // δαs, δu_s, δu_f, δ ln Θ, δw_s at the centres, each field scaled to max |·| = 1
  Eigen::VectorXcd vector;    // the eigenvector in the transient's unknowns
};

struct StabilityResult {
  std::vector<std::complex<double>> eigenvalues;  // finite ones, largest real part first
  int unstable = 0;                               // Re λ > 0 (beyond round-off of the spectrum)
  double equilibrium_residual = 0.0;              // max |F(0, y)| of the state given
  double polished_residual = 0.0;                 // … and of the equilibrium after Newton's polish
  Vector equilibrium;                             // the polished equilibrium (the transient's own, to round-off)
  std::vector<StabilityMode> modes;               // the leading ones
};

// Eigen's QZ does not balance the pencil; where it does not converge, the pencil balanced by powers
// of 2 is solved instead (`balance` = true: balanced from the start, for a test).
// ∂F/∂y is differenced centrally at `jacobian_step` of each unknown's scale.
constexpr double kStabilityJacobianStep = 1e-7;
StabilityResult linear_stability(const TransientProblem& problem, const Vector& equilibrium, int modes = 6,
                                 bool balance = false, double jacobian_step = kStabilityJacobianStep);

// The depth-only spectrum of a steady state x of the steady solver, on its grid and at its scene's
// own yield regularisation (not the transient's Ŝ_r): whether the flow the solver reports can be
// seen at all. The stress sweep reports it for each steady flow, and for a failure, for the flow
// the coarse start found on a coarser grid and could not carry (SolveReport::uncarried_flow).
// The spectrum is computed twice, with ∂F/∂y differenced at kStabilityJacobianStep and at 10× it:
// "stable" where neither has a growing mode (Re λ above 1e-10 of its largest |λ|); "unstable" where
// both lead with a positive growth rate, the two within 10 % of each other (though one spectrum's
// round-off bound may call it 0); else "unresolved" — the leading eigenvalues move with the
// difference step, so they are the difference quotient's round-off, not the flow's, and the
// depth-only question is not answered.
constexpr double kDepthStabilityCheckStep = 1e-6;
struct DepthStability {
  std::string verdict;       // "stable", "unstable", "unresolved", or "error" (message says why)
  int cells = 0;
  int unstable_modes = 0;    // eigenvalues with Re λ > 0 (beyond the spectrum's round-off; ≥ 1 when unstable)
  double max_growth_rate = NAN, angular_frequency = NAN;  // the leading λ [1/s]
  double check_growth_rate = NAN;  // the leading Re λ with the check's difference step [1/s]
  // max |F(0, y)| of the transient's equilibrium after Newton's polish (StabilityResult): ~1e-11
  // where the steady state is the transient's to round-off; larger where the transient's floors of
  // αs and Θ move it (a dry atmosphere at αs ~ 1e-33), and the polish cannot take it there.
  double equilibrium_residual = NAN;
  std::string message;
};
DepthStability depth_stability(const SteadyProblem& problem, const Vector& x);
// The rule above, from each spectrum's count of growing modes and its leading Re λ.
std::string depth_verdict(int unstable, double growth_rate, int check_unstable, double check_growth_rate);

}  // namespace gwflow
