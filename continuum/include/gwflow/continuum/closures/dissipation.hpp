#pragma once
// Collisional dissipation per unit mass, Eq. 14: J_s = 48/√π η(1−η) αs R Θ^(3/2) / ds.
// The Θ equation (Eq. 12) takes αs ρs J_s, which is Lun's 12(1−e²) αs² ρs R Θ^(3/2)/(ds √π).
#include <cmath>

#include "gwflow/continuum/closures/radial_distribution.hpp"

namespace gwflow::closures {

template <class T>
T collisional_dissipation(const T& solid_fraction, const T& granular_temperature, const T& eta,
                          double grain_diameter) {
  using std::sqrt;
  const T R = radial_distribution_carnahan_starling(solid_fraction);
  return 48.0 / std::sqrt(M_PI) * eta * (1.0 - eta) * solid_fraction * R * granular_temperature *
         sqrt(granular_temperature) / grain_diameter;
}

// The energy sink αs ρs J_s [W/m³] with OpenFOAM's residual floor (kineticTheory gammaCoeff):
// 12(1−e²) max(αs², α_r) ρs R Θ^(3/2)/(ds √π). α_r = 0 is the paper's αs ρs J_s.
template <class T>
T collisional_dissipation_rate(const T& solid_fraction, const T& granular_temperature, const T& eta,
                               double grain_density, double grain_diameter, double residual_alpha) {
  if (!(residual_alpha > 0.0))
    return solid_fraction * grain_density *
           collisional_dissipation(solid_fraction, granular_temperature, eta, grain_diameter);
  using std::sqrt;
  const T R = radial_distribution_carnahan_starling(solid_fraction);
  T a2 = solid_fraction * solid_fraction;
  if (a2 < residual_alpha) a2 = T(residual_alpha);
  return 48.0 / std::sqrt(M_PI) * eta * (1.0 - eta) * a2 * grain_density * R * granular_temperature *
         sqrt(granular_temperature) / grain_diameter;
}

}  // namespace gwflow::closures
