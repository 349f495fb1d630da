// solve_steady (docs/solver.md): warm start → the plain Newton of a scene without continuation →
// the grid sequence → the direct path from each easy start in turn → the last starts, in the order
// of cold_path::kLastStarts. Each part is a function of its own below; ColdPath holds what they
// share within one solve.
#include "gwflow/continuum/steady/solve.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "steady/cold_path.hpp"

namespace gwflow {

bool cold_path::accepted_steady_state(const SteadyProblem& problem, const Vector& x, double& residual_norm) {
  Vector r;
  problem.residual(x, r);
  residual_norm = r.cwiseAbs().maxCoeff();
  return r.allFinite() && residual_norm < std::sqrt(problem.scene().numerics.tolerance);
}

namespace {
using cold_path::kLastStarts;
using cold_path::LastStart;
using cold_path::StartContext;
using cold_path::StartOutcome;

// The grid sequence's coarsest level [cells].
constexpr int kCoarsestSequencedGrid = 50;
// The grid sequence hands the path over to the next finer grid at λ = 1.3 (the yield
// regularisation 126× the target's): a sharp yield front does not survive interpolation, and from
// λ = 1.5 on the carried front no longer converges on the rigid Table 1 case; at λ = 1.0 the
// finer grids carry more of the physics half's steps.
constexpr double kGridSequenceHandoff = 1.3;

// Newton from a warm start on the same grid (options.initial). Skips what the scene does not need:
// where the warm start is dilute everywhere (αs below α_min by a margin), Eqs. 18–19 contribute
// nothing, and the solve runs without them (FrictionalStressModel::none). Exact by verification:
// the result must satisfy the full scene's residual to the tolerance, else Newton goes on with the
// frictional terms in. True where the solve is answered (converged, or not and no cold path may
// follow).
bool warm_start(SteadyProblem& problem, const Scene& target, Vector& x, const SolveOptions& options,
                const NewtonOptions& newton, SolveReport& report) {
  Vector trial = *options.initial;
  NewtonOptions warm = newton;
  warm.initial_pseudo_time = 1e4;  // a little pseudo time damps the first steps of a large change
  warm.max_iterations = 40;
  // A state that stagnates below √tolerance is accepted where it stagnates: that is the solver's
  // final acceptance (accepted_steady_state), which a frictional plug's rows meet at their
  // round-off above the tolerance itself.
  warm.stagnation_level = std::sqrt(target.numerics.tolerance);
  auto dilute = [&]() {
    for (const auto& c : problem.cell_states(trial))
      if (!(c.alpha < target.friction.alpha_min - 0.01)) return false;
    return true;
  };
  const bool skip = options.skip_unneeded_closures &&
                    target.closures.frictional_stress != closures::FrictionalStressModel::none && dilute();
  if (skip) {
    Scene kinetic = target;
    kinetic.closures.frictional_stress = closures::FrictionalStressModel::none;
    problem.set_scene(kinetic);
  }
  NewtonReport r = newton_solve(problem, trial, warm);
  report.newton_iterations += r.iterations;
  if (skip) {
    problem.set_scene(target);
    Vector full;
    problem.residual(trial, full);
    // Newton's own acceptance (≤ its tolerance, or its square root after stagnation) is the bar:
    // the full scene's residual must be no larger than what Newton reached without the terms.
    report.frictional_skipped = r.converged && full.allFinite() &&
                                full.cwiseAbs().maxCoeff() <= std::max(target.numerics.tolerance, r.residual_norm);
    if (r.converged && !report.frictional_skipped) {
      r = newton_solve(problem, trial, warm);
      report.newton_iterations += r.iterations;
    }
    if (report.frictional_skipped) r.residual_norm = full.cwiseAbs().maxCoeff();
  }
  if (r.converged) {
    x = trial;
    report.converged = true;
    report.warm_start = true;
    report.residual_norm = r.residual_norm;
    report.message = report.frictional_skipped ? "converged from the warm start (dilute: no frictional closure)"
                                               : "converged from the warm start";
    return true;
  }
  if (!options.cold_path) {
    report.residual_norm = r.residual_norm;
    report.message = "the warm start did not converge: " + r.message;
    return true;
  }
  return false;
}

// The cold path of one solve: the path of scenes (homotopy_scene) — Newton on the easy scene at
// λ = 0, the physics λ: 0 → 1 with a smooth yield regularisation, its sharpening λ: 1 → 2 — from
// each easy start in turn, first on a grid sequence, then on the scene's grid; where every path
// fails, the last starts.
class ColdPath {
 public:
  ColdPath(SteadyProblem& problem, const Scene& target, const SolveOptions& options, const NewtonOptions& newton,
           SolveReport& report)
      : problem_(problem), target_(target), options_(options), newton_(newton), report_(report) {
    copt_.final_tolerance = target.numerics.tolerance;
    copt_.verbose = options.verbose;
    // The easy scene's starts, in the order tried: without the yield stress, then with it; then
    // both with a viscous water (a wet scene only: the same scene otherwise); all of it again from
    // the resolved atmosphere (a dilute scene only: the same start otherwise). A start whose path
    // then fails makes way for the next one (the path differs with the yield weight and the
    // viscosity).
    const bool dilute = target.mean_solid_fraction < target.friction.alpha_min;
    for (bool resolved : {false, true})
      for (bool thick : {false, true})
        for (bool yield : {false, true})
          if ((!resolved || dilute) && (!thick || target.has_fluid())) starts_.push_back({resolved, thick, yield});
  }

