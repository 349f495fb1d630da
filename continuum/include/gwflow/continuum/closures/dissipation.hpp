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

}  // namespace gwflow::closures
