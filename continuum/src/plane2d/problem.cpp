#include "gwflow/continuum/plane2d/problem.hpp"
#include "gwflow/continuum/plane2d/front.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <utility>

#include "gwflow/continuum/plane2d/reconstruction.hpp"
#include "gwflow/continuum/transient/smooth_upwind.hpp"

namespace gwflow {

PlaneProblem::PlaneProblem(const Scene& scene, Grid grid)
    : column_(scene, std::move(grid)),
      columns_(scene.domain.cells_x),
      cells_(column_.grid().cells()),
      auxiliary_(column_.terms().fluid_phase ? 4 : 1),
      dx_(scene.domain.length / scene.domain.cells_x) {
  if (!(columns_ >= 2 * x_reach() + 1) || !(dx_ > 0.0))
    throw std::invalid_argument(fmt::format("the (x, z) model needs domain.cells_x ≥ {} and domain.length > 0 (got {} and {} m)",
                                            2 * x_reach() + 1, columns_, scene.domain.length));
}

double PlaneProblem::top_pressure_scale() const {
  if (!free_surface()) return lid_pressure_scale();
  return scene().fluid_properties.density * scene().gravity * std::cos(scene().slope) * scene().depth;
}

PlaneProblem::ColumnFields PlaneProblem::fields_of(const double* y) const {
  const TransientProblem& col = column_;
  const Grid& g = col.grid();
  const int N = g.cells();
  const bool wet = col.terms().fluid_phase;
  ColumnFields f;
  const double top = y[index_top_volume()];
  f.alpha = col.solid_fractions(y, top);
  const double alpha_max = scene().packing_limit();
  for (double a : f.alpha)
    if (!(a > -1e-3 && a < alpha_max)) {  // the column refuses the same states (column.cpp)
      f.admissible = false;
      return f;
    }
  f.cells = col.cell_states(y, top);
  f.mixture.assign(N, 0.0);
  for (int k = 0; k < N; ++k) {
    if (wet) f.mixture[k] = f.alpha[k] * y[col.index_us(k)] + (1.0 - f.alpha[k]) * y[col.index_uf(k)];
    if (!std::isfinite(f.cells[k].pressure) || !std::isfinite(f.cells[k].theta)) f.admissible = false;
  }
  if (wet) f.discharge = y[index_discharge_sum(N - 1)];
  // The normal velocities at the faces 0…N (0 at the bed and, under the lid, at the top; the
  // fluid's from the mixture's flux j = αs w_s + αf w_f), and the normal stresses' viscosities.
  std::vector<double> ws(N + 1, 0.0), wf(N + 1, 0.0);
  for (int k = 1; k < N; ++k) ws[k] = y[col.index_ws(k)];
  if (free_surface()) {
    ws[N] = y[index_surface_normal_velocity()];
    f.surface = y[index_lid_pressure()] * scene().depth;
    f.top_mixture = f.mixture[N - 1];
    // The fluxes at the top cell's lower face over its width: η times them is what the layer above h
    // takes (their gradient there times −η). One cell has no lower face: nothing then.
    if (N > 1) {
      const FaceFlux<double> lower = col.steady_rows().face_between(N - 1, f.cells[N - 2], f.cells[N - 1]);
      const double dz = g.widths[N - 1];
      f.top_solid_stress = lower.solid_stress / dz;
      f.top_fluid_stress = lower.fluid_stress / dz;
      f.top_conduction = lower.conduction / dz;
    }
  }
  for (int k = 1; k <= N && wet; ++k) {
    const double a = k < N ? 0.5 * (f.alpha[k - 1] + f.alpha[k]) : f.alpha[N - 1];
    wf[k] = (y[index_mixture_flux(k - 1)] - a * ws[k]) / (1.0 - a);
  }
  f.nonhydrostatic_pressure.assign(N, 0.0);
  for (int k = 0; k < N && wet; ++k) f.nonhydrostatic_pressure[k] = y[index_nonhydrostatic_pressure(k)] * lid_pressure_scale();
  f.viscosity.resize(N);
  f.solid_divergence.resize(N);
  f.fluid_divergence.assign(N, 0.0);
  for (int k = 0; k < N; ++k) {
    f.viscosity[k] = col.normal_viscosity(f.cells, ws, k);
    f.solid_divergence[k] = (ws[k + 1] - ws[k]) / g.widths[k];
    if (wet) f.fluid_divergence[k] = (wf[k + 1] - wf[k]) / g.widths[k];
  }
  f.solid_normal_velocity = std::move(ws);
  f.fluid_normal_velocity = std::move(wf);
  f.lid_pressure = y[index_lid_pressure()] * top_pressure_scale();
  return f;
}

PlaneProblem::ColumnFields PlaneProblem::mirror(ColumnFields f) {
  for (auto& c : f.cells) {
    c.us = -c.us;
    c.uf = -c.uf;
  }
  for (double& q : f.mixture) q = -q;
  f.discharge = -f.discharge;
  f.lid_pressure = 0.0;
  return f;
}

namespace {
// The downslope fluxes through the face between columns m and m + 1 of `c` at one level.
struct DownslopeFace {
  double solid = 0.0;             // Q_s = v α̂s [m/s]
  double solid_momentum = 0.0;    // Q_s û_s
  double fluctuation = 0.0;       // Q_s Θ̂
  double mixture = 0.0;           // the mean of the columns' q
  double fluid_momentum = 0.0;    // (q̂ − Q_s) û_f
};
// The face's two states of one field (reconstruction.hpp): q(column, level) of the columns
// m − 1 … m + 2; ε its limiter threshold.
struct FaceStates {
  double left, right;
};
template <class Field>
FaceStates face_states(const PlaneProblem::Around& c, int m, bool second_order, Field q, double epsilon) {
  const double a = q(c.at(m)), b = q(c.at(m + 1));
  if (!second_order) return {a, b};
  return {reconstruction::face_state(q(c.at(m - 1)), a, b, epsilon), reconstruction::face_state(q(c.at(m + 2)), b, a, epsilon)};
}

DownslopeFace downslope_face(const PlaneProblem::Around& c, int m, int k, bool wet, double sign_width, bool second_order,
                             double velocity_scale) {
  using Fields = PlaneProblem::ColumnFields;
  const Fields &a = c.at(m), &b = c.at(m + 1);
  const CellState<double>&ca = a.cells[k], &cb = b.cells[k];
  const double eps = reconstruction::kLimiterThreshold;
  DownslopeFace face;
  const double v = 0.5 * (ca.us + cb.us);
  const double t = smooth_upwind::weight(v, sign_width);
  const FaceStates alpha = face_states(c, m, second_order, [k](const Fields& f) { return f.alpha[k]; }, eps);
  const FaceStates us = face_states(c, m, second_order, [k](const Fields& f) { return f.cells[k].us; }, eps * velocity_scale);
  const FaceStates theta = face_states(c, m, second_order, [k](const Fields& f) { return f.cells[k].theta; },
                                       eps * 0.5 * (ca.theta + cb.theta));
  face.solid = v * smooth_upwind::solid_fraction(t, alpha.left, alpha.right, v);
  face.solid_momentum = face.solid * smooth_upwind::face_value(t, us.left, us.right);
  face.fluctuation = face.solid * smooth_upwind::face_value(t, theta.left, theta.right);
  if (wet) {
    face.mixture = 0.5 * (a.mixture[k] + b.mixture[k]);
    const double tf = smooth_upwind::weight(0.5 * (ca.uf + cb.uf), sign_width);
    const FaceStates uf = face_states(c, m, second_order, [k](const Fields& f) { return f.cells[k].uf; }, eps * velocity_scale);
    face.fluid_momentum = (face.mixture - face.solid) * smooth_upwind::face_value(tf, uf.left, uf.right);
  }
  return face;
}
}  // namespace

bool PlaneProblem::residual(int i, const Around& around, const double* y, const double* yp, double* F) const {
  const int reach = x_reach();
  for (int m = -reach; m <= reach; ++m)
    if (!around.at(m).admissible) return false;
  const ColumnFields &left = around.at(-1), &here = around.at(0), &right = around.at(1);
  const TransientProblem& col = column_;
  const Scene& s = scene();
  const Grid& g = col.grid();
  const int N = g.cells();
  const bool wet = col.terms().fluid_phase;
  const double rho_s = s.grains.density, rho_f = wet ? s.fluid_properties.density : 0.0;
  // The column's row scales (column.cpp): stresses by ρs a ds per ds, Θ by ρs a ds √(a ds), volumes by U.
  const double u_scale = s.velocity_scale(), a_scale = s.acceleration_scale();
  const double x_scale = rho_s * a_scale, theta_scale = rho_s * a_scale * std::sqrt(a_scale * s.grains.diameter);
  const double width = s.numerics.sign_velocity;

  thread_local std::vector<DownslopeFace> up, down;  // the faces upslope (i − ½) and downslope (i + ½)
  thread_local std::vector<double> j, j_rate;  // the mixture's normal flux at the faces 0…N, and its rate
  up.resize(N);
  down.resize(N);
  j.assign(N + 1, 0.0);
  j_rate.assign(N + 1, 0.0);
  for (int k = 0; k < N; ++k) {
    up[k] = downslope_face(around, -1, k, wet, width, reach > 1, u_scale);
    down[k] = downslope_face(around, 0, k, wet, width, reach > 1, u_scale);
    if (wet) {
      j[k + 1] = y[index_mixture_flux(k)];
      j_rate[k + 1] = yp[index_mixture_flux(k)];
    }
  }
  TransientProblem::TopFace top;
  top.volume = y[index_top_volume()];
  top.volume_rate = yp[index_top_volume()];
  // The free surface at the column's centre: its height η_i and slope ∂η/∂x from the two faces'.
  const bool moving_top = free_surface();
  const double eta = moving_top ? 0.5 * (left.surface + here.surface) : 0.0;
  const double eta_slope = moving_top ? (here.surface - left.surface) / dx_ : 0.0;
  if (moving_top) top.velocity = y[index_surface_normal_velocity()];
  if (wet) {
    top.mixture_flux = j.data();
    top.mixture_flux_rate = j_rate.data();
  }
  // ∂w/∂x at the column's inner faces (centred), which the column's face shear rates take: the
  // ∂w/∂x parts of τ_xz and of the shear production (Eqs. 8, 12, 15).
  thread_local std::vector<double> dws_dx, dwf_dx;
  dws_dx.assign(N + 1, 0.0);
  dwf_dx.assign(N + 1, 0.0);
  for (int f = 1; f < N; ++f) {
    dws_dx[f] = (right.solid_normal_velocity[f] - left.solid_normal_velocity[f]) / (2.0 * dx_);
    if (wet) dwf_dx[f] = (right.fluid_normal_velocity[f] - left.fluid_normal_velocity[f]) / (2.0 * dx_);
  }
  top.solid_shear_x = dws_dx.data();
  if (wet) top.fluid_shear_x = dwf_dx.data();
  if (!col.residual(y, yp, F, top)) return false;
  if (moving_top) {
    // The stresses and Θ's flux at h, η times their values at the top cell's lower face over its
    // width, in the top cell's rows (whose balances are −(upper − lower flux)/Δz: column.cpp).
    const double dz = g.widths[N - 1];
    F[col.index_us(N - 1)] -= eta * here.top_solid_stress / (dz * x_scale);
    if (wet) F[col.index_uf(N - 1)] -= eta * here.top_fluid_stress / (dz * x_scale);
    F[col.index_log_theta(N - 1)] -= eta * here.top_conduction / (dz * theta_scale);
  }

  // The sums' recursions, cell by cell up the column (the sums below the bed are 0).
  for (int k = 0; k < N; ++k) {
    const double dz = g.widths[k];
    const double s_below = k > 0 ? y[index_solid_sum(k - 1)] : 0.0;
    F[index_solid_sum(k)] = (y[index_solid_sum(k)] - s_below - dz * (down[k].solid - up[k].solid) / dx_) / u_scale;
    if (wet) {
      F[index_mixture_flux(k)] = (y[index_mixture_flux(k)] - j[k] + dz * (down[k].mixture - up[k].mixture) / dx_) / u_scale;
      const double d_below = k > 0 ? y[index_discharge_sum(k - 1)] : 0.0;
      F[index_discharge_sum(k)] = (y[index_discharge_sum(k)] - d_below - here.mixture[k] * dz) / (u_scale * s.depth);
    }
  }
  for (int f = 1; f < N; ++f) F[col.index_volume(f)] += y[index_solid_sum(f - 1)] / u_scale;
  F[index_top_volume()] = (yp[index_top_volume()] + y[index_solid_sum(N - 1)]) / u_scale;
  if (moving_top) F[index_top_volume()] += here.alpha[N - 1] * y[index_surface_normal_velocity()] / u_scale;  // into the layer
  const double lid_gradient = (here.lid_pressure - left.lid_pressure) / dx_;
  // τ_xx at the face between columns m and m + 1 at level k (Eq. 15), the viscosities and ∂w/∂z
  // the two columns' means.
  const double mu_water = wet ? s.fluid_properties.viscosity : 0.0;
  auto solid_normal_stress = [&](int m, int k) {
    const ColumnFields &a = around.at(m), &b = around.at(m + 1);
    const double mu = 0.5 * (a.viscosity[k].total + b.viscosity[k].total), bulk = 0.5 * (a.viscosity[k].bulk + b.viscosity[k].bulk);
    const double D = (b.cells[k].us - a.cells[k].us) / dx_, E = 0.5 * (a.solid_divergence[k] + b.solid_divergence[k]);
    return mu * (4.0 / 3.0 * D - 2.0 / 3.0 * E) + bulk * (D + E);
  };
  // Θ's conduction flux κ ∂Θ/∂x at the face between columns m and m + 1 (Eq. 13's κ, their mean).
  auto conduction = [&](int m, int k) {
    const CellState<double>&a = around.at(m).cells[k], &b = around.at(m + 1).cells[k];
    return 0.5 * (a.kappa + b.kappa) * (b.theta - a.theta) / dx_;
  };
  auto fluid_normal_stress = [&](int m, int k) {
    const ColumnFields &a = around.at(m), &b = around.at(m + 1);
    const double D = (b.cells[k].uf - a.cells[k].uf) / dx_, E = 0.5 * (a.fluid_divergence[k] + b.fluid_divergence[k]);
    return 0.5 * (a.cells[k].alpha_f + b.cells[k].alpha_f) * mu_water * (4.0 / 3.0 * D - 2.0 / 3.0 * E);
  };
  for (int k = 0; k < N; ++k) {
    const CellState<double>& c = here.cells[k];
    const double dz = g.widths[k];
    // −∂p_s/∂x, centred; with closures.granular_pressure_gradient = alpha_only only its part
    // (∂p_s/∂αs)|_Θ ∂αs/∂x, as in the column's normal rows: the collisional pressure's change with Θ
    // (p_c ∝ Θ at fixed αs) taken out.
    double pressure_change = right.cells[k].pressure - left.cells[k].pressure;
    if (s.closures.pressure_gradient == PressureGradientModel::alpha_only)
      pressure_change -= (c.pressure - c.p_f) / c.theta * (right.cells[k].theta - left.cells[k].theta);
    const double nonhydrostatic_gradient =
        wet ? (right.nonhydrostatic_pressure[k] - left.nonhydrostatic_pressure[k]) / (2.0 * dx_) : 0.0;
    F[col.index_us(k)] += (rho_s * (down[k].solid_momentum - up[k].solid_momentum) / dx_ +
                           c.alpha * (lid_gradient + nonhydrostatic_gradient) +
                           pressure_change / (2.0 * dx_) - (solid_normal_stress(0, k) - solid_normal_stress(-1, k)) / dx_) /
                          x_scale;
    if (wet) {
      // The fluid's normal flux j − αs w_s: the column carries −αs w_s, here the part j adds.
      auto carried = [&](int f) {
        if (f == 0) return 0.0;
        const double below = here.cells[f - 1].uf, above = f < N ? here.cells[f].uf : below;
        return j[f] * smooth_upwind::face_value(smooth_upwind::weight(j[f], width), below, above);
      };
      F[col.index_uf(k)] += (rho_f * (down[k].fluid_momentum - up[k].fluid_momentum) / dx_ +
                             rho_f * (carried(k + 1) - carried(k)) / dz + c.alpha_f * (lid_gradient + nonhydrostatic_gradient) -
                             (fluid_normal_stress(0, k) - fluid_normal_stress(-1, k)) / dx_) / x_scale;
    }
    // The production of the normal stresses' x-parts, τ_xx ∂u_s/∂x + the ∂u_s/∂x part of τ_zz
    // times ∂w_s/∂z, with the collisional viscosity as the column's normal production.
    const double D = (right.cells[k].us - left.cells[k].us) / (2.0 * dx_), E = here.solid_divergence[k];
    const TransientProblem::NormalViscosity& mu = here.viscosity[k];
    const double production = mu.collisional * (4.0 / 3.0) * (D * D - D * E) + mu.bulk * (D * D + 2.0 * D * E);
    F[col.index_log_theta(k)] += (1.5 * rho_s * (down[k].fluctuation - up[k].fluctuation) / dx_ + (c.pressure - c.p_f) * D -
                                  production - (conduction(0, k) - conduction(-1, k)) / dx_) / theta_scale;
  }
  // The ∂u_s/∂x part of the grains' τ_zz, (λ − 2/3 μs) ∂u_s/∂x, differenced across each inner face
  // in the normal rows.
  auto normal_part = [&](int k) {
    const TransientProblem::NormalViscosity& mu = here.viscosity[k];
    return (mu.bulk - 2.0 / 3.0 * mu.total) * (right.cells[k].us - left.cells[k].us) / (2.0 * dx_);
  };
  // τ_zx at the corner between columns m and m + 1 on inner face f (Eqs. 8, 15): the face flux of
  // the four cells' means at γ̇ = ∂u/∂z (the two columns' mean) + ∂w/∂x (across the corner).
  auto corner_stress = [&](int m, int f) {
    const ColumnFields &A = around.at(m), &B = around.at(m + 1);
    const CellState<double>&a0 = A.cells[f - 1], &a1 = A.cells[f], &b0 = B.cells[f - 1], &b1 = B.cells[f];
    auto mean = [&](double CellState<double>::*q) { return 0.25 * (a0.*q + a1.*q + b0.*q + b1.*q); };
    const double delta = g.face_spacing[f];
    const double shear = 0.5 * (a1.us - a0.us + b1.us - b0.us) / delta +
                         (B.solid_normal_velocity[f] - A.solid_normal_velocity[f]) / dx_;
    const double fluid_shear = wet ? 0.5 * (a1.uf - a0.uf + b1.uf - b0.uf) / delta +
                                         (B.fluid_normal_velocity[f] - A.fluid_normal_velocity[f]) / dx_
                                   : 0.0;
    return face_flux(s, shear, mean(&CellState<double>::mu_c), mean(&CellState<double>::p_f),
                     mean(&CellState<double>::alpha_f), fluid_shear, 0.0, 0.0);
  };
  // ∂τ_zx/∂x at each inner face, of the grains and of the fluid.
  thread_local std::vector<double> dtau_s_dx, dtau_f_dx;
  dtau_s_dx.assign(N + 1, 0.0);
  dtau_f_dx.assign(N + 1, 0.0);
  for (int f = 1; f < N; ++f) {
    const FaceFlux<double> up_corner = corner_stress(-1, f), down_corner = corner_stress(0, f);
    dtau_s_dx[f] = (down_corner.solid_stress - up_corner.solid_stress) / dx_;
    dtau_f_dx[f] = (down_corner.fluid_stress - up_corner.fluid_stress) / dx_;
  }
  // Under a free surface the fluid's shear stress at h, η × its value over the top cell, at each
  // face between columns from the face's η and the two columns' means.
  if (moving_top && wet)
    dtau_f_dx[N] = (here.surface * 0.5 * (here.top_fluid_stress + right.top_fluid_stress) -
                    left.surface * 0.5 * (left.top_fluid_stress + here.top_fluid_stress)) / dx_;
  // At each inner face: the advection u ∂w/∂x of both phases (centred) and ∂τ_zx/∂x, the fluid's
  // parts times αs/αf as the column eliminates the fluid's pressure.
  for (int f = 1; f < N; ++f) {
    const CellState<double>&lo = here.cells[f - 1], &hi = here.cells[f];
    const double a = 0.5 * (lo.alpha + hi.alpha);
    double momentum = rho_s * a * 0.5 * (lo.us + hi.us) * dws_dx[f] - dtau_s_dx[f];
    if (wet)
      momentum += -a * rho_f * 0.5 * (lo.uf + hi.uf) * dwf_dx[f] + a / (1.0 - a) * dtau_f_dx[f];
    F[col.index_ws(f)] += (momentum - (normal_part(f) - normal_part(f - 1)) / g.face_spacing[f]) / x_scale;
  }
  // The non-hydrostatic pressure, down from the lid: P_k = P_k+1 − δ (∂p/∂z) at the face above
  // (the top cell's half cell below the lid, where w_s = 0 and the fluid's shear stress vanishes).
  if (wet) {
    const double p_scale = lid_pressure_scale();
    // The raw αs's rate per cell from the volumes' rates (the bed's is 0, the top's V_N's).
    auto alpha_rate = [&](int k) {
      const double lo = k > 0 ? yp[col.index_volume(k)] : 0.0, hi = k + 1 < N ? yp[col.index_volume(k + 1)] : yp[index_top_volume()];
      return (hi - lo) / g.widths[k];
    };
    for (int f = N; f >= 1; --f) {
      const bool top_face = f == N;
      const CellState<double>& lo = here.cells[f - 1];
      const CellState<double>& hi = top_face ? lo : here.cells[f];
      const double delta = top_face ? 0.5 * g.widths[N - 1] : g.face_spacing[f];
      const double a = 0.5 * (lo.alpha + hi.alpha), b = 1.0 - a;
      const double uf = 0.5 * (lo.uf + hi.uf), K = 0.5 * (lo.drag_K + hi.drag_K);
      // w_f = (j − ᾱ w_s)/(1 − ᾱ), ᾱ the raw face αs (the top cell's at the lid), and its rate.
      const double raw = top_face ? here.alpha[N - 1] : 0.5 * (here.alpha[f - 1] + here.alpha[f]);
      const double raw_rate = top_face ? alpha_rate(N - 1) : 0.5 * (alpha_rate(f - 1) + alpha_rate(f));
      const int w_slot = top_face ? (moving_top ? index_surface_normal_velocity() : -1) : col.index_ws(f);
      const double ws = w_slot < 0 ? 0.0 : y[w_slot], ws_rate = w_slot < 0 ? 0.0 : yp[w_slot];
      const double wf = here.fluid_normal_velocity[f];
      const double wf_rate = (j_rate[f] - raw_rate * ws - raw * ws_rate + wf * raw_rate) / (1.0 - raw);
      const double dwf_dx_f = (right.fluid_normal_velocity[f] - left.fluid_normal_velocity[f]) / (2.0 * dx_);
      double dpdz = -rho_f * (wf_rate + uf * dwf_dx_f) + K / b * (ws - wf);
      dpdz += dtau_f_dx[f] / b;  // 0 at the lid
      const double above = top_face ? 0.0 : y[index_nonhydrostatic_pressure(f)];
      F[index_nonhydrostatic_pressure(f - 1)] = y[index_nonhydrostatic_pressure(f - 1)] - above + delta * dpdz / p_scale;
    }
  }
  // The lid: periodic, the columns' discharges equal (the first column's row fixes the pressure's
  // level); between walls, each column's discharge 0 (the level is the left wall's).
  if (moving_top) {
    // The surface's kinematics at the column's right face: the mixture below h and the layer above
    // it (moving with the top cell's q at the columns' η) carry the volume that moves η.
    const double layer_here = here.top_mixture * eta, layer_right = right.top_mixture * 0.5 * (here.surface + right.surface);
    F[index_lid_pressure()] =
        (yp[index_lid_pressure()] * s.depth + (right.discharge + layer_right - here.discharge - layer_here) / dx_) / u_scale;
    // The grains follow the surface: w_s(h) = ∂η/∂t + u_s ∂η/∂x, with the mixture's kinematics
    // ∂η/∂t + q ∂η/∂x = j(h): w_s(h) = j(h) − αf (u_f − u_s) ∂η/∂x.
    const CellState<double>& c = here.cells[N - 1];
    F[index_surface_normal_velocity()] =
        (y[index_surface_normal_velocity()] - j[N] + (1.0 - here.alpha[N - 1]) * (c.uf - c.us) * eta_slope) / u_scale;
  } else if (!wet || (i == 0 && !walls())) {
    F[index_lid_pressure()] = y[index_lid_pressure()];
  } else {
    F[index_lid_pressure()] = (walls() ? -here.discharge : right.discharge - here.discharge) / (u_scale * s.depth);
  }
  for (int r = 0; r < dof(); ++r)
    if (!std::isfinite(F[r])) return false;
  return true;
}

int PlaneProblem::level_of(int r) const {
  const int n = column_.size();
  if (r < n) return std::min(r / column_.vars_per_cell(), cells_ - 1);
  if (r < index_top_volume()) return (r - n) / auxiliary_;
  if (r == index_top_volume()) return cells_ - 1;
  if (free_surface() && r == index_surface_normal_velocity()) return cells_ - 1;
  return -1;
}

std::vector<double> PlaneProblem::differential() const {
  std::vector<double> id = column_.differential();
  id.resize(dof(), 0.0);  // the sums, the lid pressure and w_s at a free surface are algebraic
  id[index_top_volume()] = 1.0;
  if (free_surface()) id[index_lid_pressure()] = 1.0;  // η
  return id;
}

std::vector<double> PlaneProblem::scales() const {
  std::vector<double> sc = column_.scales();
  const double u = scene().velocity_scale();
  sc.resize(dof(), 1.0);
  for (int k = 0; k < cells_; ++k) {
    sc[index_solid_sum(k)] = u;
    if (auxiliary_ > 1) {
      sc[index_mixture_flux(k)] = u;
      sc[index_discharge_sum(k)] = u * scene().depth;
    }
  }
  sc[index_top_volume()] = scene().depth;
  if (free_surface()) sc[index_surface_normal_velocity()] = u;
  return sc;
}

std::vector<double> PlaneProblem::from_column(const Vector& column_state) const {
  std::vector<double> y(column_state.data(), column_state.data() + column_state.size());
  y.resize(dof(), 0.0);
  y[index_top_volume()] = scene().mean_solid_fraction * scene().depth;
  return y;
}

void PlaneProblem::fill_sums(std::vector<double>& state) const {
  const int n = dof();
  const bool wet = auxiliary_ > 1;
  std::vector<ColumnFields> f(columns_);
  // D first (fields_of reads the discharge from it), then the fields, then S and j.
  for (int i = 0; i < columns_; ++i) {
    double* y = state.data() + static_cast<size_t>(n) * i;
    const std::vector<double> a = column_.solid_fractions(y, y[index_top_volume()]);
    double d = 0.0;
    for (int k = 0; k < cells_ && wet; ++k) {
      d += (a[k] * y[column_.index_us(k)] + (1.0 - a[k]) * y[column_.index_uf(k)]) * column_.grid().widths[k];
      y[index_discharge_sum(k)] = d;
    }
  }
  for (int i = 0; i < columns_; ++i) f[i] = fields_of(state.data() + static_cast<size_t>(n) * i);
  const double width = scene().numerics.sign_velocity;
  const int reach = x_reach();
  ColumnFields ghosts[2 * kMaxXReach + 1];
  for (int i = 0; i < columns_; ++i) {
    Around around;
    for (int m = -reach; m <= reach; ++m) {
      if (mirrored(i + m)) {
        ghosts[m + kMaxXReach] = mirror(f[source(i + m)]);
        around.set(m, ghosts[m + kMaxXReach]);
      } else {
        around.set(m, f[source(i + m)]);
      }
    }
    double* y = state.data() + static_cast<size_t>(n) * i;
    double solid = 0.0, mixture = 0.0;
    for (int k = 0; k < cells_; ++k) {
      const DownslopeFace up = downslope_face(around, -1, k, wet, width, reach > 1, scene().velocity_scale()),
                          down = downslope_face(around, 0, k, wet, width, reach > 1, scene().velocity_scale());
      const double dz = column_.grid().widths[k];
      solid += dz * (down.solid - up.solid) / dx_;
      y[index_solid_sum(k)] = solid;
      if (wet) {
        mixture -= dz * (down.mixture - up.mixture) / dx_;
        y[index_mixture_flux(k)] = mixture;
      }
    }
  }
}

std::vector<double> PlaneProblem::initial_state(const Vector& column_state) const {
  const std::vector<double> one = from_column(column_state);
  const int n = dof(), N = column_.grid().cells();
  const DomainSettings& d = scene().domain;
  std::vector<double> y(static_cast<size_t>(n) * columns_);
  const std::vector<double> alpha = column_.solid_fractions(one.data(), one[index_top_volume()]);
  const double densest = *std::max_element(alpha.begin(), alpha.end());
  if (d.start_from_column) {
    // The collapse's start: each column at rest, its grains αs_c below H_c where its centre lies
    // within the column's length, none elsewhere (the cell that H_c cuts holds its share).
    const Grid& g = column_.grid();
    for (int i = 0; i < columns_; ++i) {
      double* c = y.data() + static_cast<size_t>(n) * i;
      std::copy(one.begin(), one.end(), c);
      const double fraction = x_centre(i) < d.column_length ? d.column_solid_fraction : 0.0;
      for (int f = 1; f < N; ++f) c[column_.index_volume(f)] = fraction * std::min(g.faces[f], d.column_height);
      c[index_top_volume()] = fraction * d.column_height;
    }
    fill_sums(y);
    return y;
  }
  for (int i = 0; i < columns_; ++i) {
    const double factor = 1.0 + d.perturbation * std::sin(2.0 * M_PI * d.perturbation_wavelengths * x_centre(i) / d.length);
    if (factor * densest >= scene().packing_limit())
      throw std::invalid_argument(fmt::format("domain.perturbation = {:g} packs the densest cell to αs = {:.4g}, at or above the "
                                              "packing limit {:.4g}", d.perturbation, factor * densest, scene().packing_limit()));
    double* c = y.data() + static_cast<size_t>(n) * i;
    std::copy(one.begin(), one.end(), c);
    for (int f = 1; f < N; ++f) c[column_.index_volume(f)] *= factor;
    c[index_top_volume()] *= factor;
  }
  // The lid's constraint at the start: each column's discharge is the box's mean (0 between walls),
  // both phases' velocities shifted by one constant per column (the slip kept). A start that breaks
  // it would have its velocities jump in BDF's first step, whatever its size. A free surface has no
  // such constraint: it starts flat, the velocities as they are.
  if (column_.terms().fluid_phase && !free_surface()) {
    fill_sums(y);
    std::vector<double> discharge(columns_);
    double mean = 0.0;
    for (int i = 0; i < columns_; ++i) {
      discharge[i] = y[static_cast<size_t>(n) * i + index_discharge_sum(N - 1)];
      mean += walls() ? 0.0 : discharge[i] / columns_;
    }
    for (int i = 0; i < columns_; ++i) {
      double* c = y.data() + static_cast<size_t>(n) * i;
      const double shift = (mean - discharge[i]) / scene().depth;
      for (int k = 0; k < N; ++k) {
        c[column_.index_us(k)] += shift;
        c[column_.index_uf(k)] += shift;
      }
    }
  }
  fill_sums(y);
  if (free_surface())  // w_s(h) = j(h) on the flat surface
    for (int i = 0; i < columns_; ++i) {
      double* c = y.data() + static_cast<size_t>(n) * i;
      c[index_surface_normal_velocity()] = c[index_mixture_flux(N - 1)];
    }
  return y;
}

PlaneHistory plane_history(const PlaneProblem& problem, double t, const std::vector<double>& state) {
  const TransientProblem& col = problem.column();
  const Grid& g = col.grid();
  const Scene& s = problem.scene();
  const int N = g.cells(), n = problem.dof();
  const bool wet = col.terms().fluid_phase;
  const double rho_s = s.grains.density, rho_f = wet ? s.fluid_properties.density : 0.0, dx = problem.dx();
  const std::vector<double> zero(n, 0.0);
  PlaneHistory h;
  h.time = t;
  h.inventory_min = INFINITY;
  h.inventory_max = -INFINITY;
  h.surface_min = problem.free_surface() ? INFINITY : 0.0;
  h.surface_max = problem.free_surface() ? -INFINITY : 0.0;
  std::complex<double> mode = 0.0;
  for (int i = 0; i < problem.columns(); ++i) {
    const double* y = state.data() + static_cast<size_t>(n) * i;
    const std::vector<double> a = col.solid_fractions(y, y[problem.index_top_volume()]);
    const auto c = col.cell_states(y, y[problem.index_top_volume()]);
    for (int k = 0; k < N; ++k) {
      const double dz = g.widths[k];
      const double uf = wet ? c[k].uf : 0.0;
      h.solid_volume += a[k] * dz * dx;
      h.fluid_volume += (1.0 - a[k]) * dz * dx;
      h.solid_discharge += a[k] * c[k].us * dz * dx;
      h.fluid_discharge += (1.0 - a[k]) * uf * dz * dx;
      h.kinetic_energy += 0.5 * (rho_s * a[k] * c[k].us * c[k].us + rho_f * (1.0 - a[k]) * uf * uf) * dz * dx;
      h.fluctuation_energy += 1.5 * rho_s * a[k] * c[k].theta * dz * dx;
      if (k > 0) h.max_normal_velocity = std::max(h.max_normal_velocity, std::abs(y[col.index_ws(k)]));
    }
    if (problem.free_surface()) {  // the layer above h, η_i thick, of the top cell's αs
      const int left = (i + problem.columns() - 1) % problem.columns();
      const double eta = 0.5 * s.depth * (y[problem.index_lid_pressure()] + state[static_cast<size_t>(n) * left + problem.index_lid_pressure()]);
      h.solid_volume += a[N - 1] * eta * dx;
      h.fluid_volume += (1.0 - a[N - 1]) * eta * dx;
      h.surface_min = std::min(h.surface_min, s.depth * y[problem.index_lid_pressure()]);
      h.surface_max = std::max(h.surface_max, s.depth * y[problem.index_lid_pressure()]);
    }
    h.inventory_min = std::min(h.inventory_min, y[problem.index_top_volume()]);
    h.inventory_max = std::max(h.inventory_max, y[problem.index_top_volume()]);
    const double phase = -2.0 * M_PI * s.domain.perturbation_wavelengths * problem.x_centre(i) / s.domain.length;
    mode += (2.0 / problem.columns()) * y[problem.index_top_volume()] * std::complex<double>(std::cos(phase), std::sin(phase));
  }
  if (s.domain.start_from_column) {
    std::vector<double> inventory(problem.columns());
    for (int i = 0; i < problem.columns(); ++i) inventory[i] = state[static_cast<size_t>(n) * i + problem.index_top_volume()];
    h.front_position = collapse_front(inventory, dx, s.domain.length, 0.01 * s.domain.column_height * s.domain.column_solid_fraction);
  }
  h.mode_amplitude = std::abs(mode);
  h.mode_phase = std::arg(mode);
  h.solid_discharge /= s.domain.length;
  h.fluid_discharge /= s.domain.length;
  return h;
}

}  // namespace gwflow
