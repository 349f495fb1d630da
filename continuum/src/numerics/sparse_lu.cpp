#include "gwflow/continuum/numerics/sparse_lu.hpp"

#include <klu.h>

#include <algorithm>

namespace gwflow {

struct SparseLU::Klu {
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  // The pattern the symbolic analysis was made for.
  Eigen::SparseMatrix<double> pattern;

  Klu() { klu_defaults(&common); }
  ~Klu() {
    release_numeric();
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
  void release_numeric() {
    if (numeric) klu_free_numeric(&numeric, &common);
  }
};

SparseLU::SparseLU() : klu_(std::make_unique<Klu>()) {}
SparseLU::~SparseLU() = default;

namespace {
bool same_pattern(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}
}  // namespace

bool SparseLU::factorize(const Eigen::SparseMatrix<double>& A) {
  Klu& k = *klu_;
  k.release_numeric();
  if (!A.isCompressed() || A.rows() != A.cols()) return false;
  int* Ap = const_cast<int*>(A.outerIndexPtr());
  int* Ai = const_cast<int*>(A.innerIndexPtr());
  if (!k.symbolic || !same_pattern(A, k.pattern)) {
    if (k.symbolic) klu_free_symbolic(&k.symbolic, &k.common);
    k.pattern = A;
    k.symbolic = klu_analyze(static_cast<int>(A.rows()), Ap, Ai, &k.common);
    if (!k.symbolic) return false;
  }
  k.numeric = klu_factor(Ap, Ai, const_cast<double*>(A.valuePtr()), k.symbolic, &k.common);
  return k.numeric != nullptr;
}

Eigen::VectorXd SparseLU::solve(const Eigen::VectorXd& b) {
  Klu& k = *klu_;
  Eigen::VectorXd x = b;
  if (!k.numeric || x.size() != k.pattern.rows()) return Eigen::VectorXd();
  if (!klu_solve(k.symbolic, k.numeric, static_cast<int>(x.size()), 1, x.data(), &k.common)) return Eigen::VectorXd();
  return x;
}

}  // namespace gwflow
