// Manufactured solution: sources are added to every cell balance so that chosen smooth profiles
// P(z), u_s(z), u_f(z), Θ(z) solve the model exactly; the discrete solution must approach them at
// the design order (2). The sources are the exact cell integrals — face fluxes from the exact
// profiles and their analytic derivatives, volume terms by 6-point Gauss–Legendre quadrature —
// evaluated with the same closure functions, so the test measures the discretisation alone.
// Boundary conditions of the erodible bed (no slip, no Θ flux at z = 0; a free lid at z = h):
// the profiles are chosen to satisfy them. The sidewall term is off (its smooth sign has a
// sub-millimetre layer at u_s = 0 that no grid here resolves).
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady1d.hpp"

using namespace gwflow;

namespace {

struct Exact {
  double h, U = 0.5, theta0 = 5e-3, p_bed = 100.0, p_top = 40.0;
  double us(double z) const { return U * (1 - std::cos(M_PI * z / h)) / 2; }
  double dus(double z) const { return U * M_PI / (2 * h) * std::sin(M_PI * z / h); }
  double uf(double z) const { return 1.2 * us(z); }
  double duf(double z) const { return 1.2 * dus(z); }
  double theta(double z) const { return theta0 * (1.5 + std::cos(M_PI * z / h)) / 2.5; }
  double dtheta(double z) const { return -theta0 * M_PI / h * std::sin(M_PI * z / h) / 2.5; }
  double p(double z) const { return p_bed - (p_bed - p_top) * z / h; }
};

struct Point {
  CellState<double> c;
  double solid_flux, fluid_flux, conduction;
};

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

double solve_error(int cells) {
  Exact e;
  Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml",
                      {"scene.channel_width=inf", "numerics.cells=" + std::to_string(cells)});
  e.h = s.depth;
  s.mean_solid_fraction = (e.p_bed - e.p_top) / (s.normal_buoyant_weight() * s.depth);  // the inventory row
  SteadyProblem pb(s, Grid::make(s.depth, cells, GridKind::uniform, 1.0));
  pb.set_manufactured_sources(sources(pb, e));
  const Grid& g = pb.grid();
  Vector x(pb.size());
  for (int j = 0; j <= cells; ++j) x[pb.index_log_pressure(j)] = std::log(e.p(g.faces[j]));
  for (int i = 0; i < cells; ++i) {
    x[pb.index_us(i)] = e.us(g.centres[i]);
    x[pb.index_uf(i)] = e.uf(g.centres[i]);
    x[pb.index_log_theta(i)] = std::log(e.theta(g.centres[i]));
  }
  x[pb.index_wall_slip()] = 0.0;
  x[pb.index_wall_log_theta()] = x[pb.index_log_theta(0)];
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
    err = std::max(err, std::abs(x[pb.index_uf(i)] - e.uf(z)) / (1.2 * e.U));
    err = std::max(err, std::abs(std::exp(x[pb.index_log_theta(i)]) - e.theta(z)) / e.theta0);
  }
  // The manufactured state must exercise the closures it claims to: frictional pressure on, drag
  // on its dense branch, the restitution clip off.
  const auto c = pb.cell_states(x);
  EXPECT_GT(c.back().alpha, s.friction.alpha_min);
  EXPECT_GT(c.back().restitution, 0.1);
  return err;
}

}  // namespace

TEST(ManufacturedSolution, SecondOrderInTheMaxNorm) {
  std::vector<double> err;
  for (int n : {25, 50, 100, 200}) err.push_back(solve_error(n));
  for (size_t k = 0; k < err.size(); ++k) std::printf("N=%d: max relative error %.3e\n", 25 << k, err[k]);
  for (size_t k = 0; k + 1 < err.size(); ++k) {
    const double order = std::log2(err[k] / err[k + 1]);
    std::printf("observed order %.2f\n", order);
    EXPECT_GT(order, 1.8);
  }
}
