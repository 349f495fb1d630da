#include "gwflow/continuum/numerics/nonlinear.hpp"
#include "gwflow/continuum/numerics/sparse_assembly.hpp"
#include "gwflow/continuum/numerics/sparse_lu.hpp"
#include "gwflow/io/heartbeat.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <utility>
#include <limits>

namespace gwflow {
namespace {

double max_abs(const Vector& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

bool all_finite(const Vector& v) { return v.allFinite(); }

SparseMatrix add_to_diagonal(const SparseMatrix& J, const Vector& mass, double shift) {
  SparseMatrix A = J;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() == it.col()) it.valueRef() += shift * mass[it.row()];
  return A;
}

}  // namespace

NewtonReport newton_solve(const NonlinearProblem& problem, Vector& x, const NewtonOptions& options) {
  NewtonReport report;
  const int n = problem.size();
  Vector r(n), r_trial(n), x_trial(n);
  SparseMatrix J;
  SparseLU linear;
  problem.residual(x, r);
  if (!all_finite(r)) {
    report.message = "the residual of the initial state is not finite";
    return report;
  }
  double merit = r.norm();
  const Vector mass = problem.pseudo_time_mass();
  double pseudo_time = options.initial_pseudo_time > 0 ? options.initial_pseudo_time : INFINITY;
  for (int it = 0; it < options.max_iterations; ++it) {
    report.residual_norm = max_abs(r);
    report.iterations = it;
    heartbeat({"Newton", it, "|r|", report.residual_norm});
    if (report.residual_norm < options.tolerance) {
      report.converged = true;
      report.message = "converged";
      return report;
    }
    problem.jacobian(x, r, J);
    const bool transient = std::isfinite(pseudo_time);
    const SparseMatrix A = transient ? add_to_diagonal(J, mass, 1.0 / pseudo_time) : J;
    ++report.factorizations;
    Vector dx;
    if (linear.factorize(A)) dx = -linear.solve(r);
    if (dx.size() != n || !all_finite(dx)) {
      pseudo_time = std::isfinite(pseudo_time) ? pseudo_time * 0.1 : 1.0;
      continue;
    }
    dx *= problem.step_limit(x, dx);
    // A full Newton step below round-off of the state: the residual left is the round-off of
    // the stiffest rows (a frictional plug), not an error Newton can remove.
    if (!transient && report.residual_norm < std::sqrt(options.tolerance) &&
        dx.cwiseAbs().maxCoeff() < 1e-13 * (1.0 + x.cwiseAbs().maxCoeff())) {
      report.converged = true;
      report.message = "converged (step below round-off)";
      if (options.verbose) {
        Eigen::Index worst = 0;
        r.cwiseAbs().maxCoeff(&worst);
        fmt::print(stderr, "newton {:3d}: |r|_max {:.3e} (row {}) is round-off: the full Newton step is {:.1e}\n", it,
                   report.residual_norm, worst, dx.cwiseAbs().maxCoeff());
      }
      return report;
    }
    bool accepted = false;
    double t = 1.0;
    for (int k = 0; k < 10; ++k, t *= 0.5) {
      x_trial = x + t * dx;
      problem.residual(x_trial, r_trial);
      const double m = all_finite(r_trial) ? r_trial.norm() : INFINITY;
      // While pseudo time is finite the step follows the pseudo dynamics, which need not
      // decrease |r| every step (a safeguard bounds the growth); as plain Newton it must.
      if (transient ? m <= 3.0 * merit : m <= (1.0 - 1e-4 * t) * merit) {
        accepted = true;
        // Switched evolution relaxation: the pseudo time grows as the residual falls.
        // Below the stagnation level the pseudo time is dropped: plain Newton converges there
        // quadratically, where a pseudo time still growing by 10× a step takes iterations to.
        if (std::isfinite(pseudo_time)) {
          pseudo_time *= std::clamp(1.5 * merit / m, 0.2, 10.0);
          if (pseudo_time > 1e8 || r_trial.cwiseAbs().maxCoeff() < options.stagnation_level) pseudo_time = INFINITY;
        }
        x.swap(x_trial);
        r.swap(r_trial);
        merit = m;
        break;
      }
    }
    // A plain Newton step whose full length does not lower |r| (the line search had to shorten
    // or refuse it) from below the stagnation level: |r| has met a floor Newton cannot get under
    // (a frictional plug's round-off), and the state is accepted there.
    if (!transient && t < 1.0 && max_abs(r) < options.stagnation_level) {
      report.converged = true;
      report.residual_norm = max_abs(r);
      report.iterations = it + 1;
      report.message = fmt::format("converged (stagnated at a scaled residual of {:.3g})", report.residual_norm);
      if (options.verbose) fmt::print(stderr, "newton {:3d}: |r|_max {:.3e}: stagnated\n", it, report.residual_norm);
      return report;
    }
    if (options.verbose)
    {
      Eigen::Index worst = 0;
      r.cwiseAbs().maxCoeff(&worst);
      fmt::print(stderr, "newton {:3d}: |r|_max {:.3e} (row {})  |r|_2 {:.3e}  step {:.3g}  dtau {:.3g}{}\n", it,
                 report.residual_norm, worst, merit, t, pseudo_time, accepted ? "" : "  (rejected)");
    }
    if (!accepted) pseudo_time = std::isfinite(pseudo_time) ? pseudo_time * 0.1 : 1.0;
    if (pseudo_time < 1e-12) {
      report.message = "no descent direction (pseudo time step collapsed)";
      break;
    }
  }
  report.residual_norm = max_abs(r);
  if (report.residual_norm < options.tolerance) {
    report.converged = true;
    report.message = "converged";
  } else if (report.message.empty()) {
    report.message = fmt::format("not converged in {} iterations (max scaled residual {:.3e})",
                                 options.max_iterations, report.residual_norm);
  }
  return report;
}

namespace {

// dr/dλ by a central difference: the parameter enters through closure constants only.
Vector parameter_derivative(ParameterFamily& fam, const Vector& x, double lambda, double h) {
  const int n = fam.problem->size();
  Vector rp(n), rm(n);
  fam.set_parameter(lambda + h);
  fam.problem->residual(x, rp);
  fam.set_parameter(lambda - h);
  fam.problem->residual(x, rm);
  fam.set_parameter(lambda);
  return (rp - rm) / (2.0 * h);
}

// [J r_λ; w tₓᵀ t_λ]: the bordered matrix of the pseudo-arclength corrector, assembled by
// `assembler` (whose pattern repeats from one corrector iteration to the next).
SparseMatrix bordered(const SparseMatrix& J, const Vector& r_lambda, const Vector& tx, double tl, double w,
                      SparseAssembler& assembler) {
  const int n = static_cast<int>(J.rows());
  assembler.clear();
  for (int k = 0; k < J.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(J, k); it; ++it) assembler.add(static_cast<int>(it.row()), k, it.value());
  for (int i = 0; i < n; ++i) {
    assembler.add(i, n, r_lambda[i]);
    assembler.add(n, i, w * tx[i]);
  }
  assembler.add(n, n, tl);
  SparseMatrix A;
  assembler.assemble(n + 1, A);
  return A;
}

// sign det A from a sparse LU (KLU does not give it), 0 where the factorization fails.
int determinant_sign(const SparseMatrix& A) {
  Eigen::SparseLU<SparseMatrix> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) return 0;
  const double sign = lu.signDeterminant();
  return sign > 0 ? 1 : sign < 0 ? -1 : 0;
}

}  // namespace

