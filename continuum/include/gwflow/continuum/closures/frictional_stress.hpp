#pragma once
// Frictional (enduring-contact) stresses, Eqs. 17–19.
//  - `paper`: p_s^f of Eq. 19 and the viscosity of Eq. 18, a Coulomb yield stress p_s^f sin φ in
//    simple shear. Ŝ is regularised as √(Ŝ² + Ŝ_r²) (docs/model.md): below Ŝ_r the static bed creeps
//    with viscosity p_s^f sin φ / Ŝ_r.
//  - `johnson_jackson`: OpenFOAM's JohnsonJackson frictionalStressModel — the same pressure with
//    Fr = η ρs g ds and the denominator floored at alphaDeltaMin, and a viscosity
//    μs^f = (0.5 s) p_s^f sin φ with no shear rate in it (OpenFOAM's form, kept as is).
//  - `johnson_jackson_schaeffer`: OpenFOAM's JohnsonJacksonSchaeffer — JohnsonJackson's pressure
//    and Schaeffer's (1987) viscosity μs^f = 0.5 p_s^f sin φ / √(tr(D)²/3 − II(D)), which in simple
//    shear is p_s^f sin φ / |du/dz|: a Coulomb yield stress, with Ŝ regularised as for `paper`
//    (OpenFOAM adds 1e-15 to the root instead).
//  - `mu_i`: JohnsonJackson's pressure and the μ(I) rheology (Jop, Forterre & Pouliquen 2006, as
//    SedFoam's MuI): μs^f = μ(I) p_s^f / Ŝ, μ(I) = μ_s + Δμ / (I_0/I + 1), I = Ŝ ds / √(p_s^f/ρs),
//    with μ_s = tan φ (Jop et al.'s tan θ1), Δμ = μ_2 − μ_s and I_0 keys (their glass beads: 0.26,
//    0.279). At I → 0 it is the yield stress p_s^f tan φ; faster, the friction grows to μ_s + Δμ.
//    Optional dilatancy (`closures.dilatancy = pailha_pouliquen`, mu_i only): the friction gains the
//    dilatancy angle of Pailha & Pouliquen (2009), tan ψ = K (αs − α_eq(I)), with Roux & Radjai's
//    (1998) steady-state packing falling with I as SedFoam's MuIdila writes it, α_eq = α_c/(1 + b I);
//    tan ψ is clipped to ±0.5 (SedFoam's bounds; C¹ here). A packing denser than its steady state
//    at that I resists more (it must dilate to shear), a looser one less: what makes dense and loose
//    packings behave differently at the same pressure.
//  - `none`: no enduring contacts (kinetic theory alone). A user's choice for dilute flows, and
//    what the steady solver selects by itself where the solid fraction stays below α_min, so
//    that a dilute scene spends no time in these closures (solve_steady; exact: p_s^f ≡ 0 there).
#include <cmath>
#include <stdexcept>

#include "gwflow/continuum/closures/smooth.hpp"

