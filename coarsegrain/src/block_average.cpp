#include "gwflow/coarsegrain/block_average.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gwflow::cg {

BlockAverager::BlockAverager(std::size_t size, std::size_t max_blocks)
    : size_(size), max_blocks_(max_blocks & ~std::size_t{1}), sum_(size, 0.0), current_(size, 0.0) {
  if (size_ == 0 || max_blocks_ < 8) throw std::invalid_argument("BlockAverager: empty sample or fewer than 8 blocks");
}

void BlockAverager::add(const std::vector<double>& x) {
  if (x.size() != size_) throw std::invalid_argument("BlockAverager: sample of the wrong size");
  for (std::size_t i = 0; i < size_; ++i) {
    sum_[i] += x[i];
    current_[i] += x[i];
  }
  ++samples_;
  if (++in_current_ < block_length_) return;
  for (std::size_t i = 0; i < size_; ++i) blocks_.push_back(current_[i] / static_cast<double>(block_length_));
  std::fill(current_.begin(), current_.end(), 0.0);
  in_current_ = 0;
  if (blocks() < max_blocks_) return;
  // Merge neighbours: half as many blocks, twice as long.
  const std::size_t m = blocks() / 2;
  for (std::size_t b = 0; b < m; ++b)
    for (std::size_t i = 0; i < size_; ++i)
      blocks_[b * size_ + i] = 0.5 * (blocks_[2 * b * size_ + i] + blocks_[(2 * b + 1) * size_ + i]);
  blocks_.resize(m * size_);
  block_length_ *= 2;
}

std::vector<double> BlockAverager::mean() const {
  std::vector<double> m(size_, std::numeric_limits<double>::quiet_NaN());
  if (samples_ == 0) return m;
  for (std::size_t i = 0; i < size_; ++i) m[i] = sum_[i] / static_cast<double>(samples_);
  return m;
}

BlockAverager::Estimate BlockAverager::estimate(const Derived& f) const {
  Estimate e;
  e.value = f(mean());
  const std::size_t n_out = e.value.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.error.assign(n_out, nan);
  e.block.assign(n_out, 0);
  e.plateau.assign(n_out, false);
  // The jackknife standard error at each level (blocks merged 2^level at a time).
  std::vector<std::vector<double>> se_levels;
  std::vector<std::size_t> length_levels;
  std::vector<double> level_blocks(blocks_);
  std::size_t m = blocks(), length = block_length_;
  while (m >= 4) {
    std::vector<double> total(size_, 0.0);
    for (std::size_t b = 0; b < m; ++b)
      for (std::size_t i = 0; i < size_; ++i) total[i] += level_blocks[b * size_ + i];
    std::vector<std::vector<double>> loo(m);
    std::vector<double> avg(n_out, 0.0), x(size_);
    for (std::size_t b = 0; b < m; ++b) {
      for (std::size_t i = 0; i < size_; ++i) x[i] = (total[i] - level_blocks[b * size_ + i]) / static_cast<double>(m - 1);
      loo[b] = f(x);
      for (std::size_t j = 0; j < n_out; ++j) avg[j] += loo[b][j] / static_cast<double>(m);
    }
    std::vector<double> se(n_out, 0.0);
    for (std::size_t b = 0; b < m; ++b)
      for (std::size_t j = 0; j < n_out; ++j) se[j] += (loo[b][j] - avg[j]) * (loo[b][j] - avg[j]);
    for (std::size_t j = 0; j < n_out; ++j) se[j] = std::sqrt(se[j] * static_cast<double>(m - 1) / static_cast<double>(m));
    se_levels.push_back(std::move(se));
    length_levels.push_back(length);
    // Next level: merge pairs (an odd last block is dropped).
    const std::size_t half = m / 2;
    for (std::size_t b = 0; b < half; ++b)
      for (std::size_t i = 0; i < size_; ++i)
        level_blocks[b * size_ + i] = 0.5 * (level_blocks[2 * b * size_ + i] + level_blocks[(2 * b + 1) * size_ + i]);
    m = half;
    length *= 2;
  }
  if (se_levels.empty()) return e;
  const double n = static_cast<double>(blocks() * block_length_);
  for (std::size_t j = 0; j < n_out; ++j) {
    const double s1 = se_levels[0][j];
    if (!std::isfinite(s1)) continue;
    std::size_t chosen = se_levels.size();
    for (std::size_t l = 0; l < se_levels.size(); ++l) {
      const double B = static_cast<double>(length_levels[l]);
      const double ratio = s1 > 0.0 ? se_levels[l][j] / s1 : 1.0;
      if (B * B * B > 2.0 * n * ratio * ratio * ratio * ratio) {
        chosen = l;
        break;
      }
    }
    if (chosen < se_levels.size()) {
      e.error[j] = se_levels[chosen][j];
      e.block[j] = length_levels[chosen];
      e.plateau[j] = true;
    } else {  // no plateau: the largest error among levels with at least 8 blocks
      double worst = s1;
      std::size_t at = 0;
      for (std::size_t l = 0; l < se_levels.size(); ++l)
        if (blocks() / (std::size_t{1} << l) >= 8 && se_levels[l][j] > worst) {
          worst = se_levels[l][j];
          at = l;
        }
      e.error[j] = worst;
      e.block[j] = length_levels[at];
    }
  }
  return e;
}

}  // namespace gwflow::cg