  // The physics half of the path on a coarse grid (its cost per step is what N sets), carried to
  // finer grids while the yield regularisation is still smooth, then the sharpening on this grid.
  // True with the solution in x.
  bool grid_sequence(Vector& x) {
    const int cells = problem_.grid().cells();
    if (!target_.numerics.grid_sequencing || cells < 2 * kCoarsestSequencedGrid) return false;
    std::vector<int> levels{cells};
    while (levels.back() / 2 >= kCoarsestSequencedGrid) levels.push_back((levels.back() + 1) / 2);
    std::reverse(levels.begin(), levels.end());
    auto coarse = steady_problem_on(target_, levels.front());
    Vector xc;
    bool ok = easy_start(*coarse, xc, 0) >= 0 && follow(*coarse, xc, 0.0, kGridSequenceHandoff);
    NewtonOptions carry = newton_;
    carry.initial_pseudo_time = 1e4;
    carry.max_iterations = 40;
    for (size_t k = 1; ok && k < levels.size(); ++k) {
      const bool last = k + 1 == levels.size();
      auto owned = last ? nullptr : steady_problem_on(target_, levels[k]);
      SteadyProblem& pk = last ? problem_ : *owned;
      pk.set_scene(homotopy_scene(target_, kGridSequenceHandoff, keep_yield_, viscous_));
      Vector xk = pk.interpolate_from(*coarse, xc);
      const NewtonReport r = newton_solve(pk, xk, carry);
      report_.newton_iterations += r.iterations;
      // Accepted as the solver accepts an end point (accepted_steady_state): on fine grids a
      // frictional plug's rows stagnate at their round-off, above the tolerance (the rigid Table 1
      // case at N = 800: 1e-9 against 1e-10), and the continuation's corrector goes on from there.
      double residual_norm;
      ok = r.converged || cold_path::accepted_steady_state(pk, xk, residual_norm);
      if (ok && last) {
        x = xk;
      } else if (ok) {
        coarse = std::move(owned);
        xc = std::move(xk);
      }
    }
    const bool done = ok && follow(problem_, x, kGridSequenceHandoff, 2.0);
    if (done) report_.message = fmt::format("grid sequence {}", fmt::join(levels, " → "));
    return done;
  }

  // The whole path on this grid from each easy start in turn, then the last starts. A failure
  // reports the path that got furthest (its state, λ and message): the sweep tells an accelerating
  // or jammed flow from a numerical failure by them, and the furthest path has the most of the
  // scene's physics in. True with the solution in x; false where every start failed.
  bool direct_path(Vector& x) {
    report_.path_parameter = NAN;  // where a grid sequence stopped no longer applies
    for (size_t first = 0;;) {
      const int used = easy_start(problem_, x, first);
      if (used < 0) return last_starts(x);
      if (follow(problem_, x, 0.0, 2.0)) {
        report_.message.clear();  // an earlier start's failed path is not what solved it
        return true;
      }
      if (report_.path_parameter >= lambda_failed_) {
        path_failure_ = report_.message;
        x_failed_ = x;
        lambda_failed_ = report_.path_parameter;
      }
      first = static_cast<size_t>(used) + 1;
    }
  }

 private:
  struct EasyStart {
    bool resolved, thick, yield;  // the resolved atmosphere, the viscous water, the yield stress kept
  };

  // Newton on the easy scene from starts_[first…]; the index that converged, or −1.
  int easy_start(SteadyProblem& p, Vector& xp, size_t first) {
    NewtonReport r;
    for (size_t k = first; k < starts_.size(); ++k) {
      keep_yield_ = starts_[k].yield;
      viscous_ = starts_[k].thick;
      xp = p.initial_guess(starts_[k].resolved);
      p.set_scene(homotopy_scene(target_, 0.0, keep_yield_, viscous_));
      r = newton_solve(p, xp, newton_);
      report_.newton_iterations += r.iterations;
      if (r.converged) {
        report_.viscous_start = viscous_;
        report_.resolved_atmosphere = starts_[k].resolved;
        return static_cast<int>(k);
      }
    }
    report_.viscous_start = report_.resolved_atmosphere = false;
    if (!path_failure_.empty()) {
      report_.message = path_failure_;
    } else {
      report_.message = "the easy scene (constant e, blended drag, no sidewall; with and without the yield stress; "
                        "with the water's viscosity and 1000× it; from a settled and a resolved atmosphere) did not "
                        "converge: " +
                        r.message;
      report_.residual_norm = r.residual_norm;
    }
    return -1;
  }

