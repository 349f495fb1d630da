#pragma once
// A granular column's front in a collapse (docs/plane2d.md, "A granular column collapse"): where
// the columns' grain inventory Σ αs Δz, read downslope from the left wall, falls through
// `threshold` (1 % of the column's at the start), linearly between column centres; the box's
// length where the last column still holds it; 0 where no column does. One definition for the
// (x, z) box's history and for its OpenFOAM twin's.
#include <vector>

namespace gwflow {

inline double collapse_front(const std::vector<double>& inventory, double dx, double length, double threshold) {
  double front = 0.0, previous = 0.0;
  const int n = static_cast<int>(inventory.size());
  for (int i = 0; i < n; ++i) {
    const double centre = (i + 0.5) * dx;
    if (inventory[i] >= threshold)
      front = i + 1 < n ? centre : length;
    else if (i > 0 && previous >= threshold)
      front = (i - 0.5) * dx + dx * (previous - threshold) / (previous - inventory[i]);
    previous = inventory[i];
  }
  return front;
}

}  // namespace gwflow
