#include "gwflow/continuum/steady1d.hpp"
#include "gwflow/continuum/transient1d.hpp"

#include <ceres/jet.h>
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <optional>

namespace gwflow {
namespace {
// The half cell between the bed and the first centre. Its coefficients are the means of the
// first cell's and the wall's (αs from the bed-face pressure P_0 and Θ_w), so the bed flux is as
// accurate as an interior face.
template <class T>
struct BedHalfCell {
  FaceFlux<T> flux;
  T alpha_w, theta_w, pf_w;
};

template <class T>
BedHalfCell<T> bed_half_cell(const Scene& s, const ClosureParams& cp, const CellState<T>& c, const T& log_p0,
                             const T& u_w, const T& log_theta_w, double delta) {
  using std::exp;
  BedHalfCell<T> b;
  const double rho = s.grains.density, d = s.grains.diameter;
  b.theta_w = exp(log_theta_w);
  const T eta_w = closures::eta_collision(restitution_of(s, cp, b.theta_w));
  b.alpha_w = solid_fraction(s, log_p0, b.theta_w, eta_w);
  b.pf_w = closures::frictional_pressure(s.closures.frictional_stress, b.alpha_w, s.friction, rho, s.gravity, d);
  const T mu_w = closures::collisional_viscosity(s.closures.viscosity, b.alpha_w, b.theta_w, eta_w, rho, d);
  const T kappa_w = closures::fluctuation_conductivity(s.closures.conductivity, b.alpha_w, b.theta_w, eta_w, rho, d);
  b.flux = face_flux(s, T((c.us - u_w) / delta), T(0.5 * (c.mu_c + mu_w)), T(0.5 * (c.p_f + b.pf_w)),
                     T(0.5 * (c.alpha_f + 1.0 - b.alpha_w)), T(c.uf / delta), T(0.5 * (c.kappa + kappa_w)),
                     T((c.theta - b.theta_w) / delta));
  return b;
}

// The steady solver's acceptance of an end point, at the problem's scene: its scaled residual
// finite and below the square root of the tolerance (where Newton stagnated on a frictional plug's
// round-off). `residual_norm` receives the residual's max norm.
bool accepted_steady_state(const SteadyProblem& problem, const Vector& x, double& residual_norm) {
  Vector r;
  problem.residual(x, r);
  residual_norm = r.cwiseAbs().maxCoeff();
  return r.allFinite() && residual_norm < std::sqrt(problem.scene().numerics.tolerance);
}
}  // namespace

SteadyProblem::SteadyProblem(const Scene& scene, Grid grid) : grid_(std::move(grid)), reference_grid_(grid_) {
  cells_ = grid_.cells();
  set_scene(scene);
}

void SteadyProblem::set_scene(const Scene& scene) {
  // The domain is the column (z from the bed to h): a scene of another depth — a continuation in
  // scene.depth — gets the grid the problem was built with, scaled to it, so the state's cells
  // keep their place in z/h (once, the grid kept the first depth, and only the inventory α0 h
  // followed the new one). It is scaled from that grid, not from the last one, so that a
  // continuation that comes back to the first depth comes back to its grid to the bit: scaled
  // step by step, the grid was left some ulps off after the depth start, and Newton from a fast
  // column's state after it converged or not by that (sweep case 106).
  grid_ = reference_grid_;
  const double top = grid_.faces.empty() ? 0.0 : grid_.faces.back();
  if (top > 0.0 && scene.depth > 0.0 && std::abs(scene.depth - top) > 1e-12 * top) {
    const double f = scene.depth / top;
    for (auto* v : {&grid_.faces, &grid_.centres, &grid_.widths, &grid_.face_spacing})
      for (double& z : *v) z *= f;
  }
  scene_ = scene;
  terms_ = Terms::of(scene_);
  params_ = ClosureParams::of(scene_);
  nv_ = terms_.fluid_phase ? 4 : 3;
  n_ = cells_ * nv_ + 3;
}

void SteadyProblem::set_grid(Grid grid) {
  if (grid.cells() != cells_) throw std::invalid_argument("set_grid: the grid must have the problem's cells");
  if (std::abs(grid.faces.back() - scene_.depth) > 1e-12 * scene_.depth)
    throw std::invalid_argument("set_grid: the grid must span the scene's depth");
  reference_grid_ = grid;
  grid_ = std::move(grid);
}

template <class T>
void SteadyProblem::cell_block(int i, const BlockVars<T>& v, const CellState<T>* b, const CellState<T>& c,
                               const CellState<T>* a, T* out) const {
  using std::exp;
  using std::log;
  using std::sinh;
  const Scene& s = scene_;
  const int N = cells_;
  const double dz = grid_.widths[i];
  const double rho_s = s.grains.density, g = s.gravity, d = s.grains.diameter;
  const bool has_prev = i > 0, has_next = i < N - 1;

  FaceFlux<T> lower, upper;
  BedHalfCell<T> bed;
  T production_dz(0.0);
  if (has_prev) {
    const double delta = grid_.face_spacing[i];
    lower = face_flux(s, T((c.us - b->us) / delta), T(0.5 * (c.mu_c + b->mu_c)), T(0.5 * (c.p_f + b->p_f)),
                      T(0.5 * (c.alpha_f + b->alpha_f)), T((c.uf - b->uf) / delta), T(0.5 * (c.kappa + b->kappa)),
                      T((c.theta - b->theta) / delta));
    production_dz += 0.5 * delta * lower.production;
  } else {
    // Half cell between the bed and the first centre: wall values u_w, Θ_w.
    const double delta = grid_.face_spacing[0];
    bed = bed_half_cell(s, params_, c, v.log_p_lo, v.wall_slip, v.wall_log_theta, delta);
    lower = bed.flux;
    production_dz += delta * lower.production;
  }
  if (has_next) {
    const double delta = grid_.face_spacing[i + 1];
    upper = face_flux(s, T((a->us - c.us) / delta), T(0.5 * (c.mu_c + a->mu_c)), T(0.5 * (c.p_f + a->p_f)),
                      T(0.5 * (c.alpha_f + a->alpha_f)), T((a->uf - c.uf) / delta), T(0.5 * (c.kappa + a->kappa)),
                      T((a->theta - c.theta) / delta));
    production_dz += 0.5 * delta * upper.production;
  }  // the top face (the water surface): no shear for either phase, no flux of Θ

  const double sin_t = std::sin(s.slope);
  // Normal balance of the grains in cell i, divided by the cell pressure √(P_i P_{i+1}).
  T weight = s.normal_buoyant_weight() * dz * c.alpha;
  if (s.closures.pressure_gradient == PressureGradientModel::alpha_only) {
    // (∂p_s/∂αs)|_Θ ∂αs/∂z = ∂p_s/∂z − (p_s^c/Θ) ∂Θ/∂z (p_s^c ∝ Θ at fixed αs): over the cell,
    // P_i − P_{i+1} = W αs Δz − (p_s^c/Θ)_i (Θ_{i+1/2} − Θ_{i−1/2}), Θ on faces by geometric means.
    const T theta_lo = has_prev ? T(exp(0.5 * (v.log_theta + log(b->theta)))) : T(exp(v.wall_log_theta));
    const T theta_hi = has_next ? T(exp(0.5 * (v.log_theta + log(a->theta)))) : c.theta;
    weight -= (c.pressure - c.p_f) / c.theta * (theta_hi - theta_lo);
  }
  out[0] = 2.0 * sinh(0.5 * (v.log_p_lo - v.log_p_hi)) - weight * exp(-c.log_pressure);
  const std::array<double, 4> added = sources_.empty() ? std::array<double, 4>{} : sources_[i];
  if (!sources_.empty()) out[0] -= added[0] * exp(-c.log_pressure);
  // Solid x-momentum (Eq. 4): sidewall friction opposes the motion (NOTES.md: the printed + is a typo).
  T sidewall(0.0);
  if (terms_.sidewall)
    sidewall = s.sidewall_coefficient() * c.pressure * closures::smooth_sign(c.us, s.numerics.sign_velocity);
  const T drag = c.drag_K * c.slip;  // F of Eq. 5, on the grains
  // Balances are written as −(flux difference + sources) so that dx/dτ = −r is the physical
  // direction of time (pseudo-transient continuation needs it).
  out[1] = -(upper.solid_stress - lower.solid_stress + dz * (drag + c.alpha * rho_s * g * sin_t - sidewall) - added[1]) /
           (dz * rho_s * g);
  // Fluid x-momentum (Eq. 3).
  if (terms_.fluid_phase)
    out[2] = -(upper.fluid_stress - lower.fluid_stress +
              dz * (-drag + c.alpha_f * s.fluid_properties.density * g * sin_t) - added[2]) /
             (dz * rho_s * g);
  // Fluctuation energy (Eq. 12), steady.
  out[3] = -(upper.conduction - lower.conduction + production_dz + dz * (c.gamma - c.dissipation) - added[3]) /
           (dz * rho_s * g * std::sqrt(g * d));

  if (i == 0) {
    const double stress_scale = rho_s * g * d, flux_scale = rho_s * std::pow(g * d, 1.5);
    if (s.bed == BedType::erodible) {
      out[4] = v.wall_slip / std::sqrt(g * d);  // no slip
      out[5] = v.wall_log_theta - v.log_theta;  // zero flux of Θ
    } else {
      T tau_w, q_w;
      if (s.closures.wall == WallModel::johnson_jackson) {
        tau_w = closures::wall_shear_stress(bed.alpha_w, bed.theta_w, v.wall_slip, T(s.homotopy.yield_weight * bed.pf_w),
                                            params_.wall, s.numerics.sign_velocity);
        q_w = closures::wall_fluctuation_flux(bed.alpha_w, bed.theta_w, v.wall_slip, params_.wall);
      } else {
        // OpenFOAM evaluates its wall patch with αs of the cell next to it (zeroGradient) and Θ_w.
        const T mu_c_w = closures::collisional_viscosity(s.closures.viscosity, c.alpha, bed.theta_w, c.eta, rho_s, d);
        const T mu_f_w = s.homotopy.yield_weight *
                         closures::frictional_viscosity(s.closures.frictional_stress, c.p_f,
                                                        T((c.us - v.wall_slip) / grid_.face_spacing[0]), T(0.0),
                                                        s.friction, s.numerics.strain_rate_regularisation);
        tau_w = closures::wall_shear_stress_openfoam(c.alpha, bed.theta_w, v.wall_slip, T((mu_c_w + mu_f_w) / mu_c_w),
                                                     params_.wall);
        q_w = closures::wall_fluctuation_flux_openfoam(c.alpha, c.theta, bed.theta_w, v.wall_slip, params_.wall);
      }
      out[4] = (lower.solid_stress - tau_w - wall_sources_[0]) / stress_scale;
      out[5] = (lower.conduction + q_w - wall_sources_[1]) / flux_scale;
    }
  }
}

void SteadyProblem::cell_rows(int i, const BlockVars<double>& v, const CellState<double>* below,
                              const CellState<double>& cell, const CellState<double>* above, double out[6]) const {
  cell_block(i, v, below, cell, above, out);
}

void SteadyProblem::residual(const Vector& x, Vector& r) const {
  r.resize(n_);
  const std::vector<CellState<double>> states = cell_states(x);
  double out[6];
  for (int i = 0; i < cells_; ++i) {
    const BlockVars<double> v{x[index_log_pressure(i)], x[index_log_pressure(i + 1)], x[index_log_theta(i)],
                              x[index_wall_slip()], x[index_wall_log_theta()]};
    cell_block(i, v, i > 0 ? &states[i - 1] : nullptr, states[i], i + 1 < cells_ ? &states[i + 1] : nullptr, out);
    r[i * nv_] = out[0];
    r[index_us(i)] = out[1];
    if (terms_.fluid_phase) r[index_uf(i)] = out[2];
    r[index_log_theta(i)] = out[3];
    if (i == 0) {
      r[cells_ * nv_ + 1] = out[4];
      r[cells_ * nv_ + 2] = out[5];
    }
  }
  if (scene_.closures.pressure_gradient == PressureGradientModel::alpha_only) {
    // The normal rows no longer sum to P_0 − P_N = W α0 h: the inventory is summed as it is.
    double mass = 0.0;
    for (int i = 0; i < cells_; ++i) mass += states[i].alpha * grid_.widths[i];
    r[cells_ * nv_] = mass / (scene_.mean_solid_fraction * scene_.depth) - 1.0;
    return;
  }
  const double load = scene_.normal_buoyant_weight() * scene_.mean_solid_fraction * scene_.depth;
  r[cells_ * nv_] = (std::exp(x[index_log_pressure(0)]) - std::exp(x[index_log_pressure(cells_)])) / load - 1.0;
}

namespace {
// The unknowns the rows of cell i depend on, numbered locally: ln P on faces i−1…i+2, u_s, (u_f,)
// ln Θ of cells i−1…i+1, then u_w and ln Θ_w — 15 in a wet scene, 12 in a dry one, whose jets
// carry no fluid slots at all.
template <bool Wet>
struct Layout {
  static constexpr int kLocal = Wet ? 15 : 12;
  static constexpr int kCell = Wet ? 5 : 4;  // a cell's own: ln P below, ln P above, u_s, (u_f,) ln Θ
  static constexpr int q(int k) { return k; }
  static constexpr int us(int k) { return 4 + k; }
  static constexpr int uf(int k) { return 7 + k; }
  static constexpr int log_theta(int k) { return (Wet ? 10 : 7) + k; }
  static constexpr int wall_slip = Wet ? 13 : 10;
  static constexpr int wall_log_theta = Wet ? 14 : 11;
};

// A cell's state is differentiated once, with jets over its own unknowns, then its derivatives
// are placed in the local numbering of each of the three blocks that use it.
template <int M, int C>
ceres::Jet<double, M> lift(const ceres::Jet<double, C>& v, const int* slots) {
  ceres::Jet<double, M> out(v.a);
  for (int k = 0; k < C; ++k) out.v[slots[k]] = v.v[k];
  return out;
}

template <int M, int C>
CellState<ceres::Jet<double, M>> lift(const CellState<ceres::Jet<double, C>>& c, const int* slots) {
  CellState<ceres::Jet<double, M>> o;
  auto L = [slots](const ceres::Jet<double, C>& v) { return lift<M, C>(v, slots); };
  o.log_pressure = L(c.log_pressure);
  o.pressure = L(c.pressure);
  o.theta = L(c.theta);
  o.restitution = L(c.restitution);
  o.eta = L(c.eta);
  o.alpha = L(c.alpha);
  o.alpha_f = L(c.alpha_f);
  o.mu_c = L(c.mu_c);
  o.kappa = L(c.kappa);
  o.p_f = L(c.p_f);
  o.us = L(c.us);
  o.uf = L(c.uf);
  o.slip = L(c.slip);
  o.drag_K = L(c.drag_K);
  o.dissipation = L(c.dissipation);
  o.gamma = L(c.gamma);
  return o;
}
}  // namespace

void SteadyProblem::jacobian(const Vector& x, Vector& r, SparseMatrix& J) const {
  if (terms_.fluid_phase) jacobian_impl<true>(x, r, J);
  else jacobian_impl<false>(x, r, J);
}

template <bool Wet>
void SteadyProblem::jacobian_impl(const Vector& x, Vector& r, SparseMatrix& J) const {
  using Lay = Layout<Wet>;
  constexpr int M = Lay::kLocal, C = Lay::kCell;
  using BlockJet = ceres::Jet<double, M>;
  using CellJet = ceres::Jet<double, C>;
  r.resize(n_);
  std::vector<CellState<CellJet>> states(cells_);
  for (int i = 0; i < cells_; ++i) {
    const CellJet lo(x[index_log_pressure(i)], 0), hi(x[index_log_pressure(i + 1)], 1);
    const CellJet uf = Wet ? CellJet(x[index_uf(i)], 3) : CellJet(0.0);
    states[i] = cell_state(scene_, terms_, params_, CellJet(0.5 * (lo + hi)), CellJet(x[index_us(i)], 2), uf,
                           CellJet(x[index_log_theta(i)], C - 1));
  }
  int slots[3][C];
  for (int k = 0; k < 3; ++k) {
    slots[k][0] = Lay::q(k);
    slots[k][1] = Lay::q(k + 1);
    slots[k][2] = Lay::us(k);
    if constexpr (Wet) slots[k][3] = Lay::uf(k);
    slots[k][C - 1] = Lay::log_theta(k);
  }
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(cells_) * nv_ * M + 16);
  int cols[M];
  BlockJet out[6];
  auto put = [&](int row, const BlockJet& v) {
    r[row] = v.a;
    for (int m = 0; m < M; ++m)
      if (cols[m] >= 0) trip.emplace_back(row, cols[m], v.v[m]);
  };
  CellState<BlockJet> prev, here, next;
  for (int i = 0; i < cells_; ++i) {
    for (int k = 0; k < 4; ++k) {
      const int face = i - 1 + k;
      cols[Lay::q(k)] = (face >= 0 && face <= cells_) ? index_log_pressure(face) : -1;
    }
    for (int k = 0; k < 3; ++k) {
      const int c = i - 1 + k;
      const bool in = c >= 0 && c < cells_;
      cols[Lay::us(k)] = in ? index_us(c) : -1;
      if constexpr (Wet) cols[Lay::uf(k)] = in ? index_uf(c) : -1;
      cols[Lay::log_theta(k)] = in ? index_log_theta(c) : -1;
    }
    cols[Lay::wall_slip] = index_wall_slip();
    cols[Lay::wall_log_theta] = index_wall_log_theta();
    const BlockVars<BlockJet> v{BlockJet(x[index_log_pressure(i)], Lay::q(1)),
                                BlockJet(x[index_log_pressure(i + 1)], Lay::q(2)),
                                BlockJet(x[index_log_theta(i)], Lay::log_theta(1)),
                                BlockJet(x[index_wall_slip()], Lay::wall_slip),
                                BlockJet(x[index_wall_log_theta()], Lay::wall_log_theta)};
    here = lift<M, C>(states[i], slots[1]);
    if (i > 0) prev = lift<M, C>(states[i - 1], slots[0]);
    if (i + 1 < cells_) next = lift<M, C>(states[i + 1], slots[2]);
    cell_block(i, v, i > 0 ? &prev : nullptr, here, i + 1 < cells_ ? &next : nullptr, out);
    put(i * nv_, out[0]);
    put(index_us(i), out[1]);
    if (terms_.fluid_phase) put(index_uf(i), out[2]);
    put(index_log_theta(i), out[3]);
    if (i == 0) {
      put(cells_ * nv_ + 1, out[4]);
      put(cells_ * nv_ + 2, out[5]);
    }
  }
  const int row = cells_ * nv_;
  if (scene_.closures.pressure_gradient == PressureGradientModel::alpha_only) {
    // A dense row: every cell's αs (of its two face pressures and its Θ).
    const double inventory = scene_.mean_solid_fraction * scene_.depth;
    double mass = 0.0;
    for (int i = 0; i < cells_; ++i) {
      const double w = grid_.widths[i] / inventory;
      mass += states[i].alpha.a * grid_.widths[i];
      trip.emplace_back(row, index_log_pressure(i), w * states[i].alpha.v[0]);
      trip.emplace_back(row, index_log_pressure(i + 1), w * states[i].alpha.v[1]);
      trip.emplace_back(row, index_log_theta(i), w * states[i].alpha.v[C - 1]);
    }
    r[row] = mass / inventory - 1.0;
  } else {
    const double load = scene_.normal_buoyant_weight() * scene_.mean_solid_fraction * scene_.depth;
    const double p0 = std::exp(x[index_log_pressure(0)]), pN = std::exp(x[index_log_pressure(cells_)]);
    r[row] = (p0 - pN) / load - 1.0;
    trip.emplace_back(row, index_log_pressure(0), p0 / load);
    trip.emplace_back(row, index_log_pressure(cells_), -pN / load);
  }
  J.resize(n_, n_);
  J.setFromTriplets(trip.begin(), trip.end());
}

