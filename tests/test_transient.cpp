// The transient column (issue 3): its equilibria are the steady solver's solutions, it conserves
// the grains, settles to hydrostatic equilibrium, reproduces Haff's cooling law at the order of
// its tolerance, reaches a stable steady state from rest, and departs from an unstable one at the
// growth rate the linear stability analysis predicts.
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/transient/column.hpp"

namespace gwflow {
namespace {

Scene table1(const std::string& file, int cells, std::vector<std::string> sets = {}) {
  sets.push_back("numerics.cells=" + std::to_string(cells));
  sets.push_back("numerics.strain_rate_regularisation=0.1");  // the transient's default Ŝ_r
  return load_case(std::string(GWFLOW_CASES_DIR) + "/" + file, sets);
}

Grid grid_of(const Scene& s) { return Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement); }

// The column from rest as the sweep runs it (run_transient_case, sweep.cpp).
TransientOptions sweep_transient_options() {
  TransientOptions o;
  o.until = 5.0;
  o.output_interval = 0.5;
  o.steady_tolerance = 1e-6;
  o.max_steps = 20000;
  return o;
}

struct Equilibrium {
  Scene scene;
  Grid grid;
  Vector x, y;  // steady and transient unknowns
};

Equilibrium steady_equilibrium(const Scene& s) {
  Equilibrium e{s, grid_of(s), {}, {}};
  SteadyProblem sp(s, e.grid);
  const SolveReport r = solve_steady(sp, e.x);
  EXPECT_TRUE(r.converged) << r.message;
  TransientProblem tp(s, e.grid);
  e.y = tp.from_steady(sp, e.x);
  return e;
}

// A change mid-run may set what acts on the column, not what it is (check_transient_change): a
// change of the depth, α0, the fluid or the cells is refused with the keys named; the slope and
// the restitution go through.
TEST(Transient, AChangeOfWhatMakesTheColumnIsRefused) {
  const Scene s = table1("rigid_bed.toml", 20);
  const ParameterChange ch{6.0, "scene.depth=0.05"};
  auto refused = [&](const std::vector<std::string>& sets) {
    try {
      check_transient_change(s, table1("rigid_bed.toml", 20, sets), ch);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused({"scene.depth=0.05"}).find("scene.depth cannot change"), std::string::npos);
  EXPECT_NE(refused({"scene.mean_solid_fraction=0.3", "scene.fluid=none"}).find("scene.mean_solid_fraction, scene.fluid"),
            std::string::npos);
  EXPECT_EQ(refused({"scene.slope_deg=24", "grains.restitution_dry=0.8"}), "");
  Scene more_cells = s;
  more_cells.numerics.cells = 40;
  EXPECT_THROW(check_transient_change(s, more_cells, ch), std::invalid_argument);
}

// The steady solution is an equilibrium of the transient DAE to round-off: both share the x and Θ
// rows, and the normal balance is written on the same face pressures.
TEST(Transient, SteadySolutionIsAnEquilibrium) {
  for (const char* file : {"erodible_bed.toml", "rigid_bed.toml"}) {
    for (bool dry : {false, true}) {
      if (dry && std::string(file) == "erodible_bed.toml") continue;  // no dry steady state at 8° (φ = 20°)
      const Scene s = table1(file, 50, dry ? std::vector<std::string>{"scene.fluid=none", "scene.channel_width=inf"}
                                           : std::vector<std::string>{});
      const Equilibrium e = steady_equilibrium(s);
      TransientProblem tp(s, e.grid);
      Vector F(tp.size()), yp = Vector::Zero(tp.size());
      ASSERT_TRUE(tp.residual(e.y.data(), yp.data(), F.data()));
      EXPECT_LT(F.cwiseAbs().maxCoeff(), 1e-8) << file << (dry ? " dry" : " wet");
    }
  }
}

// A column at θ = 0 from a uniform start settles to hydrostatic equilibrium: the grains' weight
// carried by the granular pressure gradient, no velocity left, the inventory exact.
TEST(Transient, ColumnAtRestSettlesToHydrostaticEquilibrium) {
  for (bool dry : {false, true}) {
    std::vector<std::string> sets{"scene.slope_deg=0"};
    if (dry) sets.push_back("scene.fluid=none");
    const Scene s = table1("erodible_bed.toml", 30, sets);
    TransientProblem tp(s, grid_of(s));
    Vector y = tp.state_at_rest(1e-4 * s.gravity * s.grains.diameter);
    const double inventory = s.mean_solid_fraction * s.depth;
    double worst_mass = 0.0;
    TransientOptions o;
    o.until = 5.0;
    o.output_interval = 0.5;
    o.on_output = [&](double t, const double* yy) {
      worst_mass = std::max(worst_mass, std::abs(history_of(tp, t, yy).solid_volume - inventory) / inventory);
    };
    const TransientReport r = integrate_transient(tp, y, o);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_LT(worst_mass, 1e-12) << (dry ? "dry" : "wet");
    const TransientHistory h = history_of(tp, o.until, y.data());
    std::printf("%s: settled in %ld steps, %.2f s; kinetic energy %.3e J/m², max |w_s| %.2e m/s\n", dry ? "dry" : "wet",
                r.steps, r.wall_seconds, h.kinetic_energy, h.max_normal_velocity);
    EXPECT_LT(std::abs(h.solid_discharge), 1e-15);  // no downslope motion at θ = 0
    // Normal balance at each interior face, as a force: the z-momentum rows with ∂/∂t = 0, times
    // their scale and the face spacing, against the column's weight.
    Vector F(tp.size()), yp = Vector::Zero(tp.size());
    ASSERT_TRUE(tp.residual(y.data(), yp.data(), F.data()));
    const double weight = s.normal_buoyant_weight() * inventory;
    double worst = 0.0;
    for (int f = 1; f < tp.grid().cells(); ++f)
      worst = std::max(worst, std::abs(F[tp.index_ws(f)]) * s.grains.density * s.gravity * tp.grid().face_spacing[f]);
    std::printf("  worst face imbalance / weight %.2e\n", worst / weight);
    EXPECT_LT(worst / weight, 1e-6) << (dry ? "dry" : "wet");
    // The settled bed sits above α_min (where the frictional pressure carries it).
    const auto a = tp.solid_fractions(y.data());
    EXPECT_GT(a.front(), s.friction.alpha_min);
  }
}

// Homogeneous cooling (Haff's law): a uniform granular gas at rest (no gravity to speak of) cools
// by inelastic collisions alone, (3/2) αs ρs dΘ/dt = −αs ρs J_s (Eqs. 12, 14), so with e = e_d
// and J_s = c Θ^{3/2}, Θ(t) = Θ0 / (1 + c √Θ0 t / 3)². IDA controls the local error per step of
// a BDF of order q ≤ 5: at a fixed order, steps h ∝ tol^{1/(q+1)} and the global error
// ∝ h^q ∝ tol^{q/(q+1)}, between tol^0.5 (q = 1) and tol^0.83 (q = 5). IDA raises the order as the
// tolerance tightens, which steepens the measured slope toward tolerance proportionality
// (error ∝ tol, slope 1), the most a local-error controller gives. Measured: 0.96 (1e-4 → 1e-8).
TEST(Transient, HomogeneousCoolingFollowsHaffsLaw) {
  const Scene s = table1("rigid_bed.toml", 8,
                         {"scene.fluid=none", "scene.channel_width=inf", "scene.slope_deg=0", "scene.gravity=1e-9",
                          "scene.mean_solid_fraction=0.3", "scene.bed=erodible"});
  const double theta0 = 1e-2, a = 0.3, eta = 0.5 * (1.0 + s.grains.restitution_dry);
  const double R = (2.0 - a) / (2.0 * std::pow(1.0 - a, 3));  // Carnahan–Starling as in Eq. 10
  const double c = 48.0 / std::sqrt(M_PI) * eta * (1.0 - eta) * a * R / s.grains.diameter;
  const double t_end = 10.0 * 3.0 / (c * std::sqrt(theta0));  // Θ falls by ~100×
  auto haff = [&](double t) { return theta0 / std::pow(1.0 + c * std::sqrt(theta0) * t / 3.0, 2); };
  std::vector<double> errors;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    TransientProblem tp(s, grid_of(s));
    Vector y = tp.state_at_rest(theta0);
    TransientOptions o;
    o.until = t_end;
    o.output_interval = t_end / 20;
    o.tolerance = tol;
    double err = 0.0;
    o.on_output = [&](double t, const double* yy) {
      for (int i = 0; i < tp.grid().cells(); ++i)
        err = std::max(err, std::abs(std::exp(yy[tp.index_log_theta(i)]) / haff(t) - 1.0));
    };
    const TransientReport r = integrate_transient(tp, y, o);
    ASSERT_TRUE(r.completed) << r.message;
    errors.push_back(err);
    std::printf("Haff: tolerance %g: max relative error %.3e (%ld steps)\n", tol, err, r.steps);
  }
  EXPECT_LT(errors[2], 1e-6);
  for (int k = 0; k + 1 < 3; ++k) EXPECT_LT(errors[k + 1], errors[k]);
  const double exponent = std::log10(errors[0] / errors[2]) / 4.0;  // per decade of tolerance, 1e-4 → 1e-8
  EXPECT_GT(exponent, 0.5 - 0.1);
  EXPECT_LT(exponent, 1.0 + 0.1);
}

// From rest, the rigid-bed case (stable: every eigenvalue in the left half plane) reaches the
// steady solver's solution.
TEST(Transient, RigidBedFromRestReachesTheSteadySolution) {
  const Scene s = table1("rigid_bed.toml", 50);
  const Equilibrium e = steady_equilibrium(s);
  TransientProblem tp(s, e.grid);
  const StabilityResult st = linear_stability(tp, e.y, 1);
  ASSERT_EQ(st.unstable, 0);
  Vector y = tp.state_at_rest(1e-4 * s.gravity * s.grains.diameter);
  TransientOptions o;
  o.until = 30.0;
  o.output_interval = 1.0;
  o.steady_tolerance = 1e-8;
  const TransientReport r = integrate_transient(tp, y, o);
  ASSERT_TRUE(r.reached_steady) << r.message;
  const auto a = tp.cell_states(y.data()), b = tp.cell_states(e.y.data());
  double worst = 0.0, us_max = 0.0, theta_max = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    us_max = std::max(us_max, std::abs(b[i].us));
    theta_max = std::max(theta_max, b[i].theta);
  }
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i].alpha - b[i].alpha) / s.friction.alpha_max);
    worst = std::max(worst, std::abs(a[i].us - b[i].us) / us_max);
    worst = std::max(worst, std::abs(a[i].theta - b[i].theta) / theta_max);
  }
  EXPECT_LT(worst, 1e-4);
}

