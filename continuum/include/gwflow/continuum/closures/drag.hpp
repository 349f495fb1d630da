#pragma once
// Interphase drag, Eqs. 5–7: F = K (U_f − U_s).
//  - `paper`: Eq. 6 as printed. Its dense (Ergun) branch carries 1/αf² and 1/αf where Gidaspow
//    (1994) has 1/αf and 1; the branches do not meet at αs = 0.2 (docs/model.md).
//  - `gidaspow1994`: the textbook form (Ergun 150 αs² μf/(αf ds²) + 1.75 ρf αs |ΔU|/ds).
//  - `blended`: the paper's two branches joined by Huilin & Gidaspow's (2003) weight
//    φ = 1/2 + arctan(262.5 (αs − 0.2))/π, which is smooth across αs = 0.2.
//  - `gidaspow_ergun_wen_yu`: OpenFOAM's GidaspowErgunWenYu as twoPhaseEulerFoam codes it,
//    K = max(αs, 1e-6) · 3/4 C_D Re ρf νf/ds²: for αf ≥ 0.8 Wen & Yu with the Reynolds number
//    αf Re and αf^−2.65, 18 μf αs/ds² (1 + 0.15 (αf Re)^0.687) αf^−2.65 (0.44 above αf Re = 1000);
//    below, Ergun as `gidaspow1994`. Eq. 6 carries αf^−1.65 and Re, not αf Re.
// Eq. 7 (Schiller–Naumann, C_D = 0.44 above Re = 1000) is written as K_dilute =
// 18 μf αs/ds² (1 + 0.15 Re^0.687) αf^−1.65 so that it has its finite Stokes limit as |ΔU| → 0.
#include <cmath>

#include "gwflow/continuum/closures/smooth.hpp"