Vector SteadyProblem::pseudo_time_mass() const {
  Vector m = Vector::Zero(n_);
  for (int i = 0; i < cells_; ++i) {
    m[index_us(i)] = 1.0;
    if (terms_.fluid_phase) m[index_uf(i)] = 1.0;
    m[index_log_theta(i)] = 1.0;
  }
  return m;
}

double SteadyProblem::step_limit(const Vector& /*x*/, const Vector& dx) const {
  // Logarithmic unknowns (pressure, Θ) change by at most a factor e² per step.
  double worst = 0.0;
  for (int face = 0; face <= cells_; ++face) worst = std::max(worst, std::abs(dx[index_log_pressure(face)]));
  for (int i = 0; i < cells_; ++i) worst = std::max(worst, std::abs(dx[index_log_theta(i)]));
  worst = std::max(worst, std::abs(dx[index_wall_log_theta()]));
  return worst > 2.0 ? 2.0 / worst : 1.0;
}

Vector SteadyProblem::initial_guess(bool resolved_atmosphere) const {
  const Scene& s = scene_;
  Vector x(n_);
  const double gw = s.normal_buoyant_weight(), h = s.depth, a0 = s.mean_solid_fraction;
  const double theta0 = 0.02 * s.gravity * s.grains.diameter;
  const double u0 = 0.1 * std::sqrt(s.gravity * h);
  // A dilute column (α0 < α_min) starts settled: a layer at αs = (α_min + α_max)/2 holding the
  // inventory, with the atmosphere of a uniform Θ0 above it (scale height ρs Θ0 / ((ρs − ρf) g
  // cosθ)); from a uniform α0 its granular surface would have to cross most of the depth, which
  // Newton does poorly. A dense one starts from its mean α0 (the Table 1 cases: measured, the
  // settled start sends the rigid case's N ≥ 400 grid sequence onto the slow direct path).
  const double a_settled =
      a0 < s.friction.alpha_min ? 0.5 * (s.friction.alpha_min + s.friction.alpha_max) : a0;
  const double h_settled = a0 * h / a_settled;
  // The atmosphere's scale height at Θ0 is ~0.02 ds (3e-5 m for 1 mm grains in water): tens of
  // e-folds per cell on any practical grid, a discrete normal balance far from any Newton step
  // (stress sweep, case 0: initial residual 7e19). The resolved atmosphere has a scale height of
  // at least half the widest cell and the Θ that makes it its own (p_s = ρs αs Θ when dilute:
  // scale height ρs Θ / W); initial residual O(1). It is the second try, not the first: measured
  // on 570 sweep cases as the only start, 45 failures became steady and 18 steady cases failed.
  const double widest = *std::max_element(grid_.widths.begin(), grid_.widths.end());
  const double scale_height =
      std::max(s.grains.density * theta0 / gw, resolved_atmosphere ? 0.5 * widest : 0.0);
  const double theta_atmosphere = gw * scale_height / s.grains.density;
  const double p_surface = 1e-3 * gw * a0 * h;
  for (int face = 0; face <= cells_; ++face) {
    const double z = grid_.faces[face];
    // The atmosphere's pressure falls by e per scale height, ~0.02 ds: over a deep clear layer
    // it underflowed (e^-2500 in the stress sweep: 131 cases whose initial residual was not
    // finite); capped at 500 e-folds (a ratio of 1e-217: empty, and still a normal double).
    x[index_log_pressure(face)] = z < h_settled ? std::log(gw * a_settled * (h_settled - z) + p_surface)
                                                : std::log(p_surface) - std::min((z - h_settled) / scale_height, 500.0);
  }
  for (int i = 0; i < cells_; ++i) {
    x[index_us(i)] = u0 * grid_.centres[i] / h;
    if (terms_.fluid_phase) x[index_uf(i)] = x[index_us(i)];
    x[index_log_theta(i)] = std::log(grid_.centres[i] > h_settled ? theta_atmosphere : theta0);
  }
  x[index_wall_slip()] = s.bed == BedType::rigid ? 0.2 * u0 : 0.0;
  x[index_wall_log_theta()] = std::log(theta0);
  return x;
}

