#pragma once
// The rough base of a chute: one layer of frozen spheres of diameter d_b resting on the floor,
// laid by random sequential addition (RSA) on the periodic floor up to a given coverage (their
// projected area over the floor's). RSA of equal discs jams at a coverage of 0.547 (Feder 1980),
// so a coverage above 0.54 cannot be laid; a random layer rather than a lattice keeps the flow
// from crystallising and sliding over it.
#include <array>
#include <cstdint>
#include <vector>

namespace gwflow::dem {

constexpr double kRsaJammingCoverage = 0.547;  // Feder (1980); Hinrichsen, Feder & Jøssang (1986)

struct RoughBase {
  std::vector<std::array<double, 2>> centres;  // (x, y) of each sphere [m]; z = d_b / 2
  double coverage = 0.0;                       // laid: count π d_b² / 4 / (Lx Ly)
  double exposed_floor = 0.0;                  // share of the floor the smallest grains can touch (exposed_floor_fraction)
};

// Lays round(coverage Lx Ly / (π d_b² / 4)) spheres; throws std::invalid_argument when RSA cannot
// place them (coverage above 0.54, or a box too small for one sphere).
RoughBase lay_rough_base(double lx, double ly, double base_diameter, double coverage, std::uint64_t seed);

// The share of the floor where a grain of diameter d could rest on the floor itself, between the
// base spheres: a point is exposed when every centre is at least √(d d_b) away in the plane (the
// grain at height d/2 and a base sphere at d_b/2 then do not overlap). Sampled on a grid of
// spacing d_b / 20.
double exposed_floor_fraction(const std::vector<std::array<double, 2>>& centres, double lx, double ly, double base_diameter,
                              double grain_diameter);

// Closes every hole a grain of diameter d could pass through: a base sphere is added at each
// exposed point (sampled as exposed_floor_fraction samples them) until none is left. A plane-shear
// cell's walls have no floor behind them, so a hole would let grains out of the gap. Returns the
// spheres added; `base.coverage` and `base.exposed_floor` are updated.
int close_holes(RoughBase& base, double lx, double ly, double base_diameter, double grain_diameter);

}  // namespace gwflow::dem
