#pragma once
// Assembly of a sparse matrix from (row, column, value) entries whose pattern repeats from one
// call to the next, as a Newton iteration's Jacobian does: the first call with a pattern sorts the
// entries into compressed columns (Eigen's setFromTriplets, duplicates summed) and remembers where
// each entry lands; later calls with the same entries in the same order only scatter the values.
// The last few patterns are remembered per thread, so that a new problem of a pattern seen before
// (the next solve of a sweep, a warm start) skips the sort as well. The entries are kept in a
// buffer of the assembler's own, so that no call allocates once the first has sized it.
#include <Eigen/Sparse>

#include <memory>
#include <vector>

namespace gwflow {

class SparseAssembler {
 public:
  // Start a matrix: drop the last call's entries, keep their storage.
  void clear() {
    rows_.clear();
    cols_.clear();
    values_.clear();
  }
  void add(int row, int col, double value) {
    rows_.push_back(row);
    cols_.push_back(col);
    values_.push_back(value);
  }
  // The n × n matrix of the entries added since clear(), into A.
  void assemble(int n, Eigen::SparseMatrix<double>& A);

  // A pattern: its entries' rows and columns in order, the matrix's structure, and the place of
  // each entry in its values.
  struct Pattern {
    std::vector<int> rows, cols, slot;
    Eigen::SparseMatrix<double> matrix;
  };

 private:
  std::vector<int> rows_, cols_;
  std::vector<double> values_;
  std::shared_ptr<const Pattern> pattern_;
};

}  // namespace gwflow
