// Speed of the steady solver: each Table 1 case at N = 100 … 1600 from a cold start (uniform α0,
// linear velocity) and at N = 100 … 800 from a warm start (the solution at a slope 0.1° lower);
// one Newton iteration of each Table 1 case at N = 200 by its parts (residual, Jacobian, sparse
// LU, triangular solves) at its steady state; what leaving out each term a scene can do without
// saves in one Jacobian and one residual; a dilute warm start with and without its frictional
// closure; the transient column wet and dry: one residual, and a run from rest (0.5 s simulated,
// tolerance 1e-6).
// Run: build/bench/bench_steady [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/numerics/sparse_lu.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/transient/column.hpp"

using namespace gwflow;

namespace {
const char* kCases[] = {"erodible_bed.toml", "rigid_bed.toml"};

Scene scene(int which, int cells, std::vector<std::string> sets = {}) {
  sets.push_back("numerics.cells=" + std::to_string(cells));
  return load_case(std::string(GWFLOW_CASES_DIR) + "/" + kCases[which], sets);
}

SteadyProblem problem_of(const Scene& s) {
  return SteadyProblem(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
}

void BM_ColdStart(benchmark::State& st) {
  const Scene s = scene(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  int iterations = 0;
  for (auto _ : st) {
    SteadyProblem p = problem_of(s);
    Vector x;
    const SolveReport r = solve_steady(p, x);
    iterations = r.newton_iterations;
    if (!r.converged) st.SkipWithError(r.message.c_str());
  }
  st.counters["newton_iterations"] = iterations;
}

void BM_WarmStart(benchmark::State& st) {
  const int which = static_cast<int>(st.range(0)), cells = static_cast<int>(st.range(1));
  const Scene base = scene(which, cells);
  const Scene s = scene(which, cells, {fmt::format("scene.slope_deg={}", radians_to_degrees(base.slope) + 0.1)});
  SteadyProblem p0 = problem_of(base);
  Vector x0;
  solve_steady(p0, x0);
  int iterations = 0;
  for (auto _ : st) {
    SteadyProblem p = problem_of(s);
    Vector x;
    SolveOptions o;
    o.initial = x0;
    const SolveReport r = solve_steady(p, x, o);
    iterations = r.newton_iterations;
    if (!r.converged) st.SkipWithError(r.message.c_str());
  }
  st.counters["newton_iterations"] = iterations;
}

// One Newton iteration's parts at the steady state of case range(0), N = 200: 0 residual,
// 1 Jacobian (with the residual, as Newton takes them), 2 the sparse LU as Newton's iterations
// redo it (SparseLU: the pattern's analysis kept), 3 the triangular solves.
void BM_NewtonParts(benchmark::State& st) {
  SteadyProblem p = problem_of(scene(static_cast<int>(st.range(0)), 200));
  Vector x, r;
  if (!solve_steady(p, x).converged) st.SkipWithError("no steady state");
  SparseMatrix J;
  p.jacobian(x, r, J);
  SparseLU lu;
  lu.factorize(J);
  Vector dx;
  const int part = static_cast<int>(st.range(1));
  for (auto _ : st) {
    switch (part) {
      case 0: p.residual(x, r); benchmark::DoNotOptimize(r.data()); break;
      case 1: p.jacobian(x, r, J); benchmark::DoNotOptimize(J.valuePtr()); break;
      case 2: lu.factorize(J); benchmark::DoNotOptimize(&lu); break;
      default: dx = lu.solve(r); benchmark::DoNotOptimize(dx.data()); break;
    }
  }
  st.counters["unknowns"] = p.size();
}

// A dilute scene (rigid case, wet, α0 = 0.1 at 30.1°, e_d = 0.95: αs ≤ 0.37 < α_min = 0.5 at every
// depth) from a warm start 0.1° lower (30°: the cold path fails at 29.9° — the sweep's main
// failure class), with and without the solver's choice to leave the frictional closure
// (Eqs. 18–19) out.
Scene dilute(int cells, double slope_deg, bool frictional = true) {
  std::vector<std::string> sets = {"scene.mean_solid_fraction=0.1", "grains.restitution_dry=0.95",
                                   fmt::format("scene.slope_deg={}", slope_deg)};
  if (!frictional) sets.push_back("closures.frictional_stress=none");
  return scene(1, cells, sets);
}

// What skipping a term saves: one Jacobian (range(1) = 0) or one residual (1) of the rigid case at
// N = 200 with the full scene's terms, and with each term the scene can leave out left out (its
// Terms): 0 full, 1 dry (no fluid row, drag, buoyancy, Γ; e = e_d), 2 no sidewall (W = ∞),
// 3 e = e_d (no Stokes-number restitution) — at the full scene's steady state (the dry scene at its
// own first guess: its state has no fluid unknowns); then the frictional closure (Eqs. 18–19) where
// the solver leaves it out, a dilute scene (dilute() below) at its steady state: 4 with it, 5 without.
void BM_TermSkipping(benchmark::State& st) {
  const char* left_out[] = {nullptr, "scene.fluid=none", "scene.channel_width=inf", "closures.restitution=constant"};
  const int which = static_cast<int>(st.range(0));
  const bool dilute_scene = which >= 4;
  SteadyProblem full = problem_of(dilute_scene ? dilute(200, 30.0) : scene(1, 200));
  Vector x, r;
  solve_steady(full, x);
  SteadyProblem p = problem_of(dilute_scene            ? dilute(200, 30.0, which == 4)
                               : left_out[which] ? scene(1, 200, {left_out[which]})
                                                 : scene(1, 200));
  if (p.size() != full.size()) x = p.initial_guess();
  SparseMatrix J;
  const bool jacobian = st.range(1) == 0;
  for (auto _ : st) {
    if (jacobian) {
      p.jacobian(x, r, J);
      benchmark::DoNotOptimize(J.valuePtr());
    } else {
      p.residual(x, r);
      benchmark::DoNotOptimize(r.data());
    }
  }
  st.counters["unknowns"] = p.size();
}

void BM_WarmStartDilute(benchmark::State& st) {
  const bool skip = st.range(0) == 1;
  SteadyProblem p0 = problem_of(dilute(200, 30.0));
  Vector x0;
  solve_steady(p0, x0);
  const Scene s = dilute(200, 30.1);
  bool skipped = false;
  for (auto _ : st) {
    SteadyProblem p = problem_of(s);
    Vector x;
    SolveOptions o;
    o.initial = x0;
    o.skip_unneeded_closures = skip;
    const SolveReport r = solve_steady(p, x, o);
    if (!r.converged) st.SkipWithError(r.message.c_str());
    skipped = r.frictional_skipped;
  }
  st.counters["frictional_skipped"] = skipped;
}

// The transient column of the rigid case at N = 200, wet or dry (W = ∞ both, so the only
// difference is the fluid: its x-momentum row, drag, buoyancy and Γ).
TransientProblem transient_of(bool dry) {
  std::vector<std::string> sets = {"scene.channel_width=inf", "numerics.strain_rate_regularisation=0.1"};
  if (dry) sets.push_back("scene.fluid=none");
  const Scene s = scene(1, 200, sets);
  return TransientProblem(s, Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement));
}

void BM_TransientResidual(benchmark::State& st) {
  const TransientProblem p = transient_of(st.range(0) == 1);
  const Vector y = p.state_at_rest(1e-3);
  Vector yp = Vector::Zero(p.size()), F(p.size());
  for (auto _ : st) {
    p.residual(y.data(), yp.data(), F.data());
    benchmark::DoNotOptimize(F.data());
  }
  st.counters["unknowns"] = p.size();
}

void BM_TransientRun(benchmark::State& st) {
  TransientProblem p = transient_of(st.range(0) == 1);
  long steps = 0;
  for (auto _ : st) {
    Vector y = p.state_at_rest(1e-4 * p.scene().gravity * p.scene().grains.diameter);
    TransientOptions o;
    o.until = 0.5;
    o.output_interval = 0.5;
    const TransientReport r = integrate_transient(p, y, o);
    if (!r.completed) st.SkipWithError(r.message.c_str());
    steps = r.steps;
  }
  st.counters["steps"] = steps;
  st.counters["unknowns"] = p.size();
}
}  // namespace

BENCHMARK(BM_ColdStart)->ArgsProduct({{0, 1}, {100, 200, 400, 800, 1600}})->ArgNames({"case", "N"})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WarmStart)->ArgsProduct({{0, 1}, {100, 200, 400, 800}})->ArgNames({"case", "N"})->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_NewtonParts)->ArgsProduct({{0, 1}, {0, 1, 2, 3}})->ArgNames({"case", "part"})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TermSkipping)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}})->ArgNames({"left_out", "residual"})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WarmStartDilute)->Arg(0)->Arg(1)->ArgName("skip")->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_TransientResidual)->Arg(0)->Arg(1)->ArgName("dry")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientRun)->Arg(0)->Arg(1)->ArgName("dry")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
