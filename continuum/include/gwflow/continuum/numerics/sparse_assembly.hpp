#pragma once
// Assembly of a sparse matrix from (row, column, value) entries whose pattern repeats from one
// call to the next, as a Newton iteration's Jacobian does: the first call sorts the entries into
// compressed columns (Eigen's setFromTriplets, duplicates summed) and remembers where each entry
// lands; later calls with the same entries in the same order only scatter the values. The
// entries are kept in a buffer of the assembler's own, so that no call allocates once the first
// has sized it.
#include <Eigen/Sparse>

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

 private:
  std::vector<int> rows_, cols_;
  std::vector<double> values_;
  // The pattern of the last full assembly: its entries' rows and columns in order, the matrix's
  // structure, and the place of each entry in its values.
  std::vector<int> pattern_rows_, pattern_cols_, slot_;
  Eigen::SparseMatrix<double> pattern_;
};

}  // namespace gwflow
