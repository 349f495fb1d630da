// Pseudo-arclength continuation and Newton's homotopy (numerics/nonlinear.hpp) on problems whose
// branches are known in closed form (a folding parabola, a stepped line, a pitchfork,
// Freudenstein and Roth's function), and the steady solver's use of them.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/long_wave.hpp"
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/sweep.hpp"
#include "gwflow/continuum/transient/column.hpp"

#include "steady_support.hpp"

using namespace gwflow;
using namespace gwflow::testing_support;

namespace {

// r(x, λ) = λ − x(1 − x): one unknown, a fold at (x, λ) = (½, ¼), known analytically.
struct FoldingParabola : NonlinearProblem {
  double lambda = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    r[0] = lambda - x[0] * (1.0 - x[0]);
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = 2.0 * x[0] - 1.0;
  }
};

// Pseudo-arclength continuation on a branch that folds back: r(x, λ) = λ − x(1 − x) rises from
// (0, 0) to its fold at (x, λ) = (½, ¼) and returns through λ = 0 at x = 1 — the target λ = 1 is
// not on it. Before the stop at a tenth of the span past the start, such a path ran on to
// λ → −∞ (in the homotopy, whose scene is clamped below λ = 0, to −1,900 after 2,000 steps).
// Expected: the path passes the fold (one fold counted) and stops soon after crossing λ = −0.1.
TEST(Continuation, StopsWhenTheBranchTurnsBackPastItsStart) {
  FoldingParabola p;
  Vector x(1);
  x[0] = 0.0;
  ContinuationOptions o;
  const ContinuationReport rep =
      arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o);
  EXPECT_FALSE(rep.reached);
  EXPECT_EQ(rep.folds, 1);
  EXPECT_NE(rep.message.find("turned back"), std::string::npos) << rep.message;
  EXPECT_LT(rep.last_parameter, -0.1);
  EXPECT_GT(rep.last_parameter, -0.1 - o.max_step);  // one step past the line at most
  EXPECT_LT(rep.steps, 200);
  EXPECT_GT(x[0], 1.0);  // on the returning side of the fold
}

// A residual with a floor Newton cannot get under: r = x − λ ± δ (+ from x = λ on), a jump of 2δ
// where its root would be, with the Jacobian taken as 1 (the jump left out, as a closure's switch
// sharper than the Jacobian resolves would be), so |r| ≥ δ everywhere. With
// δ = 1e-7 the corrector (1e-5) follows the path, the final Newton (1e-10) stagnates, and the end
// is accepted only with accept_stagnated_end, the steady solver's own final rule (|r| < √tolerance
// = 1e-5); with δ = 1e-4 (corrector 1e-3) it is above that and refused even then.
struct SteppedLine : NonlinearProblem {
  double lambda = 0.0, jump = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    const double d = x[0] - lambda;
    r[0] = d + (d >= 0.0 ? jump : -jump);
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = 1.0;
  }
};

TEST(Continuation, AStagnatedEndIsAcceptedOnlyOnRequestAndBelowTheRootOfTheTolerance) {
  auto run = [](double jump, bool accept, double corrector) {
    SteppedLine p;
    p.jump = jump;
    Vector x = Vector::Zero(1);  // on the path at λ = 0
    ContinuationOptions o;
    o.tolerance = corrector;
    o.accept_stagnated_end = accept;
    return arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o);
  };
  const ContinuationReport strict = run(1e-7, false, 1e-5);
  EXPECT_FALSE(strict.reached);
  EXPECT_NE(strict.message.find("final Newton at the target failed"), std::string::npos) << strict.message;
  const ContinuationReport accepted = run(1e-7, true, 1e-5);
  EXPECT_TRUE(accepted.reached) << accepted.message;
  EXPECT_NE(accepted.message.find("stagnated"), std::string::npos) << accepted.message;
  const ContinuationReport above = run(1e-4, true, 1e-3);
  EXPECT_FALSE(above.reached) << above.message;
  EXPECT_NE(above.message.find("final Newton at the target failed"), std::string::npos) << above.message;
}

