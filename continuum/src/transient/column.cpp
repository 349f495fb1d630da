#include "gwflow/continuum/transient/column.hpp"
#include "gwflow/continuum/transient/smooth_upwind.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace gwflow {

TransientProblem::TransientProblem(const Scene& scene, Grid grid)
    : scene_(scene), grid_(std::move(grid)), steady_(scene, grid_) {
  cells_ = grid_.cells();
  set_scene(scene);
}

void TransientProblem::set_scene(const Scene& scene) {
  scene_ = scene;
  terms_ = Terms::of(scene_);
  params_ = ClosureParams::of(scene_);
  steady_.set_scene(scene_);
  nv_ = terms_.fluid_phase ? 5 : 4;
  n_ = cells_ * nv_ + (scene_.is_plane_shear() ? 2 : 0);
}

namespace {
// The face pressures a cell implies: P_below − P_above = w (its buoyant weight per unit area) and
// P_below P_above = p² (the steady problem's geometric mean), both positive. The root r ± w/2
// whose terms add is formed first and the other is p²/it: the difference cancels where |w| ≫ p,
// and w < 0 in a cell the grains have left (αs a little below 0, inside the tolerance on V, or
// Θ falling off upward), where P_below = w/2 + r rounded to 0 and P_above = p²/P_below to ∞
// (a dry column from rest of coarse grains has such a cell between the bed and its dilute top:
// formed the other way, every corrector iterate with its ln Θ a little lower gives a non-finite
// residual, and IDA's step falls to ~1e-13 s).
struct FacePressures {
  double below, above;
};
FacePressures face_pressures(double p, double w) {
  const double root = std::sqrt(0.25 * w * w + p * p);
  if (w >= 0.0) {
    const double below = 0.5 * w + root;
    return {below, p * p / below};
  }
  const double above = root - 0.5 * w;
  return {p * p / above, above};
}

// A cell that the grains leave (the top of a settling column) empties exponentially; IDA's
// predictor overshoots it to αs ≤ 0, well inside the tolerance on V (~1e-5 in αs). So the
// closures and the storage coefficients see a C¹ floor of αs at the residual fraction (as
// OpenFOAM's residualAlpha; smooth_upwind.hpp), while the fluxes, which conserve the grains, see αs itself.
using smooth_upwind::effective_fraction;
using smooth_upwind::kResidualFraction;
using smooth_upwind::Effective;
constexpr double kRefusedFraction = -1e-3;  // below this the step is refused (the predictor went wild)
}  // namespace

std::vector<double> TransientProblem::solid_fractions(const double* y, double top_volume) const {
  std::vector<double> a(cells_);
  const double total = std::isnan(top_volume) ? scene_.mean_solid_fraction * scene_.depth : top_volume;
  for (int i = 0; i < cells_; ++i) {
    const double lo = i == 0 ? 0.0 : y[index_volume(i)];
    const double hi = i == cells_ - 1 ? total : y[index_volume(i + 1)];
    a[i] = (hi - lo) / grid_.widths[i];
  }
  return a;
}

std::vector<CellState<double>> TransientProblem::cell_states(const double* y, double top_volume) const {
  const std::vector<double> a = solid_fractions(y, top_volume);
  std::vector<CellState<double>> c(cells_);
  for (int i = 0; i < cells_; ++i)
    c[i] = cell_state_from_solid_fraction(scene_, terms_, params_, effective_fraction(a[i]).value, y[index_us(i)],
                                          terms_.fluid_phase ? y[index_uf(i)] : 0.0, y[index_log_theta(i)]);
  return c;
}

void TransientProblem::effective_solid_fraction(double alpha, double& value, double& slope) {
  const Effective e = effective_fraction(alpha);
  value = e.value;
  slope = e.slope;
}

bool TransientProblem::residual(const double* y, const double* yp, double* F) const {
  return residual(y, yp, F, TopFace{});
}

