// The transient start and the column resumed: the cold path's physical path.
//
// The transient start, the first of the cold path's last starts, once no easy scene converges or
// every path from one fails: the physical path. The transient column from rest (at the transient's
// yield regularisation, where IDA takes sensible steps) runs until it settles, Newton trying from
// its state at 200, 600 and 2000 √(h/g), and with its own step alone every 50 √(h/g) from 100 on
// (within kTransientStartSteps IDA steps in all, and, where they ran out and every other start
// failed, resumed to numerics.column_steps); the state Newton converges from, solved at that
// regularisation, is then sharpened by continuation to the scene's. Deep flows of fine grains take
// that long: on the stress sweep's failures at 200 √(h/g) (h/d ≈ 50–200, u_s ≈ 20–50 m/s) the
// column from rest was still gaining speed, and reached its steady state at 500–1000 √(h/g). A flow
// that still accelerates at the end leaves Newton far from any steady state, and the start fails,
// saying what the column was doing (column_verdict on its mean u_s every 10 √(h/g)) and how many
// dense layers of its last state lie on dilute ones.
#include <fmt/core.h>

#include <algorithm>
#include <exception>

#include "steady/cold_path.hpp"

namespace gwflow::cold_path {

// A dry column that can stand is answered by standing (the sweep calls it static): from rest it
// creeps under the regularised yield stress, at a cost of seconds for no flowing state.
bool transient_start_applies(const StartContext& c) {
  return c.target.numerics.transient_start && !dry_column_stands(c.target) && !(c.target.is_plane_shear() && c.target.shear.pressure_control);
}

namespace {
std::string budget_spent(const Scene& target) {
  return fmt::format(" (numerics.column_steps = {} ran out; a larger one lets the column run on)",
                     target.numerics.column_steps);
}
}  // namespace

bool transient_start(StartContext& c, Vector& x, StartOutcome& out) {
  const Scene& target = c.target;
  bool solved = false;
  try {
    c.column.emplace(c.problem, target, c.newton, c.copt);
    solved = c.column->run(std::min(kTransientStartSteps, target.numerics.column_steps), x, c.report, out.why);
  } catch (const std::exception& e) {
    out.why = std::string("the transient column failed: ") + e.what();
    c.column.reset();
  }
  if (solved) {
    out.solved_by = fmt::format("from the transient column from rest, run for {:.3g} s", c.report.transient_time);
    return true;
  }
  // The transient start had the whole budget: nothing is left to resume.
  if (c.column && c.column->out_of_steps() && target.numerics.column_steps <= kTransientStartSteps)
    out.why += budget_spent(target);
  return false;
}

// Last, the column resumed where its steps ran out: deep wet columns still gaining speed at
// kTransientStartSteps steps reach their steady state later (docs/solver.md). It runs after every
// other start but the coarse and front-following ones, so that the longer column changes no flow
// another start finds.
bool resumed_column_applies(const StartContext& c) {
  return c.column && c.column->out_of_steps() && c.target.numerics.column_steps > kTransientStartSteps;
}

bool resumed_column(StartContext& c, Vector& x, StartOutcome& out) {
  const bool solved = c.column->run(c.target.numerics.column_steps, x, c.report, out.why);
  c.problem.set_scene(c.target);
  if (solved) {
    out.solved_by = fmt::format("from the transient column from rest, resumed past {} IDA steps and run for {:.3g} s",
                                kTransientStartSteps, c.report.transient_time);
    return true;
  }
  if (c.column->out_of_steps()) out.why += budget_spent(c.target);
  return false;
}

}  // namespace gwflow::cold_path
