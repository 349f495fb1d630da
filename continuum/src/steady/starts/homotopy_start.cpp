// Newton's homotopy from the column's last state (docs/solver.md): Newton's homotopy
// (newton_homotopy) on the transient start's scene, from the state its column from rest stopped
// in, then the sharpening to the scene's regularisation. Where Newton from that state runs into a
// fold of the residual, the homotopy's branch goes round it. It runs after the depth start, so that
// it changes no flow the other starts find. Where it stalls, the corrector stagnates on one row (a
// pressure row near the column's top, where a full Newton step raises the residual and half a step
// lowers it); neither a wider drag switch nor a corrector halving its steps gets past that.
#include <fmt/core.h>

#include "steady/cold_path.hpp"

namespace gwflow::cold_path {

bool homotopy_start_applies(const StartContext& c) { return c.column && c.column->stopped(); }

bool homotopy_start(StartContext& c, Vector& x, StartOutcome& out) {
  x = c.column->stopped_state();
  c.problem.set_scene(transient_start_scene(c.target));
  const ContinuationReport h = newton_homotopy(c.problem, x, c.copt);
  c.report.add_counts(h);
  if (!h.reached) {
    out.why = h.message;
    return false;
  }
  if (!sharpen_regularisation(c.problem, c.target, x, c.report, c.copt, out.why)) return false;
  out.solved_by = fmt::format("by Newton's homotopy from the transient column from rest, stopped at {:.3g} s",
                              c.report.transient_time);
  return true;
}

}  // namespace gwflow::cold_path
