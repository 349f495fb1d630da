#pragma once
// The transient start's column from rest (docs/solver.md, "The transient start"): the transient
// column at the transient's yield regularisation, run on from rest in stretches, with Newton tried
// from its state as it goes; kept between its runs, so that the starts after the transient start
// take it up where it stopped.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "gwflow/continuum/numerics/nonlinear.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/transient/column.hpp"

namespace gwflow::cold_path {

// The scene the transient start solves: the target at the transient's yield regularisation.
Scene transient_start_scene(const Scene& target);

// From a solution of transient_start_scene(target) in x to the target's, by continuation in the
// yield regularisation (geometric in it).
bool sharpen_regularisation(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                            const ContinuationOptions& copt, std::string& why);

// What a column from rest was doing where it stopped, in a clause for a failure's message.
std::string describe_column(const ColumnVerdict& c, int inverted);


// The transient start's column from rest, kept between its runs: where IDA's steps ran out, the
// cold path runs it on with a larger budget after every other start has failed, so that the
// longer column changes no flow another start finds.
class ColumnFromRest {
 public:
  ColumnFromRest(SteadyProblem& problem, const Scene& target, const NewtonOptions& newton,
                 const ContinuationOptions& copt)
      : problem_(problem),
        target_(target),
        soft_(transient_start_scene(target)),
        newton_(newton),
        copt_(copt),
        T_(std::sqrt(target.depth / target.gravity)),
        tp_(soft_, problem.grid()),
        y_(tp_.state_at_rest(tp_.rest_temperature())) {}

  // Runs the column on until it has taken max_steps IDA steps in all (or reached its last
  // checkpoint); true with the steady state, sharpened to the target's regularisation, in x.
  bool run(long max_steps, Vector& x, SolveReport& report, std::string& why) {
    stopped_ = out_of_steps_ = false;
    try {
      if (!integrate(max_steps, x, report, why)) return false;
    } catch (const std::exception& e) {
      why = std::string("the transient column failed: ") + e.what();
      return false;
    }
    return sharpen_regularisation(problem_, target_, x, report, copt_, why);
  }
  // The last run ended in a state Newton did not converge from (at its last checkpoint, or where
  // IDA stopped), not on an error.
  bool stopped() const { return stopped_; }
  // … and it stopped because its steps ran out.
  bool out_of_steps() const { return out_of_steps_; }
  // Where the column stopped, as a steady state of transient_start_scene(target).
  Vector stopped_state() {
    problem_.set_scene(soft_);
    return tp_.to_steady(problem_, y_.data());
  }

 private:
  static constexpr double kCheckpoints[] = {200.0, 600.0, 2000.0};  // [√(h/g)]
  static constexpr double kFirstTry = 100.0, kTryEvery = 50.0;       // [√(h/g)]

  // Newton first as from a warm start (Δτ = 1e4: Newton's own step from the first iteration):
  // from a column that has settled the pseudo-transient's small first Δτ can walk away from the
  // steady state (from a scaled residual of 1e-6 to order 1); then the pseudo-transient, which
  // converges from states further off.
  NewtonReport newton_from(const double* state, bool direct_only, Vector& x, SolveReport& report) {
    problem_.set_scene(soft_);
    NewtonOptions direct = newton_;
    direct.initial_pseudo_time = 1e4;
    direct.max_iterations = std::min(newton_.max_iterations, 40);
    NewtonReport r;
    for (const NewtonOptions* n : std::initializer_list<const NewtonOptions*>{&direct, &newton_}) {
      if (direct_only && n == &newton_) break;
      x = tp_.to_steady(problem_, state);
      r = newton_solve(problem_, x, *n);
      report.newton_iterations += r.iterations;
      if (r.converged) break;
    }
    return r;
  }

  bool integrate(long max_steps, Vector& x, SolveReport& report, std::string& why) {
    for (; checkpoint_ < std::size(kCheckpoints); ++checkpoint_) {
      // Each stretch starts IDA afresh from the last state: IDACalcIC re-solves its algebraic
      // unknowns, which are consistent already.
      TransientOptions o;
      o.until = kCheckpoints[checkpoint_] * T_ - t_;
      o.output_interval = o.until;
      o.tolerance = 1e-6;
      o.steady_tolerance = 1e-6;
      o.max_steps = max_steps - steps_;
      // Between the checkpoints, Newton's own step is tried from the column as it goes, every
      // kTryEvery √(h/g): a column that wanders about its steady state passes near it at times no
      // fixed checkpoint hits, and which ones do is at the mercy of the trajectory's round-off.
      o.on_step = [&, t0 = t_](double ts, const double* ys) {
        const double now = t0 + ts;
        // The column's mean u_s every 10 √(h/g), for what it was doing where it stopped.
        if (samples_.empty() || now >= samples_.back().first + 10.0 * T_)
          samples_.emplace_back(now, history_of(tp_, ts, ys).mean_solid_velocity);
        if (now >= next_try_ * T_) {
          next_try_ = std::floor(now / T_ / kTryEvery) * kTryEvery + kTryEvery;
          if (newton_from(ys, true, x, report).converged) return false;  // x holds the solution
        }
        return true;
      };
      const TransientReport tr = integrate_transient(tp_, y_, o);
      t_ += tr.end_time;
      steps_ += tr.steps;
      report.transient_time = t_;
      if (tr.stopped_by_observer) return true;
      if (!y_.allFinite()) {
        why = "the column's state is not finite: " + tr.message;
        return false;
      }
      const bool last = !tr.completed || tr.reached_steady || checkpoint_ + 1 == std::size(kCheckpoints);
      const NewtonReport r = newton_from(y_.data(), false, x, report);
      if (r.converged) return true;
      if (last) {
        stopped_ = true;
        out_of_steps_ = !tr.completed && steps_ >= max_steps;
        const std::string stopped =
            !tr.completed
                ? fmt::format(" (where it stopped: {})",
                              out_of_steps_ ? fmt::format("after {} IDA steps", max_steps) : tr.message)
                : "";
        const ColumnVerdict verdict = column_verdict(samples_);
        std::vector<double> alpha;
        for (const auto& c : tp_.cell_states(y_.data())) alpha.push_back(c.alpha);
        report.transient_column = verdict.verdict;
        report.transient_inverted_layers = inverted_layers(alpha);
        why = fmt::format("Newton from its state at t = {:.3g} s{} did not converge ({}); the column {}", t_, stopped,
                          r.message, describe_column(verdict, report.transient_inverted_layers));
        return false;
      }
    }
    why = "the column has run to its last checkpoint";
    return false;
  }

  SteadyProblem& problem_;
  const Scene target_, soft_;
  const NewtonOptions newton_;
  const ContinuationOptions copt_;
  const double T_;  // √(h/g) [s]
  TransientProblem tp_;
  Vector y_;
  long steps_ = 0;
  double t_ = 0.0;
  size_t checkpoint_ = 0;
  double next_try_ = kFirstTry;  // [√(h/g)]
  std::vector<std::pair<double, double>> samples_;  // (t, mean u_s)
  bool stopped_ = false, out_of_steps_ = false;
};

}  // namespace gwflow::cold_path