bool TransientProblem::residual(const double* y, const double* yp, double* F, const TopFace& top) const {
  const Scene& s = scene_;
  const int N = cells_;
  const double rho_s = s.grains.density, d = s.grains.diameter;
  auto bulk_viscosity = [&](const CellState<double>& q) { return lun_bulk_viscosity(q, rho_s, d, s.closures.radial_distribution); };
  const double rho_f = terms_.fluid_phase ? s.fluid_properties.density : 0.0;
  const double gw = s.normal_buoyant_weight();
  const double alpha_max = s.packing_limit();  // α_max, or α_c where R diverges first
  const double total = std::isnan(top.volume) ? s.mean_solid_fraction * s.depth : top.volume;
  const double u_scale = s.velocity_scale(), a_scale = s.acceleration_scale();
  const double x_scale = rho_s * a_scale, theta_scale = rho_s * a_scale * std::sqrt(a_scale * d);
  const double w_eps = s.numerics.sign_velocity;

  thread_local std::vector<CellState<double>> c;
  // alpha: αs itself (fluxes, weight); a_eff, a_eff_dot: the floored one and its rate (closures, storage).
  thread_local std::vector<double> alpha, a_eff, a_eff_dot, ws, P_below, P_above, sigma_zz, divergence;
  c.resize(N);
  alpha.resize(N);
  a_eff.resize(N);
  a_eff_dot.resize(N);
  ws.assign(N + 1, 0.0);
  P_below.resize(N);
  P_above.resize(N);
  sigma_zz.resize(N);
  divergence.resize(N);
  for (int i = 0; i < N; ++i) {
    const double lo = i == 0 ? 0.0 : y[index_volume(i)];
    const double hi = i == N - 1 ? total : y[index_volume(i + 1)];
    const double lo_dot = i == 0 ? 0.0 : yp[index_volume(i)];
    const double hi_dot = i == N - 1 ? top.volume_rate : yp[index_volume(i + 1)];
    alpha[i] = (hi - lo) / grid_.widths[i];
    if (!(alpha[i] > kRefusedFraction && alpha[i] < alpha_max)) return false;
    const Effective e = effective_fraction(alpha[i]);
    a_eff[i] = e.value;
    a_eff_dot[i] = e.slope * (hi_dot - lo_dot) / grid_.widths[i];
    if (i > 0) ws[i] = y[index_ws(i)];
  }
  ws[N] = top.velocity;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(y[index_log_theta(i)]) || !std::isfinite(y[index_us(i)])) return false;
    c[i] = cell_state_from_solid_fraction(s, terms_, params_, a_eff[i], y[index_us(i)],
                                          terms_.fluid_phase ? y[index_uf(i)] : 0.0, y[index_log_theta(i)]);
    if (!std::isfinite(c[i].pressure) || !std::isfinite(c[i].kappa)) return false;
    divergence[i] = (ws[i + 1] - ws[i]) / grid_.widths[i];
  }
  for (int i = 0; i < N; ++i) {
    double weight = gw * alpha[i] * grid_.widths[i];
    if (s.closures.pressure_gradient == PressureGradientModel::alpha_only) {
      // The pressure change over the cell that (∂p_s/∂αs)|_Θ ∂αs/∂z leaves: the steady normal row's
      // (steady1d.cpp), so that the equilibria of both are the same.
      const double theta_lo = i > 0 ? std::sqrt(c[i].theta * c[i - 1].theta) : std::exp(y[index_wall_log_theta()]);
      const double theta_hi = i + 1 < N ? std::sqrt(c[i].theta * c[i + 1].theta) : c[i].theta;
      weight -= (c[i].pressure - c[i].p_f) / c[i].theta * (theta_hi - theta_lo);
    }
    const FacePressures P = face_pressures(c[i].pressure, weight);
    P_below[i] = P.below;
    P_above[i] = P.above;
  }
  // The normal deviatoric stress of Eq. 15 with the whole viscosity μs = μs^c + μs^f: Eq. 18's
  // frictional part, at the cell's strain rate Ŝ = √(2 S:S) = √((∂u_s/∂z)² + 2 (∂w_s/∂z)²), is
  // what damps the compaction of a dense column (with μs^c alone a dry column rings — its normal
  // waves have no other damping at Θ ~ 0 — and IDA crawls through them).
  for (int i = 0; i < N; ++i) {
    const NormalViscosity mu = normal_viscosity(c, ws, i);
    sigma_zz[i] = 4.0 / 3.0 * mu.total * divergence[i];
    if (terms_.bulk_viscosity) sigma_zz[i] += mu.bulk * divergence[i];
  }
  // Face quantities: the grains' volume flux (a smooth upwind αs, so a cell that empties stops
  // losing grains), and the advected u_s, u_f, Θ (smooth upwind too).
  // One smooth upwind weight per face, tanh(w_s/w_eps), for αs and for the advected fields.
  thread_local std::vector<double> flux, upwind;  // (αs w_s) at faces
  flux.assign(N + 1, 0.0);
  upwind.assign(N + 1, 0.0);
  // How far a cell holds grains to give: α_eff/(α_eff + α_r), 0 where it is empty, 1 where αs ≫ α_r.
  auto face_value = [&](int f, double below, double above) { return smooth_upwind::face_value(upwind[f], below, above); };
  for (int f = 1; f < N; ++f) {
    upwind[f] = smooth_upwind::weight(ws[f], w_eps);
    // The smooth upwind value is (1 − |t|) × the mean + |t| × the giving cell's αs. Where |w_s| <
    // w_eps its mean part would let a cell next to a dense one go on giving grains it does not
    // hold (in a dry column from rest, the cell between the settling bed and the dilute top falls
    // to the refused αs = −1e-3 at w_s ≈ −1e-5 m/s, and IDA's step to ~1e-13 s). The mean part is
    // scaled by how far both cells
    // hold grains, so the face value vanishes as the giver's αs falls through 0 (the mean part
    // halved at αs = 0, 1 % of it left at −1e-4, inside the tolerance on V); between cells with
    // αs ≫ α_r = 1e-6 nothing changes, nor does ∂(flux)/∂w_s at w_s = 0 (the mean's), so neither
    // do the equilibria nor, but for nearly empty cells, their linearisation.
    flux[f] = ws[f] * smooth_upwind::solid_fraction(upwind[f], alpha[f - 1], alpha[f], ws[f]);
  }
  flux[N] = ws[N] * alpha[N - 1];

  double out[7];
  for (int i = 0; i < N; ++i) {
    const bool upper_wall = s.is_plane_shear() && i == N - 1;  // the cell's wall unknowns are the upper wall's
    const BlockVars<double> v{std::log(P_below[i]), std::log(P_above[i]), y[index_log_theta(i)],
                              y[upper_wall ? index_upper_wall_slip() : index_wall_slip()],
                              y[upper_wall ? index_upper_wall_log_theta() : index_wall_log_theta()]};
    double shear_x[4] = {0.0, 0.0, 0.0, 0.0};
    if (top.solid_shear_x) {  // inner faces only: w vanishes along the bed and the lid
      if (i > 0) shear_x[0] = top.solid_shear_x[i];
      if (i + 1 < N) shear_x[2] = top.solid_shear_x[i + 1];
    }
    if (top.fluid_shear_x) {
      if (i > 0) shear_x[1] = top.fluid_shear_x[i];
      if (i + 1 < N) shear_x[3] = top.fluid_shear_x[i + 1];
    }
    steady_.cell_rows(i, v, i > 0 ? &c[i - 1] : nullptr, c[i], i + 1 < N ? &c[i + 1] : nullptr, out,
                      top.solid_shear_x || top.fluid_shear_x ? shear_x : nullptr);
    const double dz = grid_.widths[i];
    // Advected face values upwind, as αs's: a face mean lets a cell with Θ ≪ its neighbour's
    // export more fluctuation energy than it holds, and ln Θ ran to −600 in the shear band under a
    // sliding plug of a dry column from rest. At an equilibrium the flux is zero, so
    // neither the steady states nor their linearisation change.
    auto advected = [&](auto get) {
      const double upper = i + 1 < N ? flux[i + 1] * face_value(i + 1, get(c[i]), get(c[i + 1])) : flux[N] * get(c[i]);
      const double bottom = i > 0 ? flux[i] * face_value(i, get(c[i - 1]), get(c[i])) : 0.0;
      return (upper - bottom) / dz;
    };
    // Solid x-momentum (Eq. 4): ρs ∂(αs u_s)/∂t + ∂(ρs αs w_s u_s)/∂z = the steady balance.
    const double solid_storage = rho_s * (a_eff_dot[i] * c[i].us + a_eff[i] * yp[index_us(i)]);
    F[index_us(i)] = out[1] + (solid_storage + rho_s * advected([](const auto& q) { return q.us; })) / x_scale;
    if (terms_.fluid_phase) {
      // Fluid x-momentum (Eq. 3), with αf w_f = −αs w_s.
      const double fluid_storage = rho_f * (-a_eff_dot[i] * c[i].uf + c[i].alpha_f * yp[index_uf(i)]);
      F[index_uf(i)] = out[2] + (fluid_storage - rho_f * advected([](const auto& q) { return q.uf; })) / x_scale;
    }
    // Fluctuation energy (Eq. 12), with the normal compression work −p_s^c ∂w_s/∂z and the
    // deviatoric normal production (4/3) μs^c (∂w_s/∂z)².
    const double theta_storage =
        1.5 * rho_s * (a_eff_dot[i] * c[i].theta + a_eff[i] * c[i].theta * yp[index_log_theta(i)]);
    // Floor of Θ: where nothing produces fluctuations (a bed at rest) Θ decays without end —
    // exponentially under the fluid's damping 3KΘ — and ln Θ would chase it to −∞ with ever
    // smaller steps. A source that balances both sinks at Θ_min = 1e-10 g ds (√Θ ~ µm/s: at rest)
    // stops it there; at the Θ ≥ 1e-8 m²/s² of a sheared or conducting layer it is < 1e-4 of them.
    const double theta_min = 1e-10 * a_scale * d;
    const double floor_source = (c[i].dissipation + 3.0 * c[i].drag_K * c[i].theta) * theta_min / c[i].theta;
    const double collisional_pressure = c[i].pressure - c[i].p_f;
    double normal_work = (collisional_pressure - 4.0 / 3.0 * c[i].mu_c * divergence[i]) * divergence[i];
    if (terms_.bulk_viscosity) normal_work -= bulk_viscosity(c[i]) * divergence[i] * divergence[i];
    F[index_log_theta(i)] =
        out[3] + (theta_storage + 1.5 * rho_s * advected([](const auto& q) { return q.theta; }) + normal_work -
                  floor_source) / theta_scale;
    if (i == 0) {
      F[index_wall_slip()] = out[4];
      F[index_wall_log_theta()] = out[5];
    } else if (upper_wall) {
      F[index_upper_wall_slip()] = out[4];
      F[index_upper_wall_log_theta()] = out[5];
    }
  }
  for (int f = 1; f < N; ++f) {
    // Continuity of the grains (Eq. 2) for the volume below face f.
    F[index_volume(f)] = (yp[index_volume(f)] + flux[f]) / u_scale;
    // Normal momentum of the grains with the fluid's pressure eliminated (see the header).
    const double a = 0.5 * (a_eff[f - 1] + a_eff[f]);
    const double af = 1.0 - a;
    const double mass = rho_s * a + rho_f * a * a / af;
    const double K = 0.5 * (c[f - 1].drag_K + c[f].drag_K);
    const double delta = grid_.face_spacing[f];
    const double up_force = (P_above[f - 1] - P_below[f]) / delta + (sigma_zz[f] - sigma_zz[f - 1]) / delta;
    double row = mass * yp[index_ws(f)] - up_force + K * ws[f] / (af * af);
    // The mixture's normal volume flux j (the (x, z) model's; 0 in the column): the fluid moves at
    // w_f = (j − αs w_s)/αf, which adds its drag and the fluid's inertia (see the header).
    if (top.mixture_flux) row -= K * top.mixture_flux[f] / (af * af) + rho_f * a / af * top.mixture_flux_rate[f];
    F[index_ws(f)] = row / x_scale;
  }
  for (int k = 0; k < n_; ++k)
    if (!std::isfinite(F[k])) return false;
  return true;
}

