#include "gwflow/continuum/stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace gwflow {

namespace {
// ∂F/∂y at (0, y) by central differences (step 1e-7 of each unknown's scale).
Eigen::MatrixXd state_jacobian(const TransientProblem& problem, const Vector& y) {
  const int n = problem.size();
  const Vector yp = Vector::Zero(n);
  const std::vector<double> sc = problem.scales();
  Eigen::MatrixXd A(n, n);
  Vector Fp(n), Fm(n);
  for (int j = 0; j < n; ++j) {
    const double e = 1e-7 * sc[j];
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

StabilityResult linear_stability(const TransientProblem& problem, const Vector& y_given, int n_modes) {
  const int n = problem.size();
  const Vector yp = Vector::Zero(n);
  Vector F0(n), Fp(n), Fm(n);
  if (!problem.residual(y_given.data(), yp.data(), F0.data()))
    throw std::invalid_argument("linear_stability: the equilibrium is not an admissible state");
  StabilityResult out;
  out.equilibrium_residual = F0.cwiseAbs().maxCoeff();
  Vector y = y_given;
  for (int it = 0; it < 4 && F0.cwiseAbs().maxCoeff() > 1e-13; ++it) {
    const Vector step = state_jacobian(problem, y).partialPivLu().solve(F0);
    const Vector trial = y - step;
    Vector Ft(n);
    if (!problem.residual(trial.data(), yp.data(), Ft.data()) || !(Ft.cwiseAbs().maxCoeff() < F0.cwiseAbs().maxCoeff()))
      break;
    y = trial;
    F0 = Ft;
  }
  out.polished_residual = F0.cwiseAbs().maxCoeff();
  out.equilibrium = y;
  // ∂F/∂y by central differences; ∂F/∂y' exactly, F being linear in y'.
  const Eigen::MatrixXd A = state_jacobian(problem, y);
  Eigen::MatrixXd B(n, n);
  const std::vector<double> sc = problem.scales();
  for (int j = 0; j < n; ++j) {
    Vector yp1 = yp;
    yp1[j] = 1.0;
    problem.residual(y.data(), yp1.data(), Fp.data());
    B.col(j) = Fp - F0;
  }
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(A, -B, true);
  if (ges.info() != Eigen::Success) throw std::runtime_error("linear_stability: the QZ iteration did not converge");
  const auto alphas = ges.alphas();
  const auto betas = ges.betas();
  std::vector<int> finite;
  const double bscale = B.cwiseAbs().maxCoeff();
  for (int k = 0; k < n; ++k)
    if (std::abs(betas[k]) > 1e-10 * bscale) finite.push_back(k);
  auto lambda = [&](int k) { return alphas[k] / betas[k]; };
  std::sort(finite.begin(), finite.end(), [&](int a, int b) { return lambda(a).real() > lambda(b).real(); });
  double largest = 0.0;
  for (int k : finite) largest = std::max(largest, std::abs(lambda(k)));
  for (int k : finite) {
    out.eigenvalues.push_back(lambda(k));
    // Round-off of the spectrum: |λ| up to ~1e8 1/s (the regularised plug) gives absolute errors
    // of ~1e-10 |λ|max in the small ones.
    if (lambda(k).real() > 1e-10 * largest) ++out.unstable;
  }
  const Eigen::MatrixXcd V = ges.eigenvectors();
  const Grid& g = problem.grid();
  const int N = g.cells();
  for (int m = 0; m < std::min<int>(n_modes, static_cast<int>(finite.size())); ++m) {
    const Eigen::VectorXcd v = V.col(finite[m]);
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

}  // namespace gwflow
