#pragma once
// The generalized eigenproblem A v = λ B v of a real pencil by LAPACK's QZ (dggev): eigenvalues as
// α/β (α complex, β real ≥ 0; β = 0 for an infinite eigenvalue), and on request the right
// eigenvectors. On the depth-only pencils (~500 unknowns) dggev takes a third to a half of the
// time of Eigen's RealQZ, with the same eigenvalues to round-off.
#include <Eigen/Core>

namespace gwflow {

struct GeneralizedEigen {
  bool converged = false;  // false where the QZ iteration failed (LAPACK's info > 0)
  Eigen::VectorXcd alphas;
  Eigen::VectorXd betas;
  Eigen::MatrixXcd eigenvectors;  // columns; empty unless asked for
};

GeneralizedEigen generalized_eigen(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, bool vectors);

}  // namespace gwflow