std::vector<double> TransientProblem::differential() const {
  std::vector<double> id(n_, 1.0);
  id[index_wall_slip()] = 0.0;
  id[index_wall_log_theta()] = 0.0;
  if (scene_.is_plane_shear()) id[index_upper_wall_slip()] = id[index_upper_wall_log_theta()] = 0.0;
  return id;
}

std::vector<double> TransientProblem::scales() const {
  std::vector<double> sc(n_, 1.0);
  const double u = scene_.velocity_scale();
  for (int i = 0; i < cells_; ++i) {
    if (i > 0) {
      sc[index_volume(i)] = scene_.depth;
      sc[index_ws(i)] = u;
    }
    sc[index_us(i)] = u;
    if (terms_.fluid_phase) sc[index_uf(i)] = u;
  }
  sc[index_wall_slip()] = u;
  if (scene_.is_plane_shear()) sc[index_upper_wall_slip()] = u;
  return sc;
}

Vector TransientProblem::state_at_rest(double theta0) const {
  Vector y = Vector::Zero(n_);
  for (int f = 1; f < cells_; ++f) y[index_volume(f)] = scene_.mean_solid_fraction * grid_.faces[f];
  for (int i = 0; i < cells_; ++i) y[index_log_theta(i)] = std::log(theta0);
  y[index_wall_log_theta()] = std::log(theta0);
  if (scene_.is_plane_shear()) {
    // Grains at rest between walls that already move: each wall slips past them at its own speed.
    y[index_wall_slip()] = -scene_.lower_wall_velocity();
    y[index_upper_wall_slip()] = -scene_.upper_wall_velocity();
    y[index_upper_wall_log_theta()] = std::log(theta0);
  }
  return y;
}