// Newton alone on the same stepped line: from x = 0.5 its steps jump across the step and |r|
// stays at 2δ = 2e-7. Without a stagnation level (the default) it runs out of iterations there;
// with 1e-5 (the warm start's, √tolerance) it ends as converged at the first step that cannot
// lower |r|; a floor above the level (δ = 1e-4) is refused even with it.
TEST(Newton, AStagnatedStateIsAcceptedOnlyBelowTheStagnationLevel) {
  auto run = [](double jump, double level) {
    SteppedLine p;
    p.jump = jump;
    Vector x = Vector::Constant(1, 0.5);
    NewtonOptions o;
    o.initial_pseudo_time = 0.0;
    o.max_iterations = 30;
    o.stagnation_level = level;
    const NewtonReport r = newton_solve(p, x, o);
    return std::make_pair(r, x[0]);
  };
  const auto [strict, x_strict] = run(1e-7, 0.0);
  EXPECT_FALSE(strict.converged) << strict.message;
  EXPECT_EQ(strict.iterations, 29);
  const auto [stagnated, x_stagnated] = run(1e-7, 1e-5);
  EXPECT_TRUE(stagnated.converged) << stagnated.message;
  EXPECT_NE(stagnated.message.find("stagnated"), std::string::npos) << stagnated.message;
  EXPECT_LT(stagnated.iterations, 5);
  EXPECT_LE(stagnated.residual_norm, 2e-7 * (1 + 1e-9));
  EXPECT_LT(std::abs(x_stagnated), 3e-7);  // at the step, within the floor
  const auto [above, x_above] = run(1e-4, 1e-5);
  EXPECT_FALSE(above.converged) << above.message;
}

// The same parabola λ = x (1 − x) (its fold at λ = 1/4, analytically) from λ = 0.12 on its lower
// limb toward 1, with the family's members declared to exist only above λ = 0.06 (the depth start
// stops a depth leg at half its first depth): the path passes the fold, comes back down the upper
// limb, and ends once below 0.06, before the generic guard (a tenth of the span below the start,
// 0.032) would stop it.
TEST(Continuation, EndsBelowTheFamilysLowestParameter) {
  FoldingParabola p;
  Vector x(1);
  x[0] = 0.5 * (1.0 - std::sqrt(1.0 - 4.0 * 0.12));
  ContinuationOptions o;
  o.lowest_parameter = 0.06;
  o.initial_step = o.max_step = 0.01;  // steps short enough to tell the two guards apart
  const ContinuationReport rep =
      arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.12, 1.0, o);
  EXPECT_FALSE(rep.reached);
  EXPECT_EQ(rep.folds, 1);
  EXPECT_NE(rep.message.find("turned back below 0.06"), std::string::npos) << rep.message;
  EXPECT_LT(rep.last_parameter, 0.06);
  EXPECT_GT(rep.last_parameter, 0.12 - 0.1 * 0.88);
  EXPECT_GT(x[0], 0.5);  // on the upper limb, past the fold
}

// The singular points of the two branches above, where they are known analytically: the
// parabola's fold at λ = 1/4, and the pitchfork r(x, λ) = x (λ − x²) + δ, whose trivial branch
// x = 0 (δ = 0) crosses the parabola λ = x² at the branch point (0, 0). The fold changes only
// sign det J (2x − 1: −1 below, +1 above); the branch point changes the bordered determinant's
// sign too. With δ = 0.01 the pitchfork is broken: the branch through (0.0099, −1) is
// λ = x² − δ/x, monotone in x (dλ/dx = 2x + δ/x² > 0), and has no singular point at all.
struct Pitchfork : NonlinearProblem {
  double lambda = 0.0, imperfection = 0.0;
  int size() const override { return 1; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(1);
    r[0] = x[0] * (lambda - x[0] * x[0]) + imperfection;
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(1, 1);
    J.insert(0, 0) = lambda - 3.0 * x[0] * x[0];
  }
};

