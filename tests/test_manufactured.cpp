// Manufactured solution: sources are added to every cell balance so that chosen smooth profiles
// P(z), u_s(z), u_f(z), Θ(z) solve the model exactly; the discrete solution must approach them at
// the design order (2). The sources are the exact cell integrals — face fluxes from the exact
// profiles and their analytic derivatives, volume terms by 6-point Gauss–Legendre quadrature —
// evaluated with the same closure functions, so the test measures the discretisation alone.
// Erodible bed: the profiles satisfy its conditions (no slip, no Θ flux at z = 0; a free lid at
// z = h). Rigid bed: the grains slip and Θ has a gradient at the wall, and the Johnson–Jackson
// conditions (Eqs. 20–21) get sources too, so those are tested as well. The sidewall term is off
// (its smooth sign has a sub-millimetre layer at u_s = 0 that no grid here resolves).
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady/solve.hpp"

using namespace gwflow;

namespace {

// Erodible-bed profiles: u_s(0) = u_f(0) = 0, Θ'(0) = 0; shear and Θ' vanish at the lid.
struct ExactErodible {
  double h, U = 0.5, theta0 = 5e-3, p_bed = 100.0, p_top = 40.0;
  double us(double z) const { return U * (1 - std::cos(M_PI * z / h)) / 2; }
  double dus(double z) const { return U * M_PI / (2 * h) * std::sin(M_PI * z / h); }
  double uf(double z) const { return 1.2 * us(z); }
  double duf(double z) const { return 1.2 * dus(z); }
  double theta(double z) const { return theta0 * (1.5 + std::cos(M_PI * z / h)) / 2.5; }
  double dtheta(double z) const { return -theta0 * M_PI / h * std::sin(M_PI * z / h) / 2.5; }
  double p(double z) const { return p_bed - (p_bed - p_top) * z / h; }
};

// Rigid-bed profiles: the grains slip at the wall with a shear, Θ has a wall gradient, the water
// sticks; shear and Θ' vanish at the lid.
struct ExactRigid {
  double h, U = 0.5, slip = 0.2, theta0 = 5e-3, p_bed = 100.0, p_top = 40.0;
  double s(double z) const { return std::sin(M_PI * z / (2 * h)); }
  double c(double z) const { return std::cos(M_PI * z / (2 * h)); }
  double us(double z) const { return slip + U * s(z); }
  double dus(double z) const { return U * M_PI / (2 * h) * c(z); }
  double uf(double z) const { return 1.1 * (slip + U) * s(z); }
  double duf(double z) const { return 1.1 * (slip + U) * M_PI / (2 * h) * c(z); }
  double theta(double z) const { return theta0 * (1.5 - 0.5 * s(z)) / 1.5; }
  double dtheta(double z) const { return -theta0 * 0.5 * M_PI / (2 * h) * c(z) / 1.5; }
  double p(double z) const { return p_bed - (p_bed - p_top) * z / h; }
};

struct Point {
  CellState<double> c;
  double solid_flux, fluid_flux, conduction;
};

template <class Exact>
Point at(const SteadyProblem& pb, const Exact& e, double z) {
  const Scene& s = pb.scene();
  Point p;
  p.c = cell_state(s, pb.terms(), ClosureParams::of(s), std::log(e.p(z)), e.us(z), e.uf(z), std::log(e.theta(z)));
  const FaceFlux<double> f = face_flux(s, e.dus(z), p.c.mu_c, p.c.p_f, p.c.alpha_f, e.duf(z), p.c.kappa, e.dtheta(z));
  p.solid_flux = f.solid_stress;
  p.fluid_flux = f.fluid_stress;
  p.conduction = f.conduction;
  return p;
}

template <class Exact>
std::vector<std::array<double, 4>> sources(const SteadyProblem& pb, const Exact& e) {
  static const double x6[] = {-0.9324695142, -0.6612093865, -0.2386191861, 0.2386191861, 0.6612093865, 0.9324695142};
  static const double w6[] = {0.1713244924, 0.3607615730, 0.4679139346, 0.4679139346, 0.3607615730, 0.1713244924};
  const Scene& s = pb.scene();
  const Grid& g = pb.grid();
  const double sin_t = std::sin(s.slope), gw = s.normal_buoyant_weight();
  std::vector<std::array<double, 4>> out(g.cells());
  for (int i = 0; i < g.cells(); ++i) {
    const double a = g.faces[i], b = g.faces[i + 1];
    const Point pa = at(pb, e, a), pbb = at(pb, e, b);
    double mass = 0, solid = 0, fluid = 0, energy = 0;
    for (int k = 0; k < 6; ++k) {
      const double z = 0.5 * (a + b) + 0.5 * (b - a) * x6[k], w = 0.5 * (b - a) * w6[k];
      const Point q = at(pb, e, z);
      const double drag = q.c.drag_K * q.c.slip;
      mass += w * q.c.alpha;
      solid += w * (drag + q.c.alpha * s.grains.density * s.gravity * sin_t);
      fluid += w * (-drag + q.c.alpha_f * s.fluid_properties.density * s.gravity * sin_t);
      energy += w * (q.c.mu_c * e.dus(z) * e.dus(z) - q.c.dissipation + q.c.gamma);
    }
    out[i] = {e.p(a) - e.p(b) - gw * mass, pbb.solid_flux - pa.solid_flux + solid, pbb.fluid_flux - pa.fluid_flux + fluid,
              pbb.conduction - pa.conduction + energy};
  }
  return out;
}

template <class Exact>
double solve_error(const std::string& file, int cells, std::vector<std::string> extra = {}) {
  Exact e;
  std::vector<std::string> sets{"scene.channel_width=inf", "numerics.cells=" + std::to_string(cells), "numerics.grid=uniform"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, sets);
  e.h = s.depth;
  s.mean_solid_fraction = (e.p_bed - e.p_top) / (s.normal_buoyant_weight() * s.depth);  // the inventory row
  SteadyProblem pb(s, Grid::make(s.depth, cells, GridKind::uniform, 1.0));
  pb.set_manufactured_sources(sources(pb, e));
  if (s.bed == BedType::rigid) {
    // The continuous wall conditions the exact profiles satisfy: τ_s(0) − τ_JJ = f_u and
    // κ Θ'(0) + q_JJ = f_Θ, with τ_JJ, q_JJ of Eqs. 20–21 at the exact wall state.
    const Point w = at(pb, e, 0.0);
    const ClosureParams cp = ClosureParams::of(s);
    const double pf = closures::frictional_pressure(s.closures.frictional_stress, w.c.alpha, s.friction,
                                                    s.grains.density, s.gravity, s.grains.diameter);
    const double tau_jj = closures::wall_shear_stress(w.c.alpha, w.c.theta, e.us(0.0), pf, cp.wall, s.numerics.sign_velocity);
    const double q_jj = closures::wall_fluctuation_flux(w.c.alpha, w.c.theta, e.us(0.0), cp.wall);
    pb.set_manufactured_wall_sources({w.solid_flux - tau_jj, w.conduction + q_jj});
  }
  const Grid& g = pb.grid();
  Vector x(pb.size());
  for (int j = 0; j <= cells; ++j) x[pb.index_log_pressure(j)] = std::log(e.p(g.faces[j]));
  for (int i = 0; i < cells; ++i) {
    x[pb.index_us(i)] = e.us(g.centres[i]);
    x[pb.index_uf(i)] = e.uf(g.centres[i]);
    x[pb.index_log_theta(i)] = std::log(e.theta(g.centres[i]));
  }
  x[pb.index_wall_slip()] = e.us(0.0);
  x[pb.index_wall_log_theta()] = std::log(e.theta(0.0));
  NewtonOptions o;
  o.initial_pseudo_time = 0.0;
  o.tolerance = 1e-12;
  const NewtonReport r = newton_solve(pb, x, o);
  EXPECT_TRUE(r.converged) << cells << ": " << r.message;
  double err = 0;
  for (int j = 0; j <= cells; ++j) err = std::max(err, std::abs(std::exp(x[pb.index_log_pressure(j)]) - e.p(g.faces[j])) / e.p_bed);
  for (int i = 0; i < cells; ++i) {
    const double z = g.centres[i];
    err = std::max(err, std::abs(x[pb.index_us(i)] - e.us(z)) / e.U);
    err = std::max(err, std::abs(x[pb.index_uf(i)] - e.uf(z)) / e.U);
    err = std::max(err, std::abs(std::exp(x[pb.index_log_theta(i)]) - e.theta(z)) / e.theta0);
  }
  if (s.bed == BedType::rigid) {
    err = std::max(err, std::abs(x[pb.index_wall_slip()] - e.us(0.0)) / e.U);
    err = std::max(err, std::abs(std::exp(x[pb.index_wall_log_theta()]) - e.theta(0.0)) / e.theta0);
  }
  // The manufactured state must exercise the closures it claims to: frictional pressure on, drag
  // on its dense branch, the restitution clip off.
  const auto c = pb.cell_states(x);
  EXPECT_GT(c.back().alpha, s.friction.alpha_min);
  EXPECT_GT(c.back().restitution, 0.1);
  return err;
}

template <class Exact>
std::vector<double> errors(const std::string& file) {
  std::vector<double> err;
  for (int n : {25, 50, 100, 200}) err.push_back(solve_error<Exact>(file, n));
  for (size_t k = 0; k < err.size(); ++k) std::printf("%s N=%d: max relative error %.3e\n", file.c_str(), 25 << k, err[k]);
  return err;
}

}  // namespace