Vector SteadyProblem::interpolate_from(const SteadyProblem& other, const Vector& xo, bool extrapolate) const {
  const Grid& go = other.grid();
  auto interp = [extrapolate](const std::vector<double>& zs, const std::vector<double>& vs, double z) {
    const bool end = z <= zs.front() || z >= zs.back();
    if (end && (!extrapolate || zs.size() < 2)) return z <= zs.front() ? vs.front() : vs.back();
    size_t k = static_cast<size_t>(std::upper_bound(zs.begin(), zs.end(), z) - zs.begin());
    k = std::clamp<size_t>(k, 1, zs.size() - 1);
    const double t = (z - zs[k - 1]) / (zs[k] - zs[k - 1]);
    return (1 - t) * vs[k - 1] + t * vs[k];
  };
  std::vector<double> q(go.faces.size()), us(go.centres.size()), uf(go.centres.size()), st(go.centres.size());
  for (size_t j = 0; j < go.faces.size(); ++j) q[j] = xo[other.index_log_pressure(static_cast<int>(j))];
  for (int i = 0; i < go.cells(); ++i) {
    us[i] = xo[other.index_us(i)];
    uf[i] = other.terms().fluid_phase ? xo[other.index_uf(i)] : us[i];
    st[i] = xo[other.index_log_theta(i)];
  }
  Vector x(n_);
  for (int j = 0; j <= cells_; ++j) x[index_log_pressure(j)] = interp(go.faces, q, grid_.faces[j]);
  for (int i = 0; i < cells_; ++i) {
    x[index_us(i)] = interp(go.centres, us, grid_.centres[i]);
    if (terms_.fluid_phase) x[index_uf(i)] = interp(go.centres, uf, grid_.centres[i]);
    x[index_log_theta(i)] = interp(go.centres, st, grid_.centres[i]);
  }
  x[index_wall_slip()] = xo[other.index_wall_slip()];
  x[index_wall_log_theta()] = xo[other.index_wall_log_theta()];
  return x;
}

std::vector<CellState<double>> SteadyProblem::cell_states(const Vector& x) const {
  if (x.size() != size())
    throw std::invalid_argument(fmt::format("cell_states: a state of {} unknowns for a problem of {}", x.size(), size()));
  std::vector<CellState<double>> out(cells_);
  for (int i = 0; i < cells_; ++i) {
    const double lnp = 0.5 * (x[index_log_pressure(i)] + x[index_log_pressure(i + 1)]);
    out[i] = cell_state(scene_, terms_, params_, lnp, x[index_us(i)],
                        terms_.fluid_phase ? x[index_uf(i)] : 0.0, x[index_log_theta(i)]);
  }
  return out;
}

double budget_residual(const SteadyProblem& problem, const Vector& x) {
  const Scene& s = problem.scene();
  const SteadyBudgets b = budgets(problem, x);
  const double drive = b.solid_gravity + b.fluid_gravity;
  const double solid = std::abs(b.solid_gravity + b.drag_on_solid - b.sidewall - b.solid_bed_stress) / drive;
  const double fluid = std::abs(b.fluid_gravity - b.drag_on_solid - b.fluid_bed_stress) / drive;
  const double g = s.gravity, rho = s.grains.density, d = s.grains.diameter;
  // What a converged residual can leave unbalanced: each Θ row ≤ tolerance × ρs g √(g ds) Δz.
  const double left_by_solver = s.numerics.tolerance * rho * g * std::sqrt(g * d) * s.depth;
  const double theta = std::abs(b.theta_production + b.theta_fluid + b.theta_bed_flux - b.theta_dissipation) /
                       std::max(b.theta_production + b.theta_dissipation, left_by_solver / kBudgetTolerance);
  return std::max({solid, fluid, theta});
}

bool dry_column_stands(const Scene& s) {
  if (s.has_fluid() || s.closures.frictional_stress != closures::FrictionalStressModel::paper) return false;
  const double t = std::tan(s.slope);
  if (t > std::sin(s.friction.friction_angle)) return false;
  return s.bed == BedType::erodible || t <= std::tan(s.wall.friction_angle);
}

SteadySummary summarize(const SteadyProblem& problem, const Vector& x) {
  const Scene& s = problem.scene();
  const Grid& g = problem.grid();
  const auto cells = problem.cell_states(x);
  const int N = g.cells();
  SteadySummary out{};
  constexpr double kSurfaceFraction = 0.01;
  double mass = 0.0, qs = 0.0, qf = 0.0, clipped = 0.0, theta_max = 0.0;
  const ClosureParams cp = ClosureParams::of(s);
  for (int i = 0; i < N; ++i) {
    const auto& c = cells[i];
    mass += c.alpha * g.widths[i];
    qs += c.alpha * c.us * g.widths[i];
    qf += c.alpha_f * c.uf * g.widths[i];
    theta_max = std::max(theta_max, c.theta);
    if (problem.terms().stokes_restitution && closures::restitution_stokes_unclipped(c.theta, cp.restitution) < 0.0)
      clipped += g.widths[i];
  }
  out.mean_solid_fraction = mass / s.depth;
  out.solid_discharge = qs;
  out.fluid_discharge = problem.terms().fluid_phase ? qf : 0.0;
  out.max_granular_temperature = theta_max;
  out.restitution_clip_fraction = clipped / s.depth;
  // Granular surface: the top-most crossing of αs = 0.01 (interpolated in ln αs).
  int top = N - 1;
  while (top > 0 && cells[top].alpha < kSurfaceFraction) --top;
  if (top == N - 1) {
    out.granular_surface_height = s.depth;
  } else {
    const double a = std::log(cells[top].alpha), b = std::log(std::max(cells[top + 1].alpha, 1e-300));
    const double t = (a - std::log(kSurfaceFraction)) / (a - b);
    out.granular_surface_height = g.centres[top] + t * (g.centres[top + 1] - g.centres[top]);
  }
  out.surface_solid_velocity = cells[top].us;
  {
    const double half = 0.5 * cells[0].alpha;
    out.half_concentration_height = s.depth;
    for (int i = N - 1; i > 0; --i)
      if (cells[i - 1].alpha >= half && cells[i].alpha < half) {
        const double t = (cells[i - 1].alpha - half) / (cells[i - 1].alpha - cells[i].alpha);
        out.half_concentration_height = g.centres[i - 1] + t * (g.centres[i] - g.centres[i - 1]);
        break;
      }
  }
  double umax = 0.0;
  for (int i = 0; i <= top; ++i) umax = std::max(umax, cells[i].us);
  double z_base = 0.0;
  if (!(cells[0].us >= 0.01 * umax)) {
    for (int i = 1; i <= top; ++i)
      if (cells[i].us >= 0.01 * umax) {
        const double t = (0.01 * umax - cells[i - 1].us) / (cells[i].us - cells[i - 1].us);
        z_base = g.centres[i - 1] + t * (g.centres[i] - g.centres[i - 1]);
        break;
      }
  }
  out.flowing_layer_thickness = std::max(0.0, out.granular_surface_height - z_base);
  out.jammed = umax < 100.0 * s.numerics.strain_rate_regularisation * s.depth;
  if (out.jammed) out.flowing_layer_thickness = 0.0;
  out.bed_normal_stress = std::exp(x[problem.index_log_pressure(0)]);
  out.top_granular_pressure = std::exp(x[problem.index_log_pressure(N)]);
  std::vector<double> alpha(N);
  for (int i = 0; i < N; ++i) alpha[i] = cells[i].alpha;
  out.inverted_layers = inverted_layers(alpha);
  return out;
}

int inverted_layers(const std::vector<double>& solid_fraction, double contrast) {
  int layers = 0;
  double trough = INFINITY, peak = -INFINITY;  // lowest αs since the last layer; the layer's highest
  bool in_layer = false;
  for (double a : solid_fraction) {
    if (!in_layer) {
      trough = std::min(trough, a);
      if (a > trough + contrast) {
        ++layers;
        in_layer = true;
        peak = a;
      }
    } else {
      peak = std::max(peak, a);
      if (a < peak - contrast) {
        in_layer = false;
        trough = a;
      }
    }
  }
  return layers;
}

ColumnVerdict column_verdict(const std::vector<std::pair<double, double>>& samples) {
  ColumnVerdict out;
  if (samples.empty()) return out;
  out.window_end = samples.back().first;
  out.window_start = out.window_end * 2.0 / 3.0;
  std::vector<double> u;
  for (const auto& [t, v] : samples)
    if (t >= out.window_start) u.push_back(v);
  if (u.size() < 4) return out;
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  out.lowest = *lo;
  out.highest = *hi;
  out.first = u.front();
  out.last = u.back();
  const size_t half = u.size() / 2;
  double first = 0.0, second = 0.0, mean = 0.0;
  for (size_t i = 0; i < u.size(); ++i) (i < half ? first : second) += u[i], mean += u[i];
  first /= half;
  second /= u.size() - half;
  mean /= u.size();
  const double range = *hi - *lo;
  out.verdict = range <= 0.01 * std::abs(mean) ? "settled" : second - first > 0.3 * range ? "accelerating" : "unsettled";
  return out;
}

SteadyBudgets budgets(const SteadyProblem& problem, const Vector& x) {
  const Scene& s = problem.scene();
  const Grid& g = problem.grid();
  const auto c = problem.cell_states(x);
  const int N = g.cells();
  SteadyBudgets b{};
  const double sin_t = std::sin(s.slope);
  for (int i = 0; i < N; ++i) {
    const double dz = g.widths[i];
    b.solid_gravity += c[i].alpha * s.grains.density * s.gravity * sin_t * dz;
    if (problem.terms().fluid_phase) b.fluid_gravity += c[i].alpha_f * s.fluid_properties.density * s.gravity * sin_t * dz;
    b.drag_on_solid += c[i].drag_K * c[i].slip * dz;
    if (problem.terms().sidewall)
      b.sidewall += s.sidewall_coefficient() * c[i].pressure * closures::smooth_sign(c[i].us, s.numerics.sign_velocity) * dz;
    b.theta_dissipation += c[i].dissipation * dz;
    b.theta_fluid += c[i].gamma * dz;
    b.solid_fraction_integral += c[i].alpha * dz;
    if (i > 0) {
      const double delta = g.face_spacing[i];
      const FaceFlux<double> f = face_flux(s, (c[i].us - c[i - 1].us) / delta, 0.5 * (c[i].mu_c + c[i - 1].mu_c),
                                           0.5 * (c[i].p_f + c[i - 1].p_f), 0.5 * (c[i].alpha_f + c[i - 1].alpha_f),
                                           (c[i].uf - c[i - 1].uf) / delta, 0.5 * (c[i].kappa + c[i - 1].kappa),
                                           (c[i].theta - c[i - 1].theta) / delta);
      b.theta_production += f.production * delta;
    }
  }
  const double delta = g.face_spacing[0];
  const FaceFlux<double> bed = bed_half_cell(s, ClosureParams::of(s), c[0], x[problem.index_log_pressure(0)],
                                             x[problem.index_wall_slip()], x[problem.index_wall_log_theta()], delta)
                                   .flux;
  b.theta_production += bed.production * delta;
  b.solid_bed_stress = bed.solid_stress;
  b.fluid_bed_stress = problem.terms().fluid_phase ? bed.fluid_stress : 0.0;
  b.theta_bed_flux = -bed.conduction;
  b.pressure_drop = std::exp(x[problem.index_log_pressure(0)]) - std::exp(x[problem.index_log_pressure(N)]);
  return b;
}

namespace {
constexpr int kCoarsestSequencedGrid = 50;
constexpr double kDepthStartGrains = 20.0;  // the depth start's column [ds]
// The transient start's IDA steps; the resumed column's in all are the scene's
// numerics.column_steps (160,000 by default: measured on the 31 failures of the stress sweep on
// e2bb0bc, 5 of them converge, cases 12, 136, 406, 587 and 896, at twice the 31 rows' solver time;
// the stress sweep's spec gives 640,000, README).
constexpr long kTransientStartSteps = 40000;
// The drag's switch at αs = 0.2 (Eq. 6, and OpenFOAM's GidaspowErgunWenYu) is smoothed over ±0.05
// in αs where a path moves the profile a long way: the easy scenes' physics half, and the depth
// start's continuation in depth.
constexpr double kEasyDragSwitchWidth = 0.05;
}  // namespace