TEST(Continuation, LocatesFoldsAndBranchPointsByTheSignsOfItsDeterminants) {
  ContinuationOptions o;
  o.locate_singular_points = true;
  auto brackets = [](const SingularPoint& p, double at) {  // a branch point lies between its neighbours
    return std::min(p.parameter_before, p.parameter_after) <= at && at <= std::max(p.parameter_before, p.parameter_after);
  };
  {
    FoldingParabola p;
    Vector x = Vector::Zero(1);
    int points = 0, signs_right = 0;
    const ContinuationReport rep = arclength_continuation(
        ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, o, [&](const BranchPoint& b) {
          ++points;
          signs_right += b.jacobian_sign == (b.state[0] > 0.5 ? 1 : -1);
        });
    EXPECT_EQ(signs_right, points);  // sign det J = sign(2x − 1) at every point
    ASSERT_EQ(rep.singular_points.size(), 1u);
    EXPECT_EQ(rep.singular_points[0].kind, "fold");
    // λ turns at the fold: both neighbours lie below 1/4, within a step of it.
    const SingularPoint& f = rep.singular_points[0];
    EXPECT_LT(std::max(f.parameter_before, f.parameter_after), 0.25);
    EXPECT_GT(std::min(f.parameter_before, f.parameter_after), 0.25 - o.max_step);
  }
  {
    Pitchfork p;
    Vector x = Vector::Zero(1);
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, -1.0, 1.0, o);
    EXPECT_TRUE(rep.reached) << rep.message;
    EXPECT_NEAR(x[0], 0.0, 1e-12);  // through the branch point on the trivial branch
    ASSERT_EQ(rep.singular_points.size(), 1u);
    EXPECT_EQ(rep.singular_points[0].kind, "branch point");
    EXPECT_TRUE(brackets(rep.singular_points[0], 0.0));
  }
  {
    Pitchfork p;
    p.imperfection = 0.01;
    p.lambda = -1.0;
    Vector x = Vector::Constant(1, 0.0099);
    const NewtonReport n = newton_solve(p, x, NewtonOptions{});
    ASSERT_TRUE(n.converged) << n.message;
    // Steps short enough to stay on the branch where it bends round (0, δ^(1/3)): with the default
    // (up to half the span) the path jumps to the branch x ≈ −δ/λ near the broken crossing.
    ContinuationOptions fine = o;
    fine.initial_step = fine.max_step = 0.01;
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, -1.0, 1.0, fine);
    EXPECT_TRUE(rep.reached) << rep.message;
    EXPECT_GT(x[0], 1.0);  // on the upper limb: x² − 0.01/x = 1
    EXPECT_TRUE(rep.singular_points.empty());
  }
  // Not asked for, nothing is located.
  {
    FoldingParabola p;
    Vector x = Vector::Zero(1);
    const ContinuationReport rep =
        arclength_continuation(ParameterFamily{&p, [&](double l) { p.lambda = l; }}, x, 0.0, 1.0, ContinuationOptions{});
    EXPECT_TRUE(rep.singular_points.empty());
  }
}

// Freudenstein and Roth's function (Moré, Garbow & Hillstrom 1981, problem 2): its one root is
// (5, 4), and from (0.5, −2) and (15, −2) Newton runs into the local minimum of |r| near
// (11.41, −0.8968), where the Jacobian is singular; damped and pseudo-transient iterations stall
// there. Newton's homotopy from the same starts passes two folds, dipping to λ ≈ −0.69 on the way
// (measured), and ends at (5, 4); with the default turn-back guard (a tenth of the span) it stops.
struct FreudensteinRoth : NonlinearProblem {
  int size() const override { return 2; }
  void residual(const Vector& x, Vector& r) const override {
    r.resize(2);
    r[0] = -13.0 + x[0] + ((5.0 - x[1]) * x[1] - 2.0) * x[1];
    r[1] = -29.0 + x[0] + ((x[1] + 1.0) * x[1] - 14.0) * x[1];
  }
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override {
    residual(x, r);
    J.resize(2, 2);
    J.insert(0, 0) = 1.0;
    J.insert(0, 1) = 10.0 * x[1] - 3.0 * x[1] * x[1] - 2.0;
    J.insert(1, 0) = 1.0;
    J.insert(1, 1) = 3.0 * x[1] * x[1] + 2.0 * x[1] - 14.0;
  }
};

TEST(Continuation, NewtonsHomotopyPassesTheFoldsWhereNewtonStalls) {
  const FreudensteinRoth p;
  for (const auto& [a, b] : {std::pair{0.5, -2.0}, std::pair{15.0, -2.0}}) {
    Vector x(2);
    x << a, b;
    EXPECT_FALSE(newton_solve(p, x, NewtonOptions{}).converged);
    x << a, b;
    ContinuationOptions guarded;
    EXPECT_FALSE(newton_homotopy(p, x, guarded).reached);
    x << a, b;
    ContinuationOptions o;
    o.turn_back_span = 1.0;
    double lowest = 0.0;
    const ContinuationReport rep =
        newton_homotopy(p, x, o, [&](const BranchPoint& point) { lowest = std::min(lowest, point.parameter); });
    ASSERT_TRUE(rep.reached) << rep.message;
    EXPECT_EQ(rep.folds, 2);
    EXPECT_LT(lowest, -0.5);
    EXPECT_NEAR(x[0], 5.0, 1e-9);
    EXPECT_NEAR(x[1], 4.0, 1e-9);
  }
}

