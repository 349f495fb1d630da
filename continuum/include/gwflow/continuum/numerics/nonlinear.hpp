#pragma once
// Nonlinear solvers kept apart from the problems they solve (the SUNDIALS split): a problem gives
// its residual and sparse Jacobian; Newton's method (globalised by pseudo-transient continuation
// and a line search) and pseudo-arclength continuation work on any such problem.
#include <Eigen/Sparse>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace gwflow {

using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

class NonlinearProblem {
 public:
  virtual ~NonlinearProblem() = default;
  virtual int size() const = 0;
  virtual void residual(const Vector& x, Vector& r) const = 0;
  virtual void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const = 0;
  // Shrink a Newton step so the iterate stays admissible; returns the factor applied (≤ 1).
  virtual double step_limit(const Vector& /*x*/, const Vector& /*dx*/) const { return 1.0; }
  // Pseudo-transient continuation solves M dx/dτ = −r toward the steady state: 1 for rows that
  // are oriented as a time derivative (dx/dτ = −r is stable for them), 0 for algebraic rows.
  virtual Vector pseudo_time_mass() const { return Vector::Ones(size()); }
};

struct NewtonOptions {
  double tolerance = 1e-10;        // on max |scaled residual|
  int max_iterations = 200;
  double initial_pseudo_time = 1e-1;  // pseudo-transient continuation: first Δτ (0: plain Newton)
  // Off (0) by default. Below this max |scaled residual| the pseudo time is dropped (plain Newton
  // converges there quadratically), and a plain Newton step that cannot lower |r| ends the solve
  // as converged: the level at which a caller accepts a state whose rows stagnate at a floor
  // (solve_steady's √tolerance), reached without iterating on at that floor.
  double stagnation_level = 0.0;
  bool verbose = false;
};

struct NewtonReport {
  bool converged = false;
  int iterations = 0;
  int factorizations = 0;
  double residual_norm = 0.0;  // max |scaled residual|
  std::string message;
};

NewtonReport newton_solve(const NonlinearProblem& problem, Vector& x, const NewtonOptions& options);

// A one-parameter family of problems: set_parameter(λ) makes `problem` the member at λ.
struct ParameterFamily {
  NonlinearProblem* problem;
  std::function<void(double)> set_parameter;
};

struct ContinuationOptions {
  double initial_step = 0.05;   // in arclength (λ units for a flat branch)
  double min_step = 1e-6;
  double max_step = 0.5;
  int max_steps = 2000;
  int corrector_iterations = 8;
  double tolerance = 1e-5;        // corrector, along the branch (the end point is polished)
  double final_tolerance = 1e-10; // Newton at the end point
  // The family's members exist only above this λ (a depth must stay positive): a path that goes
  // below it has turned back and ends there.
  double lowest_parameter = -INFINITY;
  // A path back past its start by this fraction of the span has turned back and ends there.
  double turn_back_span = 0.1;
  // Accept an end point whose final Newton stagnated below √final_tolerance (the steady solver's
  // own final acceptance), for a path that ends at the problem the caller solves.
  bool accept_stagnated_end = false;
  // Locate the branch's singular points by the signs of det J and of the bordered matrix's
  // determinant at every accepted point (two more sparse LUs a step; the path is the same).
  bool locate_singular_points = false;
  bool verbose = false;
};

struct BranchPoint {
  double parameter;
  Vector state;
  int corrector_iterations;
  // sign det J and sign det [J r_λ; w tₓᵀ t_λ] (the tangent oriented along the path), ±1; 0 where
  // not located (ContinuationOptions::locate_singular_points) or singular to the factorization.
  int jacobian_sign = 0;
  int bordered_sign = 0;
};

// A singular point between two accepted points of the path (Keller 1977; Allgower & Georg 1990,
// ch. 8): det J changes sign at a fold (turning point) and at a simple branch point, and the
// bordered determinant, with the tangent kept in one orientation, only at the branch point, where
// a second branch crosses this one. The kind is told by which signs change.
struct SingularPoint {
  std::string kind;  // "fold" or "branch point"
  double parameter_before = 0.0, parameter_after = 0.0;  // λ of the accepted points on either side
  int step = 0;                                          // the accepted step that passed it
};

struct ContinuationReport {
  bool reached = false;
  int steps = 0;
  int rejected_steps = 0;
  int total_corrector_iterations = 0;
  int folds = 0;  // changes of direction in λ along the branch
  double last_parameter = 0.0;  // λ of the last accepted point
  std::vector<SingularPoint> singular_points;  // with ContinuationOptions::locate_singular_points
  std::string message;
};

// Follow the branch through (x, λ_from) to λ_to by pseudo-arclength continuation (Keller), with
// the augmented Jacobian factorized whole so folds do not stop it. On success x holds the
// solution at λ_to. `on_point` (optional) sees every accepted point.
ContinuationReport arclength_continuation(ParameterFamily family, Vector& x, double from, double to,
                                          const ContinuationOptions& options,
                                          const std::function<void(const BranchPoint&)>& on_point = {});

// Newton's homotopy (the residual-shift or global Newton homotopy): H(x, λ) = r(x) − (1 − λ) r(x₀),
// followed from x₀ at λ = 0 to a root of r at λ = 1 by the continuation above. Its branch is the
// continuous Newton flow from x₀, which passes through folds (a singular Jacobian on the way)
// where Newton's own iteration, damped or pseudo-transient, stalls.
ContinuationReport newton_homotopy(const NonlinearProblem& problem, Vector& x, const ContinuationOptions& options,
                                   const std::function<void(const BranchPoint&)>& on_point = {});

}  // namespace gwflow
