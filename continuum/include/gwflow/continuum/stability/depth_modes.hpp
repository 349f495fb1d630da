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

#include "gwflow/continuum/transient/column.hpp"
#include "gwflow/continuum/stability/verdict.hpp"

namespace gwflow {

struct StabilityMode {
  std::complex<double> rate;  // λ [1/s]: growth rate (real part) and angular frequency (imaginary)
  Profiles shape;             // δαs, δu_s, δu_f, δ ln Θ, δw_s at the centres, each field scaled to max |·| = 1
  Eigen::VectorXcd vector;    // the eigenvector in the transient's unknowns
};

struct StabilityResult {
  std::vector<std::complex<double>> eigenvalues;  // finite ones, largest real part first
  int unstable = 0;                               // Re λ > 0 (beyond round-off: kSpectrumRoundOff n |λ|max)
  double largest_rate = 0.0;                      // |λ|max of the finite eigenvalues [1/s]
  double equilibrium_residual = 0.0;              // max |F(0, y)| of the state given
  double polished_residual = 0.0;                 // … and of the equilibrium after Newton's polish
  Vector equilibrium;                             // the polished equilibrium (the transient's own, to round-off)
  bool balanced = true;                           // whether the QZ solved the balanced pencil
  std::vector<StabilityMode> modes;               // the leading ones
};

// The pencil is balanced by powers of 2 before the QZ (Eigen's does not balance), where it does not
// converge balanced, solved plain; `balance` = false: plain only (to compare, in a test).
// ∂F/∂y is differenced centrally at `jacobian_step` of each unknown's scale.
constexpr double kStabilityJacobianStep = 1e-7;
// A growth rate counts where Re λ > kSpectrumRoundOff n |λ|max (n the pencil's size): the QZ's
// backward error, machine epsilon times n, carried to a well-conditioned eigenvalue.
constexpr double kSpectrumRoundOff = 2.220446049250313e-16;
// The equilibrium given, polished by up to 4 Newton steps on F(0, y) = 0 (∂F/∂y differenced at
// `jacobian_step`); the max |F| before and after. Throws std::invalid_argument where it is not admissible.
Vector polished_equilibrium(const TransientProblem& problem, const Vector& equilibrium, double& residual_given,
                            double& residual_polished, double jacobian_step = kStabilityJacobianStep);
StabilityResult linear_stability(const TransientProblem& problem, const Vector& equilibrium, int modes = 6,
                                 bool balance = true, double jacobian_step = kStabilityJacobianStep);

// The depth-only spectrum of a steady state x of the steady solver, on its grid and at its scene's
// own yield regularisation (not the transient's Ŝ_r): whether the flow the solver reports can be
// seen at all. The stress sweep reports it for each steady flow, and for a failure, for the flow
// the coarse start found on a coarser grid and could not carry (SolveReport::uncarried_flow).
// The spectrum is computed twice, with ∂F/∂y differenced at kStabilityJacobianStep and at 10× it:
// "stable" where neither has a growing mode (Re λ above kSpectrumRoundOff n |λ|max); "unstable" where
// both lead with a positive growth rate, the two within 10 % of each other (though one spectrum's
// round-off bound may call it 0); else "unresolved" — the leading eigenvalues move with the
// difference step, so they are the difference quotient's round-off, not the flow's, and the
// depth-only question is not answered.
constexpr double kDepthStabilityCheckStep = 1e-6;
struct DepthStability {
  StabilityVerdict verdict = StabilityVerdict::error;  // stable, unstable, unresolved, or error (message says why)
  int cells = 0;
  int unstable_modes = 0;    // eigenvalues with Re λ > 0 (beyond the spectrum's round-off; ≥ 1 when unstable)
  double max_growth_rate = NAN, angular_frequency = NAN;  // the leading λ [1/s]
  double check_growth_rate = NAN;  // the leading Re λ with the check's difference step [1/s]
  // The leading mode's share (of its squared amplitude, each unknown in its own scale) in the
  // cells sheared at less than kWeakShearRate times Ŝ_r, where Eq. 18's regularisation shapes the
  // frictional stress: a creeping bed or plug, and also a dilute top, which has no frictional
  // stress to shape (mode_in_weak_shear). Near 0, the mode is the sheared layer's.
  double mode_in_weak_shear = NAN;
  // Where unstable: the leading Re λ of the same flow with Eq. 18's regularisation Ŝ_r divided by
  // kSharperRegularisation (solved by Newton from x) [1/s]; NaN where not unstable or where that
  // solve does not converge (message says). A rate the sharper regularisation leaves alone is the
  // flow's; one that grows with it (as Ŝ_r → 0) is the regularised plug's, whose Coulomb limit has
  // no bounded growth rate.
  double sharper_growth_rate = NAN;
  // max |F(0, y)| of the transient's equilibrium after Newton's polish (StabilityResult): ~1e-11
  // where the steady state is the transient's to round-off; larger where the transient's floors of
  // αs and Θ move it (a dry atmosphere at αs ~ 1e-33), and the polish cannot take it there.
  double equilibrium_residual = NAN;
  std::string message;
};
DepthStability depth_stability(const SteadyProblem& problem, const Vector& x);
constexpr double kSharperRegularisation = 3.1622776601683795;  // √10
constexpr double kWeakShearRate = 10.0;  // × Ŝ_r: √(Ŝ² + Ŝ_r²) is within 0.5 % of Ŝ above it
// The share of mode `v` (in the transient's unknowns) in the cells of `equilibrium` whose shear
// rate |∂u_s/∂z| is below kWeakShearRate Ŝ_r (the scene's).
double mode_in_weak_shear(const TransientProblem& problem, const Vector& equilibrium, const Eigen::VectorXcd& v);
// The leading Re λ of the steady flow x of `problem` with Ŝ_r divided by kSharperRegularisation,
// the flow continued there in log Ŝ_r; NaN where it was not, `why` saying why ("" otherwise).
double sharper_regularisation_growth_rate(const SteadyProblem& problem, const Vector& x, std::string& why);
// The rule above, from each spectrum's count of growing modes and its leading Re λ.
StabilityVerdict depth_verdict(int unstable, double growth_rate, int check_unstable, double check_growth_rate);

}  // namespace gwflow
