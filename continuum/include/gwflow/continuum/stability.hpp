#pragma once
// Linear stability of an equilibrium of the transient column (issue 3, depth-only perturbations):
// with F(y', y) = 0 linearised about (0, y*), a perturbation e^{λt} v satisfies the generalised
// eigenproblem  ∂F/∂y v = −λ ∂F/∂y' v. The algebraic rows (the bed conditions) make ∂F/∂y'
// singular; their infinite eigenvalues are dropped. The state given (the steady solver's solution)
// is first polished by Newton's method on F(0, y) = 0: the transient's floors of αs and Θ move its
// equilibrium by ~1e-10 from the steady one, which an unstable mode would amplify.
#include <Eigen/Core>

#include <complex>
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

StabilityResult linear_stability(const TransientProblem& problem, const Vector& equilibrium, int modes = 6);

}  // namespace gwflow
