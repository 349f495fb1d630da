#include "gwflow/continuum/numerics/sparse_assembly.hpp"

#include <algorithm>

namespace gwflow {

void SparseAssembler::assemble(int n, Eigen::SparseMatrix<double>& A) {
  const bool same = pattern_.rows() == n && pattern_rows_ == rows_ && pattern_cols_ == cols_;
  if (!same) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(rows_.size());
    for (size_t k = 0; k < rows_.size(); ++k) trip.emplace_back(rows_[k], cols_[k], 0.0);
    pattern_.resize(n, n);
    pattern_.setFromTriplets(trip.begin(), trip.end());
    pattern_.makeCompressed();
    pattern_rows_ = rows_;
    pattern_cols_ = cols_;
    // Each entry's place: its row among its column's (sorted) rows.
    slot_.resize(rows_.size());
    const int* outer = pattern_.outerIndexPtr();
    const int* inner = pattern_.innerIndexPtr();
    for (size_t k = 0; k < rows_.size(); ++k) {
      const int* first = inner + outer[cols_[k]];
      const int* last = inner + outer[cols_[k] + 1];
      slot_[k] = static_cast<int>(std::lower_bound(first, last, rows_[k]) - inner);
    }
  }
  A = pattern_;  // the structure; the values are set below
  double* v = A.valuePtr();
  std::fill(v, v + A.nonZeros(), 0.0);
  for (size_t k = 0; k < values_.size(); ++k) v[slot_[k]] += values_[k];
}

}  // namespace gwflow
