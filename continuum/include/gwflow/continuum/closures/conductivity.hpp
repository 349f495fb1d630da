#pragma once
// Conductivity of fluctuation energy, Eq. 13 (Lun et al. 1984):
// κs = 75 ρs ds √(πΘ) / (48 η (41−33η) R) [ (1 + 12/5 η αs R)(1 + 12/5 η²(4η−3) αs R)
//      + 64/(25π) (41−33η) η² αs² R² ].
#include <cmath>

#include "gwflow/continuum/closures/radial_distribution.hpp"

namespace gwflow::closures {

template <class T>
T fluctuation_conductivity(const T& solid_fraction, const T& granular_temperature, const T& eta,
                           double grain_density, double grain_diameter) {
  using std::sqrt;
  const T R = radial_distribution_carnahan_starling(solid_fraction);
  const T aR = solid_fraction * R;
  const T a = 41.0 - 33.0 * eta;
  const T bracket = (1.0 + 2.4 * eta * aR) * (1.0 + 2.4 * eta * eta * (4.0 * eta - 3.0) * aR) +
                    64.0 / (25.0 * M_PI) * a * eta * eta * aR * aR;
  return 75.0 * grain_density * grain_diameter * sqrt(M_PI * granular_temperature) /
         (48.0 * eta * a * R) * bracket;
}

}  // namespace gwflow::closures
