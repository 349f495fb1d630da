#include "gwflow/continuum/model/homogeneous_shear.hpp"

#include <cmath>

#include "gwflow/continuum/model/local_physics.hpp"

namespace gwflow {

HomogeneousShear homogeneous_shear(const Scene& s, double solid_fraction, double shear_rate) {
  HomogeneousShear h;
  h.solid_fraction = solid_fraction;
  h.shear_rate = shear_rate;
  if (!(solid_fraction > 0.0 && solid_fraction < s.packing_limit()) || !(shear_rate > 0.0) || !std::isfinite(shear_rate))
    return h;
  const Terms terms = Terms::of(s);
  const ClosureParams cp = ClosureParams::of(s);
  const double rate2 = shear_rate * shear_rate;
  auto state = [&](double log_theta) {
    return cell_state_from_solid_fraction(s, terms, cp, solid_fraction, 0.0, 0.0, log_theta);
  };
  // production − sink at ln Θ: positive below the root, negative above it.
  auto balance = [&](double log_theta) {
    const CellState<double> c = state(log_theta);
    return c.mu_c * rate2 - (dissipation_in_shear(s, c, rate2) - c.gamma);
  };
  // Bracket in units of (ds γ̇)², the Bagnold scale of Θ, then bisect to round-off.
  const double scale = std::log(s.grains.diameter * s.grains.diameter * rate2);
  double lo = scale - 60.0, hi = scale + 20.0;
  if (!(balance(lo) > 0.0) || !(balance(hi) < 0.0)) return h;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, std::abs(lo)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (balance(mid) > 0.0 ? lo : hi) = mid;
  }
  const CellState<double> c = state(0.5 * (lo + hi));
  h.granular_temperature = c.theta;
  h.restitution = c.restitution;
  h.collisional_pressure = c.pressure - c.p_f;
  h.frictional_pressure = c.p_f;
  const double mu_f = closures::frictional_viscosity(s.closures.frictional_stress, c.p_f, shear_rate, 0.0, s.friction,
                                                     s.numerics.strain_rate_regularisation, &solid_fraction);
  h.shear_stress = (c.mu_c + mu_f) * shear_rate;
  const double sink = dissipation_in_shear(s, c, rate2);
  h.correlation_length = sink > 0.0 ? c.dissipation / sink : 1.0;
  h.admissible = true;
  return h;
}

}  // namespace gwflow