ContinuationReport arclength_continuation(ParameterFamily family, Vector& x, double from, double to,
                                          const ContinuationOptions& options,
                                          const std::function<void(const BranchPoint&)>& on_point) {
  ContinuationReport report;
  NonlinearProblem& problem = *family.problem;
  const int n = problem.size();
  const double direction = to > from ? 1.0 : -1.0;
  const double span = std::abs(to - from);
  const double w = 1.0 / n;  // weight of the state in the arclength: its RMS change counts like λ
  const double fd = 1e-7 * std::max(1.0, span);
  SparseLU linear;
  SparseAssembler bordered_entries;
  SparseMatrix J;
  Vector r(n);

  double lambda = from;
  report.last_parameter = from;
  family.set_parameter(lambda);
  // Initial tangent from J tₓ = −r_λ with t_λ = direction.
  problem.jacobian(x, r, J);
  Vector tx = Vector::Zero(n);
  double tl = direction;
  Vector rl0 = parameter_derivative(family, x, lambda, fd);
  {
    if (linear.factorize(J)) tx = -linear.solve(rl0) * direction;
    if (!tx.allFinite()) tx.setZero();
    const double norm = std::sqrt(w * tx.squaredNorm() + 1.0);
    tx /= norm;
    tl /= norm;
  }
  // The test functions of SingularPoint at an accepted point (J and r_λ there, the tangent along
  // the path), and their change from the last point.
  // A point exactly on a singular point (a sign of 0) is passed over: the change is counted
  // against the last nonzero sign.
  int jacobian_sign = 0, bordered_sign = 0, last_jacobian_sign = 0, last_bordered_sign = 0;
  double last_signed_lambda = lambda;
  auto locate = [&](const Vector& rl, double at_lambda) {
    if (!options.locate_singular_points) return;
    jacobian_sign = determinant_sign(J);
    bordered_sign = determinant_sign(bordered(J, rl, tx, tl, w, bordered_entries));
    const bool branch = bordered_sign * last_bordered_sign < 0, fold = jacobian_sign * last_jacobian_sign < 0;
    if (branch || fold)
      report.singular_points.push_back({branch ? "branch point" : "fold", last_signed_lambda, at_lambda, report.steps});
    if (bordered_sign != 0) last_bordered_sign = bordered_sign;
    if (jacobian_sign != 0) last_jacobian_sign = jacobian_sign;
    if (bordered_sign != 0 && jacobian_sign != 0) last_signed_lambda = at_lambda;
  };
  locate(rl0, lambda);
  SparseLU bordered_solver;
  double ds = options.initial_step * span;
  if (on_point) on_point({lambda, x, 0, jacobian_sign, bordered_sign});
  double last_dl = direction;
  // A path that creeps — accepted steps that move λ by less than 1e-3 of the span over the last
  // 200 — has met a state it cannot pass as surely as one whose step shrinks below min_step; it
  // only takes longer to say so (a creeping path can spend minutes on thousands of such steps).
  constexpr int kCreepWindow = 200;
  std::vector<double> history;
  while (report.steps < options.max_steps) {
    // Predictor along the tangent; clip the last step so it lands near λ_to.
    double step = ds;
    if (tl * direction > 0 && (to - lambda) * direction < step * std::abs(tl)) step = std::abs((to - lambda) / tl);
    Vector xp = x + step * tx;
    double lp = lambda + step * tl;
    Vector xc = xp;
    double lc = lp;
    bool ok = false;
    int iters = 0;
    std::string why_rejected = "the corrector did not converge";
    for (; iters < options.corrector_iterations; ++iters) {
      family.set_parameter(lc);
      problem.jacobian(xc, r, J);
      const double arc = w * tx.dot(xc - xp) + tl * (lc - lp);
      if (!r.allFinite()) {
        why_rejected = "the residual is not finite";
        break;
      }
      if (r.cwiseAbs().maxCoeff() < options.tolerance && std::abs(arc) < options.tolerance) {
        ok = true;
        break;
      }
      const Vector rl = parameter_derivative(family, xc, lc, fd);
      const SparseMatrix A = bordered(J, rl, tx, tl, w, bordered_entries);
      if (!bordered_solver.factorize(A)) {
        why_rejected = "the bordered Jacobian is singular";
        break;
      }
      Vector rhs(n + 1);
      rhs.head(n) = -r;
      rhs[n] = -arc;
      Vector d = bordered_solver.solve(rhs);
      if (!d.allFinite()) {
        why_rejected = "the corrector's step is not finite";
        break;
      }
      Vector dx = d.head(n);
      const double f = problem.step_limit(xc, dx);
      if (options.verbose) {
        Eigen::Index worst = 0;
        const double worst_r = r.cwiseAbs().maxCoeff(&worst);
        fmt::print(stderr, "  corrector {}: |r| {:.3e} (row {}), |arc| {:.3e}, step limit {:.3g}, |dλ| {:.3e}\n", iters,
                   worst_r, worst, std::abs(arc), f, std::abs(d[n]));
      }
      xc += f * dx;
      lc += f * d[n];
    }
    report.total_corrector_iterations += iters;
    if (!ok) {
      ++report.rejected_steps;
      ds *= 0.5;
      if (options.verbose) fmt::print(stderr, "arclength: rejected at λ={:.6g} ({}), ds -> {:.3g}\n", lp, why_rejected, ds);
      if (ds < options.min_step * span) {
        family.set_parameter(lambda);
        report.message = fmt::format("continuation stalled at parameter {:.6g} (step below {:.1e})", lambda,
                                     options.min_step * span);
        return report;
      }
      continue;
    }
    ++report.steps;
    // Secant tangent, oriented along the branch.
    Vector ntx = xc - x;
    double ntl = lc - lambda;
    const double norm = std::sqrt(w * ntx.squaredNorm() + ntl * ntl);
    if (norm > 0) {
      ntx /= norm;
      ntl /= norm;
      if (w * ntx.dot(tx) + ntl * tl < 0) {
        ntx = -ntx;
        ntl = -ntl;
      }
      tx = ntx;
      tl = ntl;
    }
    if (options.locate_singular_points) locate(parameter_derivative(family, xc, lc, fd), lc);
    if ((lc - lambda) * last_dl < 0) ++report.folds;
    if (lc != lambda) last_dl = lc - lambda;
    x = xc;
    lambda = lc;
    report.last_parameter = lambda;
    history.push_back(lambda);
    // Back past the start by turn_back_span (a tenth of the span by default): the branch folded and
    // returns, and beyond the start a homotopy's scene is its first (clamped), so nothing would stop
    // the path running on toward λ → −∞, at seconds a case. Newton's homotopy is defined
    // below λ = 0 too, and its branch may come back from there (Freudenstein–Roth: to −0.69).
    if (lambda < options.lowest_parameter) {
      family.set_parameter(lambda);
      report.message = fmt::format("continuation turned back below {:.6g}, at parameter {:.6g} after {} fold(s): the "
                                   "branch from the start does not reach the target",
                                   options.lowest_parameter, lambda, report.folds);
      return report;
    }
    if ((lambda - from) * direction < -options.turn_back_span * span) {
      family.set_parameter(lambda);
      report.message = fmt::format("continuation turned back past its start, at parameter {:.6g} after {} fold(s): the "
                                   "branch from the start does not reach the target", lambda, report.folds);
      return report;
    }
    if (history.size() > static_cast<size_t>(kCreepWindow) &&
        std::abs(lambda - history[history.size() - 1 - kCreepWindow]) < 1e-3 * span) {
      family.set_parameter(lambda);
      report.message = fmt::format("continuation creeps at parameter {:.6g} (λ moved < {:.1e} in {} steps)", lambda,
                                   1e-3 * span, kCreepWindow);
      return report;
    }
    if (on_point) on_point({lambda, x, iters, jacobian_sign, bordered_sign});
    heartbeat({"continuation", report.steps, "λ", lambda});
    if (options.verbose) fmt::print(stderr, "arclength: λ={:.6g} ({} corrector iterations, ds {:.3g})\n", lambda, iters, ds);
    if (std::abs(lambda - to) <= 1e-12 * std::max(1.0, span) || (lambda - to) * direction > 0) break;
    if (iters <= 3) ds = std::min(ds * 2.0, options.max_step * span);
    else if (iters <= 5) ds = std::min(ds * 1.3, options.max_step * span);
    else ds *= 0.7;
  }
  if (report.steps >= options.max_steps && (lambda - to) * direction < 0 &&
      std::abs(lambda - to) > options.max_step * span) {
    // Ran out of steps far from the target: a Newton solve there from here would only fail with a
    // message about the target, which is not where the path stopped.
    family.set_parameter(lambda);
    report.message = fmt::format("continuation ran out of steps ({}) at parameter {:.6g}", options.max_steps, lambda);
    return report;
  }
  // Land exactly on λ_to.
  family.set_parameter(to);
  NewtonOptions newton;
  newton.tolerance = options.final_tolerance;
  newton.initial_pseudo_time = 0.0;
  newton.max_iterations = 30;
  newton.verbose = options.verbose;
  const NewtonReport final_newton = newton_solve(problem, x, newton);
  report.total_corrector_iterations += final_newton.iterations;
  report.reached = final_newton.converged;
  report.message = final_newton.converged ? "reached" : "final Newton at the target failed: " + final_newton.message;
  // On request, the steady solver's own acceptance (solve_steady: ≤ the tolerance, or its square
  // root once Newton stagnates), so that a leg that ends at the scene is not held to more than the
  // solve it serves: on a dense plug's top cells the final Newton can stagnate far above the
  // residual's round-off level with the linear solve exact, the rows taking turns.
  if (options.accept_stagnated_end && !report.reached && x.allFinite() &&
      final_newton.residual_norm < std::sqrt(options.final_tolerance)) {
    report.reached = true;
    report.message = fmt::format("reached (the final Newton stagnated at a scaled residual of {:.3g}, below the square "
                                 "root of its tolerance)",
                                 final_newton.residual_norm);
  }
  return report;
}

