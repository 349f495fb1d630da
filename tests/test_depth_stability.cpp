// The depth-only spectrum of a steady flow (stability/depth_modes.hpp): the balanced pencil, the
// check against a second difference step, the regularised plug's modes told from the flow's, and
// a failure's uncarried coarse flow with its spectrum.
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

// ‖(∂F/∂y + λ ∂F/∂y') v‖ / ‖∂F/∂y v‖ of the leading mode of `st` (linear_stability with its
// eigenvector), with ∂F/∂y v by central differences along v's real and imaginary parts and
// ∂F/∂y' v exactly (F is linear in y'): the eigenpair checked against the linearised residual
// itself, not the QZ that found it.
double eigenpair_residual(const TransientProblem& tp, const StabilityResult& st) {
  const std::complex<double> lambda = st.modes.at(0).rate;
  const int n = tp.size();
  const std::vector<double> sc = tp.scales();
  const Eigen::VectorXcd& v = st.modes[0].vector;
  double vmax = 0.0;
  for (int k = 0; k < n; ++k) vmax = std::max(vmax, std::abs(v[k]) / sc[k]);
  const double eps = 1e-7 / vmax;
  const Vector& y = st.equilibrium;
  const Vector zero = Vector::Zero(n);
  auto apply = [&](const Vector& dir, Vector& jv, Vector& mv) {
    Vector fp(n), fm(n), f0(n), fv(n);
    const Vector yp = y + eps * dir, ym = y - eps * dir;
    if (!tp.residual(yp.data(), zero.data(), fp.data()) || !tp.residual(ym.data(), zero.data(), fm.data()) ||
        !tp.residual(y.data(), zero.data(), f0.data()) || !tp.residual(y.data(), dir.data(), fv.data()))
      throw std::runtime_error("eigenpair_residual: a perturbed state is not admissible");
    jv = (fp - fm) / (2.0 * eps);
    mv = fv - f0;
  };
  Vector jr, mr, ji, mi;
  apply(v.real(), jr, mr);
  apply(v.imag(), ji, mi);
  const std::complex<double> i(0.0, 1.0);
  const Eigen::VectorXcd jv = jr.cast<std::complex<double>>() + i * ji.cast<std::complex<double>>();
  const Eigen::VectorXcd mv = mr.cast<std::complex<double>>() + i * mi.cast<std::complex<double>>();
  return (jv + lambda * mv).norm() / jv.norm();
}

// A stress-sweep case's steady flow, and the same state as the transient column's equilibrium.
struct SweepEquilibrium {
  std::unique_ptr<SteadyProblem> problem;
  Vector x;
  std::unique_ptr<TransientProblem> transient;
  Vector y;
};

SweepEquilibrium sweep_equilibrium(const std::string& name) {
  SweepEquilibrium e;
  e.problem = stress_sweep_scene(name);
  const SolveReport rep = solve_steady(*e.problem, e.x);
  if (!rep.converged) throw std::runtime_error(fmt::format("{} did not converge: {}", name, rep.message));
  e.transient = std::make_unique<TransientProblem>(e.problem->scene(), e.problem->grid());
  e.y = e.transient->from_steady(*e.problem, e.x);
  return e;
}

