#include "gwflow/continuum/stability/waves.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "gwflow/continuum/model/local_physics.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"

namespace gwflow {

namespace {
using cd = std::complex<double>;
using Form = Eigen::RowVectorXcd;  // a linear form on the operator's unknowns
using J4 = ceres::Jet<double, 4>;  // over a cell's αs, u_s, u_f, ln Θ
using J9 = ceres::Jet<double, 9>;  // over two cells' (a face's), and the face's shear rate

// The base state at a cell: the closures and their derivatives in the cell's own unknowns.
struct CellBase {
  double alpha = 0.0;   // αs itself (the fluxes')
  double a = 0.0;       // α_eff (the closures' and the storage's)
  double slope = 1.0;   // dα_eff/dαs
  CellState<J4> c;
  double mu = 0.0;      // μs^c + μs^f at the cell's shear rate (the normal stress's viscosity)
  double bulk = 0.0;    // Lun's bulk viscosity (OpenFOAM preset), else 0
};

// The base state at an inner face: the depth-only rows' face fluxes, differentiated.
struct FaceBase {
  FaceFlux<J9> flux;
  double a = 0.0, b = 1.0, us = 0.0, uf = 0.0, K = 0.0;  // means of the two cells
};
}  // namespace

WaveOperator wave_operator(const TransientProblem& problem, const Vector& y, double k, const WaveOptions& options,
                           double step) {
  const Scene& s = problem.scene();
  const Terms& terms = problem.terms();
  const bool wet = terms.fluid_phase;
  const ClosureParams cp = ClosureParams::of(s);
  const Grid& g = problem.grid();
  const int N = g.cells(), n = problem.size();
  const int iV = n, iW = n + 1, iE = n + 2, ne = n + 3;
  const std::vector<double> sc = problem.scales();
  const double grav = s.gravity, h = s.depth, u_scale = std::sqrt(grav * h);
  const double rho_s = s.grains.density, d = s.grains.diameter;
  const double rho_f = s.fluid_properties.density, mu_water = s.fluid_properties.viscosity;
  const double x_scale = rho_s * grav, theta_scale = rho_s * grav * std::sqrt(grav * d);
  const double cos_t = std::cos(s.slope);
  const double total = s.mean_solid_fraction * h;
  const bool lid = options.top == WaveTop::lid;
  const WaveTerms& terms_x = options.terms;
  if (!(k >= 0.0) || !std::isfinite(k)) throw std::invalid_argument(fmt::format("wave_operator: the wavenumber must be ≥ 0 and finite, not {}", k));

  if (!wet)
    throw std::invalid_argument(
        "wave_operator: a dry column has no free surface in the model (its top is the steady problem's lid, over "
        "a dilute atmosphere of grains); the full model's downslope waves are computed for wet scenes only");

  // ---- k = 0: the depth-only rows by central differences, with the top's volume and velocity free.
  const Vector yp0 = Vector::Zero(n);
  Vector F0(n), Fp(n), Fm(n);
  TransientProblem::TopFace top0;
  top0.volume = total;
  if (!problem.residual(y.data(), yp0.data(), F0.data(), top0))
    throw std::invalid_argument("wave_operator: the equilibrium is not an admissible state");
  Eigen::MatrixXd J0 = Eigen::MatrixXd::Zero(ne, ne), M0 = Eigen::MatrixXd::Zero(ne, ne);
  auto column = [&](int col, double e, auto perturb) {
    Vector y1 = y;
    TransientProblem::TopFace t1 = top0;
    perturb(y1, t1, e);
    const bool ok_p = problem.residual(y1.data(), yp0.data(), Fp.data(), t1);
    y1 = y;
    t1 = top0;
    perturb(y1, t1, -e);
    const bool ok_m = problem.residual(y1.data(), yp0.data(), Fm.data(), t1);
    if (!ok_p || !ok_m) throw std::invalid_argument("wave_operator: the equilibrium sits on the edge of admissible states");
    J0.col(col).head(n) = (Fp - Fm) / (2.0 * e);
  };
  for (int j = 0; j < n; ++j) column(j, step * sc[j], [j](Vector& y1, TransientProblem::TopFace&, double e) { y1[j] += e; });
  column(iV, step * h, [](Vector&, TransientProblem::TopFace& t, double e) { t.volume += e; });
  column(iW, step * u_scale, [](Vector&, TransientProblem::TopFace& t, double e) { t.velocity += e; });
  const std::vector<double> alpha = problem.solid_fractions(y.data());
  // ∂F/∂y' exactly (F is linear in the rates).
  auto mass_column = [&](int col, auto set_rate) {
    Vector yp1 = yp0;
    TransientProblem::TopFace t1 = top0;
    set_rate(yp1, t1);
    problem.residual(y.data(), yp1.data(), Fp.data(), t1);
    M0.col(col).head(n) = Fp - F0;
  };
  for (int j = 0; j < n; ++j) mass_column(j, [j](Vector& yp1, TransientProblem::TopFace&) { yp1[j] = 1.0; });
  mass_column(iV, [](Vector&, TransientProblem::TopFace& t) { t.volume_rate = 1.0; });

  // ---- The base state's closures, differentiated.
  std::vector<CellBase> cell(N);
  for (int i = 0; i < N; ++i) {
    CellBase& b = cell[i];
    b.alpha = alpha[i];
    TransientProblem::effective_solid_fraction(alpha[i], b.a, b.slope);
    b.c = cell_state_from_solid_fraction(s, terms, cp, J4(b.a, 0), J4(y[problem.index_us(i)], 1),
                                         J4(y[problem.index_uf(i)], 2), J4(y[problem.index_log_theta(i)], 3));
  }
  for (int i = 0; i < N; ++i) {
    const int lo = i > 0 ? i - 1 : i, hi = i + 1 < N ? i + 1 : i;
    const double shear = (cell[hi].c.us.a - cell[lo].c.us.a) / (g.centres[hi] - g.centres[lo]);
    const double mu_f = s.homotopy.yield_weight * closures::frictional_viscosity(s.closures.frictional_stress,
                                                                                 cell[i].c.p_f.a, shear, 0.0, s.friction,
                                                                                 s.numerics.strain_rate_regularisation, &cell[i].a);
    cell[i].mu = cell[i].c.mu_c.a + mu_f;
    if (terms.bulk_viscosity) {
      CellState<double> q;
      q.alpha = cell[i].a;
      q.eta = cell[i].c.eta.a;
      q.theta = cell[i].c.theta.a;
      cell[i].bulk = lun_bulk_viscosity(q, rho_s, d, s.closures.radial_distribution);
    }
  }
  std::vector<FaceBase> face(N + 1);
  for (int f = 1; f < N; ++f) {
    auto state = [&](int i, int off) {
      return cell_state_from_solid_fraction(s, terms, cp, J9(cell[i].a, off), J9(cell[i].c.us.a, off + 1),
                                            J9(cell[i].c.uf.a, off + 2), J9(y[problem.index_log_theta(i)], off + 3));
    };
    const CellState<J9> lo = state(f - 1, 0), up = state(f, 4);
    const double delta = g.face_spacing[f];
    face[f].flux = face_flux(s, J9((up.us - lo.us) / delta + J9(0.0, 8)), J9(0.5 * (lo.mu_c + up.mu_c)),
                             J9(0.5 * (lo.p_f + up.p_f)), J9(0.5 * (lo.alpha_f + up.alpha_f)), J9((up.uf - lo.uf) / delta),
                             J9(0.5 * (lo.kappa + up.kappa)), J9((up.theta - lo.theta) / delta));
    face[f].a = 0.5 * (cell[f - 1].a + cell[f].a);
    face[f].b = 1.0 - face[f].a;
    face[f].us = 0.5 * (cell[f - 1].c.us.a + cell[f].c.us.a);
    face[f].uf = 0.5 * (cell[f - 1].c.uf.a + cell[f].c.uf.a);
    face[f].K = 0.5 * (cell[f - 1].c.drag_K.a + cell[f].c.drag_K.a);
  }
  // The base gradients at the top of the shear stresses and of the Θ flux, which vanish on the
  // surface: over the top cell, from the flux through its lower face.
  const double dz_top = g.widths[N - 1];
  const double solid_stress_gradient_top = -face[N - 1].flux.solid_stress.a / dz_top;
  const double fluid_stress_gradient_top = -face[N - 1].flux.fluid_stress.a / dz_top;
  const double conduction_gradient_top = -face[N - 1].flux.conduction.a / dz_top;

  // ---- Linear forms of the perturbation's pieces.
  const cd ik(0.0, k);
  auto unit = [&](int idx) -> Form {
    Form r = Form::Zero(ne);
    r[idx] = 1.0;
    return r;
  };
  const Form zero = Form::Zero(ne);
  auto A = [&](int i) -> Form {  // δαs of cell i
    Form r = Form::Zero(ne);
    if (i > 0) r[problem.index_volume(i)] -= 1.0 / g.widths[i];
    r[i + 1 < N ? problem.index_volume(i + 1) : iV] += 1.0 / g.widths[i];
    return r;
  };
  auto U = [&](int i) -> Form { return unit(problem.index_us(i)); };
  auto V = [&](int i) -> Form { return unit(problem.index_uf(i)); };
  auto T = [&](int i) -> Form { return unit(problem.index_log_theta(i)); };
  auto W = [&](int f) -> Form { return f == 0 ? zero : f < N ? unit(problem.index_ws(f)) : unit(iW); };
  auto cell_delta = [&](int i, const J4& q) -> Form {
    return (q.v[0] * cell[i].slope) * A(i) + q.v[1] * U(i) + q.v[2] * V(i) + q.v[3] * T(i);
  };
  auto face_delta = [&](int f, const J9& q) -> Form {
    return (q.v[0] * cell[f - 1].slope) * A(f - 1) + q.v[1] * U(f - 1) + q.v[2] * V(f - 1) +
           q.v[3] * T(f - 1) + (q.v[4] * cell[f].slope) * A(f) + q.v[5] * U(f) + q.v[6] * V(f) +
           q.v[7] * T(f);
  };
  // The mixture's normal volume flux j_f (from the bed) and the fluid's normal velocity w_f.
  std::vector<Form> j(N + 1, zero), X(N + 1, zero);
  for (int f = 1; f <= N; ++f) {
    const int i = f - 1;
    const CellBase& b = cell[i];
    j[f] = j[f - 1] - ik * g.widths[i] * (b.alpha * U(i) + b.c.us.a * A(i) + (1.0 - b.alpha) * V(i) - b.c.uf.a * A(i));
    const double af = f < N ? 0.5 * (alpha[f - 1] + alpha[f]) : alpha[N - 1];
    X[f] = (j[f] - af * W(f)) / (1.0 - af);
  }
  // The full shear stresses' perturbations at the inner faces (the ∂w/∂x part included).
  std::vector<Form> tau_s(N + 1, zero), tau_f(N + 1, zero);
  for (int f = 1; f < N; ++f) {
    tau_s[f] = face_delta(f, face[f].flux.solid_stress);
    tau_f[f] = face_delta(f, face[f].flux.fluid_stress);
    if (terms_x.shear_stress_x) {  // the ∂w/∂x parts
      tau_s[f] += ik * face[f].flux.solid_stress.v[8] * W(f);
      tau_f[f] += ik * (face[f].b * mu_water) * X[f];
    }
  }
  if (!lid) {  // the shear stresses vanish on the moved surface
    tau_s[N] = -solid_stress_gradient_top * unit(iE);
    tau_f[N] = -fluid_stress_gradient_top * unit(iE);
  }
  // δp_f at the cells, in two parts: P = P0 + λ P1, integrated down from the moved surface (or the
  // lid, where it is the lid's pressure); without the non-hydrostatic part it keeps the surface's value at every height.
  std::vector<Form> P0(N + 1, zero), P1(N + 1, zero);
  P0[N] = (lid ? rho_s * grav * h : rho_f * grav * cos_t) * unit(iE);
  for (int f = N; f >= 1 && !terms_x.nonhydrostatic; --f) P0[f - 1] = P0[N];
  for (int f = N; f >= 1 && terms_x.nonhydrostatic; --f) {
    const bool top = f == N;
    const double delta = top ? 0.5 * dz_top : g.face_spacing[f];
    const double a = top ? cell[N - 1].a : face[f].a, b = 1.0 - a;
    const double uf = top ? cell[N - 1].c.uf.a : face[f].uf, K = top ? cell[N - 1].c.drag_K.a : face[f].K;
    const Form dpdz0 = -rho_f * ik * uf * X[f] + (K / b) * (W(f) - X[f]) + (ik / b) * tau_f[f];
    const Form dpdz1 = -rho_f * X[f];
    P0[f - 1] = P0[f] - delta * dpdz0;
    P1[f - 1] = P1[f] - delta * dpdz1;
  }

  Eigen::MatrixXcd J = J0.cast<cd>(), M = M0.cast<cd>();
  const double k2 = k * k;
  // ---- Grain volume below each face: ∂(αs u_s)/∂x.
  {
    Form below = zero;
    for (int f = 1; f <= N; ++f) {
      const int i = f - 1;
      below += ik * g.widths[i] * (cell[i].alpha * U(i) + cell[i].c.us.a * A(i));
      J.row(f < N ? problem.index_volume(f) : iV) += below / u_scale;
    }
    M(iV, iV) += 1.0 / u_scale;
    J(iV, iW) += std::max(alpha[N - 1], 0.0) / u_scale;
  }
  for (int i = 0; i < N; ++i) {
    const CellBase& b = cell[i];
    const double dz = g.widths[i];
    const double us = b.c.us.a, uf = b.c.uf.a, theta = b.c.theta.a;
    const Form dWdz = (W(i + 1) - W(i)) / dz;
    // x-momentum of the grains (Eq. 4), as LHS − RHS.
    // −∂p_s/∂x; with the alpha_only gradient closure (as the depth-only rows) only (∂p_s/∂αs)|_Θ ∂αs/∂x.
    const Form dps = s.closures.pressure_gradient == PressureGradientModel::alpha_only
                         ? Form((b.c.pressure.v[0] * b.slope) * A(i))
                         : cell_delta(i, b.c.pressure);
    Form xs = rho_s * ik * (2.0 * b.a * us * U(i) + us * us * b.slope * A(i)) + ik * dps;
    if (terms_x.normal_stress_x) {  // ∂τ_xx/∂x
      xs -= -(4.0 / 3.0) * k2 * b.mu * U(i) - (2.0 / 3.0) * ik * b.mu * dWdz;
      if (b.bulk > 0.0) xs -= ik * b.bulk * (ik * U(i) + dWdz);
    }
    if (terms_x.shear_stress_x) {  // the ∂w/∂x part of τ_xz
      if (i + 1 < N) xs -= ik * face[i + 1].flux.solid_stress.v[8] * W(i + 1) / dz;
      if (i > 0) xs += ik * face[i].flux.solid_stress.v[8] * W(i) / dz;
    }
    if (i == N - 1) xs -= tau_s[N] / dz;
    xs += ik * b.a * P0[i];
    J.row(problem.index_us(i)) += xs / x_scale;
    M.row(problem.index_us(i)) += ik * b.a * P1[i] / x_scale;
    // x-momentum of the fluid (Eq. 3).
    const double bf = 1.0 - b.a;
    Form xf = rho_f * ik * (2.0 * bf * uf * V(i) - uf * uf * b.slope * A(i));
    const double uf_up = i + 1 < N ? face[i + 1].uf : uf, uf_lo = i > 0 ? face[i].uf : 0.0;
    xf += rho_f * (j[i + 1] * uf_up - j[i] * uf_lo) / dz;  // the normal flux beyond αf w_f = −αs w_s
    if (terms_x.normal_stress_x)
      xf -= -(4.0 / 3.0) * k2 * bf * mu_water * V(i) - (2.0 / 3.0) * ik * bf * mu_water * (X[i + 1] - X[i]) / dz;
    if (terms_x.shear_stress_x) {
      if (i + 1 < N) xf -= ik * face[i + 1].b * mu_water * X[i + 1] / dz;
      if (i > 0) xf += ik * face[i].b * mu_water * X[i] / dz;
    }
    if (i == N - 1) xf -= tau_f[N] / dz;
    xf += ik * bf * P0[i];
    J.row(problem.index_uf(i)) += xf / x_scale;
    M.row(problem.index_uf(i)) += ik * bf * P1[i] / x_scale;
    // Fluctuation energy (Eq. 12).
    const double collisional_pressure = b.c.pressure.a - b.c.p_f.a;
    Form th = 1.5 * rho_s * ik * (b.a * us * theta * T(i) + b.a * theta * U(i) + us * theta * b.slope * A(i)) +
              collisional_pressure * ik * U(i);
    if (terms_x.conduction_x) th -= -k2 * b.c.kappa.a * theta * T(i);
    if (terms_x.shear_stress_x) {  // the ∂w/∂x part of the production
      if (i > 0) th -= 0.5 * g.face_spacing[i] * face[i].flux.production.v[8] * ik * W(i) / dz;
      if (i + 1 < N) th -= 0.5 * g.face_spacing[i + 1] * face[i + 1].flux.production.v[8] * ik * W(i + 1) / dz;
    }
    if (i == N - 1 && !lid) th -= -conduction_gradient_top * unit(iE) / dz;
    J.row(problem.index_log_theta(i)) += th / theta_scale;
  }
  // ---- Normal momentum of the grains, the fluid's pressure eliminated (transient1d.hpp).
  // (At the surface the grains' w is the surface's: its row is the substitution below.)
  for (int f = 1; f < N; ++f) {
    const double delta = g.face_spacing[f];
    const double a = face[f].a, b = 1.0 - a;
    // The fluid's part of the eliminated pair: its drag (and below, its inertia) on the flux j
    // beyond αf w_f = −αs w_s.
    Form zr = -(face[f].K / b) * j[f] / b;
    // Advection of both phases' w along x.
    if (terms_x.normal_advection) zr += rho_s * a * ik * face[f].us * W(f) - a * rho_f * ik * face[f].uf * X[f];
    // ∂τ_zx/∂x (the grains' and the fluid's).
    if (terms_x.shear_stress_x) zr += -ik * tau_s[f] + (a / b) * ik * tau_f[f];
    if (terms_x.normal_stress_x) {
      // The ∂u_s/∂x part of τ_zz (Eq. 15, and Lun's bulk viscosity), differenced across the face.
      auto normal_part = [&](int i) -> Form { return (-(2.0 / 3.0) * cell[i].mu + cell[i].bulk) * ik * U(i); };
      zr -= (normal_part(f) - normal_part(f - 1)) / delta;
    }
    M.row(problem.index_ws(f)) += -a * rho_f * j[f] / b / x_scale;
    J.row(problem.index_ws(f)) += zr / x_scale;
  }
  // ---- The surface.
  const double us_top = cell[N - 1].c.us.a, uf_top = cell[N - 1].c.uf.a;
  if (lid) {
    // j(h) = −ik ∫ δq dz = 0: the discharge's perturbation vanishes (k > 0); at k = 0 the lid's
    // pressure acts on nothing and its row fixes it.
    if (k > 0.0)
      J.row(iE) += j[N] / (-ik * u_scale * h);
    else
      J(iE, iE) = 1.0;
  } else {
    // The grains move the surface (∂η/∂t + u_s ∂η/∂x = w_s at h) as the water does, which they do not leave.
    M(iE, iE) += 1.0 / u_scale;
    J.row(iE) += (ik * us_top * unit(iE) - unit(iW)) / u_scale;
  }

  WaveOperator op;
  op.wavenumber = k;
  op.index_top_volume = iV;
  op.index_top_velocity = iW;
  op.index_surface = iE;
  op.top = options.top;
  if (lid) op.algebraic.push_back(iE);
  if (lid && k > 0.0) op.multiplier = iE;
  {
    // Free surface: both phases' kinematic conditions, with w_f = (j − αs w_s)/αf at h, leave
    // w_s(h) = j(h) − ik αf (u_f − u_s) η: no rate in it, so it is substituted into J and M alike.
    // Under the lid the grains do not cross it: w_s(h) = 0.
    const double b_top = 1.0 - alpha[N - 1];
    const Form ws_top = lid ? zero : Form(j[N] - ik * b_top * (uf_top - us_top) * unit(iE));
    const Eigen::VectorXcd Jc = J.col(iW), Mc = M.col(iW);
    for (int q = 0; q < ne; ++q) {
      if (ws_top[q] == cd(0.0)) continue;
      J.col(q) += Jc * ws_top[q];
      M.col(q) += Mc * ws_top[q];
    }
    op.top_velocity = ws_top;
    J.row(iW).setZero();
    J.col(iW).setZero();
    M.row(iW).setZero();
    M.col(iW).setZero();
    J(iW, iW) = 1.0;
    op.algebraic.push_back(iW);
  }
  for (int q = 0; q < n; ++q)
    if (M.col(q).cwiseAbs().maxCoeff() == 0.0) op.algebraic.push_back(q);
  std::sort(op.algebraic.begin(), op.algebraic.end());
  op.J = std::move(J);
  op.M = std::move(M);
  return op;
}

WaveSpectrum wave_spectrum(const WaveOperator& op, bool want_vector) {
  const int ne = static_cast<int>(op.J.rows());
  const int mult = op.multiplier;
  // The unknowns eliminated as index 1 (the algebraic ones but the multiplier), and the rest:
  // the dynamic unknowns, then the multiplier where there is one.
  std::vector<int> alg, dyn;
  {
    std::vector<char> is_alg(ne, 0);
    for (int q : op.algebraic) is_alg[q] = 1;
    for (int q = 0; q < ne; ++q)
      if (q == mult) continue;
      else (is_alg[q] ? alg : dyn).push_back(q);
  }
  const int nd = static_cast<int>(dyn.size());
  std::vector<int> kept = dyn;
  if (mult >= 0) kept.push_back(mult);
  // The algebraic rows are those with no rate in them (the bed's conditions, the substituted slot,
  // the box's sums), the multiplier's constraint apart.
  std::vector<int> alg_rows, dyn_rows;
  for (int r = 0; r < ne; ++r)
    if (r == mult) continue;
    else (op.M.row(r).cwiseAbs().maxCoeff() == 0.0 ? alg_rows : dyn_rows).push_back(r);
  if (alg_rows.size() != alg.size() || dyn_rows.size() != dyn.size())
    throw std::runtime_error(fmt::format("wave_spectrum: {} rows without a rate against {} unknowns without one", alg_rows.size(), alg.size()));
  auto block = [&](const Eigen::MatrixXcd& Z, const std::vector<int>& rows, const std::vector<int>& cols) {
    Eigen::MatrixXcd B(rows.size(), cols.size());
    for (size_t r = 0; r < rows.size(); ++r)
      for (size_t c = 0; c < cols.size(); ++c) B(r, c) = Z(rows[r], cols[c]);
    return B;
  };
  const Eigen::PartialPivLU<Eigen::MatrixXcd> aa(block(op.J, alg_rows, alg));
  const Eigen::MatrixXcd elim = aa.solve(block(op.J, alg_rows, kept));  // algebraic = −elim · kept
  // An algebraic unknown may still carry a rate into the dynamic rows (the box's mixture flux j,
  // whose rate is the fluid's normal inertia): it is eliminated from M as from J.
  const Eigen::MatrixXcd Jr = block(op.J, dyn_rows, kept) - block(op.J, dyn_rows, alg) * elim;
  const Eigen::MatrixXcd Mr = block(op.M, dyn_rows, kept) - block(op.M, dyn_rows, alg) * elim;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> mass(Mr.leftCols(nd));
  Eigen::MatrixXcd Aop = -mass.solve(Jr.leftCols(nd));
  // Index 2: the multiplier p (the lid's pressure) has no rate and is absent from its own row, the
  // constraint c v = 0. Differentiating the constraint fixes it, p = G v with
  // G = −(c M⁻¹ b)⁻¹ c M⁻¹ J (b its column), and v' = −M⁻¹ (J + b G) v keeps v in c's null space;
  // the eigenproblem is that operator on an orthonormal basis Q of the null space (its extra,
  // spurious eigenvalue 0, the constraint's own direction, left out).
  Eigen::MatrixXcd Q, G;
  if (mult >= 0) {
    const Eigen::RowVectorXcd c = block(op.J, {mult}, kept) - block(op.J, {mult}, alg) * elim;
    const Eigen::VectorXcd b = Jr.col(nd), Mib = mass.solve(b);
    const Eigen::RowVectorXcd cd_ = c.head(nd);
    const cd cMb = (cd_ * Mib).value();
    if (!(std::abs(cMb) > 0.0) || std::abs(c[nd]) > 1e-12 * cd_.cwiseAbs().maxCoeff())
      throw std::runtime_error("wave_spectrum: the multiplier's constraint does not fix it (not index 2)");
    G = (cd_ * Aop) / cMb;  // −(c M⁻¹ b)⁻¹ c M⁻¹ J = (c A)/(c M⁻¹ b) with A = −M⁻¹ J
    Aop -= Mib * G;
    Eigen::HouseholderQR<Eigen::MatrixXcd> qr(cd_.adjoint());
    Q = (qr.householderQ() * Eigen::MatrixXcd::Identity(nd, nd)).rightCols(nd - 1);
    Aop = (Q.adjoint() * Aop * Q).eval();
  }
  if (!Aop.allFinite()) throw std::runtime_error("wave_spectrum: the rates' matrix M is singular at this state");
  const int nr = static_cast<int>(Aop.rows());
  // Balance by powers of 2 (Parlett–Reinsch): rows and columns lie decades apart (ln Θ against
  // velocities, a plug's stiff rows), and the Schur decomposition's error is relative to the norm.
  Eigen::VectorXd D = Eigen::VectorXd::Ones(nr);
  for (int sweep = 0; sweep < 20; ++sweep) {
    bool done = true;
    for (int i = 0; i < nr; ++i) {
      const double c = Aop.col(i).cwiseAbs().sum() - std::abs(Aop(i, i));
      const double r = Aop.row(i).cwiseAbs().sum() - std::abs(Aop(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
      if (f != 1.0 && (c * f + r / f) < 0.95 * (c + r)) {
        Aop.col(i) *= f;
        Aop.row(i) /= f;
        D[i] *= f;
        done = false;
      }
    }
    if (done) break;
  }
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(Aop, want_vector);
  if (es.info() != Eigen::Success) throw std::runtime_error("wave_spectrum: the Schur iteration did not converge");
  WaveSpectrum out;
  out.wavenumber = op.wavenumber;
  const Eigen::VectorXcd ev = es.eigenvalues();
  std::vector<int> order(nr);
  for (int q = 0; q < nr; ++q) order[q] = q;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ev[a].real() > ev[b].real(); });
  for (int q : order) {
    out.eigenvalues.push_back(ev[q]);
    out.largest_rate = std::max(out.largest_rate, std::abs(ev[q]));
  }
  for (const cd& l : out.eigenvalues)
    if (l.real() > kSpectrumRoundOff * nr * out.largest_rate) ++out.unstable;
  if (!out.eigenvalues.empty() && op.wavenumber > 0.0) out.leading_phase_speed = -out.eigenvalues.front().imag() / op.wavenumber;
  if (want_vector && nr > 0) {
    Eigen::VectorXcd vk = D.cast<cd>().cwiseProduct(es.eigenvectors().col(order.front()));
    if (mult >= 0) {
      const Eigen::VectorXcd vd = Q * vk;
      vk.resize(nd + 1);
      vk.head(nd) = vd;
      vk[nd] = (G * vd).value();
    }
    Eigen::VectorXcd v = Eigen::VectorXcd::Zero(ne);
    for (size_t q = 0; q < kept.size(); ++q) v[kept[q]] = vk[q];
    const Eigen::VectorXcd va = -elim * vk;
    for (size_t q = 0; q < alg.size(); ++q) v[alg[q]] = va[q];
    out.leading_vector = v / v.cwiseAbs().maxCoeff();
  }
  return out;
}

std::vector<double> default_wavenumbers(double depth, double grain_diameter, int count) {
  const double kh_lo = 1e-3, kh_hi = std::min(1e2, 2.0 * M_PI * depth / (kShortestWaveDiameters * grain_diameter));
  std::vector<double> k(count);
  for (int q = 0; q < count; ++q)
    k[q] = kh_lo * std::pow(kh_hi / kh_lo, count > 1 ? static_cast<double>(q) / (count - 1) : 0.0) / depth;
  return k;
}

Profiles wave_mode_profiles(const TransientProblem& problem, const WaveOperator& op, const Eigen::VectorXcd& v,
                            double& surface_share) {
  const Grid& g = problem.grid();
  const int N = g.cells();
  auto volume = [&](int f) { return f == 0 ? cd(0.0) : f < N ? v[problem.index_volume(f)] : v[op.index_top_volume]; };
  auto ws = [&](int f) {
    return f == 0 ? cd(0.0) : f < N ? v[problem.index_ws(f)] : cd((op.top_velocity * v).value());
  };
  std::vector<cd> fields[5];
  for (int i = 0; i < N; ++i) {
    fields[0].push_back((volume(i + 1) - volume(i)) / g.widths[i]);
    fields[1].push_back(v[problem.index_us(i)]);
    fields[2].push_back(v[problem.index_uf(i)]);
    fields[3].push_back(v[problem.index_log_theta(i)]);
    fields[4].push_back(0.5 * (ws(i) + ws(i + 1)));
  }
  double alpha_max = 0.0;
  for (const cd& a : fields[0]) alpha_max = std::max(alpha_max, std::abs(a));
  surface_share = op.top == WaveTop::lid ? 0.0
                  : alpha_max > 0.0      ? std::abs(v[op.index_surface]) / (alpha_max * problem.scene().depth)
                                         : INFINITY;
  Profiles p;
  p.z = g.centres;
  const char* names[5] = {"alpha_s", "u_s", "u_f", "log_theta", "w_s"};
  for (int q = 0; q < 5; ++q) {
    double m = 0.0;
    for (const cd& x : fields[q])
      if (std::isfinite(x.real())) m = std::max(m, std::abs(x));
    std::vector<double> re(N), im(N);
    for (int i = 0; i < N; ++i) {
      re[i] = m > 0.0 ? fields[q][i].real() / m : fields[q][i].real();
      im[i] = m > 0.0 ? fields[q][i].imag() / m : fields[q][i].imag();
    }
    p.add(std::string("re_") + names[q], re);
    p.add(std::string("im_") + names[q], im);
  }
  return p;
}

WaveDispersion wave_dispersion(const TransientProblem& problem, const Vector& equilibrium,
                               const std::vector<double>& wavenumbers, const WaveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  WaveDispersion out;
  double given = 0.0;
  const Vector y = polished_equilibrium(problem, equilibrium, given, out.equilibrium_residual);
  out.equilibrium = y;
  const int count = static_cast<int>(wavenumbers.size());
  out.spectra.resize(count);
  std::vector<std::string> errors(count);
  // Threads, not OpenMP: the wavenumbers are independent, and an -fopenmp translation unit would
  // give Eigen's inline products a second, parallel definition beside the library's serial one.
  std::atomic<int> next{0};
  auto work = [&] {
    for (int q = next++; q < count; q = next++) {
      try {
        out.spectra[q] = wave_spectrum(wave_operator(problem, y, wavenumbers[q], options));
      } catch (const std::exception& e) {
        errors[q] = e.what();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(count, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (int q = 0; q < count; ++q)
    if (!errors[q].empty()) throw std::runtime_error(fmt::format("at k = {:g} 1/m: {}", wavenumbers[q], errors[q]));
  for (int q = 0; q < count; ++q) {
    const double k = wavenumbers[q];
    const WaveSpectrum& w = out.spectra[q];
    if (w.unstable > 0) ++out.unstable_wavenumbers;
    if (!w.eigenvalues.empty() && w.eigenvalues.front().real() > out.max_growth_rate) {
      out.max_growth_rate = w.eigenvalues.front().real();
      out.most_unstable_wavenumber = k;
    }
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gwflow
