#include "gwflow/continuum/numerics/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gwflow {

Grid Grid::make(double depth, int cells, GridKind kind, double refinement) {
  if (cells < 4) throw std::invalid_argument("grid needs at least 4 cells");
  std::vector<double> w(cells, 1.0);
  if (kind == GridKind::bed_refined && refinement != 1.0) {
    const double ratio = std::pow(refinement, 1.0 / (cells - 1));
    for (int i = 1; i < cells; ++i) w[i] = w[i - 1] * ratio;
  }
  double total = 0.0;
  for (double v : w) total += v;
  std::vector<double> faces(cells + 1, 0.0);
  for (int i = 0; i < cells; ++i) faces[i + 1] = faces[i] + depth * w[i] / total;
  faces[cells] = depth;  // exact top despite round-off
  return from_faces(std::move(faces));
}

Grid Grid::from_faces(std::vector<double> faces) {
  const int cells = static_cast<int>(faces.size()) - 1;
  if (cells < 4) throw std::invalid_argument("grid needs at least 4 cells");
  if (faces[0] != 0.0) throw std::invalid_argument("grid: the first face must be the bed, z = 0");
  for (int i = 0; i < cells; ++i)
    if (!(faces[i + 1] > faces[i])) throw std::invalid_argument("grid: faces must increase strictly");
  Grid g;
  g.faces = std::move(faces);
  g.centres.resize(cells);
  g.widths.resize(cells);
  for (int i = 0; i < cells; ++i) {
    g.widths[i] = g.faces[i + 1] - g.faces[i];
    g.centres[i] = 0.5 * (g.faces[i] + g.faces[i + 1]);
  }
  g.face_spacing.assign(cells + 1, 0.0);
  g.face_spacing[0] = 0.5 * g.widths[0];
  for (int j = 1; j < cells; ++j) g.face_spacing[j] = g.centres[j] - g.centres[j - 1];
  g.face_spacing[cells] = 0.5 * g.widths[cells - 1];
  return g;
}

Grid Grid::equidistributing(const Grid& over, const std::vector<double>& density, int cells) {
  const int n = over.cells();
  if (cells < 4) throw std::invalid_argument("grid needs at least 4 cells");
  if (static_cast<int>(density.size()) != n + 1) throw std::invalid_argument("equidistributing: one density per face");
  for (double d : density)
    if (!(d > 0.0) || !std::isfinite(d)) throw std::invalid_argument("equidistributing: the density must be positive");
  // The cumulative ∫ρ dz at `over`'s faces (exact for ρ linear between them).
  std::vector<double> F(n + 1, 0.0);
  for (int j = 0; j < n; ++j) F[j + 1] = F[j] + 0.5 * (density[j] + density[j + 1]) * over.widths[j];
  std::vector<double> faces(cells + 1);
  faces[0] = 0.0;
  faces[cells] = over.faces[n];
  int j = 0;
  for (int i = 1; i < cells; ++i) {
    const double target = F[n] * i / cells;
    while (j < n - 1 && F[j + 1] < target) ++j;
    // Within `over`'s cell j, ∫ρ from its lower face to ζ is a ζ² + b ζ, ρ being linear; its root
    // in the form without cancellation (a → 0 included).
    const double a = 0.5 * (density[j + 1] - density[j]) / over.widths[j], b = density[j], c = F[j] - target;
    const double zeta = -2.0 * c / (b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c)));
    faces[i] = over.faces[j] + std::clamp(zeta, 0.0, over.widths[j]);
  }
  return from_faces(std::move(faces));
}

Grid Grid::resampled(int n) const {
  const int m = cells();
  std::vector<double> density(m + 1);
  density[0] = 1.0 / widths[0];
  density[m] = 1.0 / widths[m - 1];
  for (int j = 1; j < m; ++j) density[j] = 0.5 * (1.0 / widths[j - 1] + 1.0 / widths[j]);
  return equidistributing(*this, density, n);
}

Grid Grid::following(const std::vector<double>& f, double scale, const Grid& base, int smoothing_passes) const {
  const int n = cells();
  if (static_cast<int>(f.size()) != n) throw std::invalid_argument("following: one value per cell");
  if (!(scale > 0.0)) throw std::invalid_argument("following: the field's scale must be positive");
  const double h = faces[n];
  std::vector<double> slope(n + 1, 0.0);
  for (int j = 1; j < n; ++j) slope[j] = std::abs(f[j] - f[j - 1]) / face_spacing[j];
  slope[0] = slope[1];
  slope[n] = slope[n - 1];
  for (int pass = 0; pass < smoothing_passes; ++pass) {
    const std::vector<double> s = slope;
    for (int j = 1; j < n; ++j) slope[j] = 0.25 * s[j - 1] + 0.5 * s[j] + 0.25 * s[j + 1];
  }
  // base's density at z: its cells' 1/Δz over the mean h/N (the top face belongs to the top cell).
  const double base_mean_width = h / base.cells();
  std::vector<double> density(n + 1);
  for (int j = 0; j <= n; ++j) {
    const double z = faces[j] * base.faces.back() / h;
    const auto above = std::upper_bound(base.faces.begin(), base.faces.end(), z);
    const int i = std::clamp(static_cast<int>(above - base.faces.begin()) - 1, 0, base.cells() - 1);
    density[j] = base_mean_width / (base.widths[i] * h / base.faces.back()) + slope[j] * h / scale;
  }
  return equidistributing(*this, density, n);
}

}  // namespace gwflow