namespace gwflow::closures {

enum class DragModel { paper, gidaspow1994, blended, gidaspow_ergun_wen_yu };

// OpenFOAM's residualAlpha of the dispersed phase in K = max(αs, residualAlpha) Ki; gwflow foam writes it.
inline constexpr double kOpenFoamDragResidualAlpha = 1e-6;

struct DragParams {
  double fluid_density;    // ρf [kg/m³]
  double fluid_viscosity;  // μf [Pa s]
  double grain_diameter;   // ds [m]
  // Relative half-width of the C¹ switch of Eq. 7 at Re = 1000 (0: sharp, as printed); see
  // schiller_naumann_wake.
  double reynolds_switch_width = 0.0;
};

// |ΔU| below this [m/s] is rounded so that Re^0.687 stays differentiable at zero slip.
inline constexpr double kSlipFloor = 1e-12;

template <class T>
T particle_reynolds_number(const T& slip_speed, const DragParams& p) {
  return p.fluid_density * slip_speed * p.grain_diameter / p.fluid_viscosity;
}

// Eq. 7's wake factor C_D Re/24: 1 + 0.15 Re^0.687 below Re = 1000, 0.44 Re/24 above. The two
// do not meet: at Re = 1000 they are 18.26 and 18.33, so K jumps by 0.4 %. Sharp, a steady state
// that wants a cell on the jump has no discrete solution, and Newton stagnates there (on that one
// cell's Θ and x-momentum rows: deep wet columns whose dilute top slips at Re ≈ 1000 meet it).
// With `width` > 0 the branches are joined by a C¹ smoothstep
// over Re ∈ [1000 (1 − width), 1000 (1 + width)]; outside it Eq. 7 is as printed.
template <class T>
T schiller_naumann_wake(const T& reynolds, double width) {
  using std::pow;
  auto below = [&] { return T(1.0 + 0.15 * pow(reynolds, 0.687)); };
  auto above = [&] { return T(0.44 / 24.0 * reynolds); };
  if (!(width > 0.0)) return reynolds >= 1000.0 ? above() : below();
  const T t = (reynolds - 1000.0 * (1.0 - width)) / (2000.0 * width);
  if (t <= 0.0) return below();
  if (t >= 1.0) return above();
  const T w = t * t * (3.0 - 2.0 * t);
  return (1.0 - w) * below() + w * above();
}

// Eq. 7.
template <class T>
T drag_coefficient_single(const T& reynolds, double width = 0.0) {
  return 24.0 / reynolds * schiller_naumann_wake(reynolds, width);
}

// Eq. 6, αs ≤ 0.2 branch (Wen & Yu).
template <class T>
T drag_dilute(const T& solid_fraction, const T& slip_speed, const DragParams& p) {
  using std::pow;
  const T Re = particle_reynolds_number(slip_speed, p);
  const T fluid_fraction = 1.0 - solid_fraction;
  const T wake = schiller_naumann_wake(Re, p.reynolds_switch_width);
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

// Wen & Yu as OpenFOAM's WenYu::CdRe, in K form.
template <class T>
T drag_dilute_openfoam(const T& solid_fraction, const T& slip_speed, const DragParams& p) {
  using std::pow;
  const T af = 1.0 - solid_fraction;
  const T Res = af * particle_reynolds_number(slip_speed, p);
  T a = solid_fraction;
  if (a < kOpenFoamDragResidualAlpha) a = T(kOpenFoamDragResidualAlpha);
  const T wake = schiller_naumann_wake(Res, p.reynolds_switch_width);
  return 18.0 * p.fluid_viscosity * a / (p.grain_diameter * p.grain_diameter) * wake * pow(af, -2.65);
}

template <class T>
T huilin_gidaspow_weight(const T& solid_fraction) {
  using std::atan;
  return 0.5 + atan(262.5 * (solid_fraction - 0.2)) / M_PI;
}

// The switch at αs = 0.2 of the branched models: 0 (dilute) to 1 (dense). Sharp for width 0, as
// the models are; the cold path's continuation passes a width that it brings to 0 (homotopy_scene):
// a cell whose αs crosses 0.2 makes the residual jump, and Newton stalls on the jump (the erodible
// case with closures.preset = openfoam does at N = 100).
template <class T>
T branch_switch(const T& solid_fraction, double width) {
  if (!(width > 0.0)) return solid_fraction <= 0.2 ? T(0.0) : T(1.0);
  const T t = (solid_fraction - 0.2 + width) / (2.0 * width);
  if (t <= 0.0) return T(0.0);
  if (t >= 1.0) return T(1.0);
  return t * t * (3.0 - 2.0 * t);
}

// K [kg/(m³ s)] of Eq. 5 for the slip speed |U_f − U_s|.
template <class T>
T drag_function(DragModel model, const T& solid_fraction, const T& slip, const DragParams& p,
                double switch_width = 0.0) {
  const T speed = smooth_abs(slip, kSlipFloor);
  // Each branch is evaluated only where its weight is not 0 (the dilute one costs two pow).
  auto branched = [&](auto dilute_k, auto dense_k) {
    const T w = branch_switch(solid_fraction, switch_width);
    if (w == 0.0) return T(dilute_k());
    if (w == 1.0) return T(dense_k());
    return T((1.0 - w) * dilute_k() + w * dense_k());
  };
  auto dense = [&](bool as_printed) { return [&, as_printed] { return drag_dense(solid_fraction, speed, p, as_printed); }; };
  auto dilute = [&] { return drag_dilute(solid_fraction, speed, p); };
  switch (model) {
    case DragModel::paper:
      return branched(dilute, dense(true));
    case DragModel::gidaspow1994:
      return branched(dilute, dense(false));
    case DragModel::gidaspow_ergun_wen_yu:
      // OpenFOAM switches on αf ≥ 0.8 (pos0), the same point as αs ≤ 0.2.
      return branched([&] { return drag_dilute_openfoam(solid_fraction, speed, p); }, dense(false));
    case DragModel::blended: {
      const T w = huilin_gidaspow_weight(solid_fraction);
      return (1.0 - w) * drag_dilute(solid_fraction, speed, p) +
             w * drag_dense(solid_fraction, speed, p, true);
    }
  }
  return T(0.0);
}

}  // namespace gwflow::closures