Vector TransientProblem::from_steady(const SteadyProblem& steady, const Vector& x) const {
  if (steady.grid().cells() != cells_) throw std::invalid_argument("from_steady: the grids differ");
  const auto states = steady.cell_states(x);
  Vector y = Vector::Zero(n_);
  double volume = 0.0;
  for (int i = 0; i < cells_; ++i) {
    if (i > 0) y[index_volume(i)] = volume;
    volume += states[i].alpha * grid_.widths[i];
    y[index_us(i)] = states[i].us;
    if (terms_.fluid_phase) y[index_uf(i)] = states[i].uf;
    y[index_log_theta(i)] = std::log(states[i].theta);
  }
  y[index_wall_slip()] = x[steady.index_wall_slip()];
  y[index_wall_log_theta()] = x[steady.index_wall_log_theta()];
  if (scene_.is_plane_shear()) {
    y[index_upper_wall_slip()] = x[steady.index_upper_wall_slip()];
    y[index_upper_wall_log_theta()] = x[steady.index_upper_wall_log_theta()];
  }
  return y;
}

Vector TransientProblem::to_steady(const SteadyProblem& steady, const double* y) const {
  if (steady.grid().cells() != cells_) throw std::invalid_argument("to_steady: the grids differ");
  const auto c = cell_states(y);
  const std::vector<double> a = solid_fractions(y);
  const double gw = scene_.normal_buoyant_weight();
  Vector x = Vector::Zero(steady.size());
  std::vector<double> P(cells_ + 1);
  auto weight = [&](int i) { return gw * std::max(a[i], kResidualFraction) * grid_.widths[i]; };
  P[cells_] = face_pressures(c[cells_ - 1].pressure, weight(cells_ - 1)).above;
  for (int i = cells_ - 1; i >= 0; --i) P[i] = P[i + 1] + weight(i);
  for (int f = 0; f <= cells_; ++f) x[steady.index_log_pressure(f)] = std::log(P[f]);
  for (int i = 0; i < cells_; ++i) {
    x[steady.index_us(i)] = y[index_us(i)];
    if (terms_.fluid_phase) x[steady.index_uf(i)] = y[index_uf(i)];
    x[steady.index_log_theta(i)] = y[index_log_theta(i)];
  }
  x[steady.index_wall_slip()] = y[index_wall_slip()];
  x[steady.index_wall_log_theta()] = y[index_wall_log_theta()];
  if (scene_.is_plane_shear()) {
    x[steady.index_upper_wall_slip()] = y[index_upper_wall_slip()];
    x[steady.index_upper_wall_log_theta()] = y[index_upper_wall_log_theta()];
  }
  return x;
}

