#include "stability/qz.hpp"

#include <complex>
#include <stdexcept>
#include <vector>

extern "C" void dggev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* b,
                       const int* ldb, double* alphar, double* alphai, double* beta, double* vl, const int* ldvl,
                       double* vr, const int* ldvr, double* work, const int* lwork, int* info);

namespace gwflow {

GeneralizedEigen generalized_eigen(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, bool vectors) {
  if (A.rows() != A.cols() || B.rows() != A.rows() || B.cols() != A.cols())
    throw std::invalid_argument("generalized_eigen: A and B must be square and of one size");
  const int n = static_cast<int>(A.rows());
  GeneralizedEigen out;
  Eigen::MatrixXd a = A, b = B;  // dggev overwrites both
  std::vector<double> ar(n), ai(n), beta(n), vr(vectors ? static_cast<size_t>(n) * n : 1), work(1);
  const int one = 1, ldvr = vectors ? n : 1;
  int lwork = -1, info = 0;
  double vl = 0.0;
  const char* jobvr = vectors ? "V" : "N";
  dggev_("N", jobvr, &n, a.data(), &n, b.data(), &n, ar.data(), ai.data(), beta.data(), &vl, &one, vr.data(), &ldvr,
         work.data(), &lwork, &info);  // the workspace query
  if (info != 0) return out;
  lwork = static_cast<int>(work[0]);
  work.resize(static_cast<size_t>(lwork));
  dggev_("N", jobvr, &n, a.data(), &n, b.data(), &n, ar.data(), ai.data(), beta.data(), &vl, &one, vr.data(), &ldvr,
         work.data(), &lwork, &info);
  if (info != 0) return out;
  out.converged = true;
  out.alphas.resize(n);
  out.betas.resize(n);
  for (int k = 0; k < n; ++k) {
    out.alphas[k] = {ar[k], ai[k]};
    out.betas[k] = beta[k];
  }
  if (vectors) {
    // A complex pair's vectors come as the real and imaginary parts of the first, in columns k and k + 1.
    out.eigenvectors.resize(n, n);
    const Eigen::Map<const Eigen::MatrixXd> V(vr.data(), n, n);
    for (int k = 0; k < n; ++k) {
      if (ai[k] == 0.0) {
        out.eigenvectors.col(k) = V.col(k).cast<std::complex<double>>();
      } else if (k + 1 < n) {
        const Eigen::VectorXcd v = V.col(k).cast<std::complex<double>>() + std::complex<double>(0.0, 1.0) * V.col(k + 1);
        out.eigenvectors.col(k) = v;
        out.eigenvectors.col(k + 1) = v.conjugate();
        ++k;
      }
    }
  }
  return out;
}

}  // namespace gwflow
