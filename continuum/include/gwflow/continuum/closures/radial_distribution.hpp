#pragma once
// Radial distribution function at contact, the paper's R (below Eq. 10): Carnahan–Starling,
// R = (2 − αs) / [2 (1 − αs)³]. It is finite at α_max; only αs → 1 makes it diverge.

namespace gwflow::closures {

template <class T>
T radial_distribution_carnahan_starling(const T& solid_fraction) {
  const T one_minus = 1.0 - solid_fraction;
  return (2.0 - solid_fraction) / (2.0 * one_minus * one_minus * one_minus);
}

}  // namespace gwflow::closures
