#include "gwflow/continuum/plane2d/integrate.hpp"

#include <fmt/core.h>
#include <petscdmda.h>
#include <petscts.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace gwflow {
namespace {

void check(PetscErrorCode code, const char* what) {
  if (code) throw std::runtime_error(fmt::format("PETSc: {} failed (error {})", what, static_cast<int>(code)));
}

struct Context {
  const PlaneProblem* problem = nullptr;
  DM da = nullptr;
  const PlaneOptions* options = nullptr;
  int rank = 0;
  long residuals = 0, jacobians = 0;
  std::vector<PlaneProblem::ColumnFields> fields;  // the rank's columns and one ghost each side
  std::vector<double> outputs;                     // the output times not yet written
  size_t next_output = 0;
  Vec work = nullptr;
  bool stopped = false;
};

// F(t, y, y') over the rank's columns.
PetscErrorCode ifunction(TS /*ts*/, PetscReal /*t*/, Vec U, Vec Udot, Vec F, void* ctx) {
  auto* c = static_cast<Context*>(ctx);
  const PlaneProblem& p = *c->problem;
  Vec ul, vl;
  DMGetLocalVector(c->da, &ul);
  DMGetLocalVector(c->da, &vl);
  DMGlobalToLocalBegin(c->da, U, INSERT_VALUES, ul);
  DMGlobalToLocalEnd(c->da, U, INSERT_VALUES, ul);
  DMGlobalToLocalBegin(c->da, Udot, INSERT_VALUES, vl);
  DMGlobalToLocalEnd(c->da, Udot, INSERT_VALUES, vl);
  PetscScalar **u, **ud, **f;
  DMDAVecGetArrayDOFRead(c->da, ul, &u);
  DMDAVecGetArrayDOFRead(c->da, vl, &ud);
  DMDAVecGetArrayDOF(c->da, F, &f);
  PetscInt xs, xm;
  DMDAGetCorners(c->da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
  c->fields.resize(xm + 2);
  for (PetscInt i = xs - 1; i <= xs + xm; ++i) c->fields[i - xs + 1] = p.fields_of(u[i], ud[i]);
  bool ok = true;
  for (PetscInt i = xs; i < xs + xm && ok; ++i)
    ok = p.residual(static_cast<int>(i), c->fields[i - xs], c->fields[i - xs + 1], c->fields[i - xs + 2], u[i], ud[i], f[i]);
  if (!ok)  // a state the model refuses: NaN makes every rank's norm NaN, so every rank's Newton fails together
    for (PetscInt i = xs; i < xs + xm; ++i)
      for (int d = 0; d < p.dof(); ++d) f[i][d] = NAN;
  DMDAVecRestoreArrayDOFRead(c->da, ul, &u);
  DMDAVecRestoreArrayDOFRead(c->da, vl, &ud);
  DMDAVecRestoreArrayDOF(c->da, F, &f);
  DMRestoreLocalVector(c->da, &ul);
  DMRestoreLocalVector(c->da, &vl);
  ++c->residuals;
  return 0;
}

PetscErrorCode ijacobian(TS ts, PetscReal t, Vec U, Vec Udot, PetscReal shift, Mat A, Mat B, void* ctx) {
  ++static_cast<Context*>(ctx)->jacobians;
  return TSComputeIJacobianDefaultColor(ts, t, U, Udot, shift, A, B, nullptr);
}

// Every column's unknowns in column order: on rank 0 (to_all false) or on every rank.
std::vector<double> gather(DM da, Vec U, bool to_all, int rank) {
  Vec natural, collected;
  VecScatter scatter;
  check(DMDACreateNaturalVector(da, &natural), "DMDACreateNaturalVector");
  DMDAGlobalToNaturalBegin(da, U, INSERT_VALUES, natural);
  DMDAGlobalToNaturalEnd(da, U, INSERT_VALUES, natural);
  if (to_all) check(VecScatterCreateToAll(natural, &scatter, &collected), "VecScatterCreateToAll");
  else check(VecScatterCreateToZero(natural, &scatter, &collected), "VecScatterCreateToZero");
  VecScatterBegin(scatter, natural, collected, INSERT_VALUES, SCATTER_FORWARD);
  VecScatterEnd(scatter, natural, collected, INSERT_VALUES, SCATTER_FORWARD);
  std::vector<double> out;
  if (to_all || rank == 0) {
    const PetscScalar* a;
    PetscInt n;
    VecGetLocalSize(collected, &n);
    VecGetArrayRead(collected, &a);
    out.assign(a, a + n);
    VecRestoreArrayRead(collected, &a);
  }
  VecScatterDestroy(&scatter);
  VecDestroy(&collected);
  VecDestroy(&natural);
  return out;
}

// After every step: the output times passed (interpolated by BDF's polynomial), progress, and the stop.
PetscErrorCode monitor(TS ts, PetscInt /*step*/, PetscReal t, Vec U, void* ctx) {
  auto* c = static_cast<Context*>(ctx);
  const double eps = 1e-12 * c->options->until;
  while (c->next_output < c->outputs.size() && c->outputs[c->next_output] <= t + eps) {
    const double t_out = c->outputs[c->next_output];
    Vec V = U;
    if (std::abs(t_out - t) > eps) {
      if (!c->work) VecDuplicate(U, &c->work);
      check(TSInterpolate(ts, t_out, c->work), "TSInterpolate");
      V = c->work;
    }
    const std::vector<double> state = gather(c->da, V, false, c->rank);
    if (c->rank == 0 && c->options->on_output) c->options->on_output(t_out, state);
    ++c->next_output;
  }
  if (c->rank == 0 && c->options->on_progress) c->options->on_progress(t);
  int go = c->options->keep_going ? (c->options->keep_going() ? 1 : 0) : 1, all = 1;
  MPI_Allreduce(&go, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (!all) {
    c->stopped = true;
    TSSetConvergedReason(ts, TS_CONVERGED_USER);
  }
  return 0;
}

}  // namespace

PetscSession::PetscSession() {
  check(PetscInitializeNoArguments(), "PetscInitialize");
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank_);
  MPI_Comm_size(PETSC_COMM_WORLD, &size_);
}

PetscSession::~PetscSession() { PetscFinalize(); }

bool PetscSession::all(bool flag) const {
  int mine = flag ? 1 : 0, every = 1;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  return every == 1;
}

PlaneReport integrate_plane(const PlaneProblem& problem, std::vector<double>& state, const PlaneOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int nx = problem.columns(), dof = problem.dof();
  if (state.size() != static_cast<size_t>(nx) * dof) throw std::invalid_argument("integrate_plane: the state has the wrong size");
  Context c;
  c.problem = &problem;
  c.options = &options;
  MPI_Comm_rank(PETSC_COMM_WORLD, &c.rank);
  PlaneReport report;
  MPI_Comm_size(PETSC_COMM_WORLD, &report.ranks);
  if (nx < report.ranks)
    throw std::invalid_argument(fmt::format("{} columns cannot be shared among {} ranks: each needs one at least", nx, report.ranks));
  for (int k = 0;; ++k) {
    const double t = k * options.output_interval;
    if (t > options.until * (1.0 - 1e-12)) break;
    c.outputs.push_back(t);
  }
  c.outputs.push_back(options.until);

  check(DMDACreate1d(PETSC_COMM_WORLD, DM_BOUNDARY_PERIODIC, nx, dof, 1, nullptr, &c.da), "DMDACreate1d");
  check(DMSetFromOptions(c.da), "DMSetFromOptions");
  check(DMSetUp(c.da), "DMSetUp");
  check(DMSetMatType(c.da, MATAIJ), "DMSetMatType");
  Vec U, atol, rtol;
  Mat J;
  check(DMCreateGlobalVector(c.da, &U), "DMCreateGlobalVector");
  VecDuplicate(U, &atol);
  VecDuplicate(U, &rtol);
  check(DMCreateMatrix(c.da, &J), "DMCreateMatrix");
  {
    PetscInt xs, xm;
    DMDAGetCorners(c.da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
    PetscScalar **u, **a, **r;
    DMDAVecGetArrayDOF(c.da, U, &u);
    DMDAVecGetArrayDOF(c.da, atol, &a);
    DMDAVecGetArrayDOF(c.da, rtol, &r);
    const std::vector<double> scales = problem.scales(), id = problem.differential();
    for (PetscInt i = xs; i < xs + xm; ++i)
      for (int d = 0; d < dof; ++d) {
        u[i][d] = state[static_cast<size_t>(i) * dof + d];
        // The algebraic unknowns are left out of the error test (as IDASetSuppressAlg): the bed's
        // follow from the state, and the lid pressures are Lagrange multipliers of the discharges'
        // constraint (index 2), whose error estimate says nothing of the velocities' accuracy. So a
        // start whose algebraic unknowns are not yet consistent costs no tiny first steps.
        const bool multiplier = id[d] == 0.0;
        a[i][d] = multiplier ? 1e300 : options.tolerance * scales[d];
        r[i][d] = multiplier ? 0.0 : options.tolerance;
      }
    DMDAVecRestoreArrayDOF(c.da, U, &u);
    DMDAVecRestoreArrayDOF(c.da, atol, &a);
    DMDAVecRestoreArrayDOF(c.da, rtol, &r);
  }

  TS ts;
  check(TSCreate(PETSC_COMM_WORLD, &ts), "TSCreate");
  TSSetDM(ts, c.da);
  TSSetProblemType(ts, TS_NONLINEAR);
  TSSetType(ts, TSBDF);
  TSSetIFunction(ts, nullptr, ifunction, &c);
  TSSetIJacobian(ts, J, J, ijacobian, &c);
  TSSetTime(ts, 0.0);
  const Scene& s = problem.scene();
  TSSetTimeStep(ts, 1e-4 * std::sqrt(s.depth / s.acceleration_scale()));
  TSSetMaxTime(ts, options.until);
  TSSetMaxSteps(ts, options.max_steps);
  TSSetExactFinalTime(ts, TS_EXACTFINALTIME_MATCHSTEP);
  TSSetMaxSNESFailures(ts, -1);
  TSSetMaxStepRejections(ts, -1);
  TSSetTolerances(ts, 0.0, atol, 0.0, rtol);
  TSAdapt adapt;
  TSGetAdapt(ts, &adapt);
  TSAdaptSetType(adapt, TSADAPTBASIC);
  TSAdaptSetStepLimits(adapt, 1e-14, options.until);
  TSMonitorSet(ts, monitor, &c, nullptr);
  SNES snes;
  TSGetSNES(ts, &snes);
  SNESSetTolerances(snes, 1e-12, 1e-10, 1e-12, 12, PETSC_DEFAULT);
  // The Jacobian is kept for three Newton iterations, across steps (it is most of a step's cost:
  // 2.6× faster on the x-invariant test's run, same steps).
  SNESSetLagJacobian(snes, 3);
  SNESSetLagJacobianPersists(snes, PETSC_TRUE);
  KSP ksp;
  SNESGetKSP(snes, &ksp);
  KSPSetType(ksp, KSPPREONLY);
  PC pc;
  KSPGetPC(ksp, &pc);
  PCSetType(pc, PCLU);
  PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
  check(TSSetFromOptions(ts), "TSSetFromOptions");  // PETSC_OPTIONS may tune the method

  const PetscErrorCode solved = TSSolve(ts, U);
  TSConvergedReason reason;
  TSGetConvergedReason(ts, &reason);
  PetscReal t_end;
  TSGetTime(ts, &t_end);
  PetscInt steps, rejected, nonlinear, linear, failures;
  TSGetStepNumber(ts, &steps);
  TSGetStepRejections(ts, &rejected);
  TSGetSNESIterations(ts, &nonlinear);
  TSGetKSPIterations(ts, &linear);
  TSGetSNESFailures(ts, &failures);
  report.end_time = t_end;
  report.steps = steps;
  report.rejected_steps = rejected;
  report.nonlinear_iterations = nonlinear;
  report.linear_iterations = linear;
  report.nonlinear_failures = failures;
  long counts[2] = {c.residuals, c.jacobians}, most[2];
  MPI_Allreduce(counts, most, 2, MPI_LONG, MPI_MAX, PETSC_COMM_WORLD);
  report.residual_evaluations = most[0];
  report.jacobian_evaluations = most[1];
  report.stopped = c.stopped;
  report.completed = solved == 0 && !c.stopped && (reason == TS_CONVERGED_TIME || reason == TS_CONVERGED_ITS);
  if (solved) report.message = fmt::format("PETSc's TSSolve failed at t = {:.6g} s (error {})", t_end, static_cast<int>(solved));
  else if (c.stopped) report.message = fmt::format("stopped at t = {:.6g} s", t_end);
  else if (!report.completed) report.message = fmt::format("the integration stopped at t = {:.6g} s: {}", t_end, TSConvergedReasons[reason]);
  state = gather(c.da, U, true, c.rank);
  if (c.work) VecDestroy(&c.work);
  TSDestroy(&ts);
  MatDestroy(&J);
  VecDestroy(&U);
  VecDestroy(&atol);
  VecDestroy(&rtol);
  DMDestroy(&c.da);
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace gwflow
