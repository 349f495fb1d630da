#pragma once
// Time averages with standard errors for correlated samples (successive frames of a run are
// correlated). Samples are kept as block means in bounded memory: when the number of blocks
// reaches the cap, neighbours are merged and the block length doubles, so memory does not grow
// with the number of frames. The standard error of any function of the mean (a ratio such as the
// mass-weighted velocity, a derivative such as the shear rate) comes from the jackknife over
// blocks, at the block length chosen by the criterion of Lee, Drummond & Needs (Phys. Rev. E 83,
// 066706, 2011; as in pyblock): the smallest B with B³ > 2 N (σ_B / σ_1)⁴.
#include <cstddef>
#include <functional>
#include <vector>

namespace gwflow::cg {

class BlockAverager {
 public:
  explicit BlockAverager(std::size_t size, std::size_t max_blocks = 256);
  void add(const std::vector<double>& sample);

  std::size_t samples() const { return samples_; }
  std::size_t block_length() const { return block_length_; }
  std::size_t blocks() const { return blocks_.size() / size_; }
  std::vector<double> mean() const;  // over every sample

  using Derived = std::function<std::vector<double>(const std::vector<double>&)>;
  struct Estimate {
    std::vector<double> value;        // f(mean over all samples)
    std::vector<double> error;        // standard error (NaN with fewer than 4 blocks)
    std::vector<std::size_t> block;   // samples per block at the chosen level
    std::vector<bool> plateau;        // false: no level met the criterion (the largest error seen is given)
  };
  Estimate estimate(const Derived& f) const;

 private:
  std::size_t size_, max_blocks_;
  std::size_t samples_ = 0, block_length_ = 1, in_current_ = 0;
  std::vector<double> sum_;      // over all samples
  std::vector<double> current_;  // sum over the block being filled
  std::vector<double> blocks_;   // completed block means, block after block
};

}  // namespace gwflow::cg