// A continuation in scene.depth (gwflow solve --continue scene.depth=a:b) must end on the solution
// that a cold solve at b gives: the grid follows the depth (a grid that kept the first depth, with
// only the inventory α0 h changed, would give a different column).
TEST(SteadyRigid, ContinuationInDepthEndsOnTheDirectSolution) {
  const Solved& base = cached("rigid_bed.toml");
  ASSERT_TRUE(base.report.converged);
  const double h0 = base.scene.depth, h1 = 1.1 * h0;
  SteadyProblem p(base.scene, base.problem->grid());
  Vector x = base.x;
  ParameterFamily family{&p, [&](double h) {
                           Scene s = base.scene;
                           s.depth = h;
                           p.set_scene(s);
                         }};
  ContinuationOptions copt;
  copt.final_tolerance = base.scene.numerics.tolerance;
  const ContinuationReport c = arclength_continuation(family, x, h0, h1, copt);
  ASSERT_TRUE(c.reached) << c.message;
  EXPECT_NEAR(p.grid().faces.back(), h1, 1e-12 * h1);
  const Solved direct = solve("rigid_bed.toml", {fmt::format("scene.depth={:.17g}", h1)});
  ASSERT_TRUE(direct.report.converged) << direct.report.message;
  Solved continued;
  continued.scene = p.scene();
  continued.problem = std::make_unique<SteadyProblem>(p.scene(), p.grid());
  continued.x = x;
  EXPECT_LT(profile_difference(continued, direct, true), 1e-6);
}

// The stress sweep's case_32 (the sweep's exact inputs): 48 mm of 0.55 mm grains in water at α0 = 0.647, a
// dense plug sliding at 10.8 m/s on an erodible bed at 19.6°. Without the grid sequence the easy
// paths fail on it, and the transient start's and the depth start's last legs reach the scene with
// their final Newton stagnated at a scaled residual of 1.7e-8 (the rows of the plug's top cells
// taking turns, 1e4 above the residual's round-off level, the linear solve exact). The steady
// solver accepts an end below √tolerance = 1e-5, and a leg that ends at the scene takes that rule
// (ContinuationOptions::accept_stagnated_end): the transient start solves it. Independent of
// Newton's residual: the state must close its momentum and Θ budgets. With the grid sequence (the
// default), whose carry between grids takes the same rule, the easy path solves it, and it must be
// the same flow.
TEST(SteadyErodible, ALegEndingAtTheSceneTakesTheSolversFinalAcceptance) {
  Scene s = stress_sweep_scene_inputs("case_32");
  s.numerics.grid_sequencing = false;  // the route whose legs end stagnated
  const auto p = steady_problem_on(s, s.numerics.cells);
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  EXPECT_TRUE(rep.transient_start) << rep.message;
  EXPECT_LT(rep.residual_norm, std::sqrt(p->scene().numerics.tolerance));
  EXPECT_LT(budget_residual(*p, x), kBudgetTolerance);
  EXPECT_GT(summarize(*p, x).surface_solid_velocity, 10.0);  // the plug slides (measured 10.76 m/s)
  // Its long-wave neighbours stagnate alike (3e-8): Newton from the flow takes the same rule.
  LongWaveOptions neighbours;
  neighbours.derivatives = FamilyDerivatives::differences;
  const LongWaveResult lw = long_wave_stability(*p, x, neighbours);
  EXPECT_EQ(lw.continued_solves, 0);
  EXPECT_TRUE(std::isfinite(lw.max_growth_rate));
  // The default route: the grid sequence, to the same flow.
  const auto q = stress_sweep_scene("case_32");
  Vector y;
  const SolveReport sequenced = solve_steady(*q, y);
  ASSERT_TRUE(sequenced.converged) << sequenced.message;
  EXPECT_NE(sequenced.message.find("grid sequence"), std::string::npos) << sequenced.message;
  EXPECT_LT(relative_difference(steady_profiles(*q, y), steady_profiles(*p, x), steady_fields(), true).worst, 1e-6);
}

}  // namespace
