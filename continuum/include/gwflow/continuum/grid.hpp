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
};

}  // namespace gwflow
