#pragma once
// Interphase drag, Eqs. 5–7: F = K (U_f − U_s).
//  - `paper`: Eq. 6 as printed. Its dense (Ergun) branch carries 1/αf² and 1/αf where Gidaspow
//    (1994) has 1/αf and 1; the branches do not meet at αs = 0.2 (NOTES.md).
//  - `gidaspow1994`: the textbook form (Ergun 150 αs² μf/(αf ds²) + 1.75 ρf αs |ΔU|/ds).
//  - `blended`: the paper's two branches joined by Huilin & Gidaspow's (2003) weight
//    φ = 1/2 + arctan(262.5 (αs − 0.2))/π, which is smooth across αs = 0.2.
// Eq. 7 (Schiller–Naumann, C_D = 0.44 above Re = 1000) is written as K_dilute =
// 18 μf αs/ds² (1 + 0.15 Re^0.687) αf^−1.65 so that it has its finite Stokes limit as |ΔU| → 0.
#include <cmath>

#include "gwflow/continuum/closures/smooth.hpp"

namespace gwflow::closures {

enum class DragModel { paper, gidaspow1994, blended };

struct DragParams {
  double fluid_density;    // ρf [kg/m³]
  double fluid_viscosity;  // μf [Pa s]
  double grain_diameter;   // ds [m]
};

// |ΔU| below this [m/s] is rounded so that Re^0.687 stays differentiable at zero slip.
inline constexpr double kSlipFloor = 1e-12;

template <class T>
T particle_reynolds_number(const T& slip_speed, const DragParams& p) {
  return p.fluid_density * slip_speed * p.grain_diameter / p.fluid_viscosity;
}

// Eq. 7.
template <class T>
T drag_coefficient_single(const T& reynolds) {
  using std::pow;
  if (reynolds >= 1000.0) return T(0.44);
  return 24.0 / reynolds * (1.0 + 0.15 * pow(reynolds, 0.687));
}

// Eq. 6, αs ≤ 0.2 branch (Wen & Yu).
template <class T>
T drag_dilute(const T& solid_fraction, const T& slip_speed, const DragParams& p) {
  using std::pow;
  const T Re = particle_reynolds_number(slip_speed, p);
  const T fluid_fraction = 1.0 - solid_fraction;
  const T wake = Re >= 1000.0 ? T(0.44 * Re / 24.0) : T(1.0 + 0.15 * pow(Re, 0.687));
  return 18.0 * p.fluid_viscosity * solid_fraction / (p.grain_diameter * p.grain_diameter) * wake *
         pow(fluid_fraction, -1.65);
}

// Eq. 6, αs > 0.2 branch (Ergun), as printed (`paper`) or as in Gidaspow (1994).
template <class T>
T drag_dense(const T& solid_fraction, const T& slip_speed, const DragParams& p, bool as_printed) {
  const T af = 1.0 - solid_fraction;
  const double d = p.grain_diameter;
  const T viscous = 150.0 * solid_fraction * solid_fraction * p.fluid_viscosity / (af * d * d);
  const T inertial = 1.75 * p.fluid_density * solid_fraction * slip_speed / d;
  return as_printed ? T((viscous + inertial) / af) : T(viscous + inertial);
}

template <class T>
T huilin_gidaspow_weight(const T& solid_fraction) {
  using std::atan;
  return 0.5 + atan(262.5 * (solid_fraction - 0.2)) / M_PI;
}

// K [kg/(m³ s)] of Eq. 5 for the slip speed |U_f − U_s|.
template <class T>
T drag_function(DragModel model, const T& solid_fraction, const T& slip, const DragParams& p) {
  const T speed = smooth_abs(slip, kSlipFloor);
  switch (model) {
    case DragModel::paper:
      return solid_fraction <= 0.2 ? drag_dilute(solid_fraction, speed, p)
                                   : drag_dense(solid_fraction, speed, p, true);
    case DragModel::gidaspow1994:
      return solid_fraction <= 0.2 ? drag_dilute(solid_fraction, speed, p)
                                   : drag_dense(solid_fraction, speed, p, false);
    case DragModel::blended: {
      const T w = huilin_gidaspow_weight(solid_fraction);
      return (1.0 - w) * drag_dilute(solid_fraction, speed, p) +
             w * drag_dense(solid_fraction, speed, p, true);
    }
  }
  return T(0.0);
}

}  // namespace gwflow::closures