namespace gwflow::closures {

enum class FrictionalStressModel { paper, johnson_jackson, johnson_jackson_schaeffer, mu_i, none };

struct FrictionalParams {
  double alpha_min;            // α_min, loose packing: no frictional pressure below it
  double alpha_max;            // α_max, close packing
  double coefficient;          // η of Eq. 19 (not (1+e)/2); Fr = η ρs g ds
  double exponent_1;           // γ1
  double exponent_2;           // γ2
  double friction_angle;       // φ [rad]
  double alpha_delta_min;      // OpenFOAM's models: floor of α_max − αs (OpenFOAM's alphaDeltaMin)
  double mu_i_increase = 0.26;     // mu_i: Δμ = μ_2 − μ_s
  double mu_i_reference = 0.279;   // mu_i: I_0
  double grain_density = 0.0;      // mu_i: ρs [kg/m³] of the inertial number
  double grain_diameter = 0.0;     // mu_i: ds [m] of the inertial number
  bool dilatancy = false;          // mu_i: + tan ψ of Pailha & Pouliquen (2009)
  double dilatancy_coefficient = 0.0;  // K of tan ψ = K (αs − α_eq(I))
  double dilatancy_packing = 0.0;      // α_c: α_eq at I → 0
  double dilatancy_rate = 0.31;        // b of α_eq = α_c/(1 + b I) (SedFoam's MuIdila)
};

// The dilatancy angle's tangent, K (αs − α_c/(1 + b I)), clipped C¹ to [−0.5, 0.5].
template <class T>
T dilatancy_tangent(const T& solid_fraction, const T& inertial_number, const FrictionalParams& f) {
  const T raw = f.dilatancy_coefficient * (solid_fraction - f.dilatancy_packing / (1.0 + f.dilatancy_rate * inertial_number));
  return smooth_clip(raw, -0.5, 0.5, 0.05);
}

// The models that take OpenFOAM's JohnsonJackson pressure (its alphaDeltaMin floor).
inline bool johnson_jackson_pressure(FrictionalStressModel model) {
  return model == FrictionalStressModel::johnson_jackson || model == FrictionalStressModel::johnson_jackson_schaeffer ||
         model == FrictionalStressModel::mu_i;
}

// Eq. 19: p_s^f = η ρs g ds (αs − α_min)^γ1 / (α_max − αs)^γ2 for α_min < αs < α_max, else 0.
// γ1 > 1 makes it C¹ at α_min. The distance to α_max is kept ≥ 1e-12 so the pressure stays finite.
template <class T>
T frictional_pressure(FrictionalStressModel model, const T& solid_fraction, const FrictionalParams& f,
                      double grain_density, double gravity, double grain_diameter) {
  using std::pow;
  if (model == FrictionalStressModel::none || !(solid_fraction > f.alpha_min)) return T(0.0);
  const double floor = johnson_jackson_pressure(model) ? f.alpha_delta_min : 1e-12;
  T gap = f.alpha_max - solid_fraction;
  if (gap < floor) gap = T(floor);
  return f.coefficient * grain_density * gravity * grain_diameter *
         power(T(solid_fraction - f.alpha_min), f.exponent_1) / power(gap, f.exponent_2);
}

// Eq. 18: μs^f = p_s^f/Ŝ [ √(sin²φ + (∇·U cos²φ /(2Ŝ))²) + ∇·U cos²φ/(2Ŝ) ], Ŝ = √(2 S:S),
// with Ŝ → √(Ŝ² + Ŝ_r²). In simple shear ∇·U = 0 and Ŝ = |du/dz|, so μs^f Ŝ = p_s^f sin φ.
// `solid_fraction`: the αs where it acts, which only μ(I)'s dilatancy takes (null: none given,
// refused where the dilatancy needs it).
template <class T>
T frictional_viscosity(FrictionalStressModel model, const T& frictional_pressure_value,
                       const T& strain_rate_magnitude, const T& velocity_divergence,
                       const FrictionalParams& f, double strain_rate_regularisation, const T* solid_fraction) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (model == FrictionalStressModel::none) return T(0.0);
  const double s = std::sin(f.friction_angle);
  if (model == FrictionalStressModel::johnson_jackson) return 0.5 * frictional_pressure_value * s;
  const T S = sqrt(strain_rate_magnitude * strain_rate_magnitude +
                   strain_rate_regularisation * strain_rate_regularisation);
  if (model == FrictionalStressModel::johnson_jackson_schaeffer) return frictional_pressure_value * s / S;
  if (model == FrictionalStressModel::mu_i) {
    if (!(frictional_pressure_value > 0.0)) return T(0.0);  // p_s^f μ(I) → 0, and √p_s^f has no slope at 0
    // μ(I) = μ_s + Δμ I/(I_0 + I) with I = Ŝ ds √ρs / √p: no division by p.
    const T a = S * f.grain_diameter * std::sqrt(f.grain_density);
    T mu = std::tan(f.friction_angle) + f.mu_i_increase * a / (f.mu_i_reference * sqrt(frictional_pressure_value) + a);
    if (f.dilatancy) {
      if (!solid_fraction) throw std::logic_error("frictional_viscosity: μ(I)'s dilatancy needs the solid fraction");
      mu += dilatancy_tangent(*solid_fraction, T(a / sqrt(frictional_pressure_value)), f);
    }
    return mu * frictional_pressure_value / S;
  }
  const double c2 = std::cos(f.friction_angle) * std::cos(f.friction_angle);
  const T b = velocity_divergence * c2 / (2.0 * S);
  return frictional_pressure_value / S * (sqrt(s * s + b * b) + b);
}

// The same where no solid fraction is at hand (every model but μ(I) with dilatancy).
template <class T>
T frictional_viscosity(FrictionalStressModel model, const T& frictional_pressure_value,
                       const T& strain_rate_magnitude, const T& velocity_divergence,
                       const FrictionalParams& f, double strain_rate_regularisation) {
  return frictional_viscosity(model, frictional_pressure_value, strain_rate_magnitude, velocity_divergence, f,
                              strain_rate_regularisation, static_cast<const T*>(nullptr));
}

}  // namespace gwflow::closures
