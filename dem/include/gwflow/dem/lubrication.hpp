#pragma once
// The squeeze film between two grains (or a grain and a wall) in a viscous fluid: the short-range
// hydrodynamic force the coupled fluid's drag cannot resolve, which damps collisions in a liquid
// (docs/dem.md, "Lubrication"). For a gap h between the surfaces, R* = R1 R2/(R1 + R2) (R for a
// wall) and the relative normal velocity v_n (positive apart):
//   normal      F_n = −6π μf R*² v_n / max(h, h_r)                               for h < h_c,
//   tangential  F_t = −6π μf a [4β(2 + β + 2β²) / (15 (1 + β)³)] ln(a / max(h, h_r)) v_t,
// a the smaller radius and β = a_other / a ≥ 1 (β → ∞ for a wall: 8/15, Goldman, Cox & Brenner
// 1967; β = 1: 1/6, Kim & Karrila's Y^A for equal spheres). h_c is the cut-off (the asymptotic
// forms hold for h ≪ R*; beyond it the fluid's drag takes over); below the roughness h_r the
// asperities touch and the contact model takes over, so the film's resistance stops growing.
// Both are pure functions of the pair, independent of how the pairs are found.
#include <cmath>

namespace gwflow::dem {

struct LubricationParams {
  double viscosity = 1e-3;       // μf [Pa s]
  double cutoff_ratio = 0.1;     // h_c / R*
  double roughness = 1e-3;       // h_r [m]
  bool tangential = false;
};

// The normal resistance c = 6π μf R*² / max(h, h_r) [kg/s], 0 at or beyond h_c = cutoff_ratio R*.
inline double normal_resistance(double reduced_radius, double gap, const LubricationParams& p) {
  if (gap >= p.cutoff_ratio * reduced_radius) return 0.0;
  return 6.0 * M_PI * p.viscosity * reduced_radius * reduced_radius / std::max(gap, p.roughness);
}

// The tangential resistance [kg/s] of the pair with radii a ≤ b (b = ∞ for a wall), 0 beyond h_c.
inline double tangential_resistance(double a, double b, double gap, const LubricationParams& p) {
  const double reduced = std::isinf(b) ? a : a * b / (a + b);
  if (gap >= p.cutoff_ratio * reduced) return 0.0;
  const double shape = std::isinf(b) ? 8.0 / 15.0 : [&] {
    const double beta = b / a;
    return 4.0 * beta * (2.0 + beta + 2.0 * beta * beta) / (15.0 * std::pow(1.0 + beta, 3));
  }();
  return 6.0 * M_PI * p.viscosity * a * shape * std::log(a / std::max(gap, p.roughness));
}

// The force that a resistance c applies over one explicit step of Δt to a pair of reduced mass m*
// moving apart at v: the exact decay of the pair's relative velocity over the step,
//   F = −m* v (1 − exp(−c Δt / m*)) / Δt,
// which is −c v while c Δt / m* ≪ 1 and never reverses the relative motion however stiff the film
// (the explicit force −c v is stable only for c Δt / m* < 2, and the film's c grows as 1/h).
inline double damping_over_step(double resistance, double reduced_mass, double velocity, double dt) {
  const double x = resistance * dt / reduced_mass;
  if (x < 1e-8) return -resistance * velocity;
  return -reduced_mass * velocity * -std::expm1(-x) / dt;
}

}  // namespace gwflow::dem