// The erodible case is unstable (docs/model.md suspected it): started on its steady state plus a small
// multiple of the leading (oscillatory) mode, the departure grows by e^{σ P} over one period
// P = 2π/ω of that mode.
TEST(Transient, ErodibleBedDepartsAtThePredictedGrowthRate) {
  const Scene s = table1("erodible_bed.toml", 40);
  const Equilibrium e = steady_equilibrium(s);
  TransientProblem tp(s, e.grid);
  const StabilityResult st = linear_stability(tp, e.y, 1);
  ASSERT_GE(st.unstable, 1);
  const std::complex<double> lambda = st.modes[0].rate;
  ASSERT_GT(lambda.real(), 0.0);
  ASSERT_GT(std::abs(lambda.imag()), 0.0);
  const std::vector<double> sc = tp.scales();
  Vector dy = st.modes[0].vector.real();
  double norm = 0.0;
  for (int k = 0; k < tp.size(); ++k) norm = std::max(norm, std::abs(dy[k]) / sc[k]);
  const double eps = 1e-5;
  dy *= eps / norm;
  auto scaled_norm = [&](const Vector& d) {
    double s2 = 0.0;
    for (int k = 0; k < tp.size(); ++k) s2 += std::pow(d[k] / sc[k], 2);
    return std::sqrt(s2);
  };
  Vector y = st.equilibrium + dy;
  const double period = 2.0 * M_PI / std::abs(lambda.imag());
  TransientOptions o;
  o.until = period;
  o.output_interval = period;
  o.tolerance = 1e-9;
  const TransientReport r = integrate_transient(tp, y, o);
  ASSERT_TRUE(r.completed) << r.message;
  const double growth = scaled_norm(y - st.equilibrium) / scaled_norm(dy);
  EXPECT_NEAR(std::log(growth), lambda.real() * period, 0.05 * lambda.real() * period)
      << "predicted e^{σP} = " << std::exp(lambda.real() * period) << ", measured " << growth;
  std::printf("growth over one period %.4f, predicted e^{σP} = %.4f (λ = %.4f %+.4fi 1/s)\n", growth,
              std::exp(lambda.real() * period), lambda.real(), lambda.imag());
}

