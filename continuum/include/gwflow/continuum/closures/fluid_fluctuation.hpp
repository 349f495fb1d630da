#pragma once
// Production/dissipation of fluctuation energy by the fluid, Γ of Eq. 12 (second part of Eq. 14):
// Γ = −3 K Θ + 81 αs μf² |ΔU|² / (R ds³ ρs √(πΘ))           (`koch_sangani`, Koch & Sangani 1999)
// The paper prints the second denominator as √π Θ, which is not W/m³ (NOTES.md); it is kept as
// `paper_printed` for comparison only.
#include <cmath>

#include "gwflow/continuum/closures/radial_distribution.hpp"

namespace gwflow::closures {

enum class FluidFluctuationModel { koch_sangani, paper_printed };

struct FluidFluctuationParams {
  double fluid_viscosity;  // μf [Pa s]
  double grain_diameter;   // ds [m]
  double grain_density;    // ρs [kg/m³]
};

template <class T>
T fluid_fluctuation_exchange(FluidFluctuationModel model, const T& solid_fraction,
                             const T& granular_temperature, const T& drag_K, const T& slip,
                             const FluidFluctuationParams& p) {
  using std::sqrt;
  const T R = radial_distribution_carnahan_starling(solid_fraction);
  const double d3 = p.grain_diameter * p.grain_diameter * p.grain_diameter;
  const T numerator = 81.0 * solid_fraction * p.fluid_viscosity * p.fluid_viscosity * slip * slip;
  const T denominator = model == FluidFluctuationModel::koch_sangani
                            ? T(R * d3 * p.grain_density * sqrt(M_PI * granular_temperature))
                            : T(R * d3 * p.grain_density * std::sqrt(M_PI) * granular_temperature);
  return -3.0 * drag_K * granular_temperature + numerator / denominator;
}

}  // namespace gwflow::closures
