#pragma once
// The steady problem's bed: the half cell between the bed and the first cell centre, shared by the
// residual and the budgets (steady/diagnostics.hpp), so that the budgets' bed terms are the
// residual's own.
#include "gwflow/continuum/closures/restitution.hpp"
#include "gwflow/continuum/model/local_physics.hpp"
#include "gwflow/continuum/model/scene.hpp"

namespace gwflow {

// The half cell between the bed and the first centre. Its coefficients are the means of the
// first cell's and the wall's (αs from the bed-face pressure P_0 and Θ_w), so the bed flux is as
// accurate as an interior face. The wall moves at `wall_velocity` (0 under a chute): the grains
// slip past it at u_w (their velocity there is wall_velocity + u_w), the water sticks to it.
// Plane shear's upper wall is the same half cell seen from the other side: called with the last
// cell, P_N and the upper wall's unknowns, its gradients are (cell − wall)/δ, the upward ones negated.
template <class T>
struct BedHalfCell {
  FaceFlux<T> flux;
  T alpha_w, theta_w, pf_w;
};

template <class T>
BedHalfCell<T> bed_half_cell(const Scene& s, const ClosureParams& cp, const CellState<T>& c, const T& log_p0,
                             const T& u_w, const T& log_theta_w, double delta, double wall_velocity = 0.0) {
  using std::exp;
  BedHalfCell<T> b;
  const double rho = s.grains.density, d = s.grains.diameter;
  b.theta_w = exp(log_theta_w);
  const T eta_w = closures::eta_collision(restitution_of(s, cp, b.theta_w));
  b.alpha_w = solid_fraction(s, log_p0, b.theta_w, eta_w);
  b.pf_w = closures::frictional_pressure(s.closures.frictional_stress, b.alpha_w, s.friction, rho, s.frictional_gravity(), d);
  const T mu_w = closures::collisional_viscosity(s.closures.viscosity, b.alpha_w, b.theta_w, eta_w, rho, d,
                                                  s.closures.radial_distribution);
  const T kappa_w = closures::fluctuation_conductivity(s.closures.conductivity, b.alpha_w, b.theta_w, eta_w, rho, d,
                                                  s.closures.radial_distribution);
  b.flux = face_flux(s, T((c.us - wall_velocity - u_w) / delta), T(0.5 * (c.mu_c + mu_w)), T(0.5 * (c.p_f + b.pf_w)),
                     T(0.5 * (c.alpha_f + 1.0 - b.alpha_w)), T((c.uf - wall_velocity) / delta), T(0.5 * (c.kappa + kappa_w)),
                     T((c.theta - b.theta_w) / delta));
  return b;
}


}  // namespace gwflow
