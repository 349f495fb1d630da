#pragma once
// One frame's coarse-grained fields along z (averaged over the periodic x and y), as cell averages
// on a uniform grid: the "primary" densities from which every reported field is derived after
// time averaging. Conventions:
//   - stresses are positive in compression (so p = tr σ / 3 > 0, like the solver's p_s);
//     σ_ab = Σ f_a r_b: a is the force component, b the branch direction, so the steady x- and
//     z-momentum balances of a chute read ∂σ_xz/∂z = ρ g_x and ∂σ_zz/∂z = ρ g_z;
//   - kinetic stress Σ m v′v′ φ with v′ = v − V(z_p), the fluctuation about the coarse-grained mean
//     velocity field at the particle's own height (a linear mean shear leaks nothing into Θ);
//   - contact stress Σ f_ij ⊗ r_ij ∫₀¹ φ(z − z_i + s r_ij,z) ds (the branch-line weight), f_ij the
//     force on i; for a contact with a frozen (base) particle only the part from the flowing
//     particle's centre to the contact point counts;
//   - kernel mass beyond the grid's ends is mirrored back inside, so ∫ρ dz over the grid equals the
//     flowing mass per unit area to round-off.
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "gwflow/coarsegrain/dump.hpp"
#include "gwflow/coarsegrain/kernels.hpp"

namespace gwflow::cg {

struct Grid {
  double z_lo = 0.0, z_hi = 1.0;
  int cells = 100;
  double dz() const { return (z_hi - z_lo) / cells; }
  double center(int i) const { return z_lo + (i + 0.5) * dz(); }
};

// Primary per-frame fields, each `cells` long, stored field-major.
enum Primary : int {
  kRho,                                  // mass density [kg/m³]
  kVolume,                               // solid fraction
  kMomX, kMomY, kMomZ,                   // momentum density [kg/(m² s)]
  kKinXX, kKinYY, kKinZZ, kKinXY, kKinXZ, kKinYZ,  // kinetic stress [Pa]
  kConXX, kConYY, kConZZ, kConXY, kConXZ, kConYZ,  // contact stress [Pa]
  kWetVolume,                            // solid fraction of the grains below the water surface
  kPrimaryCount
};

struct CoarseGrainSettings {
  Grid grid;
  KernelShape shape = KernelShape::gauss;
  double width = 0.0;                 // [m]
  std::set<int> frozen_types;         // base particles: not part of the fields, only of contacts
  double density = 0.0;               // particle material density when the dump has no mass column
  double water_surface = -1e300;      // [m] a coupled fluid's surface: grains below it are wet (buoyant)
};

struct FrameStats {
  std::int64_t particles = 0, flowing = 0, frozen = 0, outside = 0;  // outside: flowing, beyond the grid
  std::int64_t contacts = 0, contacts_used = 0;
  double flowing_mass = 0.0, flowing_volume = 0.0, diameter_sum = 0.0;
  double frozen_top = -1e300;  // highest point of a frozen particle [m]
  void add(const FrameStats& o);
};

// One particle's kernel as cell averages on the grid (mass beyond the ends mirrored back): the
// weights [1/m] sum to 1/Δz·Δz = 1 over the cells. The same weights the fields use; the coupled
// DEM–fluid driver spreads particles onto its fluid grid with them.
struct CellWeight {
  int cell;
  double weight;
};
void particle_weights(KernelShape shape, double width, double radius, double z, const Grid& grid, std::vector<CellWeight>& out);

// The primary fields of one frame (kPrimaryCount × cells). Throws DumpError when a needed column
// is missing (it names the column and the columns present).
std::vector<double> coarse_grain_frame(const Table& particles, const Table* contacts, const CoarseGrainSettings& settings,
                                       FrameStats& stats);

}  // namespace gwflow::cg
