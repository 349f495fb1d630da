#include "steady/starts/column_from_rest.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "gwflow/continuum/steady/diagnostics.hpp"

namespace gwflow::cold_path {

std::string describe_column(const ColumnVerdict& c, int inverted) {
  const double span = c.window_end - c.window_start;
  std::string out;
  if (c.verdict == ColumnMotion::accelerating)
    out = fmt::format("was still gaining speed: its mean u_s went {:.3g} → {:.3g} m/s over its last {:.3g} s", c.first,
                      c.last, span);
  else if (c.verdict == ColumnMotion::unsettled)
    out = fmt::format("had not settled: over its last {:.3g} s its mean u_s ranged {:.3g}–{:.3g} m/s", span, c.lowest,
                      c.highest);
  else if (c.verdict == ColumnMotion::settled)
    out = fmt::format("had settled (its mean u_s within 1 % over its last {:.3g} s)", span);
  else
    out = "ran too briefly to judge";
  if (inverted > 0) out += fmt::format(", {} dense layer(s) of its last state lying on dilute ones", inverted);
  return out;
}

Scene transient_start_scene(const Scene& target) {
  Scene soft = target;
  soft.numerics.strain_rate_regularisation =
      std::max(target.numerics.strain_rate_regularisation, target.transient.strain_rate_regularisation);
  return soft;
}

// From a solution of transient_start_scene(target) in x to the target's, by continuation in the
// yield regularisation (geometric in it).
bool sharpen_regularisation(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                            const ContinuationOptions& copt, std::string& why) {
  const double soft_rate = transient_start_scene(target).numerics.strain_rate_regularisation;
  const double rate = target.numerics.strain_rate_regularisation;
  if (soft_rate > rate) {
    ParameterFamily family{&problem, [&](double m) {
                             Scene s = target;
                             s.numerics.strain_rate_regularisation = soft_rate * std::pow(rate / soft_rate, m);
                             problem.set_scene(s);
                           }};
    ContinuationOptions o = copt;
    o.accept_stagnated_end = true;  // ends at the scene
    const ContinuationReport c = arclength_continuation(family, x, 0.0, 1.0, o);
    report.add_counts(c);
    if (!c.reached) {
      why = "sharpening the yield regularisation from its state failed: " + c.message;
      return false;
    }
  }
  return true;
}

}  // namespace gwflow::cold_path
