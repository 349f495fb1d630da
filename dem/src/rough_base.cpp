#include "gwflow/dem/rough_base.hpp"

#include <fmt/core.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace gwflow::dem {
namespace {

// The periodic floor binned into square cells of at least `reach`, so a neighbour query looks at
// the 3 × 3 cells around a point.
class FloorCells {
 public:
  FloorCells(double lx, double ly, double reach)
      : lx_(lx), ly_(ly), nx_(std::max(1, static_cast<int>(lx / reach))), ny_(std::max(1, static_cast<int>(ly / reach))),
        cells_(static_cast<std::size_t>(nx_) * ny_) {}
  void add(const std::array<double, 2>& p, int index) { cells_[cell_of(p)].push_back(index); }
  // The smallest squared periodic distance from p to a centre within the 3 × 3 cells.
  double nearest_squared(const std::array<double, 2>& p, const std::vector<std::array<double, 2>>& centres) const {
    const int cx = static_cast<int>(p[0] / lx_ * nx_) % nx_, cy = static_cast<int>(p[1] / ly_ * ny_) % ny_;
    double best = INFINITY;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const int ix = (cx + dx + nx_) % nx_, iy = (cy + dy + ny_) % ny_;
        for (int k : cells_[static_cast<std::size_t>(ix) * ny_ + iy]) {
          double ex = std::abs(p[0] - centres[k][0]), ey = std::abs(p[1] - centres[k][1]);
          ex = std::min(ex, lx_ - ex);
          ey = std::min(ey, ly_ - ey);
          best = std::min(best, ex * ex + ey * ey);
        }
      }
    return best;
  }

 private:
  std::size_t cell_of(const std::array<double, 2>& p) const {
    const int cx = static_cast<int>(p[0] / lx_ * nx_) % nx_, cy = static_cast<int>(p[1] / ly_ * ny_) % ny_;
    return static_cast<std::size_t>(cx) * ny_ + cy;
  }
  double lx_, ly_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

RoughBase lay_rough_base(double lx, double ly, double db, double coverage, std::uint64_t seed) {
  if (!(coverage > 0) || coverage > 0.54)
    throw std::invalid_argument(fmt::format("a coverage of {} cannot be laid: random sequential addition jams at {}", coverage,
                                            kRsaJammingCoverage));
  if (lx < db || ly < db) throw std::invalid_argument("the floor is smaller than one base sphere");
  const double disc = M_PI * db * db / 4.0;
  const int target = std::max(1, static_cast<int>(std::lround(coverage * lx * ly / disc)));
  RoughBase base;
  FloorCells cells(lx, ly, db);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, lx), uy(0.0, ly);
  // RSA's coverage approaches jamming as attempts^(−1/2): far below it a few attempts per sphere
  // suffice; the budget allows near-jamming coverages in boxes of a few thousand spheres.
  const long budget = 2000L * target + 100000L;
  for (long attempt = 0; attempt < budget && static_cast<int>(base.centres.size()) < target; ++attempt) {
    const std::array<double, 2> p{ux(rng), uy(rng)};
    if (cells.nearest_squared(p, base.centres) < db * db) continue;
    cells.add(p, static_cast<int>(base.centres.size()));
    base.centres.push_back(p);
  }
  if (static_cast<int>(base.centres.size()) < target)
    throw std::invalid_argument(fmt::format("random sequential addition laid {} of {} base spheres (coverage {:.3f} of {}): too close "
                                            "to jamming for this box",
                                            base.centres.size(), target, base.centres.size() * disc / (lx * ly), coverage));
  base.coverage = base.centres.size() * disc / (lx * ly);
  return base;
}

int close_holes(RoughBase& base, double lx, double ly, double db, double d) {
  const double step = db / 20.0;
  const int nx = std::max(1, static_cast<int>(lx / step)), ny = std::max(1, static_cast<int>(ly / step));
  int added = 0;
  FloorCells cells(lx, ly, std::max(db, std::sqrt(d * db)));
  for (std::size_t k = 0; k < base.centres.size(); ++k) cells.add(base.centres[k], static_cast<int>(k));
  // A sphere fits at an exposed point when it is also d_b from every centre (always when d ≥ d_b);
  // holes narrower than that stay, and show in the exposed share.
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::array<double, 2> p{(i + 0.5) * lx / nx, (j + 0.5) * ly / ny};
      const double nearest = cells.nearest_squared(p, base.centres);
      if (nearest < d * db || nearest < db * db) continue;
      cells.add(p, static_cast<int>(base.centres.size()));
      base.centres.push_back(p);
      ++added;
    }
  base.coverage = base.centres.size() * M_PI * db * db / 4.0 / (lx * ly);
  base.exposed_floor = exposed_floor_fraction(base.centres, lx, ly, db, d);
  return added;
}

double exposed_floor_fraction(const std::vector<std::array<double, 2>>& centres, double lx, double ly, double db, double d) {
  FloorCells cells(lx, ly, std::sqrt(d * db));
  for (std::size_t k = 0; k < centres.size(); ++k) cells.add(centres[k], static_cast<int>(k));
  const double step = db / 20.0;
  const int nx = std::max(1, static_cast<int>(lx / step)), ny = std::max(1, static_cast<int>(ly / step));
  long exposed = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      if (cells.nearest_squared({(i + 0.5) * lx / nx, (j + 0.5) * ly / ny}, centres) >= d * db) ++exposed;
  return static_cast<double>(exposed) / (static_cast<double>(nx) * ny);
}

}  // namespace gwflow::dem
