#pragma once
// Smooth replacements for the kinks of the model (docs/model.md, "Numerical pitfalls"): each is C¹ and
// equal to the sharp function outside a blend of stated width, so Newton keeps its quadratic
// convergence and the width can be shown not to matter.
#include <cmath>

namespace gwflow::closures {

// max(x, 0), blended by a quadratic over |x| < width; exact for |x| >= width.
template <class T>
T smooth_ramp(const T& x, double width) {
  if (width <= 0.0) return x > 0.0 ? x : T(0.0);
  if (x >= width) return x;
  if (x <= -width) return T(0.0);
  return (x + width) * (x + width) / (4.0 * width);
}

// clip(x, lo, hi) built from two ramps; exact outside the blends.
template <class T>
T smooth_clip(const T& x, double lo, double hi, double width) {
  return lo + smooth_ramp(T(x - lo), width) - smooth_ramp(T(x - hi), width);
}

// sign(u) for friction that opposes motion; u_ref [m/s] is the width of the transition.
template <class T>
T smooth_sign(const T& u, double u_ref) {
  using std::sqrt;
  return u / sqrt(u * u + u_ref * u_ref);
}

// |u| with a floor that keeps u^p (p < 1) differentiable at u = 0.
template <class T>
T smooth_abs(const T& u, double floor) {
  using std::sqrt;
  return sqrt(u * u + floor * floor);
}

// x^e, by multiplication when e is a small whole number (Table 1's γ1 = 2, γ2 = 5): exact and
// several times cheaper than pow, which dominates the cost of a Jacobian otherwise.
template <class T>
T power(const T& x, double e) {
  using std::pow;
  if (e >= 0.0 && e <= 8.0 && e == static_cast<int>(e)) {
    T r(1.0);
    for (int k = 0; k < static_cast<int>(e); ++k) r = r * x;
    return r;
  }
  return pow(x, e);
}

}  // namespace gwflow::closures
