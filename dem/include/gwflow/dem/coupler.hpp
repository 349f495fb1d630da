#pragma once
// The two-way coupling of LIGGGHTS grains with the 1D fluid column, through LIGGGHTS'
// `fix external pf/callback`: every step, after the contact forces, the callback spreads αs onto
// the fluid grid (all ranks, summed with MPI), gives each particle its drag and buoyancy
// (fluid_coupling.hpp), spreads the opposite x-drag back as the fluid's source and advances the
// fluid by the same time. Every `fluid.coupling_interval` steps: LIGGGHTS applies the forces of
// the last call on each step in between, and the fluid steps over the whole interval with the
// opposite source, so the exchanged momentum still balances exactly.
#include <cstdint>
#include <vector>

#include "gwflow/dem/dem_case.hpp"
#include "gwflow/dem/fluid_coupling.hpp"

namespace gwflow::dem {

class FluidCoupler {
 public:
  FluidCoupler(void* liggghts, const DemCase& c, const DemGeometry& g);
  // Finds `fix <fix_id> all external pf/callback 1 1` (already defined) and hooks the callback.
  void attach(const char* fix_id);

  const FluidColumn& column() const { return column_; }
  const std::vector<double>& solid_fraction() const { return alpha_; }
  // The last coupling's x-source of the water [N/m³]: minus the drag on the grains per unit volume.
  const std::vector<double>& fluid_source() const { return source_; }
  // Of the last step, summed over ranks: x-momentum given to the particles and taken from the fluid
  // by the drag [N], and their largest mismatch over all steps so far, relative to the drag.
  double particle_drag_x() const { return particle_drag_x_; }
  double fluid_source_x() const { return fluid_source_x_; }
  double worst_mismatch() const { return worst_mismatch_; }
  double seconds() const { return seconds_; }  // wall time spent in the coupling
  long calls() const { return calls_; }

 private:
  static void callback(void* self, std::int64_t step, int nlocal, int* tag, double** x, double** f);
  void couple(int nlocal, double** x, double** f);

  void* lmp_;
  DemCase case_;
  DemGeometry geometry_;
  FluidProperties fluid_;
  FluidColumn column_;
  double area_, slope_, dt_;  // dt_: the coupling interval [s]
  std::vector<double> alpha_, source_, local_;
  std::vector<cg::CellWeight> weights_;
  std::vector<std::size_t> offset_;
  std::vector<double> volume_;
  double particle_drag_x_ = 0.0, fluid_source_x_ = 0.0, worst_mismatch_ = 0.0, seconds_ = 0.0;
  long calls_ = 0;
};

}  // namespace gwflow::dem