namespace {
class ShiftedResidual : public NonlinearProblem {
 public:
  ShiftedResidual(const NonlinearProblem& base, Vector start_residual)
      : base_(base), start_residual_(std::move(start_residual)) {}
  void set_parameter(double lambda) { remaining_ = 1.0 - lambda; }
  int size() const override { return base_.size(); }
  void residual(const Vector& x, Vector& r) const override {
    base_.residual(x, r);
    r -= remaining_ * start_residual_;
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    base_.jacobian(x, r, J);
    r -= remaining_ * start_residual_;
  }
  double step_limit(const Vector& x, const Vector& dx) const override { return base_.step_limit(x, dx); }
  Vector pseudo_time_mass() const override { return base_.pseudo_time_mass(); }

 private:
  const NonlinearProblem& base_;
  Vector start_residual_;
  double remaining_ = 1.0;
};
}  // namespace

ContinuationReport newton_homotopy(const NonlinearProblem& problem, Vector& x, const ContinuationOptions& options,
                                   const std::function<void(const BranchPoint&)>& on_point) {
  Vector r0(problem.size());
  problem.residual(x, r0);
  if (!r0.allFinite()) {
    ContinuationReport report;
    report.message = "the residual at the start is not finite";
    return report;
  }
  ShiftedResidual shifted(problem, r0);
  return arclength_continuation({&shifted, [&](double lambda) { shifted.set_parameter(lambda); }}, x, 0.0, 1.0,
                                options, on_point);
}

}  // namespace gwflow
