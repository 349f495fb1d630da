#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/numerics/nonlinear.hpp"
#include "stability/qz.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/core.h>

namespace gwflow {

namespace {
// ∂F/∂y at (0, y) by central differences (`step` of each unknown's scale).
Eigen::MatrixXd state_jacobian(const TransientProblem& problem, const Vector& y, double step) {
  const int n = problem.size();
  const Vector yp = Vector::Zero(n);
  const std::vector<double> sc = problem.scales();
  Eigen::MatrixXd A(n, n);
  Vector Fp(n), Fm(n);
  for (int j = 0; j < n; ++j) {
    const double e = step * sc[j];
    Vector y1 = y;
    y1[j] = y[j] + e;
    const bool ok_p = problem.residual(y1.data(), yp.data(), Fp.data());
    y1[j] = y[j] - e;
    const bool ok_m = problem.residual(y1.data(), yp.data(), Fm.data());
    if (!ok_p || !ok_m) throw std::invalid_argument("linear_stability: the equilibrium sits on the edge of admissible states");
    A.col(j) = (Fp - Fm) / (2.0 * e);
  }
  return A;
}
}  // namespace

Vector polished_equilibrium(const TransientProblem& problem, const Vector& y_given, double& residual_given,
                            double& residual_polished, double jacobian_step) {
  const int n = problem.size();
  const Vector yp = Vector::Zero(n);
  Vector F0(n);
  if (!problem.residual(y_given.data(), yp.data(), F0.data()))
    throw std::invalid_argument("linear_stability: the equilibrium is not an admissible state");
  residual_given = F0.cwiseAbs().maxCoeff();
  Vector y = y_given;
  for (int it = 0; it < 4 && F0.cwiseAbs().maxCoeff() > 1e-13; ++it) {
    const Vector step = state_jacobian(problem, y, jacobian_step).partialPivLu().solve(F0);
    const Vector trial = y - step;
    Vector Ft(n);
    if (!problem.residual(trial.data(), yp.data(), Ft.data()) || !(Ft.cwiseAbs().maxCoeff() < F0.cwiseAbs().maxCoeff()))
      break;
    y = trial;
    F0 = Ft;
  }
  residual_polished = F0.cwiseAbs().maxCoeff();
  return y;
}

StabilityResult linear_stability(const TransientProblem& problem, const Vector& y_given, int n_modes, bool balance,
                                 double jacobian_step) {
  const int n = problem.size();
  const Vector yp = Vector::Zero(n);
  Vector F0(n), Fp(n), Fm(n);
  StabilityResult out;
  const Vector y =
      polished_equilibrium(problem, y_given, out.equilibrium_residual, out.polished_residual, jacobian_step);
  out.equilibrium = y;
  problem.residual(y.data(), yp.data(), F0.data());
  // ∂F/∂y by central differences; ∂F/∂y' exactly, F being linear in y'.
  const Eigen::MatrixXd A = state_jacobian(problem, y, jacobian_step);
  Eigen::MatrixXd B(n, n);
  const std::vector<double> sc = problem.scales();
  for (int j = 0; j < n; ++j) {
    Vector yp1 = yp;
    yp1[j] = 1.0;
    problem.residual(y.data(), yp1.data(), Fp.data());
    B.col(j) = Fp - F0;
  }
  // The pencil balanced by powers of 2, D_r (A, B) D_c (as LAPACK's dggbal scales; Eigen's QZ does
  // not balance): the same eigenvalues, exact in binary, and its eigenvectors v' give the pencil's as
  // v = D_c v'. Why every pencil: its rows and columns lie up to 30 decades apart (a dry atmosphere at
  // αs ~ 1e-33, Θ ~ 1e-14; the regularised plug's ~1e5 Pa s rows), and on such pencils the plain
  // QZ either stalls or converges to wrong leading eigenvalues (growth rates of several 1/s on
  // rigid dry columns whose balanced pencil leads with a rate within ±1e-6 1/s of zero at every
  // difference step).
  Eigen::VectorXd col_scale = Eigen::VectorXd::Ones(n), row_scale = Eigen::VectorXd::Ones(n);
  GeneralizedEigen ges;  // LAPACK's QZ (stability/qz.hpp)
  double bscale = 0.0;  // of the pencil solved: the finite eigenvalues' β are above 1e-10 of it
  auto solve_plain = [&] {
    col_scale.setOnes();
    row_scale.setOnes();
    bscale = B.cwiseAbs().maxCoeff();
    ges = generalized_eigen(A, -B, n_modes > 0);  // eigenvectors only where modes are asked for
    out.balanced = false;
  };
  if (balance) {
    auto entry = [&](int i, int j) { return std::abs(A(i, j)) + std::abs(B(i, j)); };
    for (int sweep = 0; sweep < 10; ++sweep) {
      for (int i = 0; i < n; ++i) {
        double m = 0.0;
        for (int j = 0; j < n; ++j) m = std::max(m, entry(i, j) * col_scale[j]);
        if (m > 0) row_scale[i] = std::exp2(-std::round(std::log2(m)));
      }
      for (int j = 0; j < n; ++j) {
        double m = 0.0;
        for (int i = 0; i < n; ++i) m = std::max(m, entry(i, j) * row_scale[i]);
        if (m > 0) col_scale[j] = std::exp2(-std::round(std::log2(m)));
      }
    }
    const Eigen::MatrixXd As = row_scale.asDiagonal() * A * col_scale.asDiagonal();
    const Eigen::MatrixXd Bs = row_scale.asDiagonal() * B * col_scale.asDiagonal();
    bscale = Bs.cwiseAbs().maxCoeff();
    ges = generalized_eigen(As, -Bs, n_modes > 0);
    out.balanced = true;
    if (!ges.converged) solve_plain();  // the other way round from before; not met on the sweep
  } else {
    solve_plain();
  }
  if (!ges.converged) throw std::runtime_error("linear_stability: the QZ iteration did not converge");
  const auto& alphas = ges.alphas;
  const auto& betas = ges.betas;
  std::vector<int> finite;
  for (int k = 0; k < n; ++k)
    if (std::abs(betas[k]) > 1e-10 * bscale) finite.push_back(k);
  auto lambda = [&](int k) { return alphas[k] / betas[k]; };
  std::sort(finite.begin(), finite.end(), [&](int a, int b) { return lambda(a).real() > lambda(b).real(); });
  double largest = 0.0;
  for (int k : finite) largest = std::max(largest, std::abs(lambda(k)));
  out.largest_rate = largest;
  for (int k : finite) {
    out.eigenvalues.push_back(lambda(k));
    // Round-off of the balanced pencil's QZ: a backward error of n ε of the pencil, so the error of
    // a well-conditioned eigenvalue is up to n ε |λ|max (|λ|max up to ~1e10 1/s, the regularised
    // plug's stiff modes). Measured on the stress sweep: the smallest leading rates it gives (cases
    // 889, 152 and 860: 1e-11 … 3e-15 1/s at both difference steps) are 1e-20 … 1e-24 |λ|max; the
    // plain QZ's errors, up to ~1e-10 |λ|max (the old bound here), are gone with the balancing.
    // An ill-conditioned eigenvalue's larger error is what depth_stability's check sees.
    if (lambda(k).real() > kSpectrumRoundOff * n * largest) ++out.unstable;
  }
  if (n_modes <= 0) return out;
  const Eigen::MatrixXcd& V = ges.eigenvectors;
  const Grid& g = problem.grid();
  const int N = g.cells();
  const Eigen::MatrixXcd As = (row_scale.asDiagonal() * A * col_scale.asDiagonal()).cast<std::complex<double>>();
  const Eigen::MatrixXcd Bs = (row_scale.asDiagonal() * B * col_scale.asDiagonal()).cast<std::complex<double>>();
  for (int m = 0; m < std::min<int>(n_modes, static_cast<int>(finite.size())); ++m) {
    // The QZ's eigenvector, refined by two steps of inverse iteration on the pencil it solved:
    // within a band of close eigenvalues (a regularised plug's, dozens within a few % of each other)
    // Eigen's back-substituted eigenvector need not satisfy the pencil (componentwise backward
    // errors of order 0.1), while its eigenvalue does (σ_min(A + λB) = 0 to round-off).
    const std::complex<double> lam = lambda(finite[m]);
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(As + (lam + 1e-12 * (std::abs(lam) + 1.0)) * Bs);
    Eigen::VectorXcd w = V.col(finite[m]);
    for (int it = 0; it < 2; ++it) {
      Eigen::VectorXcd next = lu.solve(Bs * w);
      if (!next.allFinite() || next.norm() == 0.0) break;
      w = next / next.norm();
    }
    const Eigen::VectorXcd v = col_scale.cast<std::complex<double>>().asDiagonal() * w;
    // Phase: make the largest scaled component real.
    int kmax = 0;
    double vmax = 0.0;
    for (int k = 0; k < n; ++k)
      if (std::abs(v[k]) / sc[k] > vmax) vmax = std::abs(v[k]) / sc[k], kmax = k;
    const std::complex<double> phase = vmax > 0 ? std::abs(v[kmax]) / v[kmax] : 1.0;
    auto at = [&](int idx) { return (v[idx] * phase).real(); };
    std::vector<double> da(N), dus(N), duf(N), dth(N), dws(N);
    for (int i = 0; i < N; ++i) {
      const double lo = i > 0 ? at(problem.index_volume(i)) : 0.0, hi = i + 1 < N ? at(problem.index_volume(i + 1)) : 0.0;
      da[i] = (hi - lo) / g.widths[i];
      dus[i] = at(problem.index_us(i));
      duf[i] = problem.terms().fluid_phase ? at(problem.index_uf(i)) : NAN;
      dth[i] = at(problem.index_log_theta(i));
      const double wl = i > 0 ? at(problem.index_ws(i)) : 0.0, wh = i + 1 < N ? at(problem.index_ws(i + 1)) : 0.0;
      dws[i] = 0.5 * (wl + wh);
    }
    auto normalise = [](std::vector<double>& f) {
      double mx = 0.0;
      for (double x : f)
        if (std::isfinite(x)) mx = std::max(mx, std::abs(x));
      if (mx > 0)
        for (double& x : f) x /= mx;
    };
    for (auto* f : {&da, &dus, &duf, &dth, &dws}) normalise(*f);
    StabilityMode mode;
    mode.rate = lambda(finite[m]);
    mode.vector = v * phase;
    mode.shape.z = g.centres;
    mode.shape.add("d_alpha_s", da);
    mode.shape.add("d_u_s", dus);
    mode.shape.add("d_u_f", duf);
    mode.shape.add("d_log_theta", dth);
    mode.shape.add("d_w_s", dws);
    out.modes.push_back(std::move(mode));
  }
  return out;
}

StabilityVerdict depth_verdict(int unstable, double growth_rate, int check_unstable, double check_growth_rate) {
  if (unstable == 0 && check_unstable == 0) return StabilityVerdict::stable;
  // Each spectrum's own count is thresholded at n ε of its largest |λ|, which the regularised
  // plug's stiff modes make large and the difference step moves; the leading rate itself, where
  // both spectra give it, is the better witness. What would make it wrong moves with the step: the
  // difference quotient's error (~1e-9 of the Jacobian's terms), and a QZ that converges to wrong
  // leading eigenvalues on a badly scaled pencil (the reason every pencil is balanced).
  const bool agree = growth_rate > 0 && check_growth_rate > 0 &&
                     std::abs(check_growth_rate - growth_rate) <= 0.1 * std::max(check_growth_rate, growth_rate);
  return agree ? StabilityVerdict::unstable : StabilityVerdict::unresolved;
}

double mode_in_weak_shear(const TransientProblem& problem, const Vector& equilibrium, const Eigen::VectorXcd& v) {
  const Grid& g = problem.grid();
  const int N = g.cells();
  const auto cells = problem.cell_states(equilibrium.data());
  const std::vector<double> sc = problem.scales();
  const int per_cell = problem.size() / N;
  const double weak_rate = kWeakShearRate * problem.scene().numerics.strain_rate_regularisation;
  double in_weak = 0.0, total = 0.0;
  for (int i = 0; i < N; ++i) {
    const int lo = std::max(i - 1, 0), hi = std::min(i + 1, N - 1);
    const double shear = std::abs(cells[hi].us - cells[lo].us) / (g.centres[hi] - g.centres[lo]);
    double a = 0.0;
    for (int k = i * per_cell; k < (i + 1) * per_cell; ++k) a += std::norm(v[k] / sc[k]);
    total += a;
    if (shear < weak_rate) in_weak += a;
  }
  return total > 0 ? in_weak / total : NAN;
}

double sharper_regularisation_growth_rate(const SteadyProblem& problem, const Vector& x, std::string& why) {
  why.clear();
  try {
    // Continued from x in log Ŝ_r (a Newton step straight there fails on plugs).
    SteadyProblem sp = problem;
    const Scene base = problem.scene();
    auto sharpened = [&](double m) {
      Scene s = base;
      s.numerics.strain_rate_regularisation = base.numerics.strain_rate_regularisation * std::pow(10.0, m);
      return s;
    };
    ParameterFamily family{&sp, [&](double m) { sp.set_scene(sharpened(m)); }};
    ContinuationOptions o;
    o.final_tolerance = base.numerics.tolerance;
    o.accept_stagnated_end = true;  // a plug's rows stagnate at ~1e-7 (as the steady solver accepts)
    o.max_step = 0.1;
    Vector xs = x;
    const double to = -std::log10(kSharperRegularisation);
    const ContinuationReport rep = arclength_continuation(family, xs, 0.0, to, o);
    if (!rep.reached) {
      why = fmt::format("the flow was not continued to Ŝ_r / {:.4g}: {}", kSharperRegularisation, rep.message.substr(0, 200));
      return NAN;
    }
    const Scene sharp = sharpened(to);
    sp.set_scene(sharp);
    const TransientProblem ts(sharp, problem.grid());
    const StabilityResult rs = linear_stability(ts, ts.from_steady(sp, xs), 0);
    if (rs.eigenvalues.empty()) throw std::runtime_error("no finite eigenvalue");
    return rs.eigenvalues.front().real();
  } catch (const std::exception& e) {
    why = fmt::format("the spectrum at Ŝ_r / {:.4g}: {}", kSharperRegularisation, e.what());
    return NAN;
  }
}

DepthStability depth_stability(const SteadyProblem& problem, const Vector& x) {
  DepthStability out;
  out.cells = problem.grid().cells();
  try {
    const TransientProblem tp(problem.scene(), problem.grid());
    const Vector y = tp.from_steady(problem, x);
    const StabilityResult r = linear_stability(tp, y, 1);
    if (r.eigenvalues.empty()) throw std::runtime_error("no finite eigenvalue");
    out.mode_in_weak_shear = mode_in_weak_shear(tp, r.equilibrium, r.modes.front().vector);
    out.unstable_modes = r.unstable;
    out.equilibrium_residual = r.polished_residual;
    out.max_growth_rate = r.eigenvalues.front().real();
    out.angular_frequency = std::abs(r.eigenvalues.front().imag());
    // The check: ∂F/∂y differenced at 10× the step (the polish too, so each spectrum is about its
    // own polished equilibrium). Where the flow's own growth leads the spectrum it does not move
    // (on wet flows, by 1e-3 or less between steps 1e-5 and 1e-8); where the leading eigenvalues
    // are an error of the computation they move by their own size (see depth_verdict).
    const StabilityResult q = linear_stability(tp, y, 0, true, kDepthStabilityCheckStep);
    if (q.eigenvalues.empty()) throw std::runtime_error("no finite eigenvalue with the check's difference step");
    out.check_growth_rate = q.eigenvalues.front().real();
    out.verdict = depth_verdict(r.unstable, out.max_growth_rate, q.unstable, out.check_growth_rate);
    if (out.verdict == StabilityVerdict::unstable) {
      out.unstable_modes = std::max(r.unstable, 1);  // the leading one at least
      std::string why;
      out.sharper_growth_rate = sharper_regularisation_growth_rate(problem, x, why);
      if (!why.empty()) out.message = why;
    }
    if (out.verdict == StabilityVerdict::unresolved) {
      out.message = fmt::format("the leading eigenvalue depends on the Jacobian's difference step: Re λ = {:.4g} 1/s "
                                "({} growing) at {:g} of each unknown's scale, {:.4g} 1/s ({} growing) at {:g}",
                                out.max_growth_rate, r.unstable, kStabilityJacobianStep, out.check_growth_rate,
                                q.unstable, kDepthStabilityCheckStep);
    }
  } catch (const std::exception& e) {
    out.verdict = StabilityVerdict::error;
    out.message = e.what();
  }
  return out;
}

}  // namespace gwflow