TEST(Transient, ParameterChangesParse) {
  const auto c = parse_changes("5: scene.slope_deg=25; 2.5 : numerics.cells=10", "case.toml");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].time, 2.5);
  EXPECT_EQ(c[0].set, "numerics.cells=10");
  EXPECT_EQ(c[1].set, "scene.slope_deg=25");
  EXPECT_THROW(parse_changes("scene.slope_deg=25", "case.toml"), std::invalid_argument);
  EXPECT_THROW(parse_changes("-1: scene.slope_deg=25", "case.toml"), std::invalid_argument);
}

// Regression (a failure class found by the work–precision benchmark): from rest on the rigid bed,
// at loose tolerances, the corrector failed at t ~ 1e-6 s for every step size — the wall pair
// (u_w, ln Θ_w) of the algebraic rows, where Θ ~ 0 makes the wall stress a steep function of u_w.
// A fresh start from the last accepted state recovers (TransientReport::restarts); this case needs
// three and then runs to the end. The run must complete, and the inventory stay exact.
TEST(Transient, RigidBedFromRestRecoversFromCorrectorFailures) {
  const Scene s = table1("rigid_bed.toml", 100);
  TransientProblem tp(s, grid_of(s));
  Vector y = tp.state_at_rest(1e-4 * s.gravity * s.grains.diameter);
  TransientOptions o;
  o.until = 0.2;
  o.output_interval = 0.2;
  o.tolerance = 3e-5;
  const TransientReport r = integrate_transient(tp, y, o);
  std::printf("  %ld steps, %ld restarts: %s\n", r.steps, r.restarts, r.message.c_str());
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_GE(r.restarts, 1);  // the class is still exercised: without restarts this run fails
  const TransientHistory h = history_of(tp, r.end_time, y.data());
  EXPECT_NEAR(h.solid_volume, s.mean_solid_fraction * s.depth, 1e-12 * s.depth);
  EXPECT_GT(h.mean_solid_velocity, 0.0);
}

