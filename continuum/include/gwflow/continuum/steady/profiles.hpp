#pragma once
// A steady solution as depth profiles (the io/ Profiles type shared with the coarse-graining):
// z,alpha_s,u_s,u_f,theta,p_s at the cell centres (u_f NaN in a dry scene), the resolved
// parameters as attributes; with closure_fields, also the closures' values at the solution.
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow {

Profiles steady_profiles(const SteadyProblem& problem, const Vector& x, bool closure_fields = false);

// The fields a steady solution is compared by.
inline const std::vector<std::string>& steady_fields() {
  static const std::vector<std::string> f{"alpha_s", "u_s", "u_f", "theta"};
  return f;
}

// A steady flow carried to another grid (carry_to_grid: the same branch) and what changed: the
// grid's error estimate for that flow (`gwflow solve --grid-check`, `gwflow sweep --grid-check`).
// In the second-order scheme's asymptotic range the change on 2N cells is ¾ of the N flow's own
// error, and the change on N/2 four times that.
struct GridCheck {
  int cells = 0;
  bool converged = false;
  std::string message;                // carry_to_grid's
  double surface_solid_velocity = NAN;  // on `cells` [m/s]
  double relative_change = NAN;       // |Δu_s| over the larger of the two surface velocities
  double profile_relative_change = NAN;  // the worst of steady_fields() by relative RMS, on x's depths
  std::string profile_worst_field;
  double wall_seconds = 0.0;
};
GridCheck check_on_grid(const SteadyProblem& problem, const Vector& x, int cells, bool verbose = false);

}  // namespace gwflow