Profiles TransientProblem::profiles(const double* y) const {
  const auto c = cell_states(y);
  Profiles p;
  p.z = grid_.centres;
  auto col = [&](auto get) {
    std::vector<double> v(cells_);
    for (int i = 0; i < cells_; ++i) v[i] = get(i);
    return v;
  };
  p.add("alpha_s", col([&](int i) { return c[i].alpha; }));
  p.add("u_s", col([&](int i) { return c[i].us; }));
  p.add("u_f", col([&](int i) { return terms_.fluid_phase ? c[i].uf : NAN; }));
  p.add("theta", col([&](int i) { return c[i].theta; }));
  p.add("p_s", col([&](int i) { return c[i].pressure; }));
  p.add("w_s", col([&](int i) {
          const double lo = i > 0 ? y[index_ws(i)] : 0.0, hi = i + 1 < cells_ ? y[index_ws(i + 1)] : 0.0;
          return 0.5 * (lo + hi);
        }));
  return p;
}

TransientHistory history_of(const TransientProblem& problem, double t, const double* y) {
  const auto c = problem.cell_states(y);
  const Grid& g = problem.grid();
  const Scene& s = problem.scene();
  const int N = g.cells();
  const double rho_s = s.grains.density, rho_f = problem.terms().fluid_phase ? s.fluid_properties.density : 0.0;
  TransientHistory h{};
  h.time = t;
  const std::vector<double> raw = problem.solid_fractions(y);  // the conserved αs (cell states are floored)
  double mass = 0.0;
  int top = 0;
  for (int i = 0; i < N; ++i) {
    const double dz = g.widths[i];
    const double wlo = i > 0 ? y[problem.index_ws(i)] : 0.0, whi = i + 1 < N ? y[problem.index_ws(i + 1)] : 0.0;
    const double w = 0.5 * (wlo + whi);
    const double wf = -c[i].alpha * w / c[i].alpha_f;
    mass += raw[i] * dz;
    h.solid_discharge += c[i].alpha * c[i].us * dz;
    h.fluid_discharge += c[i].alpha_f * c[i].uf * dz;
    h.kinetic_energy += 0.5 * (rho_s * c[i].alpha * (c[i].us * c[i].us + w * w) +
                               rho_f * c[i].alpha_f * (c[i].uf * c[i].uf + wf * wf)) * dz;
    h.fluctuation_energy += 1.5 * rho_s * c[i].alpha * c[i].theta * dz;
    h.max_normal_velocity = std::max(h.max_normal_velocity, std::max(std::abs(wlo), std::abs(whi)));
    if (c[i].alpha >= 0.01) top = i;
  }
  h.solid_volume = mass;
  h.mean_solid_velocity = mass > 0 ? h.solid_discharge / mass : 0.0;
  h.surface_velocity = c[top].us;
  return h;
}

std::vector<ParameterChange> parse_changes(const std::string& text, const std::string& source) {
  std::vector<ParameterChange> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const auto colon = item.find(':');
    const auto eq = item.find('=');
    if (colon == std::string::npos || eq == std::string::npos || eq < colon)
      throw std::invalid_argument(fmt::format("{}: transient.changes item '{}' is not 'TIME: key=value'", source, item));
    double t = NAN;
    try {
      size_t used = 0;
      t = std::stod(item.substr(0, colon), &used);
    } catch (const std::exception&) {
    }
    if (!(t >= 0.0))
      throw std::invalid_argument(fmt::format("{}: transient.changes item '{}': the time must be a number ≥ 0 [s]", source, item));
    std::string set = item.substr(colon + 1);
    set.erase(0, set.find_first_not_of(" \t"));
    set.erase(set.find_last_not_of(" \t") + 1);
    out.push_back({t, set});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return out;
}

namespace {
// The band Jacobian J = ∂F/∂y + c_j ∂F/∂y' by grouped difference quotients (columns 2·band+1 apart
// share a residual evaluation). IDA's own difference quotients floor each increment at the error
// weight's reciprocal, rtol |y| + atol: at tolerances ≥ 1e-4 that moves αs by ~1e-2 in a cell near
// α_max, and the Newton iteration fails from the first steps. Here the increment is
// √ε max(|y_j|, 1e-6 scale_j), independent of the tolerance.
struct JacobianData {
  const TransientProblem* problem;
  std::vector<double> scales;
  long residual_evaluations = 0;
};

int ida_residual(sunrealtype /*t*/, N_Vector yy, N_Vector yp, N_Vector rr, void* user) {
  const auto* p = static_cast<const JacobianData*>(user)->problem;
  return p->residual(N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), N_VGetArrayPointer(rr)) ? 0 : 1;
}