// Regression (sweep case 58 of the stress test, its exact inputs as `gwflow sweep --print-cases`
// gives them, run as the sweep runs its transient sample): 43 mm of 0.62 mm grains in water on a
// rigid bed at 5.6°, from rest. The corrector failed at t = 5.9e-4 s, and the restart's
// IDACalcIC failed at that state too (IDA_LINESEARCH_FAIL), which would end the run there.
// Started afresh one step earlier, it runs to the end. The
// run must complete, through that route (TransientReport::restarts_one_step_back), with the
// inventory exact. Two laws bound what it reaches at 5 s: the grains have settled on the bed
// (their terminal velocity, Ferguson & Church 2004, ~0.05 m/s, hindered by Richardson–Zaki's
// (1 − α0)^4 ≈ 0.23 to ~0.012 m/s, brings the top grains the 22 mm down to the bed's top,
// α0 h / α_max, in about 2 s: the bed cell's αs above 0.6, near α_max), and the water over the bed has spun up
// from rest by at most free acceleration down the slope, g sinθ t = 4.8 m/s, since the laminar
// stress over it (spin-up time h²/ν ~ 1,900 s) only slows it; the surface grains ride in it
// (measured: 4.56 m/s).
TEST(Transient, RestartOneStepBackWhereTheConsistentValuesFail) {
  const Scene s = table1("rigid_bed.toml", 100,
                         {"scene.fluid=water", "scene.slope_deg=5.6252283276022297", "scene.depth=0.043136828192640649",
                          "grains.diameter=0.00061723872099240336", "grains.density=1752.5674712461703",
                          "scene.mean_solid_fraction=0.31032718192513814", "grains.restitution_dry=0.78559878461966459",
                          "grains.friction_angle_deg=22.046815656493038", "wall.friction_angle_deg=22.046815656493038",
                          "scene.channel_width=0.020209940539839388"});
  TransientProblem tp(s, grid_of(s));
  Vector y = tp.state_at_rest(tp.rest_temperature());
  TransientOptions o = sweep_transient_options();
  const TransientReport r = integrate_transient(tp, y, o);
  std::printf("  %ld steps, %ld restarts (%ld one step back), t = %.4g s: %s\n", r.steps, r.restarts,
              r.restarts_one_step_back, r.end_time, r.message.c_str());
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_GE(r.restarts_one_step_back, 1);  // the class is still exercised
  const TransientHistory h = history_of(tp, r.end_time, y.data());
  EXPECT_NEAR(h.solid_volume, s.mean_solid_fraction * s.depth, 1e-12 * s.depth);
  EXPECT_GT(tp.solid_fractions(y.data()).front(), 0.6);
  EXPECT_GT(h.surface_velocity, 0.0);
  EXPECT_LT(h.surface_velocity, s.gravity * std::sin(s.slope) * r.end_time);
}

