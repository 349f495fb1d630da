#pragma once
// The face values of the transient equations' advective fluxes (docs/solver.md, "The transient
// column"), shared by the depth column's normal faces and the (x, z) model's downslope faces: one
// smooth upwind weight t = tanh(v/v_eps) per face, a C¹ floor of αs for the closures, and a grain
// flux that stops as the giving cell empties.
#include <cmath>

namespace gwflow::smooth_upwind {

// The residual solid fraction under which a cell counts as empty (OpenFOAM's residualAlpha).
constexpr double kResidualFraction = 1e-6;

// The αs the closures and the storage see: a C¹ floor at kResidualFraction, and its slope dα_eff/dαs.
struct Effective {
  double value, slope;
};
inline Effective effective_fraction(double a) {
  const double r = std::sqrt(a * a + 4.0 * kResidualFraction * kResidualFraction);
  return {0.5 * (a + r), 0.5 * (1.0 + a / r)};
}

// How far a cell holds grains to give: α_eff/(α_eff + α_r), 0 where it is empty, 1 where αs ≫ α_r.
inline double holding(double a) {
  const double e = effective_fraction(a).value;
  return e / (e + kResidualFraction);
}

// The smooth upwind weight of a face whose velocity (from the `minus` cell towards the `plus` cell) is v.
inline double weight(double velocity, double width) { return std::tanh(velocity / width); }

// An advected field's face value: (1 − t) × the mean + t × the giving cell's, t = weight(v).
inline double face_value(double t, double minus, double plus) { return 0.5 * (minus + plus) + 0.5 * t * (minus - plus); }

// The grains' solid fraction carried across the face: as face_value, but the mean part is scaled by
// how far both cells hold grains, so the face value vanishes as the giver's αs falls through 0
// (a cell next to a dense one stops giving grains it does not hold); between cells with αs ≫ α_r
// it is face_value's, and so is its slope in v at v = 0.
inline double solid_fraction(double t, double a_minus, double a_plus, double velocity) {
  const double s = std::abs(t);
  const double mean = 0.5 * (a_minus + a_plus) * holding(a_minus) * holding(a_plus);
  return (1.0 - s) * mean + s * (velocity > 0.0 ? a_minus : a_plus);
}

}  // namespace gwflow::smooth_upwind