// The componentwise backward error of the leading mode of `st` as an eigenpair of the pencil
// linear_stability solves (∂F/∂y by central differences at kStabilityJacobianStep of each
// unknown's scale, ∂F/∂y' exactly): max_i |(A v + λ B v)_i| / (|A| |v| + |λ| |B| |v|)_i, which no
// scaling of rows or columns changes (Oettli–Prager).
double pencil_backward_error(const TransientProblem& tp, const StabilityResult& st) {
  const int n = tp.size();
  const std::vector<double> sc = tp.scales();
  const Vector& y = st.equilibrium;
  const Vector zero = Vector::Zero(n);
  Eigen::MatrixXd A(n, n), B(n, n);
  Vector fp(n), fm(n), f0(n);
  tp.residual(y.data(), zero.data(), f0.data());
  for (int j = 0; j < n; ++j) {
    Vector y1 = y;
    const double e = kStabilityJacobianStep * sc[j];
    y1[j] += e;
    tp.residual(y1.data(), zero.data(), fp.data());
    y1[j] -= 2.0 * e;
    tp.residual(y1.data(), zero.data(), fm.data());
    A.col(j) = (fp - fm) / (2.0 * e);
    Vector e_j = zero;
    e_j[j] = 1.0;
    tp.residual(y.data(), e_j.data(), fp.data());
    B.col(j) = fp - f0;
  }
  const std::complex<double> lambda = st.modes.at(0).rate;
  const Eigen::VectorXcd& v = st.modes[0].vector;
  const Eigen::VectorXcd r = A.cast<std::complex<double>>() * v + lambda * (B.cast<std::complex<double>>() * v);
  const Eigen::VectorXd bound = A.cwiseAbs() * v.cwiseAbs() + std::abs(lambda) * (B.cwiseAbs() * v.cwiseAbs());
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
    if (bound[i] > 0) worst = std::max(worst, std::abs(r[i]) / bound[i]);
  return worst;
}

// The stress sweep's case_89 (exact inputs) on the sweep's 100 cells, the transient and depth starts off (so
// that it fails in seconds, as the full cold path does in 234 s): the coarse start solves it on 50
// cells (from 25) and cannot carry that flow to 100. The failure must hand the 50-cell flow back
// (SolveReport::uncarried_flow): a steady state of the scene on 50 cells, its budgets closed. Its
// depth-only spectrum (depth_stability) says whether it is a flow that could be seen: it is
// unstable (measured: 6 growing modes, the fastest at 23.8 1/s, oscillating at 321 1/s). The
// leading eigenpair is checked against the linearised transient residual itself, by finite
// differences and not the QZ: ‖(∂F/∂y + λ ∂F/∂y') v‖ ≪ ‖∂F/∂y v‖.
TEST(SteadyErodible, FailureHandsBackTheUncarriedCoarseFlowAndItsSpectrum) {
  Scene s = stress_sweep_scene("case_89")->scene();
  s.numerics.transient_start = s.numerics.depth_start = s.numerics.front_following_start = false;
  auto fine = steady_problem_on(s, 100);
  Vector x;
  const SolveReport rep = solve_steady(*fine, x);
  ASSERT_FALSE(rep.converged);
  ASSERT_EQ(rep.uncarried_flow_cells, 50) << rep.message;
  const auto coarse = steady_problem_on(s, 50);
  ASSERT_EQ(rep.uncarried_flow.size(), coarse->size());
  EXPECT_LT(budget_residual(*coarse, rep.uncarried_flow), kBudgetTolerance);
  const DepthStability d = depth_stability(*coarse, rep.uncarried_flow);
  ASSERT_EQ(d.verdict, StabilityVerdict::unstable) << d.message;
  EXPECT_EQ(d.cells, 50);
  EXPECT_GT(d.unstable_modes, 0);
  EXPECT_GT(d.max_growth_rate, 0.0);
  // The same leading eigenvalue with its eigenvector computed (depth_stability skips it).
  const TransientProblem tp(coarse->scene(), coarse->grid());
  const StabilityResult st = linear_stability(tp, tp.from_steady(*coarse, rep.uncarried_flow), 1);
  ASSERT_EQ(st.modes.size(), 1u);
  const std::complex<double> lambda = st.modes[0].rate;
  EXPECT_NEAR(lambda.real(), d.max_growth_rate, 1e-8 * std::abs(lambda));
  EXPECT_NEAR(std::abs(lambda.imag()), d.angular_frequency, 1e-8 * std::abs(lambda));
  const double relative = eigenpair_residual(tp, st);
  EXPECT_LT(relative, 1e-4);
  // The plain pencil (what linear_stability solved before it balanced every pencil), where its QZ
  // converges: the same leading eigenvalue, and its eigenvector an eigenvector of the linearisation,
  // so the balanced one's, scaled back, is right.
  const StabilityResult plain = linear_stability(tp, tp.from_steady(*coarse, rep.uncarried_flow), 1, false);
  ASSERT_EQ(plain.modes.size(), 1u);
  EXPECT_TRUE(st.balanced);
  EXPECT_FALSE(plain.balanced);
  const std::complex<double> b = plain.modes[0].rate;  // of a complex pair, either may come first
  EXPECT_NEAR(std::min(std::abs(b - lambda), std::abs(b - std::conj(lambda))), 0.0, 1e-8 * std::abs(lambda));
  EXPECT_EQ(plain.unstable, st.unstable);
  EXPECT_LT(eigenpair_residual(tp, plain), 1e-4);
  std::printf("case 89: the uncarried 50-cell flow (surface u_s %.3f m/s): %d growing depth-only modes, the fastest "
              "λ = %.4g %+.4gi 1/s; eigenpair residual %.1e\n",
              summarize(*coarse, rep.uncarried_flow).surface_solid_velocity, d.unstable_modes, lambda.real(),
              lambda.imag(), relative);
}