Scene homotopy_scene(const Scene& target, double lambda, bool keep_yield, bool viscous_start) {
  // λ ∈ [0, 1]: the physics moves from the easy scene (constant e = e_d, blended drag, no
  // sidewall, no Coulomb yield stress) to the target, with a smooth yield regularisation;
  // λ ∈ [1, 2]: the regularisation sharpens to the target's (NOTES.md: large to small). Moving
  // the yield front with a sharp regularisation costs a step per cell it crosses; sharpening a
  // front already in place does not.
  constexpr double kEasyRegularisationFactor = 1e3;
  const double w = std::clamp(lambda, 0.0, 1.0);
  const double sharpening = std::clamp(lambda - 1.0, 0.0, 1.0);
  Scene s = target;
  s.homotopy.restitution_weight = w;
  s.homotopy.drag_weight = w;
  s.homotopy.yield_weight = keep_yield ? 1.0 : w;
  if (target.has_sidewall() && !keep_yield) s.channel_width = w > 0 ? target.channel_width / w : INFINITY;
  s.numerics.strain_rate_regularisation =
      target.numerics.strain_rate_regularisation * std::pow(kEasyRegularisationFactor, 1.0 - sharpening);
  // The drag switch is smoothed on the physics half (kEasyDragSwitchWidth) and sharpened to the
  // target's width with the yield regularisation.
  const double target_width = target.numerics.drag_switch_width;
  s.numerics.drag_switch_width = target_width + (std::max(kEasyDragSwitchWidth, target_width) - target_width) * (1.0 - sharpening);
  // A clear layer of laminar water over settled grains runs at g sinθ h_w²/(2ν): km/s for a few
  // cm at 10–30° (the model has no turbulence). No initial guess is near that; water 1000× more
  // viscous runs at m/s, and the physics half of the path brings the viscosity down geometrically.
  constexpr double kEasyViscosityFactor = 1e3;
  if (viscous_start && target.has_fluid())
    s.fluid_properties.viscosity = target.fluid_properties.viscosity * std::pow(kEasyViscosityFactor, 1.0 - w);
  return s;
}

namespace {
std::string describe_column(const ColumnVerdict& c, int inverted) {
  const double span = c.window_end - c.window_start;
  std::string out;
  if (c.verdict == "accelerating")
    out = fmt::format("was still gaining speed: its mean u_s went {:.3g} → {:.3g} m/s over its last {:.3g} s", c.first,
                      c.last, span);
  else if (c.verdict == "unsettled")
    out = fmt::format("had not settled: over its last {:.3g} s its mean u_s ranged {:.3g}–{:.3g} m/s", span, c.lowest,
                      c.highest);
  else if (c.verdict == "settled")
    out = fmt::format("had settled (its mean u_s within 1 % over its last {:.3g} s)", span);
  else
    out = "ran too briefly to judge";
  if (inverted > 0) out += fmt::format(", {} dense layer(s) of its last state lying on dilute ones", inverted);
  return out;
}

// The transient start, the first of the cold path's last starts, once no easy scene converges or
// every path from one fails: the physical path. The transient column from rest (at the transient's
// yield regularisation, where IDA takes sensible steps) runs until it settles, Newton trying from
// its state at 200, 600 and 2000 √(h/g), and with its own step alone every 50 √(h/g) from 100 on
// (within kTransientStartSteps IDA steps in all, and, where they ran out and every other start
// failed, resumed to numerics.column_steps); the state Newton converges from, solved at that
// regularisation, is then sharpened by continuation to the scene's. Deep flows of fine grains take
// that long: on the stress sweep's failures at 200 √(h/g) (h/d ≈ 50–200, u_s ≈ 20–50 m/s) the
// column from rest was still gaining speed, and reached its steady state at 500–1000 √(h/g). A flow
// that still accelerates at the end leaves Newton far from any steady state, and the start fails,
// saying what the column was doing (column_verdict on its mean u_s every 10 √(h/g)) and how many
// dense layers of its last state lie on dilute ones.
// The scene the transient start solves: the target at the transient's yield regularisation.
Scene transient_start_scene(const Scene& target) {
  Scene soft = target;
  soft.numerics.strain_rate_regularisation =
      std::max(target.numerics.strain_rate_regularisation, target.transient.strain_rate_regularisation);
  return soft;
}

// From a solution of transient_start_scene(target) in x to the target's, by continuation in the
// yield regularisation (geometric in it).
bool sharpen_regularisation(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                            const ContinuationOptions& copt, std::string& why) {
  const double soft_rate = transient_start_scene(target).numerics.strain_rate_regularisation;
  const double rate = target.numerics.strain_rate_regularisation;
  if (soft_rate > rate) {
    ParameterFamily family{&problem, [&](double m) {
                             Scene s = target;
                             s.numerics.strain_rate_regularisation = soft_rate * std::pow(rate / soft_rate, m);
                             problem.set_scene(s);
                           }};
    ContinuationOptions o = copt;
    o.accept_stagnated_end = true;  // ends at the scene
    const ContinuationReport c = arclength_continuation(family, x, 0.0, 1.0, o);
    report.newton_iterations += c.total_corrector_iterations;
    report.continuation_steps += c.steps;
    report.folds += c.folds;
    if (!c.reached) {
      why = "sharpening the yield regularisation from its state failed: " + c.message;
      return false;
    }
  }
  return true;
}

// The transient start's column from rest, kept between its runs: where IDA's steps ran out, the
// cold path runs it on with a larger budget after every other start has failed, so that the
// longer column changes no flow another start finds.
class ColumnFromRest {
 public:
  ColumnFromRest(SteadyProblem& problem, const Scene& target, const NewtonOptions& newton,
                 const ContinuationOptions& copt)
      : problem_(problem),
        target_(target),
        soft_(transient_start_scene(target)),
        newton_(newton),
        copt_(copt),
        T_(std::sqrt(target.depth / target.gravity)),
        tp_(soft_, problem.grid()),
        y_(tp_.state_at_rest(tp_.rest_temperature())) {}

  // Runs the column on until it has taken max_steps IDA steps in all (or reached its last
  // checkpoint); true with the steady state, sharpened to the target's regularisation, in x.
  bool run(long max_steps, Vector& x, SolveReport& report, std::string& why) {
    stopped_ = out_of_steps_ = false;
    try {
      if (!integrate(max_steps, x, report, why)) return false;
    } catch (const std::exception& e) {
      why = std::string("the transient column failed: ") + e.what();
      return false;
    }
    return sharpen_regularisation(problem_, target_, x, report, copt_, why);
  }
  // The last run ended in a state Newton did not converge from (at its last checkpoint, or where
  // IDA stopped), not on an error.
  bool stopped() const { return stopped_; }
  // … and it stopped because its steps ran out.
  bool out_of_steps() const { return out_of_steps_; }
  // Where the column stopped, as a steady state of transient_start_scene(target).
  Vector stopped_state() {
    problem_.set_scene(soft_);
    return tp_.to_steady(problem_, y_.data());
  }

 private:
  static constexpr double kCheckpoints[] = {200.0, 600.0, 2000.0};  // [√(h/g)]
  static constexpr double kFirstTry = 100.0, kTryEvery = 50.0;       // [√(h/g)]

  // Newton first as from a warm start (Δτ = 1e4: Newton's own step from the first iteration):
  // from a column that has settled the pseudo-transient's small first Δτ walks away from the
  // steady state (measured on sweep case 3: from a scaled residual of 4e-6 to 5 in 200
  // iterations); then the pseudo-transient, which converges from states further off.
  NewtonReport newton_from(const double* state, bool direct_only, Vector& x, SolveReport& report) {
    problem_.set_scene(soft_);
    NewtonOptions direct = newton_;
    direct.initial_pseudo_time = 1e4;
    direct.max_iterations = std::min(newton_.max_iterations, 40);
    NewtonReport r;
    for (const NewtonOptions* n : std::initializer_list<const NewtonOptions*>{&direct, &newton_}) {
      if (direct_only && n == &newton_) break;
      x = tp_.to_steady(problem_, state);
      r = newton_solve(problem_, x, *n);
      report.newton_iterations += r.iterations;
      if (r.converged) break;
    }
    return r;
  }

  bool integrate(long max_steps, Vector& x, SolveReport& report, std::string& why) {
    for (; checkpoint_ < std::size(kCheckpoints); ++checkpoint_) {
      // Each stretch starts IDA afresh from the last state: IDACalcIC re-solves its algebraic
      // unknowns, which are consistent already.
      TransientOptions o;
      o.until = kCheckpoints[checkpoint_] * T_ - t_;
      o.output_interval = o.until;
      o.tolerance = 1e-6;
      o.steady_tolerance = 1e-6;
      o.max_steps = max_steps - steps_;
      // Between the checkpoints, Newton's own step is tried from the column as it goes, every
      // kTryEvery √(h/g): a column that wanders about its steady state passes near it at times no
      // fixed checkpoint hits, and which ones do is at the mercy of the trajectory's round-off
      // (measured: a change that only moved IDA's output stops lost 4 of the 1,000-case sweep's
      // transient-start solutions and gained 2; the tries converge on 2 of the 60 failures left).
      o.on_step = [&, t0 = t_](double ts, const double* ys) {
        const double now = t0 + ts;
        // The column's mean u_s every 10 √(h/g), for what it was doing where it stopped.
        if (samples_.empty() || now >= samples_.back().first + 10.0 * T_)
          samples_.emplace_back(now, history_of(tp_, ts, ys).mean_solid_velocity);
        if (now >= next_try_ * T_) {
          next_try_ = std::floor(now / T_ / kTryEvery) * kTryEvery + kTryEvery;
          if (newton_from(ys, true, x, report).converged) return false;  // x holds the solution
        }
        return true;
      };
      const TransientReport tr = integrate_transient(tp_, y_, o);
      t_ += tr.end_time;
      steps_ += tr.steps;
      report.transient_time = t_;
      if (tr.stopped_by_observer) return true;
      if (!y_.allFinite()) {
        why = "the column's state is not finite: " + tr.message;
        return false;
      }
      const bool last = !tr.completed || tr.reached_steady || checkpoint_ + 1 == std::size(kCheckpoints);
      const NewtonReport r = newton_from(y_.data(), false, x, report);
      if (r.converged) return true;
      if (last) {
        stopped_ = true;
        out_of_steps_ = !tr.completed && steps_ >= max_steps;
        const std::string stopped =
            !tr.completed
                ? fmt::format(" (where it stopped: {})",
                              out_of_steps_ ? fmt::format("after {} IDA steps", max_steps) : tr.message)
                : "";
        const ColumnVerdict verdict = column_verdict(samples_);
        std::vector<double> alpha;
        for (const auto& c : tp_.cell_states(y_.data())) alpha.push_back(c.alpha);
        report.transient_column = verdict.verdict;
        report.transient_inverted_layers = inverted_layers(alpha);
        why = fmt::format("Newton from its state at t = {:.3g} s{} did not converge ({}); the column {}", t_, stopped,
                          r.message, describe_column(verdict, report.transient_inverted_layers));
        return false;
      }
    }
    why = "the column has run to its last checkpoint";
    return false;
  }

