#include "gwflow/dem/coupler.hpp"

#include <mpi.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

// LIGGGHTS' C++ classes (libliggghts-dev): the fix whose callback we set, the atom arrays.
#include "atom.h"
#include "fix_external.h"
#include "lammps.h"
#include "modify.h"

namespace gwflow::dem {

namespace {
int fluid_cells(const DemCase& c, double depth) {
  return std::max(4, static_cast<int>(std::ceil(depth / c.diameter * c.fluid_cells_per_diameter)));
}
}  // namespace

FluidCoupler::FluidCoupler(void* liggghts, const DemCase& c, const DemGeometry& g)
    : lmp_(liggghts), case_(c), geometry_(g), fluid_{c.fluid_density, c.fluid_viscosity},
      column_(g.fluid_depth, fluid_cells(c, g.fluid_depth), fluid_, c.gravity, c.slope),
      area_(g.lx * g.ly), slope_(c.slope), dt_(g.timestep * c.coupling_interval) {
  const int n = column_.grid().cells;
  alpha_.assign(n, 0.0);
  source_.assign(n, 0.0);
  local_.assign(2 * n + 1, 0.0);
}

void FluidCoupler::attach(const char* fix_id) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
  const int i = lmp->modify->find_fix(fix_id);
  if (i < 0) throw std::runtime_error(std::string("no fix ") + fix_id + " to couple the fluid through");
  auto* fix = dynamic_cast<LAMMPS_NS::FixExternal*>(lmp->modify->fix[i]);
  if (!fix) throw std::runtime_error(std::string("fix ") + fix_id + " is not a fix external");
  fix->set_callback(&FluidCoupler::callback, this);
}

void FluidCoupler::callback(void* self, std::int64_t, int nlocal, int*, double** x, double** f) {
  static_cast<FluidCoupler*>(self)->couple(nlocal, x, f);
}

void FluidCoupler::couple(int nlocal, double** x, double** fext) {
  const auto start = std::chrono::steady_clock::now();
  auto* atom = static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom;
  double** v = atom->v;
  const double* radius = atom->radius;
  const cg::Grid& grid = column_.grid();
  const int n = grid.cells;
  const double surface = grid.z_hi;
  // fexternal starts uninitialised and keeps the last call's values: every entry is set here.
  for (int i = 0; i < nlocal; ++i) fext[i][0] = fext[i][1] = fext[i][2] = 0.0;

  // Solid fraction on the fluid grid (all particles: the frozen base is porous bed for the fluid).
  std::fill(local_.begin(), local_.end(), 0.0);
  weights_.clear();
  weights_.reserve(static_cast<std::size_t>(nlocal) * 4);
  offset_.assign(static_cast<std::size_t>(nlocal) + 1, 0);
  volume_.resize(static_cast<std::size_t>(nlocal));
  const double per_area = 1.0 / area_;
  for (int i = 0; i < nlocal; ++i) {
    offset_[i] = weights_.size();
    if (x[i][2] < 0.0 || x[i][2] > surface) continue;  // above the water: dry
    // A top hat one diameter wide: on cells of d, cloud-in-cell (the Lucy kernel of radius d made
    // the coupling about a fifth dearer, for a smoother but equally conservative spread).
    cg::particle_weights(cg::KernelShape::heaviside, 0.5 * case_.diameter, radius[i], x[i][2], grid, weights_);
    volume_[i] = 4.0 / 3.0 * M_PI * radius[i] * radius[i] * radius[i];
    const double v_per_area = volume_[i] * per_area;
    for (std::size_t k = offset_[i]; k < weights_.size(); ++k) local_[weights_[k].cell] += v_per_area * weights_[k].weight;
  }
  offset_[nlocal] = weights_.size();
  MPI_Allreduce(local_.data(), alpha_.data(), n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);

  // Drag and buoyancy on each particle; the opposite x-drag is the fluid's source.
  std::fill(local_.begin(), local_.end(), 0.0);
  auto alpha_at = [&](double z) {
    const double s = std::clamp(z / grid.dz() - 0.5, 0.0, n - 1.0);
    const int j = std::min(static_cast<int>(s), n - 2);
    const double w = s - j;
    return (1.0 - w) * alpha_[j] + w * alpha_[j + 1];
  };
  const double normal_gravity = case_.gravity * std::cos(slope_);
  double drag_x = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (offset_[i] == offset_[i + 1]) continue;
    const double z = x[i][2];
    const auto force = particle_fluid_force(volume_[i], 2.0 * radius[i], alpha_at(z), column_.velocity_at(z),
                                            {v[i][0], v[i][1], v[i][2]}, fluid_, normal_gravity);
    for (int d = 0; d < 3; ++d) fext[i][d] = force[d];
    drag_x += force[0];
    const double f_per_area = force[0] * per_area;
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) local_[weights_[k].cell] -= f_per_area * weights_[k].weight;
  }
  local_[n] = drag_x;
  thread_local std::vector<double> global;
  global.assign(n + 1, 0.0);
  MPI_Allreduce(local_.data(), global.data(), n + 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  std::copy(global.begin(), global.begin() + n, source_.begin());
  particle_drag_x_ = global[n];
  fluid_source_x_ = 0.0;
  for (int j = 0; j < n; ++j) fluid_source_x_ += source_[j] * grid.dz() * area_;
  const double scale = std::max(std::abs(particle_drag_x_), 1e-300);
  worst_mismatch_ = std::max(worst_mismatch_, std::abs(particle_drag_x_ + fluid_source_x_) / scale);

  column_.step(dt_, alpha_, source_);
  ++calls_;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gwflow::dem
