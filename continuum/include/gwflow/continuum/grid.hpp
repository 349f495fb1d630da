#pragma once
// A finite-volume grid over the depth: N cells between the bed (z = 0) and the top (z = h).
#include <vector>

#include "gwflow/continuum/scene.hpp"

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
};

}  // namespace gwflow