  SteadyProblem& problem_;
  const Scene target_, soft_;
  const NewtonOptions newton_;
  const ContinuationOptions copt_;
  const double T_;  // √(h/g) [s]
  TransientProblem tp_;
  Vector y_;
  long steps_ = 0;
  double t_ = 0.0;
  size_t checkpoint_ = 0;
  double next_try_ = kFirstTry;  // [√(h/g)]
  std::vector<std::pair<double, double>> samples_;  // (t, mean u_s)
  bool stopped_ = false, out_of_steps_ = false;
};

// The cold path's start after the depth start: Newton's homotopy (newton_homotopy) on the transient
// start's scene, from the state its column from rest stopped in, then the sharpening to the scene's
// regularisation. Where Newton from that state runs into a fold of the residual, the homotopy's
// branch goes round it (measured on the 33 failures of the 1,000-case stress sweep on 665a501:
// cases 72 and 858 reached; the others stall within a few steps of the start or creep). It runs
// after the depth start, so that it changes no flow the other starts find. Where it stalls, the
// corrector stagnates on one row (case 244: a pressure row near the column's top at 2e-5, where a
// full Newton step raises the residual and half a step lowers it by a fifth); neither the drag
// switch widened to ±0.05 (8 cases tried) nor a corrector halving its steps (4) got past it.
bool homotopy_start(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                    const ContinuationOptions& copt, std::string& why) {
  problem.set_scene(transient_start_scene(target));
  const ContinuationReport h = newton_homotopy(problem, x, copt);
  report.newton_iterations += h.total_corrector_iterations;
  report.continuation_steps += h.steps;
  report.folds += h.folds;
  if (!h.reached) {
    why = h.message;
    return false;
  }
  return sharpen_regularisation(problem, target, x, report, copt, why);
}
}  // namespace

namespace {
// The cold path's start after the transient one: the scene at a depth of 20 ds, where the stress
// sweep's cold path converged on all 280 cases below h/d = 30, followed by pseudo-arclength
// continuation in the depth (the grid scales with it) to the scene's, then in the drag switch's
// width to the scene's. It finds slow steady states of deep columns that the column from rest
// does not settle to in its time (measured on 8 of the stress sweep's failures: 3 reached, at
// u_s = 0.05–2.7 m/s), and fast ones that it would reach only after hundreds of seconds.
//
// The depth is continued with the drag switch at ±kEasyDragSwitchWidth, not the scene's ±1e-3:
// a deep wet column on its way forms dense bands on dilute layers whose αs lies near 0.2, and as
// the column deepens the layers slide across the switch. On the scene's narrow switch each
// crossing is a near-jump of the drag (2× for Eq. 6 as printed) on which the corrector stalls
// (measured on sweep case 2: at 26.214 mm, each step's corrector falling only linearly to its
// 1e-5 tolerance, and its ±0.003 switch creeping at 16.5 mm, ±0.01 at 57.5 mm; ±0.03 reaches
// 89 mm, and sharpening the switch there to ±0.001 leaves the surface velocity within 2e-5,
// 82.119 against 82.121 m/s, since no cell of the deep state lies near αs = 0.2).
bool depth_start(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                 const ContinuationOptions& copt, std::string& why) {
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const bool sharpen = wide > target.numerics.drag_switch_width && target.has_fluid();
  Scene shallow = target;
  shallow.depth = kDepthStartGrains * target.grains.diameter;
  // The shallow column may take the transient start (cheap at 20 ds: √(h/g) is short; measured:
  // 20 of the stress sweep's 60 failures had no shallow column without it, and cases 100, 106 and
  // 135 converge with it in 4 s each).
  shallow.numerics.depth_start = false;
  if (sharpen) shallow.numerics.drag_switch_width = wide;
  problem.set_scene(shallow);
  Vector xs;
  SolveOptions sub;
  sub.front_following_start = false;  // it would move this problem's grid; the scene's start runs it
  const SolveReport r = solve_steady(problem, xs, sub);
  report.newton_iterations += r.newton_iterations;
  report.continuation_steps += r.continuation_steps;
  if (!r.converged) {
    why = fmt::format("the column {:.3g} mm deep did not converge: {}", 1e3 * shallow.depth, r.message);
    return false;
  }
  auto follow = [&](const std::function<void(Scene&, double)>& member, double from, double to, bool polish,
                    double lowest) {
    ParameterFamily family{&problem, [&](double p) {
                             Scene s = target;
                             member(s, p);
                             problem.set_scene(s);
                           }};
    // The depth leg's end is polished by the sharpening's own continuation: to the corrector's
    // tolerance there (measured: sweep case 458's final Newton stagnated at a scaled residual of
    // 3e-8 on the wide switch).
    ContinuationOptions o = copt;
    if (!polish) o.final_tolerance = std::max(copt.final_tolerance, copt.tolerance);
    o.accept_stagnated_end = polish;  // the leg that ends at the scene
    o.lowest_parameter = lowest;
    const ContinuationReport c = arclength_continuation(family, xs, from, to, o);
    report.newton_iterations += c.total_corrector_iterations;
    report.continuation_steps += c.steps;
    report.folds += c.folds;
    return c;
  };
  const ContinuationReport c = follow(
      [&](Scene& s, double h) {
        s.depth = h;
        s.numerics.drag_switch_width = shallow.numerics.drag_switch_width;
      },
      // A branch that folds back toward shallower columns would otherwise run on down past its
      // start toward h → 0 (the continuation's own guard allows a tenth of the span, which is
      // more than 20 ds for a column deeper than 220 ds; measured: sweep case 443 stalled at
      // 1e-7 m after 17 folds): it ends at half the shallow column's depth.
      shallow.depth, target.depth, !sharpen, 0.5 * shallow.depth);
  if (!c.reached) {
    problem.set_scene(target);
    why = fmt::format("continued from {:.3g} mm deep{}: {}", 1e3 * shallow.depth,
                      sharpen ? fmt::format(" (drag switch ±{:g})", wide) : "", c.message);
    return false;
  }
  if (sharpen) {
    const ContinuationReport cs = follow(
        [&](Scene& s, double m) {
          s.numerics.drag_switch_width = wide + (target.numerics.drag_switch_width - wide) * m;
        },
        0.0, 1.0, true, -INFINITY);
    if (!cs.reached) {
      problem.set_scene(target);
      why = fmt::format("reached the scene's depth with the drag switch at ±{:g}, but sharpening it to ±{:g} "
                        "failed: {}",
                        wide, target.numerics.drag_switch_width, cs.message);
      return false;
    }
  }
  problem.set_scene(target);
  x = xs;
  return true;
}
}  // namespace

namespace {
// The coarse start, the cold path's last: the scene on half the cells, solved by its own cold path
// (every start, its own coarse start too, down to kCoarsestCoarseStart cells), then carried to this
// grid (carry_to_grid, with its pseudo-transient route), straight or through grids
// kCoarseStartCarryRatios apart. Deep columns of fine grains have a cell per grain or less at
// N = 100, and their dense bands on dilute layers move a cell at a time along every path there; on
// a coarser grid the paths meet fewer of those steps. What comes back is a steady state of this
// grid's discrete problem, its residual below the tolerance like any other start's. It need not be
// the coarse flow's branch: these scenes have several steady states, their bands arranged
// differently under nearly the same surface flow, and the pseudo-transient can walk from one to
// another (test SteadyCarry.PseudoTransientRouteCarriesWhatNewtonsStepsOvershoot). `why` says how
// the flow was carried, or why the start failed.
constexpr int kCoarsestCoarseStart = 25;
// The chains of grids tried after the straight carry: √2 apart, then 2^(1/4) (measured on the
// stress sweep's 22 failures: the √2 chain carried 5 flows the straight carry did not, and the
// 2^(1/4) chain, 50 → 59 → 70 → 83 → 99 → 100, 2 more, cases 443 and 513).
constexpr double kCoarseStartCarryRatios[] = {1.4142135623730951, 1.189207115002721};
// The carry's last resorts (carry_to_grid: its wide drag switch, then its pseudo-transient route,
// of this many iterations): the coarse start is the last start, after every other has failed, and
// can afford them; the grid check, run on every steady flow, does not use them.
constexpr int kCoarseStartPseudoTransientIterations = 2000;

// `why_short`: the failure in one clause, for SolveReport::failed_starts.
bool coarse_start(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                  const SolveOptions& options, std::string& why, std::string& why_short) {
  const int cells = problem.grid().cells(), coarse_cells = (cells + 1) / 2;
  auto grid_problem = [&](int n) { return steady_problem_on(target, n); };
  auto add = [&](const SolveReport& r) {
    report.newton_iterations += r.newton_iterations;
    report.continuation_steps += r.continuation_steps;
    report.folds += r.folds;
  };
  const auto coarse = grid_problem(coarse_cells);
  Vector xc;
  SolveOptions sub;
  sub.verbose = options.verbose;
  sub.front_following_start = false;  // the scene's own start runs it, once, last
  const SolveReport r = solve_steady(*coarse, xc, sub);
  add(r);
  if (!r.converged) {
    report.uncarried_flow_cells = r.uncarried_flow_cells;
    report.uncarried_flow = r.uncarried_flow;
    why = fmt::format("on {} cells: {}", coarse_cells, r.message);
    why_short = r.failed_starts.empty() ? fmt::format("on {} cells: {}", coarse_cells, r.message)
                : r.uncarried_flow_cells > 0
                    ? fmt::format("no start converged on {} cells either; {} cells had a flow that did not carry to {}",
                                  coarse_cells, r.uncarried_flow_cells, coarse_cells)
                    : fmt::format("no start converged on {} cells either", coarse_cells);
    return false;
  }
  // Straight to this grid first; where that fails, through finer grids in between (measured on
  // the stress sweep's 22 failures: each way carries flows the other does not).
  problem.set_scene(target);
  SolveReport c = carry_to_grid(*coarse, xc, problem, x, options.verbose, kCoarseStartPseudoTransientIterations);
  add(c);
  if (c.converged) {
    report.coarse_start_cells = coarse_cells;
    why = c.message;  // how it was carried
    return true;
  }
  // Through grids `ratio` apart; "" when it carried the flow (in x), else why not.
  std::vector<std::string> steps;
  auto chain = [&](double ratio) -> std::string {
    steps.clear();
    std::unique_ptr<SteadyProblem> from = nullptr;
    for (int n = coarse_cells; n < cells;) {
      const int next = std::min(cells, std::max(n + 1, static_cast<int>(std::lround(n * ratio))));
      auto owned = next < cells ? grid_problem(next) : nullptr;
      SteadyProblem& to = owned ? *owned : problem;
      to.set_scene(target);
      Vector xn;
      const SolveReport k = carry_to_grid(from ? *from : *coarse, from ? x : xc, to, xn, options.verbose,
                                          kCoarseStartPseudoTransientIterations);
      add(k);
      if (!k.converged) return fmt::format("through {} cells → {}: {}", n, next, k.message);
      steps.push_back(fmt::format("to {} cells {}", next, k.message));
      x = std::move(xn);
      from = std::move(owned);
      n = next;
    }
    return "";
  };
  std::string failures = fmt::format("carrying it to {} cells failed: {}", cells, c.message);
  for (const double ratio : kCoarseStartCarryRatios) {
    const std::string failed = chain(ratio);
    if (failed.empty()) {
      report.coarse_start_cells = coarse_cells;
      why = fmt::format("{}", fmt::join(steps, ", "));
      return true;
    }
    failures += "; and " + failed;
  }
  report.uncarried_flow_cells = coarse_cells;
  report.uncarried_flow = xc;
  why = fmt::format("solved on {} cells ({}), but {}", coarse_cells, r.message, failures);
  why_short = fmt::format("solved on {} cells, but no way tried carried it to {} (straight, and through grids in between)",
                          coarse_cells, cells);
  return false;
}
}  // namespace

