#pragma once
// The sparse LU that Newton's method and the continuation's corrector factorize their Jacobians
// with: SuiteSparse's KLU, which suits the narrow-banded Jacobians of depth columns (a band with a
// closing row and the bed's unknowns at the border) far better than a supernodal LU. The symbolic
// analysis (ordering and block structure, about three factorizations' cost) depends on the
// pattern alone, and the last few patterns' analyses are kept per thread (up to 2e6 nonzeros
// each; compared entry by entry, not only by size), so that the next solve of a pattern already
// met — the next Newton solve of a cold path, a warm start — does not redo it. Each factorization
// searches its pivots afresh: refactorizing in the last pivot order
// (klu_refactor) halves its cost but moves the steps' round-off enough to send multi-stable
// scenes to another of their steady states.
#include <Eigen/Sparse>

#include <memory>

namespace gwflow {

class SparseLU {
 public:
  SparseLU();
  ~SparseLU();
  SparseLU(const SparseLU&) = delete;
  SparseLU& operator=(const SparseLU&) = delete;

  // Factorize A (compressed, column-major); false where A is singular to the factorization.
  bool factorize(const Eigen::SparseMatrix<double>& A);
  // A⁻¹ b by the last successful factorization (empty where there is none).
  Eigen::VectorXd solve(const Eigen::VectorXd& b);

 private:
  struct Klu;
  std::unique_ptr<Klu> klu_;
};

}  // namespace gwflow
