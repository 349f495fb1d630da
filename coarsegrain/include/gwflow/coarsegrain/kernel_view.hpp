#pragma once
// The continuum's profiles as coarse-graining would see them: each field convolved in z with the
// kernel that made the coarse-grained data, so that a model and a DEM profile are compared like
// with like. A coarse-grained field at z is a kernel average of particle data (Goldhirsch 2010;
// Weinhart et al. 2012); near the granular surface or the bed, where a field varies over less than
// the kernel's width, the point field of the continuum differs from it by the kernel alone (a
// Gaussian of σ = ds spreads a sharp surface over ±2 ds).
//
// With φ the kernel and the model's column [0, h] (no grains outside it):
//   αs          → φ * αs                    (the volume fraction, as the cg sums particle volumes)
//   p_s         → φ * p_s                   (a stress, as the cg spreads forces)
//   u_s, theta  → φ * (αs f) / φ * αs       (mass-weighted, as the cg's velocity and its Θ — the
//                                            kinetic stress about the mean at each particle — are)
// Every other column (u_f: the DEM's fluid is not coarse-grained from particles) is kept as is.
// The model's values are cell averages: the convolution of each cell is exact, a difference of
// the kernel's cumulative Φ. The cg's own cell averaging (cells of ~ds/4) is not repeated.
#include <string>
#include <vector>

#include "gwflow/coarsegrain/kernels.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow::cg {

struct KernelSpec {
  KernelShape shape = KernelShape::gauss;
  double width = 0.0;  // [m], as the cg reads it (Gaussian: standard deviation)
};
// "gauss:0.002" (shape:width in m); the shapes that have a width (gauss, lucy, heaviside).
KernelSpec parse_kernel_spec(const std::string& text);

// The kernel's weights for profiles on cell centres `z` over [0, h] (the solver's profiles),
// built once: a fit applies them at every evaluation on the same grid.
class KernelView {
 public:
  KernelView(std::vector<double> z, const KernelSpec& kernel);
  const std::vector<double>& z() const { return z_; }
  Profiles apply(const Profiles& model) const;  // model.z must be z()

 private:
  std::vector<double> z_;
  std::vector<std::vector<double>> weights_;  // [j][i]: ∫ over cell i of φ(z_j − z') dz'
  std::string label_;
};

// One-off: `model` on cell centres over [0, h]; returns the same depths.
Profiles as_coarse_grained(const Profiles& model, const KernelSpec& kernel);

}  // namespace gwflow::cg
