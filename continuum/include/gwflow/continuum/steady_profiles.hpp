#pragma once
// A steady solution as depth profiles (the io/ Profiles type shared with the coarse-graining):
// z,alpha_s,u_s,u_f,theta,p_s at the cell centres (u_f NaN in a dry scene), the resolved
// parameters as attributes; with closure_fields, also the closures' values at the solution.
#include "gwflow/continuum/steady1d.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow {

Profiles steady_profiles(const SteadyProblem& problem, const Vector& x, bool closure_fields = false);

// The fields a steady solution is compared by.
inline const std::vector<std::string>& steady_fields() {
  static const std::vector<std::string> f{"alpha_s", "u_s", "u_f", "theta"};
  return f;
}

}  // namespace gwflow
