#include "plane2d/backend.hpp"

#include <fmt/core.h>
#include <petscdmda.h>
#include <petscts.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace gwflow {
namespace {
// Rejections of one step, its nonlinear failures included, before the run gives up: each cuts the
// step at least fourfold, so 50 span far more than any step's range (and TSAdapt's floor of
// 1e-14 s, at which PETSc would otherwise retry without end).
constexpr int kMaxRejectionsPerStep = 50;

void check(PetscErrorCode code, const char* what) {
  if (code) throw std::runtime_error(fmt::format("PETSc: {} failed (error {})", what, static_cast<int>(code)));
}

struct Context {
  const PlaneProblem* problem = nullptr;
  DM da = nullptr;
  const PlaneOptions* options = nullptr;
  int rank = 0;
  long residuals = 0, jacobians = 0;
  std::vector<PlaneProblem::ColumnFields> fields;  // the rank's columns and x_reach() ghosts each side
  std::vector<double> outputs;                     // the output times not yet written
  size_t next_output = 0;
  Vec work = nullptr;
  bool stopped = false;
  std::vector<double> scales;
  std::vector<int> column_colours;  // each column's phase of the colouring
  // The time step the kept Jacobian was built at, and the lag it is kept for (see pre_stage).
  double jacobian_time_step = NAN;
  PetscInt jacobian_lag = 1;
  struct Colours {
    std::vector<std::vector<int>> groups;
    std::vector<int> row_level;
  } colours;
};

// The rank's columns of y and y' with x_reach() ghost columns each side, as u[i][d] (i the global
// column, ghosts included), for as long as it lives; xs, xm: the rank's first column and count.
struct LocalState {
  DM da;
  Vec ul = nullptr, vl = nullptr;
  PetscScalar **u = nullptr, **ud = nullptr;
  PetscInt xs = 0, xm = 0;
  LocalState(DM dm, Vec U, Vec Udot) : da(dm) {
    DMGetLocalVector(da, &ul);
    DMGetLocalVector(da, &vl);
    DMGlobalToLocalBegin(da, U, INSERT_VALUES, ul);
    DMGlobalToLocalEnd(da, U, INSERT_VALUES, ul);
    DMGlobalToLocalBegin(da, Udot, INSERT_VALUES, vl);
    DMGlobalToLocalEnd(da, Udot, INSERT_VALUES, vl);
    DMDAVecGetArrayDOF(da, ul, &u);
    DMDAVecGetArrayDOF(da, vl, &ud);
    DMDAGetCorners(da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
  }
  ~LocalState() {
    DMDAVecRestoreArrayDOF(da, ul, &u);
    DMDAVecRestoreArrayDOF(da, vl, &ud);
    DMRestoreLocalVector(da, &ul);
    DMRestoreLocalVector(da, &vl);
  }
  LocalState(const LocalState&) = delete;
  LocalState& operator=(const LocalState&) = delete;
};

// The fields of the rank's columns and their x_reach() neighbours each side (fields[i − xs + R] of
// position i): the columns' own, or beyond a wall the mirror of the column inside (whose unknowns
// the rank holds: it has at least R columns).
void fill_fields(const PlaneProblem& p, PetscScalar** u, PetscInt xs, PetscInt xm, std::vector<PlaneProblem::ColumnFields>& fields) {
  const int R = p.x_reach();
  for (PetscInt i = xs - R; i < xs + xm + R; ++i)
    if (!p.mirrored(static_cast<int>(i))) fields[i - xs + R] = p.fields_of(u[i]);
  for (PetscInt i = xs - R; i < xs + xm + R; ++i)
    if (p.mirrored(static_cast<int>(i))) fields[i - xs + R] = PlaneProblem::mirror(fields[p.source(static_cast<int>(i)) - xs + R]);
}

// F(t, y, y') over the rank's columns.
PetscErrorCode ifunction(TS /*ts*/, PetscReal /*t*/, Vec U, Vec Udot, Vec F, void* ctx) {
  auto* c = static_cast<Context*>(ctx);
  const PlaneProblem& p = *c->problem;
  const LocalState local(c->da, U, Udot);
  PetscScalar **u = local.u, **ud = local.ud, **f;
  DMDAVecGetArrayDOF(c->da, F, &f);
  const PetscInt xs = local.xs, xm = local.xm;
  const int R = p.x_reach();
  c->fields.resize(xm + 2 * R);
  fill_fields(p, u, xs, xm, c->fields);
  bool ok = true;
  for (PetscInt i = xs; i < xs + xm && ok; ++i) {
    PlaneProblem::Around around;
    for (int m = -R; m <= R; ++m) around.set(m, c->fields[i + m - xs + R]);
    ok = p.residual(static_cast<int>(i), around, u[i], ud[i], f[i]);
  }
  if (!ok)  // a state the model refuses: NaN makes every rank's norm NaN, so every rank's Newton fails together
    for (PetscInt i = xs; i < xs + xm; ++i)
      for (int d = 0; d < p.dof(); ++d) f[i][d] = NAN;
  DMDAVecRestoreArrayDOF(c->da, F, &f);
  ++c->residuals;
  return 0;
}

// J = ∂F/∂y + σ ∂F/∂y' by coloured one-sided differences: one colour perturbs one unknown slot of
// the cells at one level modulo 2 kReach + 1 in the columns of one phase (a row reaches R =
// x_reach() columns and kReach cells each way: no two unknowns of a colour reach one row), the lid
// pressures in a colour of their own per phase. Each colour costs one residual of the rank's
// columns — per phase (2 kReach + 1) × the slots of a cell + 1 colours, whatever the depth grid;
// PETSc's colouring of the DMDA, which knows only that a column's unknowns couple, needed
// (2R + 1) × a column's unknowns. Every structural entry is set, zeros too, so the pattern (and
// MUMPS's analysis of it) stays the same.
// The columns' phases: no two columns of a phase within 2R of each other round the periodic box
// (so no row sees two of them). Every P-th column (P = 2R + 1) where Nx is a multiple of P; else
// runs of P and (Nx mod P) runs of P + 1 phases, 0 1 … P−1 … 0 1 … P, which keep the distance
// across every join; a box too short for them takes one phase per column.
std::vector<int> column_colours(int nx, int reach) {
  const int period = 2 * reach + 1;
  std::vector<int> colour(nx);
  const int longer = nx % period;
  if (nx < period || (period + 1) * longer > nx) {
    for (int i = 0; i < nx; ++i) colour[i] = i;
    return colour;
  }
  int i = 0;
  for (int b = 0; b < longer; ++b)
    for (int k = 0; k <= period; ++k) colour[i++] = k;
  while (i < nx)
    for (int k = 0; k < period; ++k) colour[i++] = k;
  return colour;
}

// Between walls there is no wrap: every (2R + 1)-th column shares a phase. A row sees the columns
// within R of it and, near a wall, mirrors of those same columns: one column of a phase at most.
std::vector<int> wall_column_colours(int nx, int reach) {
  std::vector<int> colour(nx);
  for (int i = 0; i < nx; ++i) colour[i] = i % (2 * reach + 1);
  return colour;
}

// The unknowns of each colour within a column, and each row's level (the lid row: the top cell's).
using Colouring = Context::Colours;
Colouring colouring(const PlaneProblem& p) {
  const int n = p.dof(), nv = p.column().vars_per_cell(), n_col = p.column().size(), period = 2 * PlaneProblem::kReach + 1;
  const int slots = nv + p.auxiliary_per_cell() + (p.free_surface() ? 2 : 1);  // V_N's, and w_s(h)'s
  Colouring c;
  std::vector<std::vector<int>> by_key(static_cast<size_t>(slots) * period);
  c.row_level.resize(n);
  for (int r = 0; r < n; ++r) {
    const int level = p.level_of(r);
    c.row_level[r] = level < 0 ? p.column().grid().cells() - 1 : level;
    if (level < 0) continue;
    const int slot = r < n_col                  ? r % nv
                     : r < p.index_top_volume()  ? nv + (r - n_col) % p.auxiliary_per_cell()
                     : r == p.index_top_volume() ? nv + p.auxiliary_per_cell()
                                                 : slots - 1;
    by_key[static_cast<size_t>(slot) * period + level % period].push_back(r);
  }
  for (auto& g : by_key)
    if (!g.empty()) c.groups.push_back(std::move(g));
  c.groups.push_back({p.index_lid_pressure()});
  return c;
}

PetscErrorCode ijacobian(TS ts, PetscReal /*t*/, Vec U, Vec Udot, PetscReal shift, Mat A, Mat B, void* ctx) {
  auto* c = static_cast<Context*>(ctx);
  ++c->jacobians;
  if (ts) {  // a rebuild that pre_stage forced returns to the kept lag
    PetscReal dt = 0.0;
    TSGetTimeStep(ts, &dt);
    c->jacobian_time_step = dt;
    SNES snes;
    TSGetSNES(ts, &snes);
    SNESSetLagJacobian(snes, c->jacobian_lag);
  }
  const PlaneProblem& p = *c->problem;
  const int n = p.dof(), nx = p.columns();
  const LocalState local(c->da, U, Udot);  // its arrays are perturbed and restored column by column below
  PetscScalar **u = local.u, **ud = local.ud;
  const PetscInt xs = local.xs, xm = local.xm;
  const int R = p.x_reach();
  auto slot = [&](PetscInt i) { return static_cast<size_t>(i - xs + R); };  // local + ghost index
  std::vector<PlaneProblem::ColumnFields> base(xm + 2 * R);
  fill_fields(p, u, xs, xm, base);
  std::vector<double> F0(static_cast<size_t>(xm) * n), F1(n);
  std::vector<std::vector<double>> h(xm + 2 * R, std::vector<double>(n));  // each column's increments
  for (PetscInt i = xs; i < xs + xm; ++i) {
    PlaneProblem::Around around;
    for (int m = -R; m <= R; ++m) around.set(m, base[slot(i + m)]);
    p.residual(static_cast<int>(i), around, u[i], ud[i], &F0[(i - xs) * n]);
  }
  const std::vector<double>& scales = c->scales;
  const int reach = PlaneProblem::kReach;
  std::vector<PlaneProblem::ColumnFields> moved(xm + 2 * R);
  std::vector<PetscInt> rows(n);
  std::vector<PetscScalar> values(n);
  MatZeroEntries(B);
  const int phases = 1 + *std::max_element(c->column_colours.begin(), c->column_colours.end());
  for (int phase = 0; phase < phases; ++phase) {
    auto perturbed = [&](PetscInt i) { return c->column_colours[p.source(static_cast<int>(i))] == phase; };
    // Beyond a wall a position mirrors a column inside: its step and its moved fields are that column's.
    auto step_slot = [&](PetscInt i) { return p.mirrored(static_cast<int>(i)) ? slot(p.source(static_cast<int>(i))) : slot(i); };
    for (const std::vector<int>& group : c->colours.groups) {
      for (PetscInt i = xs - R; i < xs + xm + R; ++i) {
        if (!perturbed(i) || p.mirrored(static_cast<int>(i))) continue;
        for (int r : group) {
          double& step = h[slot(i)][r];
          step = 1.5e-8 * std::max(std::abs(u[i][r]), 1e-6 * scales[r]);
          u[i][r] += step;
          ud[i][r] += shift * step;
        }
        moved[slot(i)] = p.fields_of(u[i]);
      }
      for (PetscInt i = xs - R; i < xs + xm + R; ++i)
        if (perturbed(i) && p.mirrored(static_cast<int>(i))) moved[slot(i)] = PlaneProblem::mirror(moved[step_slot(i)]);
      auto fields = [&](PetscInt i) -> const PlaneProblem::ColumnFields& { return perturbed(i) ? moved[slot(i)] : base[slot(i)]; };
      for (PetscInt ic = xs; ic < xs + xm; ++ic) {
        // The one perturbed column it sees, if any (columns of a phase are 2R + 1 or more apart).
        // (The ghost left of column 0 is column −1.)
        PetscInt ip = -1 - nx;
        PlaneProblem::Around around;
        for (int m = -R; m <= R; ++m) {
          if (perturbed(ic + m)) ip = ic + m;
          around.set(m, fields(ic + m));
        }
        if (ip == -1 - nx) continue;
        p.residual(static_cast<int>(ic), around, u[ic], ud[ic], F1.data());
        const double* f0 = &F0[(ic - xs) * n];
        const PetscInt column_base = static_cast<PetscInt>(p.source(static_cast<int>(ip))) * n;
        for (int r : group) {
          const int level = p.level_of(r);
          int count = 0;
          for (int row = 0; row < n; ++row) {
            if (level >= 0 && std::abs(c->colours.row_level[row] - level) > reach) continue;
            rows[count] = ic * n + row;
            values[count++] = (F1[row] - f0[row]) / h[step_slot(ip)][r];
          }
          const PetscInt col = column_base + r;
          MatSetValues(B, count, rows.data(), 1, &col, values.data(), INSERT_VALUES);
        }
      }
      for (PetscInt i = xs - R; i < xs + xm + R; ++i) {
        if (!perturbed(i) || p.mirrored(static_cast<int>(i))) continue;
        for (int r : group) {
          u[i][r] -= h[slot(i)][r];
          ud[i][r] -= shift * h[slot(i)][r];
        }
      }
    }
  }
  MatAssemblyBegin(B, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(B, MAT_FINAL_ASSEMBLY);
  if (A != B) {  // a matrix-free operator (-snes_mf_operator): its assembly sets its base state
    MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
    MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
  }
  return 0;
}

// The box's DMDA (periodic in x, a column's unknowns per point) and what the callbacks need.
void set_up(Context& c, const PlaneProblem& problem) {
  c.problem = &problem;
  MPI_Comm_rank(PETSC_COMM_WORLD, &c.rank);
  // Between walls the ghost positions beyond them are filled by mirror images (fill_fields), not by PETSc.
  const DMBoundaryType ends = problem.walls() ? DM_BOUNDARY_GHOSTED : DM_BOUNDARY_PERIODIC;
  check(DMDACreate1d(PETSC_COMM_WORLD, ends, problem.columns(), problem.dof(), problem.x_reach(), nullptr, &c.da), "DMDACreate1d");
  check(DMSetFromOptions(c.da), "DMSetFromOptions");
  check(DMSetUp(c.da), "DMSetUp");
  PetscInt xs, xm;
  DMDAGetCorners(c.da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
  int fewest = static_cast<int>(xm), everywhere = 0;
  MPI_Allreduce(&fewest, &everywhere, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (problem.walls() && everywhere < problem.x_reach())
    throw std::invalid_argument(fmt::format("between walls every rank needs at least {} columns (the mirror's reach); one has {}: "
                                            "run on fewer ranks", problem.x_reach(), everywhere));
  c.scales = problem.scales();
  c.colours = colouring(problem);
  c.column_colours = problem.walls() ? wall_column_colours(problem.columns(), problem.x_reach())
                                     : column_colours(problem.columns(), problem.x_reach());
}

// The Jacobian's matrix: each row reaches 2R + 1 columns' unknowns at 2 kReach + 1 levels, their
// volumes below the lid and two lid pressures (an upper bound per row, for the preallocation).
Mat jacobian_matrix(const Context& c) {
  const PlaneProblem& p = *c.problem;
  const PetscInt dof = p.dof(), nx = p.columns();
  PetscInt xs, xm;
  DMDAGetCorners(c.da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
  const int per_level = p.column().vars_per_cell() + p.auxiliary_per_cell();
  const PetscInt span = 2 * p.x_reach() + 1;
  const PetscInt reach = std::min<PetscInt>(span * ((2 * PlaneProblem::kReach + 1) * per_level + 2), span * dof);
  Mat J;
  check(MatCreateAIJ(PETSC_COMM_WORLD, xm * dof, xm * dof, nx * dof, nx * dof, std::min(reach, xm * dof), nullptr,
                     reach, nullptr, &J), "MatCreateAIJ");
  MatSetOption(J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE);
  return J;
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
// Before each attempt at a step: the kept Jacobian is ∂F/∂y + σ ∂F/∂y' at the σ ~ 1/Δt it was built
// at. Where a step is retried 4× shorter (a rejection), or has grown 8× since, that Jacobian's
// M part is off by as much, and Newton with it fails at every smaller step; a new one is built
// for this attempt instead.
PetscErrorCode pre_stage(TS ts, PetscReal /*stage_time*/) {
  void* ctx = nullptr;
  TSGetApplicationContext(ts, &ctx);
  auto* c = static_cast<Context*>(ctx);
  PetscReal dt = 0.0;
  TSGetTimeStep(ts, &dt);
  if (std::isfinite(c->jacobian_time_step) && (dt < c->jacobian_time_step / 3.0 || dt > 8.0 * c->jacobian_time_step)) {
    SNES snes;
    TSGetSNES(ts, &snes);
    SNESSetLagJacobian(snes, -2);  // rebuild at the next Newton iteration (ijacobian restores the lag)
  }
  return 0;
}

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

// The module's half of integrate.hpp (backend.hpp), in a namespace of its own: gwflow_continuum,
// which the module also links, has the forwarding half under the public names.
namespace plane2d_petsc {

std::string petsc_version() {
  return fmt::format("PETSc {}.{}.{}", PETSC_VERSION_MAJOR, PETSC_VERSION_MINOR, PETSC_VERSION_SUBMINOR);
}

void initialize(int* rank, int* size) {
  check(PetscInitializeNoArguments(), "PetscInitialize");
  MPI_Comm_rank(PETSC_COMM_WORLD, rank);
  MPI_Comm_size(PETSC_COMM_WORLD, size);
}

void finalize() { PetscFinalize(); }

bool all(bool flag) {
  int mine = flag ? 1 : 0, every = 1;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  return every == 1;
}

PlaneReport integrate_plane(const PlaneProblem& problem, std::vector<double>& state, const PlaneOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int nx = problem.columns(), dof = problem.dof();
  if (state.size() != static_cast<size_t>(nx) * dof) throw std::invalid_argument("integrate_plane: the state has the wrong size");
  Context c;
  c.options = &options;
  PlaneReport report;
  MPI_Comm_size(PETSC_COMM_WORLD, &report.ranks);
  if (nx < report.ranks * problem.x_reach())
    throw std::invalid_argument(fmt::format("{} columns cannot be shared among {} ranks: each needs {} at least (PETSc's ghost "
                                            "columns: the rows reach {} each way)", nx, report.ranks, problem.x_reach(), problem.x_reach()));
  if (options.output_at_start) c.outputs.push_back(options.start_time);
  for (long k = static_cast<long>(std::floor(options.start_time / options.output_interval)) + 1;; ++k) {
    const double t = k * options.output_interval;
    if (t > options.until * (1.0 - 1e-12)) break;
    if (t > options.start_time * (1.0 + 1e-12)) c.outputs.push_back(t);
  }
  c.outputs.push_back(options.until);

  set_up(c, problem);
  Vec U, atol, rtol;
  Mat J;
  check(DMCreateGlobalVector(c.da, &U), "DMCreateGlobalVector");
  VecDuplicate(U, &atol);
  VecDuplicate(U, &rtol);
  J = jacobian_matrix(c);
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
  TSSetTime(ts, options.start_time);
  const Scene& s = problem.scene();
  TSSetTimeStep(ts, 1e-4 * std::sqrt(s.depth / s.acceleration_scale()));
  TSSetMaxTime(ts, options.until);
  TSSetMaxSteps(ts, options.max_steps);
  TSSetExactFinalTime(ts, TS_EXACTFINALTIME_MATCHSTEP);
  TSSetMaxSNESFailures(ts, -1);
  TSSetMaxStepRejections(ts, kMaxRejectionsPerStep);
  TSSetErrorIfStepFails(ts, PETSC_FALSE);  // the report says why it stopped
  TSSetTolerances(ts, 0.0, atol, 0.0, rtol);
  TSAdapt adapt;
  TSGetAdapt(ts, &adapt);
  if (options.step_controller == PlaneStepController::h211pi) {
    // The step from the last two steps' errors, not the last one's alone (TSADAPTDSP's H211PI
    // filter): a smooth step sequence where the basic controller's grow-then-reject cycle rejects
    // up to a third of the steps (docs/plane2d.md, "The method").
    TSAdaptSetType(adapt, TSADAPTDSP);
    TSAdaptDSPSetFilter(adapt, "H211PI");
  } else {
    TSAdaptSetType(adapt, TSADAPTBASIC);
  }
  TSAdaptSetStepLimits(adapt, 1e-14, options.until);
  TSMonitorSet(ts, monitor, &c, nullptr);
  SNES snes;
  TSGetSNES(ts, &snes);
  SNESSetTolerances(snes, 1e-12, 1e-10, 1e-12, 12, PETSC_DEFAULT);
  KSP ksp;
  SNESGetKSP(snes, &ksp);
  PC pc;
  KSPGetPC(ksp, &pc);
  if (options.linear_solver == PlaneLinearSolver::krylov) {
    // GMRES on the Jacobian's exact action (J v by a difference of residuals along v), so Newton
    // converges as with a fresh Jacobian, preconditioned by ILU(0) of the coloured Jacobian, kept
    // for 30 Newton iterations across steps: the preconditioner may age, the operator does not.
    // A block per rank (block Jacobi). GMRES to 1e-3 of each Newton step's residual: the
    // inexact Newton still meets SNES's tolerance above; a GMRES that fails counts as a failed
    // Newton solve, and the step is retried shorter (docs/plane2d.md, "The method").
    SNESSetUseMatrixFree(snes, PETSC_TRUE, PETSC_FALSE);
    SNESSetLagJacobian(snes, 30);
    KSPSetType(ksp, KSPGMRES);
    KSPSetTolerances(ksp, 1e-3, PETSC_DEFAULT, PETSC_DEFAULT, 200);
    // Each block's own solve: ILU(0), PETSc's default, with a shift for a zero pivot — the
    // algebraic rows (the lid pressure's discharge, the bed's) have no diagonal entry of their own.
    PCSetType(pc, PCBJACOBI);
    PetscBool shift_given = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, "-sub_pc_factor_shift_type", &shift_given);
    if (!shift_given) PetscOptionsSetValue(nullptr, "-sub_pc_factor_shift_type", "nonzero");
  } else {
    // The Jacobian and its factors are kept for ten Newton iterations, across steps: together
    // they are most of a step's cost, and a Jacobian a few steps old still converges Newton in a
    // few iterations.
    SNESSetLagJacobian(snes, 10);
    KSPSetType(ksp, KSPPREONLY);
    PCSetType(pc, PCLU);
    PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
    // MUMPS's ordering: approximate minimum degree with quasi-dense row detection (QAMD, ICNTL(7)
    // = 6), which sets the lid pressures' long rows apart and factors the box's band with the least
    // work of MUMPS's orderings (docs/plane2d.md, "The method"); PETSC_OPTIONS may still choose another.
    PetscBool ordering_given = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, "-mat_mumps_icntl_7", &ordering_given);
    if (!ordering_given) PetscOptionsSetValue(nullptr, "-mat_mumps_icntl_7", "6");
  }
  SNESSetLagJacobianPersists(snes, PETSC_TRUE);
  if (options.verbose) {  // gwflow run -v: each step and each Newton solve's outcome
    PetscOptionsSetValue(nullptr, "-ts_monitor", nullptr);
    PetscOptionsSetValue(nullptr, "-snes_converged_reason", nullptr);
  }
  check(TSSetFromOptions(ts), "TSSetFromOptions");  // PETSC_OPTIONS may tune the method
  SNESGetLagJacobian(snes, &c.jacobian_lag);
  TSSetApplicationContext(ts, &c);
  TSSetPreStage(ts, pre_stage);

  const PetscErrorCode solved = TSSolve(ts, U);
  TSConvergedReason reason;
  TSGetConvergedReason(ts, &reason);
  PetscReal t_end, last_step;
  TSGetTime(ts, &t_end);
  TSGetTimeStep(ts, &last_step);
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
  else if (reason == TS_DIVERGED_STEP_REJECTED)
    report.message = fmt::format("the integration stopped at t = {:.6g} s: one step was rejected {} times (the time step fell to {:.3g} s)",
                                 t_end, kMaxRejectionsPerStep, last_step);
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

Eigen::MatrixXd plane_jacobian(const PlaneProblem& problem, const std::vector<double>& y, const std::vector<double>& yp,
                               double shift) {
  const int nx = problem.columns(), dof = problem.dof();
  Context c;
  set_up(c, problem);
  Vec U, Ud;
  DMCreateGlobalVector(c.da, &U);
  VecDuplicate(U, &Ud);
  PetscInt xs, xm;
  DMDAGetCorners(c.da, &xs, nullptr, nullptr, &xm, nullptr, nullptr);
  PetscScalar **u, **ud;
  DMDAVecGetArrayDOF(c.da, U, &u);
  DMDAVecGetArrayDOF(c.da, Ud, &ud);
  for (PetscInt i = xs; i < xs + xm; ++i)
    for (int d = 0; d < dof; ++d) {
      u[i][d] = y[static_cast<size_t>(i) * dof + d];
      ud[i][d] = yp[static_cast<size_t>(i) * dof + d];
    }
  DMDAVecRestoreArrayDOF(c.da, U, &u);
  DMDAVecRestoreArrayDOF(c.da, Ud, &ud);
  Mat J = jacobian_matrix(c);
  ijacobian(nullptr, 0.0, U, Ud, shift, J, J, &c);
  const PetscInt n = static_cast<PetscInt>(nx) * dof;
  std::vector<double> mine(static_cast<size_t>(n) * n, 0.0), all(mine.size());
  PetscInt lo, hi;
  MatGetOwnershipRange(J, &lo, &hi);
  for (PetscInt r = lo; r < hi; ++r) {
    PetscInt count;
    const PetscInt* cols;
    const PetscScalar* vals;
    MatGetRow(J, r, &count, &cols, &vals);
    for (PetscInt k = 0; k < count; ++k) mine[static_cast<size_t>(r) * n + cols[k]] = vals[k];
    MatRestoreRow(J, r, &count, &cols, &vals);
  }
  MPI_Allreduce(mine.data(), all.data(), static_cast<int>(mine.size()), MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  MatDestroy(&J);
  VecDestroy(&U);
  VecDestroy(&Ud);
  DMDestroy(&c.da);
  return Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(all.data(), n, n);
}

}  // namespace plane2d_petsc
}  // namespace gwflow

extern "C" const gwflow::Plane2dBackend* gwflow_plane2d_backend() {
  namespace b = gwflow::plane2d_petsc;
  static const gwflow::Plane2dBackend backend{b::petsc_version, b::initialize, b::finalize,
                                              b::all,           b::integrate_plane, b::plane_jacobian};
  return &backend;
}