  // Follow the path on problem p from λ = from to λ = to; false (with the message) on failure.
  bool follow(SteadyProblem& p, Vector& xp, double from, double to) {
    ParameterFamily family{&p, [&](double l) { p.set_scene(homotopy_scene(target_, l, keep_yield_, viscous_)); }};
    ContinuationOptions o = copt_;
    o.accept_stagnated_end = to >= 2.0 && &p == &problem_;  // the scene itself, on its grid
    const ContinuationReport c = arclength_continuation(family, xp, from, to, o);
    report_.add_counts(c);
    report_.path_parameter = c.reached ? to : c.last_parameter;
    if (!c.reached)
      report_.message = "continuation to the scene failed: " + c.message +
                        " (the path from the easy scene met a state it cannot pass; a scene that jams or "
                        "stays static — no Θ, no shear — is the usual cause)";
    return c.reached;
  }

  // Where no easy start's path reaches the scene: each last start that applies, in turn. True
  // with the solution in x; false with the whole account in report.message and each start in a
  // clause in report.failed_starts.
  bool last_starts(Vector& x) {
    StartContext context{problem_, target_, options_, newton_, copt_, report_, std::nullopt};
    std::vector<std::pair<const LastStart*, StartOutcome>> failed;
    for (const LastStart& start : kLastStarts) {
      if (!start.applies(context)) continue;
      Vector solved;
      StartOutcome outcome;
      if (start.run(context, solved, outcome)) {
        x = std::move(solved);
        report_.*start.solved_flag = true;
        report_.path_parameter = 2.0;
        report_.viscous_start = report_.resolved_atmosphere = false;
        report_.message = std::move(outcome.solved_by);
        return true;
      }
      failed.emplace_back(&start, std::move(outcome));
    }
    if (!path_failure_.empty()) {
      x = x_failed_;
      report_.path_parameter = lambda_failed_;
      report_.message = path_failure_;
    }
    report_.failed_starts.push_back({"the path from the easy scene", report_.message});
    for (const auto& [start, outcome] : failed) {
      if (outcome.why.empty()) continue;
      report_.message += fmt::format("; {}: {}", start->name, outcome.why);
      report_.failed_starts.push_back({start->name, outcome.why_short.empty() ? outcome.why : outcome.why_short});
    }
    return false;
  }

  SteadyProblem& problem_;
  const Scene& target_;
  const SolveOptions& options_;
  const NewtonOptions& newton_;
  SolveReport& report_;
  ContinuationOptions copt_;
  std::vector<EasyStart> starts_;
  bool keep_yield_ = false, viscous_ = false;  // the easy start the path follows from
  // The furthest path that failed, said when no later start gets further.
  std::string path_failure_;
  Vector x_failed_;
  double lambda_failed_ = -INFINITY;
};
}  // namespace

SolveReport solve_steady(SteadyProblem& problem, Vector& x, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = problem.scene();
  SolveReport report;
  NewtonOptions newton;
  newton.tolerance = target.numerics.tolerance;
  newton.max_iterations = target.numerics.max_iterations;
  newton.verbose = options.verbose;
  auto finish = [&]() {
    problem.set_scene(target);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  };

  if (options.initial && options.initial->size() == problem.size() &&
      warm_start(problem, target, x, options, newton, report))
    return finish();

  if (!target.numerics.continuation) {
    x = problem.initial_guess();
    const NewtonReport r = newton_solve(problem, x, newton);
    report.newton_iterations += r.iterations;
    if (!r.converged) {
      report.message = "Newton did not converge: " + r.message;
      report.residual_norm = r.residual_norm;
      return finish();
    }
  } else {
    ColdPath cold(problem, target, options, newton, report);
    if (!cold.grid_sequence(x) && !cold.direct_path(x)) return finish();
  }
  problem.set_scene(target);
  report.converged = cold_path::accepted_steady_state(problem, x, report.residual_norm);
  if (report.viscous_start) report.message += report.message.empty() ? "from a viscous start" : "; from a viscous start";
  if (report.resolved_atmosphere)
    report.message += report.message.empty() ? "from a resolved atmosphere" : "; from a resolved atmosphere";
  report.message = report.converged ? (report.message.empty() ? "converged" : "converged (" + report.message + ")")
                                    : "final residual above tolerance";
  return finish();
}

}  // namespace gwflow
