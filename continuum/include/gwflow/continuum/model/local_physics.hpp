#pragma once
// The model at one point, assembled from the closures: the state of a cell given its unknowns,
// and the fluxes through a face given the states on either side. Templated on the scalar so
// that automatic differentiation (ceres::Jet) gives the exact Jacobian. No grid or solver here:
// the steady 1D solver and the transient one that follows share these.
#include <ceres/jet.h>

#include <cmath>

#include "gwflow/continuum/closures/conductivity.hpp"
#include "gwflow/continuum/closures/dissipation.hpp"
#include "gwflow/continuum/closures/drag.hpp"
#include "gwflow/continuum/closures/fluid_fluctuation.hpp"
#include "gwflow/continuum/closures/frictional_stress.hpp"
#include "gwflow/continuum/closures/granular_pressure.hpp"
#include "gwflow/continuum/closures/restitution.hpp"
#include "gwflow/continuum/closures/viscosity.hpp"
#include "gwflow/continuum/closures/wall.hpp"
#include "gwflow/continuum/model/scene.hpp"

namespace gwflow {

inline double value_of(double x) { return x; }
template <int N>
double value_of(const ceres::Jet<double, N>& x) { return x.a; }

// The closure parameter packs of a scene, built once.
struct ClosureParams {
  closures::RestitutionParams restitution;
  closures::DragParams drag;
  closures::FluidFluctuationParams fluid_fluctuation;
  closures::WallParams wall;
  static ClosureParams of(const Scene& s);
};

// e from Eq. 11 (or e_d), moved by the continuation weight.
template <class T>
T restitution_of(const Scene& s, const ClosureParams& cp, const T& theta) {
  const T e_model = closures::restitution_coefficient(s.closures.restitution, theta, cp.restitution);
  const double w = s.homotopy.restitution_weight;
  return w == 1.0 ? e_model : T((1.0 - w) * cp.restitution.restitution_dry + w * e_model);
}

// p_s = p_s^c + p_s^f (Eqs. 9, 10, 19).
template <class T>
T granular_pressure(const Scene& s, const T& alpha, const T& theta, const T& eta) {
  return closures::collisional_pressure(alpha, theta, eta, s.grains.density, s.closures.radial_distribution) +
         closures::frictional_pressure(s.closures.frictional_stress, alpha, s.friction, s.grains.density,
                                       s.frictional_gravity(), s.grains.diameter);
}

// Solve p_s(αs; Θ, η) = exp(log_pressure) for αs ∈ (0, α_max): p_s is increasing in αs, so the
// root is unique; safeguarded Newton on ln αs against ln p_s (docs/model.md: inverting keeps iterates
// admissible). Returns αs (0 where it underflows).
double solid_fraction_from_log_pressure(const Scene& s, double log_pressure, double theta, double eta);

// The same, differentiable: the root in double, then one implicit-function step in T.
template <class T>
T solid_fraction(const Scene& s, const T& log_pressure, const T& theta, const T& eta) {
  using std::exp;
  using std::log;
  const double a0 = solid_fraction_from_log_pressure(s, value_of(log_pressure), value_of(theta), value_of(eta));
  if constexpr (std::is_same_v<T, double>) {
    return a0;
  } else {
    if (a0 < 1e-280) return exp(log_pressure) / (s.grains.density * theta);  // dilute limit
    using J1 = ceres::Jet<double, 1>;
    const J1 a1(a0, 0);
    const double dlnp_dalpha =
        log(granular_pressure(s, a1, J1(value_of(theta)), J1(value_of(eta)))).v[0];
    const T F = log(granular_pressure(s, T(a0), theta, eta)) - log_pressure;
    return a0 - F / dlnp_dalpha;
  }
}

template <class T>
struct CellState {
  T log_pressure, pressure;  // ln p_s, p_s [Pa] at the cell
  T theta;                   // Θ [m²/s²]
  T restitution, eta;        // e, (1+e)/2
  T alpha, alpha_f;          // αs, αf
  T mu_c, kappa, p_f;        // Eq. 16, Eq. 13, Eq. 19
  T us, uf, slip;            // velocities [m/s], slip = uf − us
  T drag_K;                  // Eq. 6 [kg/(m³ s)]
  T dissipation;             // αs ρs J_s [W/m³] of Eq. 14 (Lun's; dissipation_in_shear gives the row's)
  T gamma;                   // Γ [W/m³]
};

// The rest of a cell's state once αs, Θ, e and the velocities are in: the closures of Eqs. 5–7,
// 13, 14, 16 and 19 at the cell.
template <class T>
void complete_cell_state(const Scene& s, const Terms& terms, const ClosureParams& cp, CellState<T>& c) {
  c.alpha_f = 1.0 - c.alpha;
  const double rho = s.grains.density, d = s.grains.diameter;
  const closures::RadialDistribution& g0 = s.closures.radial_distribution;
  c.mu_c = closures::collisional_viscosity(s.closures.viscosity, c.alpha, c.theta, c.eta, rho, d, g0);
  c.kappa = closures::fluctuation_conductivity(s.closures.conductivity, c.alpha, c.theta, c.eta, rho, d, g0);
  c.p_f = closures::frictional_pressure(s.closures.frictional_stress, c.alpha, s.friction, rho, s.frictional_gravity(), d);
  if (!terms.fluid_phase) c.uf = T(0.0);
  c.slip = terms.fluid_phase ? T(c.uf - c.us) : T(0.0);
  c.dissipation = closures::collisional_dissipation_rate(c.alpha, c.theta, c.eta, rho, d, s.closures.residual_alpha, g0);
  if (terms.drag) {
    const T k_model = closures::drag_function(s.closures.drag, c.alpha, c.slip, cp.drag, s.numerics.drag_switch_width);
    const double w = s.homotopy.drag_weight;
    c.drag_K = w == 1.0 ? k_model
                        : T((1.0 - w) * closures::drag_function(closures::DragModel::blended, c.alpha,
                                                                 c.slip, cp.drag) +
                            w * k_model);
  } else {
    c.drag_K = T(0.0);
  }
  c.gamma = terms.fluid_fluctuation
                ? closures::fluid_fluctuation_exchange(s.closures.fluid_fluctuation, c.alpha, c.theta,
                                                       c.drag_K, c.slip, cp.fluid_fluctuation)
                : T(0.0);
}

// A cell's state from its granular pressure (the steady solver's unknown): αs by inverting p_s.
template <class T>
CellState<T> cell_state(const Scene& s, const Terms& terms, const ClosureParams& cp, const T& log_pressure,
                        const T& us, const T& uf, const T& log_theta) {
  using std::exp;
  CellState<T> c;
  c.log_pressure = log_pressure;
  c.pressure = exp(log_pressure);
  c.theta = exp(log_theta);
  c.restitution = restitution_of(s, cp, c.theta);
  c.eta = closures::eta_collision(c.restitution);
  c.alpha = solid_fraction(s, log_pressure, c.theta, c.eta);
  c.us = us;
  c.uf = uf;
  complete_cell_state(s, terms, cp, c);
  return c;
}

// A cell's state from its solid fraction (the transient solver's unknown): p_s of Eqs. 10 + 19.
template <class T>
CellState<T> cell_state_from_solid_fraction(const Scene& s, const Terms& terms, const ClosureParams& cp,
                                            const T& alpha, const T& us, const T& uf, const T& log_theta) {
  using std::exp;
  using std::log;
  CellState<T> c;
  c.theta = exp(log_theta);
  c.restitution = restitution_of(s, cp, c.theta);
  c.eta = closures::eta_collision(c.restitution);
  c.alpha = alpha;
  c.pressure = granular_pressure(s, alpha, c.theta, c.eta);
  c.log_pressure = log(c.pressure);
  c.us = us;
  c.uf = uf;
  complete_cell_state(s, terms, cp, c);
  return c;
}

// The collisional sink of a cell's Θ row [W/m³] for the cell's shear rate γ̇ (as γ̇²): Lun's αs ρs J_s
// of Eq. 14, or extended kinetic theory's αs ρs J_s/(L/ds) (closures/dissipation.hpp).
template <class T>
T dissipation_in_shear(const Scene& s, const CellState<T>& c, const T& shear_rate_squared) {
  if (s.closures.dissipation == closures::DissipationModel::lun) return c.dissipation;
  return c.dissipation / closures::correlation_length_ratio(c.restitution, c.theta, shear_rate_squared, s.grains.diameter,
                                                            s.closures.correlation_constant);
}

// Lun's bulk viscosity as OpenFOAM's kineticTheoryModel computes it (lambda, times ρs) [Pa s]: the
// OpenFOAM preset adds it to the normal stress and to the production of Θ.
inline double lun_bulk_viscosity(const CellState<double>& c, double grain_density, double grain_diameter,
                                 const closures::RadialDistribution& g0 = {}) {
  const double R = closures::radial_distribution(c.alpha, g0);
  return grain_density * 4.0 / 3.0 * c.alpha * c.alpha * grain_diameter * R * 2.0 * c.eta * std::sqrt(c.theta) /
         std::sqrt(M_PI);
}

// Fluxes through a face in a depth column (x down the slope, z normal; ∂/∂x = 0):
// solid shear stress τ = (μs^c + μs^f) du_s/dz (Eqs. 15, 17), fluid shear stress αf μf du_f/dz
// (Eq. 8), conduction κs dΘ/dz (Eq. 12), and the collisional shear production μs^c (du_s/dz)²
// (the second term of Eq. 12 in simple shear).
template <class T>
struct FaceFlux {
  T solid_stress{0.0}, fluid_stress{0.0}, conduction{0.0}, production{0.0};
};

template <class T>
FaceFlux<T> face_flux(const Scene& s, const T& shear_rate, const T& mu_c, const T& p_f,
                      const T& fluid_fraction, const T& fluid_shear_rate, const T& kappa,
                      const T& theta_gradient) {
  FaceFlux<T> f;
  // The face's αs, for μ(I)'s dilatancy: 1 − the face's αf (the mean of its two sides').
  const T alpha = s.friction.dilatancy ? T(1.0 - fluid_fraction) : T(0.0);
  const T mu_f = closures::frictional_viscosity(s.closures.frictional_stress, p_f, shear_rate, T(0.0), s.friction,
                                                s.numerics.strain_rate_regularisation, s.friction.dilatancy ? &alpha : nullptr);
  f.solid_stress = (mu_c + s.homotopy.yield_weight * mu_f) * shear_rate;
  f.fluid_stress = fluid_fraction * s.fluid_properties.viscosity * fluid_shear_rate;
  f.conduction = kappa * theta_gradient;
  f.production = mu_c * shear_rate * shear_rate;
  return f;
}

}  // namespace gwflow
