#pragma once
// The method for plane2d/problem.hpp: PETSc (docs/plane2d.md). The box's columns are a periodic
// DMDA along x with a column's unknowns as the degrees of freedom of each point, so MPI ranks split
// the box into runs of whole columns (the column's depth grid is small, its x extent not). TS
// integrates F(t, y, y') = 0 by BDF with error control (the algebraic unknowns — the bed's, the
// sums, the lid pressures — are left out of the error test); the Jacobian ∂F/∂y + σ ∂F/∂y' comes
// by coloured differences that follow the rows' reach (integrate.cpp) and is kept across Newton
// iterations and steps; each Newton step is solved by GMRES on the Jacobian's exact action,
// preconditioned by ILU(0) of the kept Jacobian (block Jacobi across ranks), or by MUMPS's LU of
// the kept Jacobian (PlaneLinearSolver).
#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

#include "gwflow/continuum/plane2d/problem.hpp"

namespace gwflow {

// The PETSc gwflow is built with, e.g. "PETSc 3.18.5" (gwflow --version).
std::string petsc_version();

// PETSc (and MPI) from construction to destruction; one per process.
class PetscSession {
 public:
  PetscSession();
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Every rank's flag together: true where it is true on every rank.
  bool all(bool flag) const;

 private:
  int rank_ = 0, size_ = 1;
};

struct PlaneOptions {
  double start_time = 0.0;       // [s]: where `state` is (a resumed run's restart time)
  bool output_at_start = true;   // on_output at start_time too (a resumed run has it already)
  double until = 1.0;            // [s]
  double output_interval = 0.1;  // [s]
  double tolerance = 1e-6;       // relative; absolute = tolerance × scales()
  long max_steps = 1000000;
  bool verbose = false;          // PETSc's TS step and SNES convergence monitors (rank 0's output)
  PlaneLinearSolver linear_solver = PlaneLinearSolver::krylov;
  PlaneStepController step_controller = PlaneStepController::basic;
  // At the start (output_at_start) and at every multiple of output_interval after it, and at
  // `until`, on rank 0 only, with every column's unknowns in column order.
  std::function<void(double t, const std::vector<double>& state)> on_output;
  std::function<void(double t)> on_progress;  // rank 0, after every step
  // Every rank, after every step: false ends the run there (a signal).
  std::function<bool()> keep_going;
};

struct PlaneReport {
  bool completed = false;
  bool stopped = false;  // keep_going said so
  double end_time = 0.0;
  long steps = 0, rejected_steps = 0, nonlinear_iterations = 0, linear_iterations = 0;
  long residual_evaluations = 0, jacobian_evaluations = 0, nonlinear_failures = 0;
  double wall_seconds = 0.0;
  int ranks = 1;
  std::string message;
};

// Collective: every rank passes the same `state` (every column's unknowns, column order) and gets
// the last state back.
PlaneReport integrate_plane(const PlaneProblem& problem, std::vector<double>& state, const PlaneOptions& options);

// The Jacobian ∂F/∂y + shift ∂F/∂y' that integrate_plane assembles, dense, on every rank (a check
// for small boxes: the tests compare it with plain differences).
Eigen::MatrixXd plane_jacobian(const PlaneProblem& problem, const std::vector<double>& y, const std::vector<double>& yp,
                               double shift);

}  // namespace gwflow