// The stress sweep's case_10 (exact inputs), 103 mm of dry grains on an erodible bed at 29.8°, with an
// atmosphere down to αs ~ 1e-33 and Θ ~ 5e-14: its spectrum's pencil has rows and columns some 30
// decades apart. linear_stability balances every pencil by powers of 2; on this one the plain QZ
// loses eigenvalues (measured: 307 finite of the pencil's 398, the atmosphere's β below the
// 1e-10 cut; on other dry columns, 101, 891 and 525, it does not converge at all). The balanced
// pencil must have as many finite eigenvalues as ∂F/∂y' has nonzero rows: the transient's
// unknowns less its algebraic rows (the bed conditions), counted here from ∂F/∂y' itself, which
// the residual gives exactly (F is linear in y'). That the balanced pencil's eigenvalues and
// eigenvectors, scaled back, are right is checked where both converge, on case 89's 50-cell flow
// (FailureHandsBackTheUncarriedCoarseFlowAndItsSpectrum).
// depth_stability's verdict from its two spectra (the Jacobian differenced at 1e-7 and 1e-6 of
// each unknown's scale): leading with positive growth rates within 10 % of each other is
// unstable, even where one spectrum's round-off bound counts no growing mode; growing in neither
// is stable, whatever the leading rates (both within round-off of 0); anything else says the
// spectrum's lead is the difference quotient's, not the flow's. The value pairs are leading rates
// that stress-sweep flows gave at the two steps (which flows: tests/data/README.md); the others
// are made up.
TEST(DepthStability, VerdictNeedsBothSpectraToAgree) {
  EXPECT_EQ(depth_verdict(2, 0.034356, 2, 0.034356), StabilityVerdict::unstable);
  EXPECT_EQ(depth_verdict(1, 0.178867, 1, 0.178124), StabilityVerdict::unstable);
  EXPECT_EQ(depth_verdict(0, 7.34416, 2, 7.30099), StabilityVerdict::unstable);
  EXPECT_EQ(depth_verdict(11, 749141.0, 3, 5.8552), StabilityVerdict::unresolved);
  EXPECT_EQ(depth_verdict(0, 6.86e-6, 0, 5.22e-6), StabilityVerdict::stable);
  EXPECT_EQ(depth_verdict(14, 14306.4, 1, 0.00187459), StabilityVerdict::unresolved);
  EXPECT_EQ(depth_verdict(67, 0.199634, 67, 0.199634), StabilityVerdict::unstable);
  EXPECT_EQ(depth_verdict(3, 1.0, 3, 1.2), StabilityVerdict::unresolved);   // 17 % apart
  EXPECT_EQ(depth_verdict(3, 1.0, 3, 1.09), StabilityVerdict::unstable);    // 8 % apart
  EXPECT_EQ(depth_verdict(2, 0.2, 0, -0.1), StabilityVerdict::unresolved);  // grows in one only
  EXPECT_EQ(depth_verdict(0, -0.1, 2, 0.2), StabilityVerdict::unresolved);
}