namespace {
// The front-following start, the cold path's last (wet scenes, once per solve): the scene at
// kFrontViscosityFactor × the water's viscosity, solved by the easy starts alone, then legs of
// kFrontLegSteps pseudo-arclength steps in m, μf = μ F^(1 − m), down to the water's, on the drag
// switch at ±kEasyDragSwitchWidth. After each leg the faces move kFrontMove of the way toward
// those that follow αs's jumps (Grid::following), a move Newton cannot solve from is halved down
// to kFrontSmallestMove, and where none converges the grid is kept; last, the drag switch is
// sharpened to the scene's. The answer is on that grid, and `problem` is moved to it.
// Why (README, change 25): the stress sweep's 7 failures are steady at 100× the water's viscosity
// (0.25–9.3 s each), and on the scene's uniform grid their paths in μf fold where αs's jump at the
// granular surface (0.60 → 0.06 within one cell, a cell being a grain wide) passes from one cell
// to the next; the folds moved with N (case 106: 0.076 Pa s on 100 cells, 0.089 on 200, 11 folds
// down to 0.035 on 50). With the faces following the jump, case 106 reached the water's viscosity
// (237 regrids, about 10 min), a steady state that the uniform grid does not carry.
constexpr double kFrontViscosityFactor = 100.0;
constexpr int kFrontLegSteps = 20;
constexpr double kFrontMove = 0.5;
constexpr double kFrontSmallestMove = 1.0 / 16.0;
constexpr int kFrontSmoothingPasses = 4;
// αs's scale in the density: ρ = 1 + h |dαs/dz| / 0.6, so a jump of a dense layer to a dilute one
// (Δαs ≈ 0.6) draws about as many cells as the rest of the column.
constexpr double kFrontSolidFractionScale = 0.6;
// From m > kFrontDirect on (on the path in μf, within 1.1× the water's viscosity), Newton tries the
// scene itself straight from each leg's end, in at most kFrontDirectIterations (then kFrontDirectPseudoIterations
// of the pseudo-transient).
constexpr double kFrontDirect = 0.98;
constexpr int kFrontDirectIterations = 60, kFrontDirectPseudoIterations = 500;
// A path that stops above kFrontLastTry (in μf, within 1.2× the water's) gets one such try at its end.
constexpr double kFrontLastTry = 0.96;
// A path whose m gains less than kFrontStallGain over kFrontStallLegs legs has stalled.
constexpr int kFrontStallLegs = 50;
constexpr double kFrontStallGain = 1e-3;
// Where a leg takes no step, Newton at m + each of kFrontNudgeSizes in turn, at most kFrontNudges
// times a path.
constexpr int kFrontNudges = 8;
constexpr double kFrontNudgeSizes[] = {1e-3, -1e-3, 1e-2, -1e-2};

// One path of the front-following start: the scenes m ∈ [0, 1] it follows, the scene itself at
// m = 1 (with the drag switch widened on the way), and how it names a member.
struct FrontPath {
  std::function<Scene(double)> scene_at;
  std::string from;                           // its start, in a message: "100× the water's viscosity"
  std::function<std::string(double)> where;   // a member, in a message: "μf = 0.0119 Pa s"
  bool easy_starts_only;                      // solve its start by the easy starts alone
};

bool front_following_path(SteadyProblem& problem, const Scene& target, const FrontPath& path, Vector& x,
                          SolveReport& report, const ContinuationOptions& copt, const SolveOptions& options,
                          std::string& why) {
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const auto& scene_at = path.scene_at;
  const int regrids_before = report.regrids;
  auto add = [&](int iterations, int steps, int folds) {
    report.newton_iterations += iterations;
    report.continuation_steps += steps;
    report.folds += folds;
  };
  // The path's start; the viscous scene by the easy starts only: the other last starts are for
  // scenes that one is not (the scene of heavy grains needs them: 964's, the transient start).
  Scene first = scene_at(0.0);
  if (path.easy_starts_only)
    first.numerics.transient_start = first.numerics.depth_start = first.numerics.coarse_start = false;
  const Grid base = problem.grid();
  auto p = std::make_unique<SteadyProblem>(first, base);
  Vector xp;
  SolveOptions sub;
  sub.verbose = options.verbose;
  sub.front_following_start = false;
  const SolveReport r = solve_steady(*p, xp, sub);
  add(r.newton_iterations, r.continuation_steps, r.folds);
  if (!r.converged) {
    why = fmt::format("at {}: {}", path.from, r.message);
    return false;
  }
  NewtonOptions newton;
  newton.tolerance = target.numerics.tolerance;
  newton.max_iterations = target.numerics.max_iterations;
  newton.initial_pseudo_time = 1e4;
  newton.verbose = options.verbose;
  NewtonOptions pseudo = newton;  // the carry's pseudo-transient route (carry_to_grid)
  pseudo.initial_pseudo_time = 0.1;
  pseudo.max_iterations = kCoarseStartPseudoTransientIterations;
  double m = 0.0;
  // Move p's faces toward those that follow xp's αs, solved at m.
  auto regrid = [&] {
    std::vector<double> alpha;
    for (const auto& c : p->cell_states(xp)) alpha.push_back(c.alpha);
    const Grid aim = p->grid().following(alpha, kFrontSolidFractionScale, base, kFrontSmoothingPasses);
    for (double move = kFrontMove; move >= kFrontSmallestMove; move *= 0.5) {
      std::vector<double> faces = p->grid().faces;
      for (size_t k = 0; k < faces.size(); ++k) faces[k] += move * (aim.faces[k] - faces[k]);
      auto q = std::make_unique<SteadyProblem>(scene_at(m), Grid::from_faces(std::move(faces)));
      Vector y = q->interpolate_from(*p, xp);
      NewtonReport nr = newton_solve(*q, y, newton);
      add(nr.iterations, 0, 0);
      if (!nr.converged) {
        y = q->interpolate_from(*p, xp);
        nr = newton_solve(*q, y, pseudo);
        add(nr.iterations, 0, 0);
      }
      if (nr.converged) {
        p = std::move(q);
        xp = std::move(y);
        ++report.regrids;
        return;
      }
    }
  };
  // Newton on p (at the scene itself) from y: its own steps, then the pseudo-transient.
  auto direct_to_scene = [&](Vector& y) {
    const Vector from = y;
    NewtonOptions direct = newton;
    direct.max_iterations = kFrontDirectIterations;
    NewtonReport nr = newton_solve(*p, y, direct);
    add(nr.iterations, 0, 0);
    if (!nr.converged) {
      y = from;
      direct = pseudo;
      direct.max_iterations = kFrontDirectPseudoIterations;
      nr = newton_solve(*p, y, direct);
      add(nr.iterations, 0, 0);
    }
    return nr.converged;
  };
  // Newton at m a little on either side (kFrontNudges), from a point a leg could not leave: true
  // with xp and m there.
  auto nudge = [&] {
    for (const double dm : kFrontNudgeSizes) {
      Vector y = xp;
      p->set_scene(scene_at(m + dm));
      const NewtonReport nr = newton_solve(*p, y, newton);
      add(nr.iterations, 0, 0);
      if (nr.converged) {
        xp = std::move(y);
        m += dm;
        return true;
      }
    }
    p->set_scene(scene_at(m));
    return false;
  };
  regrid();
  ContinuationOptions leg = copt;
  leg.initial_step = 0.01;
  leg.max_step = 0.05;
  leg.max_steps = kFrontLegSteps;
  std::vector<double> after_leg;
  const int legs = target.numerics.front_following_legs;
  int nudges = 0;  // kFrontNudges
  std::string stopped = fmt::format("{} legs (numerics.front_following_legs) ran out", legs);
  for (int k = 0; k < legs && m < 1.0; ++k) {
    double last = m;
    Vector x_last = xp;
    const ContinuationReport c =
        arclength_continuation(ParameterFamily{p.get(), [&](double v) { p->set_scene(scene_at(v)); }}, xp, m, 1.0, leg,
                               [&](const BranchPoint& b) {
                                 last = b.parameter;
                                 x_last = b.state;
                               });
    add(c.total_corrector_iterations, c.steps, c.folds);
    if (c.reached) {
      m = 1.0;
      break;
    }
    if (c.steps == 0) {
      // A leg that takes no step starts where the regridded branch folds (the corrector fails for
      // every step size from it); Newton a little to one side moves the start off the fold
      // (measured on sweep cases 322 and 606: their paths had stopped there, at m = 0.62 and 0.35,
      // and went on past it after 3 and 2 nudges, each to m − 0.001, m + 0.001 failing; 322 spent
      // its other 5 at a fold at m = 0.81, going back to it each time, and ends there).
      // Tried: regridding and trying the leg again, up to 4 times; every regrid there failed to
      // converge, the grid stayed, and the start stopped at the same μf.
      xp = std::move(x_last);
      if (nudges < kFrontNudges && nudge()) {
        ++nudges;
        continue;
      }
      stopped = "a leg took no step: " + c.message;
      break;
    }
    m = last;
    xp = std::move(x_last);
    p->set_scene(scene_at(m));
    after_leg.push_back(m);
    if (after_leg.size() > kFrontStallLegs && m - after_leg[after_leg.size() - 1 - kFrontStallLegs] < kFrontStallGain) {
      stopped = fmt::format("the path stalled (m gained < {:g} in {} legs)", kFrontStallGain, kFrontStallLegs);
      break;
    }
    regrid();
    if (m > kFrontDirect) {
      Vector y = xp;
      p->set_scene(scene_at(1.0));
      if (direct_to_scene(y)) {
        xp = std::move(y);
        m = 1.0;
        break;
      }
      p->set_scene(scene_at(m));
    }
  }
  if (m < 1.0 && m > kFrontLastTry) {
    // Where the path stopped near the scene, Newton tries it straight once.
    Vector y = xp;
    p->set_scene(scene_at(1.0));
    if (direct_to_scene(y)) {
      xp = std::move(y);
      m = 1.0;
    } else {
      p->set_scene(scene_at(m));
    }
  }
  if (m < 1.0) {
    // The state where the path ended, stacked in dense and dilute layers, is the usual cause
    // (README, change 27: sweep case 322's path in μf ends on 9 dense layers, each 1–5 cells thick).
    std::vector<double> alpha;
    for (const auto& c : p->cell_states(xp)) alpha.push_back(c.alpha);
    why = fmt::format("{}, at {} (from {}), after {} regrids; its last state has {} dense layer(s) lying on dilute ones",
                      stopped, path.where(m), path.where(0.0), report.regrids - regrids_before, inverted_layers(alpha));
    return false;
  }
  if (wide != target.numerics.drag_switch_width) {
    ContinuationOptions sharpen = copt;
    sharpen.accept_stagnated_end = true;
    const ContinuationReport c = arclength_continuation(
        ParameterFamily{p.get(),
                        [&](double q) {
                          Scene s = target;
                          s.numerics.drag_switch_width = wide + (target.numerics.drag_switch_width - wide) * q;
                          p->set_scene(s);
                        }},
        xp, 0.0, 1.0, sharpen);
    add(c.total_corrector_iterations, c.steps, c.folds);
    if (!c.reached) {
      why = fmt::format("reached {} after {} regrids, but sharpening the drag switch from ±{:g} failed: {}",
                        path.where(1.0), report.regrids - regrids_before, wide, c.message);
      return false;
    }
  }
  problem.set_scene(target);
  problem.set_grid(p->grid());
  x = std::move(xp);
  return true;
}

// The front-following start: the path in μf, then, where it fails on grains lighter than
// numerics.front_following_grain_density, the path in ρs from grains that dense down to the
// scene's, at the water's viscosity. Why the second (README, change 27): sweep case 964's path in
// μf stalls at 0.046 Pa s, every leg passing a fold, whatever its grid does; from 2,650 kg/m³ its
// path in ρs comes to 1,174 kg/m³ (m = 0.97) in 500 legs, and Newton goes straight from there to
// its own 1,127 kg/m³.
bool front_following_start(SteadyProblem& problem, const Scene& target, Vector& x, SolveReport& report,
                           const ContinuationOptions& copt, const SolveOptions& options, std::string& why) {
  const double wide = std::max(kEasyDragSwitchWidth, target.numerics.drag_switch_width);
  const double water = target.fluid_properties.viscosity;
  const FrontPath viscosity{[=](double m) {
                              Scene s = target;
                              s.fluid_properties.viscosity = water * std::pow(kFrontViscosityFactor, 1.0 - m);
                              s.numerics.drag_switch_width = wide;
                              return s;
                            },
                            fmt::format("{:g}× the water's viscosity", kFrontViscosityFactor),
                            [=](double m) {
                              return fmt::format("μf = {:.3g} Pa s", water * std::pow(kFrontViscosityFactor, 1.0 - m));
                            },
                            true};
  const int regrids = report.regrids;
  std::string why_viscosity;
  report.front_following_from = viscosity.from;
  if (front_following_path(problem, target, viscosity, x, report, copt, options, why_viscosity)) return true;
  const double dense = target.numerics.front_following_grain_density;
  const double grains = target.grains.density;
  if (!(dense > grains)) {
    why = why_viscosity;
    return false;
  }
  // The regrids a solve reports are those of the path that answers.
  report.regrids = regrids;
  problem.set_scene(target);
  const FrontPath density{[=](double m) {
                            Scene s = target;
                            s.grains.density = dense + (grains - dense) * m;
                            s.numerics.drag_switch_width = wide;
                            return s;
                          },
                          fmt::format("grains of {:g} kg/m³", dense),
                          [=](double m) { return fmt::format("ρs = {:.4g} kg/m³", dense + (grains - dense) * m); },
                          false};
  std::string why_density;
  report.front_following_from = density.from;
  if (front_following_path(problem, target, density, x, report, copt, options, why_density)) return true;
  report.front_following_from.clear();
  why = fmt::format("in μf: {}; in ρs: {}", why_viscosity, why_density);
  return false;
}
}  // namespace

