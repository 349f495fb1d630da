#include "gwflow/continuum/grid.hpp"

#include <cmath>
#include <stdexcept>

namespace gwflow {

Grid Grid::make(double depth, int cells, GridKind kind, double refinement) {
  if (cells < 4) throw std::invalid_argument("grid needs at least 4 cells");
  Grid g;
  g.faces.resize(cells + 1);
  std::vector<double> w(cells, 1.0);
  if (kind == GridKind::bed_refined && refinement != 1.0) {
    const double ratio = std::pow(refinement, 1.0 / (cells - 1));
    for (int i = 1; i < cells; ++i) w[i] = w[i - 1] * ratio;
  }
  double total = 0.0;
  for (double v : w) total += v;
  g.faces[0] = 0.0;
  for (int i = 0; i < cells; ++i) g.faces[i + 1] = g.faces[i] + depth * w[i] / total;
  g.faces[cells] = depth;  // exact top despite round-off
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

}  // namespace gwflow