TEST(SteadyErodible, DepthSpectrumOfADryColumnUnderAnAtmosphereNeedsTheBalancedPencil) {
  auto p = stress_sweep_scene("case_10");
  Vector x;
  const SolveReport rep = solve_steady(*p, x);
  ASSERT_TRUE(rep.converged) << rep.message;
  const TransientProblem tp(p->scene(), p->grid());
  const Vector y = tp.from_steady(*p, x);
  const int n = tp.size();
  const Vector zero = Vector::Zero(n);
  Vector f0(n), f1(n);
  ASSERT_TRUE(tp.residual(y.data(), zero.data(), f0.data()));
  std::vector<bool> differential(n, false);
  for (int j = 0; j < n; ++j) {
    Vector e = zero;
    e[j] = 1.0;
    tp.residual(y.data(), e.data(), f1.data());
    for (int i = 0; i < n; ++i)
      if (f1[i] != f0[i]) differential[i] = true;
  }
  const int rows = static_cast<int>(std::count(differential.begin(), differential.end(), true));
  const StabilityResult st = linear_stability(tp, y, 0);
  EXPECT_TRUE(st.balanced);
  EXPECT_EQ(static_cast<int>(st.eigenvalues.size()), rows);
  EXPECT_LT(rows, n);  // the bed conditions are algebraic
  const DepthStability d = depth_stability(*p, x);
  ASSERT_NE(d.verdict, StabilityVerdict::error) << d.message;
  std::printf("case 10: %d finite eigenvalues of %d unknowns (%d differential rows); %s, %d growing modes, leading "
              "λ = %.4g %+.4gi 1/s; equilibrium residual %.1e\n",
              static_cast<int>(st.eigenvalues.size()), n, rows, to_string(d.verdict), d.unstable_modes, d.max_growth_rate,
              d.angular_frequency, d.equilibrium_residual);
}

// The stress sweep's case_644 (exact inputs), 131 mm of 1.1 mm dry grains on a rigid bed at 29.5° (φ = 38.6°),
// most of it a plug creeping at the regularisation's rate. Its depth-only spectrum has a band of
// growing modes (measured: 67, at 0.18–0.20 1/s) that the plain QZ's round-off bound hid; they lie
// in the plug (the leading mode wholly in its cells sheared below 10 Ŝ_r) and grow faster as Ŝ_r falls
// (measured, the flow solved at each: 0.10, 0.11, 0.20, 0.48 and 1.23 1/s at Ŝ_r = 1e-2, 3e-3,
// 1e-3, 3e-4 and 1e-4): the Coulomb limit of the regularised plug has no bounded growth rate. Sweep
// case 126 (rigid, wet, 7.34 1/s), the other way: its leading mode is in the sheared layer and the
// same at the sharper Ŝ_r to 1e-3 (measured: 7.34416 and 7.34438 1/s). The plug band's eigenvectors
// are ill-conditioned (644's leading one: componentwise backward error 0.05 even refined, 0.27 as
// the QZ gives it); its eigenvalue is not (σ_min of the balanced A + λB at it: 0 to round-off,
// against 1.3e-5 at λ/2, measured).
TEST(DepthStability, PlugModesGrowAsTheRegularisationSharpensAndTheFlowsDoNot) {
  // The sweep's depth-only answer for its steady flow, printed.
  auto unstable_case = [](const char* name) {
    auto p = stress_sweep_scene(name);
    Vector x;
    EXPECT_TRUE(solve_steady(*p, x).converged);
    const DepthStability d = depth_stability(*p, x);
    EXPECT_EQ(d.verdict, StabilityVerdict::unstable) << d.message;
    EXPECT_TRUE(std::isfinite(d.sharper_growth_rate)) << d.message;
    std::printf("%s: %d growing, leading %.5g 1/s (%.3f weakly sheared), %.5g 1/s at Ŝ_r / √10\n", name,
                d.unstable_modes, d.max_growth_rate, d.mode_in_weak_shear, d.sharper_growth_rate);
    return d;
  };
  const DepthStability plug = unstable_case("case_644");
  EXPECT_GT(plug.unstable_modes, 10);
  EXPECT_NEAR(plug.check_growth_rate, plug.max_growth_rate, 1e-4 * plug.max_growth_rate);
  EXPECT_GT(plug.mode_in_weak_shear, 0.99);
  EXPECT_GT(plug.sharper_growth_rate, 1.5 * plug.max_growth_rate);
  const DepthStability flow = unstable_case("case_126");
  EXPECT_LT(flow.mode_in_weak_shear, 0.5);
  EXPECT_NEAR(flow.sharper_growth_rate, flow.max_growth_rate, 1e-3 * flow.max_growth_rate);
}

