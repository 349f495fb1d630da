#include "gwflow/continuum/plane2d/problem.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gwflow/continuum/transient/smooth_upwind.hpp"

namespace gwflow {

PlaneProblem::PlaneProblem(const Scene& scene, Grid grid)
    : column_(scene, std::move(grid)), columns_(scene.domain.cells_x), dx_(scene.domain.length / scene.domain.cells_x) {
  if (!(columns_ >= 3) || !(dx_ > 0.0))
    throw std::invalid_argument(fmt::format("the (x, z) model needs domain.cells_x ≥ 3 and domain.length > 0 (got {} and {} m)",
                                            columns_, scene.domain.length));
}

PlaneProblem::ColumnFields PlaneProblem::fields_of(const double* y, const double* yp) const {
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
  f.alpha_rate.resize(N);
  f.mixture.assign(N, 0.0);
  f.mixture_rate.assign(N, 0.0);
  for (int k = 0; k < N; ++k) {
    const double lo = k == 0 ? 0.0 : yp[col.index_volume(k)];
    const double hi = k == N - 1 ? yp[index_top_volume()] : yp[col.index_volume(k + 1)];
    f.alpha_rate[k] = (hi - lo) / g.widths[k];
    if (wet) {
      const double a = f.alpha[k], ar = f.alpha_rate[k];
      const double us = y[col.index_us(k)], uf = y[col.index_uf(k)];
      f.mixture[k] = a * us + (1.0 - a) * uf;
      f.mixture_rate[k] = ar * (us - uf) + a * yp[col.index_us(k)] + (1.0 - a) * yp[col.index_uf(k)];
      f.discharge += f.mixture[k] * g.widths[k];
    }
    if (!std::isfinite(f.cells[k].pressure) || !std::isfinite(f.cells[k].theta)) f.admissible = false;
  }
  f.lid_pressure = y[index_lid_pressure()] * lid_pressure_scale();
  return f;
}

namespace {
// The downslope fluxes through the face between columns a (upslope) and b at one level.
struct DownslopeFace {
  double solid = 0.0;             // Q_s = v α̂s [m/s]
  double solid_momentum = 0.0;    // Q_s û_s
  double fluctuation = 0.0;       // Q_s Θ̂
  double mixture = 0.0, mixture_rate = 0.0;  // the mean of the columns' q, and its rate
  double fluid_momentum = 0.0;    // (q̂ − Q_s) û_f
};
DownslopeFace downslope_face(const PlaneProblem::ColumnFields& a, const PlaneProblem::ColumnFields& b, int k, bool wet,
                             double sign_width) {
  const CellState<double>&ca = a.cells[k], &cb = b.cells[k];
  DownslopeFace face;
  const double v = 0.5 * (ca.us + cb.us);
  const double t = smooth_upwind::weight(v, sign_width);
  face.solid = v * smooth_upwind::solid_fraction(t, a.alpha[k], b.alpha[k], v);
  face.solid_momentum = face.solid * smooth_upwind::face_value(t, ca.us, cb.us);
  face.fluctuation = face.solid * smooth_upwind::face_value(t, ca.theta, cb.theta);
  if (wet) {
    face.mixture = 0.5 * (a.mixture[k] + b.mixture[k]);
    face.mixture_rate = 0.5 * (a.mixture_rate[k] + b.mixture_rate[k]);
    const double tf = smooth_upwind::weight(0.5 * (ca.uf + cb.uf), sign_width);
    face.fluid_momentum = (face.mixture - face.solid) * smooth_upwind::face_value(tf, ca.uf, cb.uf);
  }
  return face;
}
}  // namespace

bool PlaneProblem::residual(int i, const ColumnFields& left, const ColumnFields& here, const ColumnFields& right,
                            const double* y, const double* yp, double* F) const {
  if (!left.admissible || !here.admissible || !right.admissible) return false;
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
  thread_local std::vector<double> volume_below, j, j_rate;
  up.resize(N);
  down.resize(N);
  volume_below.assign(N + 1, 0.0);
  j.assign(N + 1, 0.0);
  j_rate.assign(N + 1, 0.0);
  for (int k = 0; k < N; ++k) {
    up[k] = downslope_face(left, here, k, wet, width);
    down[k] = downslope_face(here, right, k, wet, width);
    const double dz = g.widths[k];
    volume_below[k + 1] = volume_below[k] + dz * (down[k].solid - up[k].solid) / dx_;
    j[k + 1] = j[k] - dz * (down[k].mixture - up[k].mixture) / dx_;
    j_rate[k + 1] = j_rate[k] - dz * (down[k].mixture_rate - up[k].mixture_rate) / dx_;
  }
  TransientProblem::TopFace top;
  top.volume = y[index_top_volume()];
  top.volume_rate = yp[index_top_volume()];
  if (wet) {
    top.mixture_flux = j.data();
    top.mixture_flux_rate = j_rate.data();
  }
  if (!col.residual(y, yp, F, top)) return false;

  for (int f = 1; f < N; ++f) F[col.index_volume(f)] += volume_below[f] / u_scale;
  F[index_top_volume()] = (yp[index_top_volume()] + volume_below[N]) / u_scale;
  const double lid_gradient = (here.lid_pressure - left.lid_pressure) / dx_;
  for (int k = 0; k < N; ++k) {
    const CellState<double>& c = here.cells[k];
    const double dz = g.widths[k];
    F[col.index_us(k)] += (rho_s * (down[k].solid_momentum - up[k].solid_momentum) / dx_ + c.alpha * lid_gradient +
                           (right.cells[k].pressure - left.cells[k].pressure) / (2.0 * dx_)) / x_scale;
    if (wet) {
      // The fluid's normal flux j − αs w_s: the column carries −αs w_s, here the part j adds.
      auto carried = [&](int f) {
        if (f == 0) return 0.0;
        const double below = here.cells[f - 1].uf, above = f < N ? here.cells[f].uf : below;
        return j[f] * smooth_upwind::face_value(smooth_upwind::weight(j[f], width), below, above);
      };
      F[col.index_uf(k)] += (rho_f * (down[k].fluid_momentum - up[k].fluid_momentum) / dx_ +
                             rho_f * (carried(k + 1) - carried(k)) / dz + c.alpha_f * lid_gradient) / x_scale;
    }
    F[col.index_log_theta(k)] += (1.5 * rho_s * (down[k].fluctuation - up[k].fluctuation) / dx_ +
                                  (c.pressure - c.p_f) * (right.cells[k].us - left.cells[k].us) / (2.0 * dx_)) / theta_scale;
  }
  // The lid: the columns' discharges equal (the first column's row fixes the pressure's level).
  F[index_lid_pressure()] = (!wet || i == 0) ? y[index_lid_pressure()]
                                             : (right.discharge - here.discharge) / (u_scale * s.depth);
  for (int r = 0; r < dof(); ++r)
    if (!std::isfinite(F[r])) return false;
  return true;
}

std::vector<double> PlaneProblem::differential() const {
  std::vector<double> id = column_.differential();
  id.push_back(1.0);  // V_N
  id.push_back(0.0);  // the lid pressure
  return id;
}

std::vector<double> PlaneProblem::scales() const {
  std::vector<double> sc = column_.scales();
  sc.push_back(scene().depth);
  sc.push_back(1.0);
  return sc;
}

std::vector<double> PlaneProblem::from_column(const Vector& column_state) const {
  std::vector<double> y(column_state.data(), column_state.data() + column_state.size());
  y.push_back(scene().mean_solid_fraction * scene().depth);
  y.push_back(0.0);
  return y;
}

std::vector<double> PlaneProblem::initial_state(const Vector& column_state) const {
  const std::vector<double> one = from_column(column_state);
  const int n = dof(), N = column_.grid().cells();
  const DomainSettings& d = scene().domain;
  std::vector<double> y(static_cast<size_t>(n) * columns_);
  const std::vector<double> alpha = column_.solid_fractions(one.data(), one[index_top_volume()]);
  const double densest = *std::max_element(alpha.begin(), alpha.end());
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
  // The lid's constraint at the start: each column's discharge is the box's mean, both phases'
  // velocities shifted by one constant per column (the slip kept). A start that breaks it would
  // have its velocities jump in BDF's first step, whatever its size.
  if (column_.terms().fluid_phase) {
    const std::vector<double> none(n, 0.0);
    std::vector<double> discharge(columns_);
    double mean = 0.0;
    for (int i = 0; i < columns_; ++i) {
      discharge[i] = fields_of(y.data() + static_cast<size_t>(n) * i, none.data()).discharge;
      mean += discharge[i] / columns_;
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
    h.inventory_min = std::min(h.inventory_min, y[problem.index_top_volume()]);
    h.inventory_max = std::max(h.inventory_max, y[problem.index_top_volume()]);
  }
  h.solid_discharge /= s.domain.length;
  h.fluid_discharge /= s.domain.length;
  return h;
}

}  // namespace gwflow
