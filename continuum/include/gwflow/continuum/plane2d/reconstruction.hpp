#pragma once
// The face values of the (x, z) model's downslope advective fluxes (docs/plane2d.md, "The
// downslope scheme"). The flux through the face between columns i and i+1 takes a state on each
// side of it, blended by the smooth upwind weight of transient/smooth_upwind.hpp:
//   - upwind: each side's own column value, q_L = q_i, q_R = q_i+1 (first order: its error is a
//     diffusion u Δx/2, which damps a wave of wavenumber k at k² u Δx/2);
//   - van_albada: a limited linear reconstruction from the columns either side,
//     q_L = q_i + ½ s(q_i − q_i−1, q_i+1 − q_i), q_R = q_i+1 − ½ s(q_i+1 − q_i, q_i+2 − q_i+1),
//     with van Albada's smooth slope (van Albada, van Leer & Roberts 1982)
//     s(a, b) = (a b (a + b) + ε² (a + b)) / (a² + b² + 2ε²):
//     the mean of the two differences where they are below ε or equal (second order: Fromm's
//     scheme for small smooth perturbations, so the box's linear waves are second order), and
//     limited towards the smaller one where they differ beyond ε (a steep front keeps no
//     overshoot to speak of). It is C^∞, so Newton and the linearisation see smooth rows.
namespace gwflow::reconstruction {

// Van Albada's limited slope from a cell's backward and forward differences; ε > 0.
inline double van_albada_slope(double backward, double forward, double epsilon) {
  const double e2 = epsilon * epsilon;
  return (backward * forward + e2) * (backward + forward) / (backward * backward + forward * forward + 2.0 * e2);
}

// The state at the face of cell `near` towards cell `across`, from `far` beyond `near`:
// near + ½ s(near − far, across − near).
inline double face_state(double far, double near, double across, double epsilon) {
  return near + 0.5 * van_albada_slope(near - far, across - near, epsilon);
}

// ε per field, relative to its scale (αs: 1; velocities: √(g h); Θ: the face's mean): differences
// per column below it are not limited. A small wave's differences lie there, so its rows are the
// unlimited scheme's; with ε at a wave's own difference per column the limiter's curvature sits
// where Newton works and costs it iterations (docs/plane2d.md).
constexpr double kLimiterThreshold = 1e-2;

}  // namespace gwflow::reconstruction