// The stress sweep's case_135 (rigid, wet): with Eigen's QZ the plain pencil's spectrum led with
// 2.22 ± 5.71i 1/s at both difference steps, and the balanced one with 118.5 ± 626i 1/s at both, a
// pair the plain spectrum did not have: Eigen's unbalanced QZ lost an eigenvalue (both pairs
// satisfied the pencil: backward errors 4.4e-9 balanced, 2.9e-7 plain, each refined). LAPACK's QZ
// (dggev, stability/qz.hpp), which the spectrum now takes, finds the pair on the plain pencil too:
// both must lead with it, to 1e-6 of it, and satisfy the pencil. The QZ's own eigenvector of the
// 118.5 pair need not satisfy it; two steps of inverse iteration (linear_stability) make it.
TEST(DepthStability, BalancedAndPlainPencilsLeadWithTheModeEigensQzLost) {
  const SweepEquilibrium e = sweep_equilibrium("case_135");
  const TransientProblem& tp = *e.transient;
  const Vector& y = e.y;
  const StabilityResult balanced = linear_stability(tp, y, 1);
  const StabilityResult plain = linear_stability(tp, y, 1, false);
  const std::complex<double> lead = balanced.modes.at(0).rate;
  EXPECT_GT(lead.real(), 100.0);
  double nearest = INFINITY;
  for (const auto& l : plain.eigenvalues) nearest = std::min(nearest, std::min(std::abs(l - lead), std::abs(l - std::conj(lead))));
  EXPECT_LT(nearest, 1e-6 * std::abs(lead));
  EXPECT_NEAR(plain.modes.at(0).rate.real(), lead.real(), 1e-6 * std::abs(lead));
  const double error = pencil_backward_error(tp, balanced), plain_error = pencil_backward_error(tp, plain);
  EXPECT_LT(error, 1e-6);
  EXPECT_LT(plain_error, 1e-4);
  std::printf("case 135: balanced leads with %.5g %+.5gi 1/s (backward error %.1e), plain with %.5g %+.5gi (%.1e); "
              "the plain spectrum's nearest to the balanced lead %.3g 1/s away\n",
              lead.real(), lead.imag(), error, plain.modes[0].rate.real(), plain.modes[0].rate.imag(), plain_error, nearest);
}

// The stress sweep's case_808 (rigid, dry, 155 mm of 7.7 mm grains at 28.3°): the plain QZ led its spectrum with
// 5.2, 0.055 and 1.7 1/s at difference steps 1e-7, 3e-8 and 1e-8 and with −2.3e-5 at 1e-6 (the
// sweep called it unstable, then unresolved). Balanced, it must be stable at every step from 1e-5
// to 1e-8: no growth rate above the QZ's round-off (measured: leading −2.3e-5 … −1.0e-5 1/s).
TEST(DepthStability, BalancedPencilOfARigidDryColumnIsStableAtEveryDifferenceStep) {
  const SweepEquilibrium e = sweep_equilibrium("case_808");
  const TransientProblem& tp = *e.transient;
  const Vector& y = e.y;
  for (double step : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const StabilityResult st = linear_stability(tp, y, 0, true, step);
    EXPECT_EQ(st.unstable, 0) << "step " << step << ": leading " << st.eigenvalues.front().real();
    std::printf("case 808, step %g: leading %.4g 1/s (|λ|max %.3g)\n", step, st.eigenvalues.front().real(), st.largest_rate);
  }
  EXPECT_EQ(depth_stability(*e.problem, e.x).verdict, StabilityVerdict::stable);
}

}  // namespace
