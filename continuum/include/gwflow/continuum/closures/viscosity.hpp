#pragma once
// Collisional granular viscosity, Eq. 16 (Lun et al. 1984):
// μs^c = ρs ds √Θ [ 5√π/(96 η(2−η) R) (1 + 8/5 η αs R)(1 + 8/5 η(3η−2) αs R) + 8/(5√π) η αs² R ].
// Its first bracket stays finite as αs → 0 (the dilute kinetic limit); it vanishes with √Θ.
#include <cmath>

#include "gwflow/continuum/closures/radial_distribution.hpp"

namespace gwflow::closures {

template <class T>
T collisional_viscosity(const T& solid_fraction, const T& granular_temperature, const T& eta,
                        double grain_density, double grain_diameter) {
  using std::sqrt;
  const double sqrt_pi = std::sqrt(M_PI);
  const T R = radial_distribution_carnahan_starling(solid_fraction);
  const T aR = solid_fraction * R;
  const T kinetic = 5.0 * sqrt_pi / (96.0 * eta * (2.0 - eta) * R) * (1.0 + 1.6 * eta * aR) *
                    (1.0 + 1.6 * eta * (3.0 * eta - 2.0) * aR);
  const T collisional = 8.0 / (5.0 * sqrt_pi) * eta * solid_fraction * aR;
  return grain_density * grain_diameter * sqrt(granular_temperature) * (kinetic + collisional);
}

}  // namespace gwflow::closures