int ida_band_jacobian(sunrealtype /*t*/, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                      void* user, N_Vector t1, N_Vector t2, N_Vector t3) {
  auto* d = static_cast<JacobianData*>(user);
  const TransientProblem& p = *d->problem;
  const int n = p.size(), band = p.bandwidth(), width = 2 * band + 1;
  const double* y = N_VGetArrayPointer(yy);
  const double* ypd = N_VGetArrayPointer(yp);
  const double* F0 = N_VGetArrayPointer(rr);
  double* y1 = N_VGetArrayPointer(t1);
  double* yp1 = N_VGetArrayPointer(t2);
  double* F1 = N_VGetArrayPointer(t3);
  std::vector<double> inc(n);
  // The increment follows |y|, down to a floor far below the unknown's scale: near rest the
  // velocities are ~1e-8 m/s and the regularised stresses turn over within δ Ŝ_r of the bed's
  // shear (a smooth sign of width ~1e-8 m/s); an increment of 1.5e-8 √(g h) would straddle it.
  for (int j = 0; j < n; ++j) inc[j] = 1.5e-8 * std::max(std::abs(y[j]), 1e-6 * d->scales[j]);
  SUNMatZero(J);
  for (int g = 0; g < width; ++g) {
    for (double sign : {1.0, -1.0}) {
      std::copy(y, y + n, y1);
      std::copy(ypd, ypd + n, yp1);
      for (int j = g; j < n; j += width) {
        y1[j] += sign * inc[j];
        yp1[j] += sign * cj * inc[j];
      }
      ++d->residual_evaluations;
      if (!p.residual(y1, yp1, F1)) {
        if (sign < 0) return 1;  // neither side admissible: let IDA cut the step
        continue;
      }
      for (int j = g; j < n; j += width) {
        sunrealtype* col = SUNBandMatrix_Column(J, j);
        for (int i = std::max(0, j - band); i <= std::min(n - 1, j + band); ++i)
          SM_COLUMN_ELEMENT_B(col, i, j) = (F1[i] - F0[i]) / (sign * inc[j]);
      }
      break;
    }
  }
  return 0;
}

constexpr long kMaxRestarts = 50;

void check_ida(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("IDA: {} failed (flag {}: {})", what, flag, IDAGetReturnFlagName(flag)));
}
}  // namespace