// Regression (sweep case 3 of the stress test): a dry column from rest, α0 = 0.641 near α_max,
// below yield, compacts and leaves a plug sliding on a shear band whose Θ is ~0. With face means
// for the advected Θ the band exported more fluctuation energy than it held: ln Θ ran to −600 and
// IDA stopped at t = 0.035 s (IDA_REP_RES_ERR). Upwind face values keep Θ at or above the floor
// source's Θ_min = 1e-10 g ds (up to the tolerance).
TEST(Transient, DryPlugOverAShearBandKeepsItsTemperaturePositive) {
  const Scene s = table1("erodible_bed.toml", 100,
                         {"scene.fluid=none", "scene.slope_deg=20.0605", "scene.depth=0.164325", "grains.diameter=0.0010591",
                          "grains.density=2195.68", "scene.mean_solid_fraction=0.641425", "grains.restitution_dry=0.64047",
                          "grains.friction_angle_deg=37.7892", "scene.channel_width=0.0807029"});
  TransientProblem tp(s, grid_of(s));
  Vector y = tp.state_at_rest(1e-4 * s.gravity * s.grains.diameter);
  TransientOptions o;
  o.until = 0.06;
  o.output_interval = 0.01;
  double log_theta_min = INFINITY;
  o.on_output = [&](double, const double* yy) {
    for (int i = 0; i < tp.grid().cells(); ++i) log_theta_min = std::min(log_theta_min, yy[tp.index_log_theta(i)]);
  };
  const TransientReport r = integrate_transient(tp, y, o);
  std::printf("  %ld steps; min ln Θ %.2f (floor ln Θ_min = %.2f)\n", r.steps, log_theta_min,
              std::log(1e-10 * s.gravity * s.grains.diameter));
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_GT(log_theta_min, std::log(1e-10 * s.gravity * s.grains.diameter) - 1.0);
  const TransientHistory h = history_of(tp, r.end_time, y.data());
  EXPECT_NEAR(h.solid_volume, s.mean_solid_fraction * s.depth, 1e-12 * s.depth);
}