SolveReport solve_on_following_grid(SteadyProblem& problem, Vector& x, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = problem.scene();
  SolveReport report;
  if (!target.has_fluid()) throw std::invalid_argument("the front-following start needs a wet scene (it continues in μf)");
  ContinuationOptions copt;
  copt.final_tolerance = target.numerics.tolerance;
  copt.verbose = options.verbose;
  std::string why;
  report.front_following_start = front_following_start(problem, target, x, report, copt, options, why);
  problem.set_scene(target);
  if (report.front_following_start) report.converged = accepted_steady_state(problem, x, report.residual_norm);
  report.path_parameter = report.converged ? 2.0 : NAN;
  report.message = report.converged ? fmt::format("converged on a grid following αs's jumps ({} regrids, from {})",
                                                  report.regrids, report.front_following_from)
                                    : "the front-following start failed: " + why;
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::unique_ptr<SteadyProblem> steady_problem_on(const Scene& scene, int cells) {
  Scene s = scene;
  s.numerics.cells = cells;
  return std::make_unique<SteadyProblem>(s, Grid::make(s.depth, cells, s.numerics.grid, s.numerics.bed_refinement));
}

SolveReport solve_steady(SteadyProblem& problem, Vector& x, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = problem.scene();
  SolveReport report;
  NewtonOptions newton;
  newton.tolerance = target.numerics.tolerance;
  newton.max_iterations = target.numerics.max_iterations;
  newton.verbose = options.verbose;
  auto finish = [&](SolveReport& rep) {
    problem.set_scene(target);
    rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rep;
  };

  if (options.initial && options.initial->size() == problem.size()) {
    Vector trial = *options.initial;
    NewtonOptions warm = newton;
    warm.initial_pseudo_time = 1e4;  // a little pseudo time damps the first steps (measured: 8–11
                                  // iterations at N = 100…800 for a 0.1° change, both cases; plain
                                  // Newton took 9, 14, 23 and failed at N = 800 on the erodible case)
    warm.max_iterations = 40;
    // Skip what the scene does not need: where the warm start is dilute everywhere (αs below
    // α_min by a margin), Eqs. 18–19 contribute nothing, and the solve runs without them
    // (FrictionalStressModel::none). Exact by verification: the result must satisfy the full
    // scene's residual to the tolerance, else Newton goes on with the frictional terms in.
    auto dilute = [&]() {
      for (const auto& c : problem.cell_states(trial))
        if (!(c.alpha < target.friction.alpha_min - 0.01)) return false;
      return true;
    };
    const bool skip = options.skip_unneeded_closures &&
                      target.closures.frictional_stress != closures::FrictionalStressModel::none && dilute();
    if (skip) {
      Scene kinetic = target;
      kinetic.closures.frictional_stress = closures::FrictionalStressModel::none;
      problem.set_scene(kinetic);
    }
    NewtonReport r = newton_solve(problem, trial, warm);
    report.newton_iterations += r.iterations;
    if (skip) {
      problem.set_scene(target);
      Vector full;
      problem.residual(trial, full);
      // Newton's own acceptance (≤ its tolerance, or its square root after stagnation) is the bar:
      // the full scene's residual must be no larger than what Newton reached without the terms.
      report.frictional_skipped = r.converged && full.allFinite() &&
                                  full.cwiseAbs().maxCoeff() <= std::max(target.numerics.tolerance, r.residual_norm);
      if (r.converged && !report.frictional_skipped) {
        r = newton_solve(problem, trial, warm);
        report.newton_iterations += r.iterations;
      }
      if (report.frictional_skipped) r.residual_norm = full.cwiseAbs().maxCoeff();
    }
    if (r.converged) {
      x = trial;
      report.converged = true;
      report.warm_start = true;
      report.residual_norm = r.residual_norm;
      report.message = report.frictional_skipped ? "converged from the warm start (dilute: no frictional closure)"
                                                 : "converged from the warm start";
      return finish(report);
    }
    if (!options.cold_path) {
      report.residual_norm = r.residual_norm;
      report.message = "the warm start did not converge: " + r.message;
      return finish(report);
    }
  }

  // Cold start. The path of scenes (homotopy_scene): Newton on the easy scene at λ = 0, the
  // physics λ: 0 → 1 with a smooth yield regularisation, its sharpening λ: 1 → 2.
  if (!target.numerics.continuation) {
    x = problem.initial_guess();
    const NewtonReport r = newton_solve(problem, x, newton);
    report.newton_iterations += r.iterations;
    if (!r.converged) {
      report.message = "Newton did not converge: " + r.message;
      report.residual_norm = r.residual_norm;
      return finish(report);
    }
  } else {
    ContinuationOptions copt;
    copt.final_tolerance = target.numerics.tolerance;
    copt.verbose = options.verbose;
    bool keep_yield = false, viscous = false;
    // Follow the path on problem p from λ = from to λ = to; false (with the message) on failure.
    auto follow = [&](SteadyProblem& p, Vector& xp, double from, double to) {
      ParameterFamily family{&p, [&](double l) { p.set_scene(homotopy_scene(target, l, keep_yield, viscous)); }};
      ContinuationOptions o = copt;
      o.accept_stagnated_end = to >= 2.0 && &p == &problem;  // the scene itself, on its grid
      const ContinuationReport c = arclength_continuation(family, xp, from, to, o);
      report.newton_iterations += c.total_corrector_iterations;
      report.continuation_steps += c.steps;
      report.folds += c.folds;
      report.path_parameter = c.reached ? to : c.last_parameter;
      if (!c.reached)
        report.message = "continuation to the scene failed: " + c.message +
                         " (the path from the easy scene met a state it cannot pass; a scene that jams or "
                         "stays static — no Θ, no shear — is the usual cause)";
      return c.reached;
    };
    // The easy scene's starts, in the order tried: without the yield stress, then with it; then
    // both with a viscous water (a wet scene only: the same scene otherwise); all of it again from
    // the resolved atmosphere (a dilute scene only: the same start otherwise). A start whose path
    // then fails makes way for the next one (the path differs with the yield weight and the
    // viscosity). Before, a failed path ended the solve: all 161 path failures of the stress sweep
    // stopped on the path of the first start that converged, and 74 of them had folded back past λ = 0.
    struct Start {
      bool resolved, thick, yield;
    };
    std::vector<Start> starts;
    const bool dilute = target.mean_solid_fraction < target.friction.alpha_min;
    for (bool resolved : {false, true})
      for (bool thick : {false, true})
        for (bool yield : {false, true})
          if ((!resolved || dilute) && (!thick || target.has_fluid())) starts.push_back({resolved, thick, yield});
    std::string path_failure;  // the furthest path that failed, said when no later start gets further
    // Newton on the easy scene from starts[first…]; the index that converged, or −1.
    auto easy_start = [&](SteadyProblem& p, Vector& xp, size_t first) -> int {
      NewtonReport r;
      for (size_t k = first; k < starts.size(); ++k) {
        keep_yield = starts[k].yield;
        viscous = starts[k].thick;
        xp = p.initial_guess(starts[k].resolved);
        p.set_scene(homotopy_scene(target, 0.0, keep_yield, viscous));
        r = newton_solve(p, xp, newton);
        report.newton_iterations += r.iterations;
        if (r.converged) {
          report.viscous_start = viscous;
          report.resolved_atmosphere = starts[k].resolved;
          return static_cast<int>(k);
        }
      }
      report.viscous_start = report.resolved_atmosphere = false;
      if (!path_failure.empty()) {
        report.message = path_failure;
      } else {
        report.message = "the easy scene (constant e, blended drag, no sidewall; with and without the yield stress; "
                         "with the water's viscosity and 1000× it; from a settled and a resolved atmosphere) did not "
                         "converge: " +
                         r.message;
        report.residual_norm = r.residual_norm;
      }
      return -1;
    };
    // Grid sequencing: the physics half of the path on a coarse grid (its cost per step is
    // what N sets), carried to finer grids while the yield regularisation is still smooth —
    // a sharp yield front does not survive interpolation — then the sharpening on this grid.
    bool done = false;
    const int cells = problem.grid().cells();
    if (target.numerics.grid_sequencing && cells >= 2 * kCoarsestSequencedGrid) {
      std::vector<int> levels{cells};
      while (levels.back() / 2 >= kCoarsestSequencedGrid) levels.push_back((levels.back() + 1) / 2);
      std::reverse(levels.begin(), levels.end());
      auto level_problem = [&](int n) { return steady_problem_on(target, n); };
      auto coarse = level_problem(levels.front());
      Vector xc;
      // Hand-off at λ = 1.3 (regularisation 126× the target's). Measured at N = 200 / 800: 170 / 540 ms
      // (erodible), 190 / 560 ms (rigid); at λ = 1.0 210 / 840 and 220 / 770; from 1.5 on, the
      // carried front no longer converges on the rigid case and the direct path runs after it.
      constexpr double handoff = 1.3;
      bool ok = easy_start(*coarse, xc, 0) >= 0 && follow(*coarse, xc, 0.0, handoff);
      NewtonOptions carry = newton;
      carry.initial_pseudo_time = 1e4;
      carry.max_iterations = 40;
      for (size_t k = 1; ok && k < levels.size(); ++k) {
        const bool last = k + 1 == levels.size();
        auto owned = last ? nullptr : level_problem(levels[k]);
        SteadyProblem& pk = last ? problem : *owned;
        pk.set_scene(homotopy_scene(target, handoff, keep_yield, viscous));
        Vector xk = pk.interpolate_from(*coarse, xc);
        const NewtonReport r = newton_solve(pk, xk, carry);
        report.newton_iterations += r.iterations;
        ok = r.converged;
        if (ok && last) {
          x = xk;
        } else if (ok) {
          coarse = std::move(owned);
          xc = std::move(xk);
        }
      }
      done = ok && follow(problem, x, handoff, 2.0);
      if (done) report.message = fmt::format("grid sequence {}", fmt::join(levels, " → "));
    }
    if (!done) {
      report.path_parameter = NAN;  // the direct path starts over: where the sequence stopped no longer applies
      // A failure reports the path that got furthest (its state, λ and message): the sweep tells
      // an accelerating or jammed flow from a numerical failure by them, and the furthest path has
      // the most of the scene's physics in.
      Vector x_failed;
      double lambda_failed = -INFINITY;
      for (size_t first = 0;;) {
        const int used = easy_start(problem, x, first);
        if (used < 0) {
          std::string why;
          // The transient start's column: built when the transient start runs, and resumed last
          // where its steps ran out.
          std::optional<ColumnFromRest> column;
          // A last start that converged: its state and what it says.
          auto take = [&](Vector& solved, bool& start_flag, std::string message) {
            x = std::move(solved);
            start_flag = true;
            report.path_parameter = 2.0;
            report.viscous_start = report.resolved_atmosphere = false;
            report.message = std::move(message);
          };
          // A dry column that can stand is answered by standing (the sweep calls it static): from
          // rest it creeps under the regularised yield stress, and measured on the stress sweep its
          // transient start cost 10–12 s a case for 2 flowing states in 25.
          if (target.numerics.transient_start && !dry_column_stands(target)) {
            Vector xt;
            bool solved = false;
            try {
              column.emplace(problem, target, newton, copt);
              solved = column->run(std::min(kTransientStartSteps, target.numerics.column_steps), xt, report, why);
            } catch (const std::exception& e) {
              why = std::string("the transient column failed: ") + e.what();
              column.reset();
            }
            if (solved) {
              take(xt, report.transient_start,
                   fmt::format("from the transient column from rest, run for {:.3g} s", report.transient_time));
              break;
            }
          }
          std::string why_depth;
          const bool deep = target.depth > 1.5 * kDepthStartGrains * target.grains.diameter;
          if (target.numerics.depth_start && deep && !dry_column_stands(target)) {
            Vector xd;
            if (depth_start(problem, target, xd, report, copt, why_depth)) {
              take(xd, report.depth_start,
                   fmt::format("continued in depth from a column {:.3g} mm deep",
                               1e3 * kDepthStartGrains * target.grains.diameter));
              break;
            }
          }
          std::string why_homotopy;
          if (column && column->stopped()) {
            Vector xh = column->stopped_state();
            if (homotopy_start(problem, target, xh, report, copt, why_homotopy)) {
              take(xh, report.homotopy_start,
                   fmt::format("by Newton's homotopy from the transient column from rest, stopped at {:.3g} s",
                               report.transient_time));
              break;
            }
          }
          // Last, the column resumed where its steps ran out: deep wet columns still gaining speed
          // at 40,000 steps reach their steady state later (Cold start in the README).
          std::string why_resumed;
          const std::string budget_spent = fmt::format(
              " (numerics.column_steps = {} ran out; a larger one lets the column run on)", target.numerics.column_steps);
          if (column && column->out_of_steps() && target.numerics.column_steps <= kTransientStartSteps) {
            why += budget_spent;  // the transient start had the whole budget: nothing to resume
          } else if (column && column->out_of_steps()) {
            Vector xr;
            const bool solved = column->run(target.numerics.column_steps, xr, report, why_resumed);
            problem.set_scene(target);
            if (!solved && column->out_of_steps()) why_resumed += budget_spent;
            if (solved) {
              take(xr, report.resumed_column,
                   fmt::format("from the transient column from rest, resumed past {} IDA steps and run for {:.3g} s",
                               kTransientStartSteps, report.transient_time));
              break;
            }
          }
          // Last of all, the scene on a coarser grid, carried here.
          std::string why_coarse, why_coarse_short;
          if (target.numerics.coarse_start && problem.grid().cells() >= 2 * kCoarsestCoarseStart) {
            Vector xc;
            if (coarse_start(problem, target, xc, report, options, why_coarse, why_coarse_short)) {
              take(xc, report.coarse_start,
                   fmt::format("from the flow on {} cells, carried to {}: {}", report.coarse_start_cells,
                               problem.grid().cells(), why_coarse));
              break;
            }
            problem.set_scene(target);
          }
          // Last of all for a wet scene, the viscosity path on a grid that follows αs's jumps.
          std::string why_front;
          if (target.numerics.front_following_start && options.front_following_start && target.has_fluid()) {
            Vector xf;
            if (front_following_start(problem, target, xf, report, copt, options, why_front)) {
              const auto [narrow, broad] = std::minmax_element(problem.grid().widths.begin(), problem.grid().widths.end());
              take(xf, report.front_following_start,
                   fmt::format("on a grid following αs's jumps (cells {:.3g}–{:.3g} mm, {} regrids), from {}",
                               1e3 * *narrow, 1e3 * *broad, report.regrids, report.front_following_from));
              break;
            }
            problem.set_scene(target);
          }
          if (!path_failure.empty()) {
            x = x_failed;
            report.path_parameter = lambda_failed;
            report.message = path_failure;
          }
          // The whole account in `message`, and each start in a clause (the coarse start's nested
          // account cut short) in `failed_starts`.
          report.failed_starts.push_back({"the path from the easy scene", report.message});
          struct Tried {
            const char* start;
            const std::string &why, &in_short;
          };
          for (const Tried& t : {Tried{"the transient start", why, why}, Tried{"the depth start", why_depth, why_depth},
                                 Tried{"Newton's homotopy from the column's last state", why_homotopy, why_homotopy},
                                 Tried{"the column resumed", why_resumed, why_resumed},
                                 Tried{"the coarse start", why_coarse, why_coarse_short},
                                 Tried{"the front-following start", why_front, why_front}}) {
            if (t.why.empty()) continue;
            report.message += fmt::format("; {}: {}", t.start, t.why);
            report.failed_starts.push_back({t.start, t.in_short});
          }
          return finish(report);
        }
        if (follow(problem, x, 0.0, 2.0)) {
          report.message.clear();  // an earlier start's failed path is not what solved it
          break;
        }
        if (report.path_parameter >= lambda_failed) {
          path_failure = report.message;
          x_failed = x;
          lambda_failed = report.path_parameter;
        }
        first = static_cast<size_t>(used) + 1;
      }
    }
  }
  problem.set_scene(target);
  report.converged = accepted_steady_state(problem, x, report.residual_norm);
  if (report.viscous_start) report.message += report.message.empty() ? "from a viscous start" : "; from a viscous start";
  if (report.resolved_atmosphere)
    report.message += report.message.empty() ? "from a resolved atmosphere" : "; from a resolved atmosphere";
  report.message = report.converged ? (report.message.empty() ? "converged" : "converged (" + report.message + ")")
                                    : "final residual above tolerance";
  return finish(report);
}

SolveReport carry_to_grid(SteadyProblem& coarse, const Vector& x, SteadyProblem& fine, Vector& x_fine, bool verbose,
                          int pseudo_transient_iterations) {
  const auto start = std::chrono::steady_clock::now();
  const Scene target = fine.scene(), coarse_target = coarse.scene();
  SolveReport report;
  auto finish = [&]() {
    coarse.set_scene(coarse_target);
    fine.set_scene(target);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  };
  // Accepted as the steady solver accepts its end point: below the tolerance, or below its square
  // root where Newton stagnated (a frictional plug's round-off).
  auto accept = [&](const Vector& xf, const NewtonReport& r) {
    double norm;
    return r.converged || accepted_steady_state(fine, xf, norm);
  };
  NewtonOptions carry;
  carry.tolerance = target.numerics.tolerance;
  carry.max_iterations = 200;
  carry.initial_pseudo_time = 1e4;  // as the warm start (solve_steady)
  carry.verbose = verbose;
  x_fine = fine.interpolate_from(coarse, x, true);
  const NewtonReport r0 = newton_solve(fine, x_fine, carry);
  report.newton_iterations += r0.iterations;
  if (accept(x_fine, r0)) {
    report.converged = true;
    report.residual_norm = r0.residual_norm;
    report.message = kCarriedByNewton;
    return finish();
  }
  // The soft route, at the grid sequence's hand-off (λ = 1.3 of homotopy_scene: the regularisation
  // 10^2.1 ≈ 126× the scene's), where the cold path carries states between grids.
  constexpr double kSoftening = 125.89254117941673;  // 10^2.1
  ContinuationOptions copt;
  copt.final_tolerance = target.numerics.tolerance;
  copt.verbose = verbose;
  auto regularised = [](const Scene& base, double m) {
    Scene s = base;
    s.numerics.strain_rate_regularisation = base.numerics.strain_rate_regularisation * std::pow(kSoftening, m);
    return s;
  };
  // `member(m)`: the scene at m along the leg.
  auto leg = [&](SteadyProblem& p, const std::function<Scene(double)>& member, Vector& xp, double from, double to) {
    ParameterFamily family{&p, [&](double m) { p.set_scene(member(m)); }};
    ContinuationOptions o = copt;
    o.accept_stagnated_end = to == 0.0;
    const ContinuationReport c = arclength_continuation(family, xp, from, to, o);
    report.newton_iterations += c.total_corrector_iterations;
    report.continuation_steps += c.steps;
    report.folds += c.folds;
    return c;
  };
  // A route through a relaxed member of the scene (`relaxed(base, m)`, the base at m = 0): relaxed
  // by continuation on `coarse` to m = 1, the state interpolated and solved on `fine` at m = 1, and
  // taken back to m = 0 by continuation there. "" when it carried the flow, else why not, in the
  // words `relaxing` ("softening the regularisation"), `at` and `what` ("the regularisation").
  auto relaxed_route = [&](const std::function<Scene(const Scene&, double)>& relaxed, const std::string& relaxing,
                           const std::string& at, const std::string& what) -> std::string {
    Vector xc = x;
    if (const auto c = leg(coarse, [&](double m) { return relaxed(coarse_target, m); }, xc, 0.0, 1.0); !c.reached)
      return relaxing + " on the coarse grid failed: " + c.message;
    fine.set_scene(relaxed(target, 1.0));
    x_fine = fine.interpolate_from(coarse, xc, true);
    const NewtonReport r = newton_solve(fine, x_fine, carry);
    report.newton_iterations += r.iterations;
    if (!accept(x_fine, r)) return at + ": " + r.message;
    if (const auto c = leg(fine, [&](double m) { return relaxed(target, m); }, x_fine, 1.0, 0.0); !c.reached)
      return "sharpening " + what + " on the fine grid failed: " + c.message;
    fine.set_scene(target);
    if (accepted_steady_state(fine, x_fine, report.residual_norm)) return "";
    return what + " sharpened back, the final residual above tolerance";
  };
  std::string why = "Newton from the interpolated state: " + r0.message;
  const std::string soft = relaxed_route(regularised, "softening the regularisation", "at the softened regularisation",
                                         "the regularisation");
  if (soft.empty()) {
    report.converged = true;
    report.message = "carried at a softened yield regularisation";
    return finish();
  }
  why += "; " + soft;
  // The last resorts (pseudo_transient_iterations > 0, the coarse start's): first the wide drag
  // switch of the depth start (±kEasyDragSwitchWidth about αs = 0.2), widened by continuation on
  // `coarse`, the state interpolated and solved on `fine`, and sharpened back there. A deep wet
  // flow's bands of αs near 0.2 sit on the scene's ±1e-3 switch, a near-jump of the drag that a
  // band's interpolated edge lands on (measured on the 9 failures of d412cc2's stress sweep:
  // case 700's flow on 50 cells carried to 100 this way, u_s 41.41 → 40.81 m/s; cases 89, 606 and
  // 998 were not carried at the wide switch either, by Newton, Newton's homotopy or the
  // pseudo-transient, straight or through grids 2^(1/4) apart; 559's coarse flow folds back
  // before the switch is wide).
  if (pseudo_transient_iterations > 0 && target.has_fluid() && target.numerics.drag_switch_width < kEasyDragSwitchWidth) {
    auto switched = [](const Scene& base, double m) {
      Scene s = base;
      s.numerics.drag_switch_width = base.numerics.drag_switch_width +
                                     (kEasyDragSwitchWidth - base.numerics.drag_switch_width) * m;
      return s;
    };
    const std::string wide = relaxed_route(switched, "widening the drag switch",
                                           fmt::format("at the drag switch ±{:g}", kEasyDragSwitchWidth), "the drag switch");
    if (wide.empty()) {
      report.converged = true;
      report.message = fmt::format("carried at the drag switch ±{:g}", kEasyDragSwitchWidth);
      return finish();
    }
    why += "; " + wide;
  }
  // Last, a pseudo-transient from the interpolated state (Δτ₀ = 0.1, as the cold path's Newton):
  // its small first steps relax the interpolation's error where the full steps overshoot (measured
  // on sweep case 443's flow on 25 cells, carried to 50: 1,792 iterations).
  if (pseudo_transient_iterations > 0) {
    fine.set_scene(target);
    x_fine = fine.interpolate_from(coarse, x, true);
    NewtonOptions relax = carry;
    relax.initial_pseudo_time = 0.1;
    relax.max_iterations = pseudo_transient_iterations;
    const NewtonReport r = newton_solve(fine, x_fine, relax);
    report.newton_iterations += r.iterations;
    if (accept(x_fine, r)) {
      report.converged = true;
      report.residual_norm = r.residual_norm;
      report.message = "carried by a pseudo-transient from the interpolated state";
      return finish();
    }
    why += "; the pseudo-transient from it: " + r.message;
  }
  report.message = why;
  return finish();
}

}  // namespace gwflow
