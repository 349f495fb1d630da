#pragma once
// A finite-volume grid over the depth: N cells between the bed (z = 0) and the top (z = h).
#include <vector>

#include "gwflow/continuum/model/scene.hpp"

namespace gwflow {

struct Grid {
  std::vector<double> faces;    // z of the N+1 faces, bed first [m]
  std::vector<double> centres;  // z of the N cell centres [m]
  std::vector<double> widths;   // Δz of each cell [m]
  // Distance between the values a face flux connects [m]: centre to centre inside, and
  // centre to wall (Δz/2) at the bed; the top face carries no flux.
  std::vector<double> face_spacing;

  int cells() const { return static_cast<int>(centres.size()); }

  // Uniform, or geometric with the top cell `refinement` times the bed cell.
  static Grid make(double depth, int cells, GridKind kind, double refinement);
  // The grid on these faces (bed first at z = 0, strictly increasing, at least 4 cells).
  static Grid from_faces(std::vector<double> faces);
  // `cells` cells over `over`'s depth that equidistribute a density ρ(z) > 0 given at `over`'s
  // faces and linear between them: ∫ρ dz is the same over every cell (de Boor's equidistribution).
  static Grid equidistributing(const Grid& over, const std::vector<double>& density_at_faces, int cells);
  // `cells` cells with this grid's own point density (its 1/Δz, at a face the mean of its two
  // cells'): the same kind of grid, coarser or finer (the grid check of a grid that is not one
  // Grid::make gives).
  Grid resampled(int cells) const;
  // The grid of the same cells whose faces follow the jumps of a field f given at the centres:
  // they equidistribute ρ = ρ_base + |df/dz| h / scale, where ρ_base is `base`'s point density
  // (normalised to 1 on a uniform grid) and |df/dz| the face differences smoothed by
  // `smoothing_passes` passes of [¼ ½ ¼] (one jump spread over a few cells, not one cell).
  Grid following(const std::vector<double>& field_at_centres, double scale, const Grid& base,
                 int smoothing_passes) const;
};

}  // namespace gwflow