// A cell the grains have left sits a little below αs = 0 (inside the tolerance on V), its buoyant
// weight w < 0 and its pressure p ≪ |w| (the closures see the floored αs). The face pressures
// P_below − P_above = w, P_below P_above = p² were formed as w/2 + √(w²/4 + p²), which cancels
// to 0 there and made P_above = p²/0 infinite: IDA's corrector iterates were refused and its step
// fell to 5e-14 s (sweep case 69's dry column from rest at t = 3.13 s, a cell at αs = −3e-4). The
// residual must be finite at such a state, and continuous as αs crosses 0 (the pair is smooth in
// w: the change from αs = −δ to +δ must be O(δ), here below 1e-9 in every scaled row).
TEST(Transient, ResidualStaysFiniteInACellTheGrainsHaveLeft) {
  const Scene s = table1("erodible_bed.toml", 30, {"scene.fluid=none", "scene.slope_deg=0", "scene.mean_solid_fraction=0.3"});
  TransientProblem tp(s, grid_of(s));
  const double theta_min = 1e-10 * s.gravity * s.grains.diameter;
  const int k = 15;
  auto with_cell_at = [&](double alpha) {
    Vector y = tp.state_at_rest(tp.rest_temperature());
    // The grains the cell gives up go to the cell above it.
    y[tp.index_volume(k + 1)] = y[tp.index_volume(k)] + alpha * tp.grid().widths[k];
    y[tp.index_log_theta(k)] = std::log(theta_min);
    Vector F(tp.size()), yp = Vector::Zero(tp.size());
    EXPECT_TRUE(tp.residual(y.data(), yp.data(), F.data())) << "αs = " << alpha;
    EXPECT_TRUE(F.allFinite()) << "αs = " << alpha;
    return F;
  };
  for (double alpha : {-5e-4, -1e-5}) with_cell_at(alpha);
  const double delta = 1e-12;
  const Vector below = with_cell_at(-delta), above = with_cell_at(delta);
  EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-9);
}


// Sweep case 69 (exact inputs), 17 mm of 5 mm dry grains on an erodible bed at 3.4°, far below
// yield (φ = 24.8°; the steady outcome is static), run from rest as the sweep runs it. The grains
// settle and leave the cell between the bed's top and the dilute grains above it nearly empty.
// There the smooth upwind face value (w_s ~ 1e-5 m/s ≪ numerics.sign_velocity) went on taking
// grains out of that cell: it fell to αs = −1e-3, the refused fraction, at t = 3.16 s, and IDA's
// step to 1e-13 s. With the face value vanishing
// with the giving cell's αs, the run must end at 5 s within the sweep's 20,000 steps (measured:
// 1,456), no cell below αs = −1e-4 at any step (IDA's absolute tolerance on V, 1e-6 h, in one
// cell's αs at N = 100; measured −6.6e-5), the inventory exact, and the column at rest: below
// yield the grains' kinetic energy per area must be below 1e-6 of ρs g sinθ α0 h² (measured
// 1e-7: the surface creeps at 8e-5 m/s under the transient's yield regularisation, Ŝ_r = 0.1 1/s).
TEST(Transient, EmptiedCellStopsGivingGrains) {
  const Scene s = table1("erodible_bed.toml", 100,
                         {"scene.fluid=none", "scene.slope_deg=3.4419390366912563", "scene.depth=0.017381887249916142",
                          "grains.diameter=0.0050691285566249987", "grains.density=1645.3802466831405",
                          "scene.mean_solid_fraction=0.27232775774670748", "grains.restitution_dry=0.74592073726764818",
                          "grains.friction_angle_deg=24.788712433964672", "scene.channel_width=0.033544183637883189"});
  TransientProblem tp(s, grid_of(s));
  Vector y = tp.state_at_rest(tp.rest_temperature());
  TransientOptions o = sweep_transient_options();
  double alpha_low = INFINITY;
  o.on_step = [&](double, const double* yy) {
    for (double a : tp.solid_fractions(yy)) alpha_low = std::min(alpha_low, a);
    return true;
  };
  const TransientReport r = integrate_transient(tp, y, o);
  const TransientHistory h = history_of(tp, r.end_time, y.data());
  const double drop = s.grains.density * s.gravity * std::sin(s.slope) * s.mean_solid_fraction * s.depth * s.depth;
  std::printf("  %ld steps, t = %.4g s, lowest αs %.3e, kinetic energy %.3e J/m² (%.2e of ρs g sinθ α0 h²), surface u_s %.3e m/s\n",
              r.steps, r.end_time, alpha_low, h.kinetic_energy, h.kinetic_energy / drop, h.surface_velocity);
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_GT(alpha_low, -1e-4);
  EXPECT_NEAR(h.solid_volume, s.mean_solid_fraction * s.depth, 1e-12 * s.depth);
  EXPECT_LT(h.kinetic_energy, 1e-6 * drop);
}

}  // namespace
}  // namespace gwflow
