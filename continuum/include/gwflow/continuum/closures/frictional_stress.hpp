#pragma once
// Frictional (enduring-contact) stresses, Eqs. 17–19.
//  - `paper`: p_s^f of Eq. 19 and the viscosity of Eq. 18, a Coulomb yield stress p_s^f sin φ in
//    simple shear. Ŝ is regularised as √(Ŝ² + Ŝ_r²) (docs/model.md): below Ŝ_r the static bed creeps
//    with viscosity p_s^f sin φ / Ŝ_r.
//  - `johnson_jackson`: OpenFOAM's JohnsonJackson frictionalStressModel — the same pressure with
//    Fr = η ρs g ds and the denominator floored at alphaDeltaMin, and a viscosity
//    μs^f = (0.5 s) p_s^f sin φ with no shear rate in it (OpenFOAM's form, kept as is).
//  - `none`: no enduring contacts (kinetic theory alone). A user's choice for dilute flows, and
//    what the steady solver selects by itself where the solid fraction stays below α_min, so
//    that a dilute scene spends no time in these closures (solve_steady; exact: p_s^f ≡ 0 there).
#include <cmath>

#include "gwflow/continuum/closures/smooth.hpp"

namespace gwflow::closures {

enum class FrictionalStressModel { paper, johnson_jackson, none };

struct FrictionalParams {
  double alpha_min;            // α_min, loose packing: no frictional pressure below it
  double alpha_max;            // α_max, close packing
  double coefficient;          // η of Eq. 19 (not (1+e)/2); Fr = η ρs g ds
  double exponent_1;           // γ1
  double exponent_2;           // γ2
  double friction_angle;       // φ [rad]
  double alpha_delta_min;      // johnson_jackson only: floor of α_max − αs (OpenFOAM's alphaDeltaMin)
};

// Eq. 19: p_s^f = η ρs g ds (αs − α_min)^γ1 / (α_max − αs)^γ2 for α_min < αs < α_max, else 0.
// γ1 > 1 makes it C¹ at α_min. The distance to α_max is kept ≥ 1e-12 so the pressure stays finite.
template <class T>
T frictional_pressure(FrictionalStressModel model, const T& solid_fraction, const FrictionalParams& f,
                      double grain_density, double gravity, double grain_diameter) {
  using std::pow;
  if (model == FrictionalStressModel::none || !(solid_fraction > f.alpha_min)) return T(0.0);
  const double floor = model == FrictionalStressModel::johnson_jackson ? f.alpha_delta_min : 1e-12;
  T gap = f.alpha_max - solid_fraction;
  if (gap < floor) gap = T(floor);
  return f.coefficient * grain_density * gravity * grain_diameter *
         power(T(solid_fraction - f.alpha_min), f.exponent_1) / power(gap, f.exponent_2);
}

// Eq. 18: μs^f = p_s^f/Ŝ [ √(sin²φ + (∇·U cos²φ /(2Ŝ))²) + ∇·U cos²φ/(2Ŝ) ], Ŝ = √(2 S:S),
// with Ŝ → √(Ŝ² + Ŝ_r²). In simple shear ∇·U = 0 and Ŝ = |du/dz|, so μs^f Ŝ = p_s^f sin φ.
template <class T>
T frictional_viscosity(FrictionalStressModel model, const T& frictional_pressure_value,
                       const T& strain_rate_magnitude, const T& velocity_divergence,
                       const FrictionalParams& f, double strain_rate_regularisation) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (model == FrictionalStressModel::none) return T(0.0);
  const double s = std::sin(f.friction_angle);
  if (model == FrictionalStressModel::johnson_jackson) return 0.5 * frictional_pressure_value * s;
  const double c2 = std::cos(f.friction_angle) * std::cos(f.friction_angle);
  const T S = sqrt(strain_rate_magnitude * strain_rate_magnitude +
                   strain_rate_regularisation * strain_rate_regularisation);
  const T b = velocity_divergence * c2 / (2.0 * S);
  return frictional_pressure_value / S * (sqrt(s * s + b * b) + b);
}

}  // namespace gwflow::closures