TEST(ManufacturedSolution, ErodibleBedSecondOrderInTheMaxNorm) {
  // Measured: 1.0e-3, 2.5e-4, 6.3e-5, 1.6e-5 — order 1.99, 2.00, 1.96.
  const auto err = errors<ExactErodible>("erodible_bed.toml");
  for (size_t k = 0; k + 1 < err.size(); ++k) EXPECT_GT(std::log2(err[k] / err[k + 1]), 1.8);
}

TEST(ManufacturedSolution, RigidBedWithJohnsonJacksonWallsConverges) {
  // Measured: 1.6e-3, 1.5e-3, 8.9e-5, 1.1e-5 — the rate between neighbouring grids is erratic
  // (on N = 30…90 the error jumps ×5–10 at N = 42 and 80). The cause is the |U_f − U_s| of Eq. 6:
  // at a rigid bed the water sticks under slipping grains, so the slip reverses inside the flow,
  // and K (hence the drag's derivative and Γ's −3KΘ) has a kink there whose place in its cell
  // changes with N. Rounding |ΔU| over 0.05 m/s (a test only, not the model) makes the error fall
  // monotonically at order 1.5, 1.9, 2.0. Over N = 25 → 200 the rate is 2.4; this pins it and the
  // fine-grid error.
  const auto err = errors<ExactRigid>("rigid_bed.toml");
  EXPECT_GT(std::log2(err.front() / err.back()) / 3.0, 1.8);
  EXPECT_LT(err.back(), 3e-5);
}