TransientReport integrate_transient(TransientProblem& problem, Vector& y0, const TransientOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int n = problem.size();
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNDIALS: no context");
  N_Vector yy = N_VNew_Serial(n, ctx), yp = N_VNew_Serial(n, ctx), id = N_VNew_Serial(n, ctx),
           atol = N_VNew_Serial(n, ctx);
  std::copy(y0.data(), y0.data() + n, N_VGetArrayPointer(yy));
  N_VConst(0.0, yp);
  const std::vector<double> diff = problem.differential(), sc = problem.scales();
  for (int k = 0; k < n; ++k) {
    N_VGetArrayPointer(id)[k] = diff[k];
    N_VGetArrayPointer(atol)[k] = opt.tolerance * sc[k];
  }
  SUNMatrix A = SUNBandMatrix(n, problem.bandwidth(), problem.bandwidth(), ctx);
  SUNLinearSolver LS = SUNLinSol_Band(yy, A, ctx);
  void* mem = IDACreate(ctx);
  TransientReport rep;
  JacobianData jac_data{&problem, sc};
  auto cleanup = [&]() {
    IDAFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(yy);
    N_VDestroy(yp);
    N_VDestroy(id);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
  };
  try {
    check_ida(IDAInit(mem, ida_residual, opt.start_time, yy, yp), "IDAInit");
    check_ida(IDASetUserData(mem, &jac_data), "IDASetUserData");
    // IDA's own messages would print to stderr even for failures that a restart recovers; the
    // report's message carries the one that ends a run.
    check_ida(IDASetErrHandlerFn(mem, [](int, const char*, const char*, char*, void*) {}, nullptr), "IDASetErrHandlerFn");
    check_ida(IDASVtolerances(mem, opt.tolerance, atol), "IDASVtolerances");
    check_ida(IDASetLinearSolver(mem, LS, A), "IDASetLinearSolver");
    check_ida(IDASetJacFn(mem, ida_band_jacobian), "IDASetJacFn");
    check_ida(IDASetId(mem, id), "IDASetId");
    check_ida(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
    check_ida(IDASetMaxNumSteps(mem, 1000000), "IDASetMaxNumSteps");
    // IDACalcIC's defaults (10 Newton iterations, 4 Jacobians, 5 step reductions) are sized for a
    // nearly consistent guess; the wall pair at Θ → 0 needs more of its damped iterations.
    check_ida(IDASetMaxNumItersIC(mem, 50), "IDASetMaxNumItersIC");
    check_ida(IDASetMaxNumJacsIC(mem, 20), "IDASetMaxNumJacsIC");
    check_ida(IDASetMaxNumStepsIC(mem, 20), "IDASetMaxNumStepsIC");
    const double first_out = std::max(opt.output_interval, 1e-12);
    auto consistent = [&](double t) {
      check_ida(IDACalcIC(mem, IDA_YA_YDP_INIT, t + 1e-3 * first_out), "IDACalcIC (consistent initial values)");
      check_ida(IDAGetConsistentIC(mem, yy, yp), "IDAGetConsistentIC");
    };
    consistent(opt.start_time);
    if (opt.on_output && opt.output_at_start) opt.on_output(opt.start_time, N_VGetArrayPointer(yy));
    const Scene& scene = problem.scene();
    const double T = scene.is_plane_shear() ? scene.depth / scene.shear.wall_speed : std::sqrt(scene.depth / scene.gravity);
    // IDAReInit zeroes IDA's counters: add them up before each one.
    auto add_counters = [&]() {
      long v = 0, lr = 0;
      IDAGetNumResEvals(mem, &v);
      IDAGetNumLinResEvals(mem, &lr);
      rep.residual_evaluations += v + lr;
      IDAGetNumJacEvals(mem, &v);
      rep.jacobian_evaluations += v;
      IDAGetNumNonlinSolvIters(mem, &v);
      rep.nonlinear_iterations += v;
      IDAGetNumErrTestFails(mem, &v);
      rep.error_test_failures += v;
      IDAGetNumNonlinSolvConvFails(mem, &v);
      rep.convergence_failures += v;
    };
    size_t next_change = 0;
    while (next_change < opt.changes.size() && opt.changes[next_change].time <= opt.start_time) ++next_change;
    long out_k = static_cast<long>(std::floor(opt.start_time / opt.output_interval)) + 1;
    while (out_k * opt.output_interval <= opt.start_time * (1.0 + 1e-12)) ++out_k;
    double last_restart_time = -1.0;
    double t = opt.start_time;
    // The accepted state one step before the last (t < 0: none since the last fresh start), for a
    // restart whose consistent values fail at the last one.
    struct Accepted {
      double t = -1.0;
      std::vector<double> y, yp;
    } earlier, latest;
    auto forget_accepted = [&]() { earlier.t = latest.t = -1.0; };
    while (t < opt.until) {
      double next_out = std::min(opt.until, out_k * opt.output_interval);
      double stop = next_out;
      if (next_change < opt.changes.size() && opt.changes[next_change].time < stop)
        stop = std::max(t, opt.changes[next_change].time);
      if (stop > t) {
        check_ida(IDASetStopTime(mem, stop), "IDASetStopTime");
        const int flag = IDASolve(mem, stop, &t, yy, yp, IDA_ONE_STEP);
        // A restart that made no progress is not tried again at the same time.
        if (flag == IDA_CONV_FAIL && rep.restarts < kMaxRestarts && t > last_restart_time) {
          last_restart_time = t;
          // The corrector starts from IDA's polynomial predictor. The wall's algebraic unknowns
          // (u_w, ln Θ_w) are a stiff nonlinear pair where Θ is near zero (the wall stress grows
          // with √Θ_w u_w): an extrapolated guess can leave Newton's basin at any step size. A
          // fresh start from the last accepted state — IDACalcIC's damped Newton for the
          // algebraic unknowns, order 1 — is the standard remedy (as after a discontinuity).
          ++rep.restarts;
          add_counters();
          std::vector<double> accepted(N_VGetArrayPointer(yy), N_VGetArrayPointer(yy) + n);
          check_ida(IDAReInit(mem, t, yy, yp), "IDAReInit");
          try {
            consistent(t);
          } catch (const std::runtime_error& e) {
            // Where IDACalcIC's line search fails at the last accepted state, a fresh start one
            // step earlier takes other steps past it (test Transient.RestartOneStepBackWhereTheConsistentValuesFail).
            bool resumed = false;
            if (earlier.t >= 0.0 && earlier.t < t) {
              t = earlier.t;
              std::copy(earlier.y.begin(), earlier.y.end(), N_VGetArrayPointer(yy));
              std::copy(earlier.yp.begin(), earlier.yp.end(), N_VGetArrayPointer(yp));
              forget_accepted();
              check_ida(IDAReInit(mem, t, yy, yp), "IDAReInit");
              try {
                consistent(t);
                resumed = true;
                ++rep.restarts_one_step_back;
              } catch (const std::runtime_error&) {
              }
            }
            if (!resumed) {
              std::copy(accepted.begin(), accepted.end(), N_VGetArrayPointer(yy));  // report the last accepted state
              rep.message = fmt::format("IDA stopped at t = {:.6g} s: {} (after {} restarts)", last_restart_time,
                                        e.what(), rep.restarts);
              t = last_restart_time;
              break;
            }
          }
          forget_accepted();
          continue;
        }
        if (flag < 0) {
          rep.message = fmt::format("IDA stopped at t = {:.6g} s: {}", t, IDAGetReturnFlagName(flag));
          break;
        }
        std::swap(earlier, latest);
        latest.t = t;
        latest.y.assign(N_VGetArrayPointer(yy), N_VGetArrayPointer(yy) + n);
        latest.yp.assign(N_VGetArrayPointer(yp), N_VGetArrayPointer(yp) + n);
        if (++rep.steps > opt.max_steps) {
          rep.message = fmt::format("stopped after {} steps at t = {:.6g} s (transient.max_steps)", opt.max_steps, t);
          break;
        }
        if (opt.on_progress) opt.on_progress(t);
        if (opt.on_step && !opt.on_step(t, N_VGetArrayPointer(yy))) {
          rep.stopped_by_observer = true;
          break;
        }
        if (std::getenv("GWFLOW_IDA_DEBUG") && rep.steps % 2000 == 0) {
          N_Vector ele = N_VClone(yy), ewt = N_VClone(yy);
          IDAGetEstLocalErrors(mem, ele);
          IDAGetErrWeights(mem, ewt);
          int kmax = 0;
          double emax = 0.0;
          for (int k = 0; k < n; ++k) {
            const double e = std::abs(N_VGetArrayPointer(ele)[k] * N_VGetArrayPointer(ewt)[k]);
            if (e > emax) emax = e, kmax = k;
          }
          double hlast = 0.0;
          IDAGetLastStep(mem, &hlast);
          int q = 0;
          IDAGetLastOrder(mem, &q);
          fmt::print(stderr, "t {:.5g} h {:.3e} q {} worst local error at unknown {} (cell {}, slot {}) y {:.4g}\n", t, hlast, q, kmax,
                     kmax / problem.vars_per_cell(), kmax % problem.vars_per_cell(), N_VGetArrayPointer(yy)[kmax]);
          N_VDestroy(ele);
          N_VDestroy(ewt);
        }
        if (opt.steady_tolerance > 0.0) {
          double worst = 0.0;
          const double* ypd = N_VGetArrayPointer(yp);
          for (int k = 0; k < n; ++k)
            if (diff[k] > 0) worst = std::max(worst, std::abs(ypd[k]) * T / sc[k]);
          if (worst < opt.steady_tolerance) {
            rep.reached_steady = true;
            rep.steady_time = t;
            if (opt.on_output) opt.on_output(t, N_VGetArrayPointer(yy));
            break;
          }
        }
        if (t < stop) continue;
      }
      if (next_change < opt.changes.size() && opt.changes[next_change].time <= t) {
        while (next_change < opt.changes.size() && opt.changes[next_change].time <= t) {
          if (!opt.apply_change) throw std::invalid_argument("transient changes need apply_change");
          const Scene next = opt.apply_change(opt.changes[next_change].set, problem.scene());
          check_transient_change(problem.scene(), next, opt.changes[next_change]);
          problem.set_scene(next);
          ++next_change;
        }
        add_counters();
        check_ida(IDAReInit(mem, t, yy, yp), "IDAReInit");
        consistent(t);
        forget_accepted();
      }
      if (t >= next_out) {
        if (opt.on_output) opt.on_output(t, N_VGetArrayPointer(yy));
        ++out_k;
      }
    }
    rep.end_time = t;
    rep.completed = rep.message.empty();
    add_counters();
    rep.residual_evaluations += jac_data.residual_evaluations;
  } catch (const std::runtime_error& e) {
    rep.message = e.what();
    IDAGetCurrentTime(mem, &rep.end_time);
    rep.completed = false;
  } catch (...) {
    cleanup();
    throw;
  }
  std::copy(N_VGetArrayPointer(yy), N_VGetArrayPointer(yy) + n, y0.data());
  cleanup();
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rep;
}

void check_transient_change(const Scene& now, const Scene& next, const ParameterChange& change) {
  std::vector<std::string> keys;
  if (next.depth != now.depth) keys.push_back("scene.depth");
  if (next.mean_solid_fraction != now.mean_solid_fraction) keys.push_back("scene.mean_solid_fraction");
  if (next.has_fluid() != now.has_fluid()) keys.push_back("scene.fluid");
  if (next.numerics.cells != now.numerics.cells) keys.push_back("numerics.cells");
  if (!keys.empty())
    throw std::invalid_argument(fmt::format(
        "transient change at t = {:g} s ({}): {} cannot change during a run (the depth, α0, the fluid and the "
        "cells make the column: its grains, its unknowns, its grid); start another run instead",
        change.time, change.set, fmt::join(keys, ", ")));
}

// Eq. 15's viscosities of one cell (column.hpp). OpenFOAM's kinetic theory adds Lun's bulk
// viscosity λ = (4/3) αs² ds R (1+e) √Θ/√π (times ρs) to the normal stress (divDevRhoReff) and to
// the production of Θ (tau && gradU).
TransientProblem::NormalViscosity TransientProblem::normal_viscosity(const std::vector<CellState<double>>& c,
                                                                     const std::vector<double>& ws, int i) const {
  const Scene& s = scene_;
  const int N = cells_;
  const int lo = i > 0 ? i - 1 : i, hi = i + 1 < N ? i + 1 : i;
  const double shear = hi > lo ? (c[hi].us - c[lo].us) / (grid_.centres[hi] - grid_.centres[lo]) : 0.0;
  const double divergence = (ws[i + 1] - ws[i]) / grid_.widths[i];
  const double rate = std::sqrt(shear * shear + 2.0 * divergence * divergence);
  NormalViscosity mu;
  mu.collisional = c[i].mu_c;
  mu.total = c[i].mu_c + s.homotopy.yield_weight * closures::frictional_viscosity(s.closures.frictional_stress, c[i].p_f, rate,
                                                                                  divergence, s.friction,
                                                                                  s.numerics.strain_rate_regularisation, &c[i].alpha);
  if (terms_.bulk_viscosity) mu.bulk = lun_bulk_viscosity(c[i], s.grains.density, s.grains.diameter, s.closures.radial_distribution);
  return mu;
}

}  // namespace gwflow
