// Closure values against independent hand calculations (each expected value is worked out in the
// comment beside it from the paper's printed formula or a textbook form), and their limits.
#include <gtest/gtest.h>

#include <cmath>

#include "gwflow/continuum/model/local_physics.hpp"

using namespace gwflow;
using namespace gwflow::closures;

TEST(RadialDistribution, CarnahanStarlingValues) {
  EXPECT_DOUBLE_EQ(radial_distribution_carnahan_starling(0.0), 1.0);  // (2−0)/(2·1)
  EXPECT_DOUBLE_EQ(radial_distribution_carnahan_starling(0.5), 6.0);  // 1.5/(2·0.125)
  EXPECT_TRUE(std::isfinite(radial_distribution_carnahan_starling(0.7)));  // finite at α_max
}

TEST(GranularPressure, LunCollisionalPressure) {
  // αs=0.5, Θ=0.01, η=0.95, ρs=2000: R=6, 0.5·2000·0.01·(1 + 4·0.95·0.5·6) = 10·12.4 = 124 Pa
  EXPECT_NEAR(collisional_pressure(0.5, 0.01, 0.95, 2000.0), 124.0, 1e-12);
  EXPECT_DOUBLE_EQ(collisional_pressure(0.5, 0.0, 0.95, 2000.0), 0.0);  // Θ → 0
  EXPECT_DOUBLE_EQ(collisional_pressure(0.0, 0.01, 0.95, 2000.0), 0.0);  // αs → 0
}

TEST(Restitution, StokesNumberAndClip) {
  RestitutionParams p{0.9, 1540.0, 3.7e-3, 1e-3, 0.02};
  // St = 1540·3.7e-3·√0.01/(18e-3) = 31.6556; e = 0.9 − 2.85/√31.6556 = 0.393456
  EXPECT_NEAR(stokes_number(0.01, p), 1540.0 * 3.7e-3 * 0.1 / 18e-3, 1e-12);
  EXPECT_NEAR(restitution_coefficient(RestitutionModel::stokes, 0.01, p), 0.9 - 2.85 / std::sqrt(31.655555555555555), 1e-12);
  // docs/model.md example: √Θ = 0.01 m/s gives St ≈ 3.2 and e ≈ −0.7 before the clip; clipped to 0.
  EXPECT_NEAR(restitution_stokes_unclipped(1e-4, p), 0.9 - 2.85 / std::sqrt(1540 * 3.7e-3 * 0.01 / 18e-3), 1e-12);
  EXPECT_LT(restitution_stokes_unclipped(1e-4, p), -0.6);
  EXPECT_DOUBLE_EQ(restitution_coefficient(RestitutionModel::stokes, 1e-4, p), 0.0);
  EXPECT_DOUBLE_EQ(restitution_coefficient(RestitutionModel::stokes, 1e-12, p), 0.0);  // Θ → 0
  // Inside the blend the clip is C¹: value and slope match at both ends of the quadratic.
  EXPECT_NEAR(smooth_ramp(0.02, 0.02), 0.02, 1e-15);
  EXPECT_NEAR(smooth_ramp(-0.02, 0.02), 0.0, 1e-15);
  EXPECT_NEAR(smooth_ramp(0.0, 0.02), 0.005, 1e-15);  // (0+w)²/(4w) = w/4
  // Dry scene: no viscosity, e = e_d; constant model: e = e_d.
  RestitutionParams dry = p;
  dry.fluid_viscosity = 0.0;
  EXPECT_DOUBLE_EQ(restitution_coefficient(RestitutionModel::stokes, 1e-4, dry), 0.9);
  EXPECT_DOUBLE_EQ(restitution_coefficient(RestitutionModel::constant, 1e-4, p), 0.9);
}

TEST(KineticTheory, DiluteLimitsAndTheScalingWithTheta) {
  const double rho = 2000, d = 1e-3, eta = 0.95, th = 0.04;
  // αs → 0: R → 1; Eq. 16 → ρs d √Θ 5√π/(96 η(2−η)); Eq. 13 → 75 ρs d √(πΘ)/(48 η(41−33η)).
  EXPECT_NEAR(collisional_viscosity(0.0, th, eta, rho, d), rho * d * 0.2 * 5 * std::sqrt(M_PI) / (96 * eta * (2 - eta)), 1e-15);
  EXPECT_NEAR(fluctuation_conductivity(0.0, th, eta, rho, d),
              75 * rho * d * std::sqrt(M_PI * th) / (48 * eta * (41 - 33 * eta)), 1e-13);
  // Θ → 0: all three vanish; μ, κ ∝ √Θ and J ∝ Θ^{3/2}.
  EXPECT_DOUBLE_EQ(collisional_viscosity(0.5, 0.0, eta, rho, d), 0.0);
  EXPECT_NEAR(collisional_viscosity(0.5, 4 * th, eta, rho, d) / collisional_viscosity(0.5, th, eta, rho, d), 2.0, 1e-12);
  EXPECT_NEAR(fluctuation_conductivity(0.5, 4 * th, eta, rho, d) / fluctuation_conductivity(0.5, th, eta, rho, d), 2.0, 1e-12);
  EXPECT_NEAR(collisional_dissipation(0.5, 4 * th, eta, d) / collisional_dissipation(0.5, th, eta, d), 8.0, 1e-12);
}

TEST(KineticTheory, DissipationEqualsLunsForm) {
  // αs ρs J_s of Eq. 14 equals Lun's 12(1−e²) αs² ρs R Θ^{3/2}/(ds √π) with η = (1+e)/2.
  const double e = 0.7, a = 0.45, th = 0.02, d = 2e-3, rho = 2500;
  const double R = radial_distribution_carnahan_starling(a);
  const double lun = 12 * (1 - e * e) * a * a * rho * R * std::pow(th, 1.5) / (d * std::sqrt(M_PI));
  EXPECT_NEAR(a * rho * collisional_dissipation(a, th, eta_collision(e), d), lun, 1e-10 * lun);
  EXPECT_DOUBLE_EQ(collisional_dissipation(a, th, 1.0, d), 0.0);  // e = 1: elastic, no dissipation
}

TEST(Drag, BranchesAndLimits) {
  DragParams p{1000.0, 1e-3, 6e-3};
  // Slip → 0: K → the Stokes value 18 μf αs/ds² αf^−1.65 (dilute branch).
  const double a = 0.1;
  // (within 1e-6 relative: the slip floor of 1e-12 m/s leaves 0.15 Re^0.687 ≈ 3e-7)
  EXPECT_NEAR(drag_function(DragModel::paper, a, 0.0, p), 18e-3 * a / 36e-6 * std::pow(0.9, -1.65), 1e-6 * 59.5);
  // The printed Ergun branch is the textbook one divided by αf (docs/model.md).
  for (double u : {0.0, 0.01, 0.3}) {
    const double k_paper = drag_function(DragModel::paper, 0.55, u, p);
    const double k_text = drag_function(DragModel::gidaspow1994, 0.55, u, p);
    EXPECT_NEAR(k_paper, k_text / 0.45, 1e-9 * k_paper);
  }
  // Hand value, textbook Ergun at αs=0.55, |ΔU|=0.1: 150·0.3025·1e-3/(0.45·3.6e-5) + 1.75·1000·0.55·0.1/6e-3
  EXPECT_NEAR(drag_function(DragModel::gidaspow1994, 0.55, 0.1, p), 150 * 0.3025e-3 / (0.45 * 3.6e-5) + 1.75 * 55 / 6e-3, 1e-6);
  // Re ≥ 1000: C_D = 0.44 → K = 0.33 ρf αs |ΔU|/ds αf^−1.65 (|ΔU| = 0.2 m/s gives Re = 1200).
  EXPECT_NEAR(drag_function(DragModel::paper, 0.1, 0.2, p), 0.33 * 1000 * 0.1 * 0.2 / 6e-3 * std::pow(0.9, -1.65), 1e-6);
  // The paper's switch jumps at αs = 0.2; the blend is continuous there and the average at 0.2.
  const double below = drag_function(DragModel::paper, 0.2, 0.05, p), above = drag_function(DragModel::paper, 0.2 + 1e-9, 0.05, p);
  EXPECT_GT(above / below, 2.0);
  EXPECT_NEAR(drag_function(DragModel::blended, 0.2, 0.05, p), 0.5 * (below + above), 1e-6 * above);
  // Continuous: over Δαs = 2e-9 it moves by dK/dαs·Δαs ≈ (K_dense − K_dilute)·262.5/π·2e-9 ≈ 4e-4, not by the jump.
  EXPECT_NEAR(drag_function(DragModel::blended, 0.2 + 1e-9, 0.05, p), drag_function(DragModel::blended, 0.2 - 1e-9, 0.05, p), 1e-3);
  EXPECT_DOUBLE_EQ(drag_function(DragModel::paper, 0.0, 0.1, p), 0.0);  // αs → 0
}

// Eq. 6's dilute branch as the paper prints it, K = ¾ C_D ρf αs |ΔU| / ds · αf^−1.65 with Eq. 7's
// C_D(Re_s), Re_s = ρf |ΔU| ds / μf: drag_dilute's K form (18 μf αs / ds² · C_D Re/24 · αf^−1.65)
// must be that to round-off, on both of Eq. 7's branches and at its switch (sharp, as printed).
TEST(Drag, DiluteBranchIsEq6AsPrintedWithEq7sCoefficient) {
  const DragParams p{1000.0, 1e-3, 2e-3};
  for (double re : {1.0, 37.0, 500.0, 999.0, 1000.0, 1500.0}) {
    const double slip = re * p.fluid_viscosity / (p.fluid_density * p.grain_diameter);
    for (double a : {0.01, 0.1, 0.2}) {
      // Re_s recomputed from the slip, as the closure does (Re = 1000 must fall on the same branch).
      const double printed = 0.75 * drag_coefficient_single(particle_reynolds_number(slip, p)) * p.fluid_density * a * slip / p.grain_diameter *
                             std::pow(1.0 - a, -1.65);
      EXPECT_NEAR(drag_function(DragModel::paper, a, slip, p), printed, 1e-12 * printed) << "Re " << re << ", αs " << a;
    }
  }
}

// Eq. 7's two branches miss each other at Re = 1000 (1 + 0.15·1000^0.687 = 18.26 against
// 0.44·1000/24 = 18.33, both by hand): K jumps by 0.39 %. The C¹ switch joins them over
// Re ∈ [1000 (1 − w), 1000 (1 + w)] and leaves Eq. 7 as printed outside; value and slope must
// match each branch at the window's ends (the derivative by a dual number).
TEST(Drag, ReynoldsSwitchJoinsEq7sBranchesC1) {
  using J1 = ceres::Jet<double, 1>;
  const double below = 1.0 + 0.15 * std::pow(1000.0, 0.687), above = 0.44 * 1000.0 / 24.0;
  EXPECT_NEAR(above / below - 1.0, 0.0039, 1e-4);
  EXPECT_DOUBLE_EQ(schiller_naumann_wake(1000.0 - 1e-9, 0.0), 1.0 + 0.15 * std::pow(1000.0 - 1e-9, 0.687));
  EXPECT_DOUBLE_EQ(schiller_naumann_wake(1000.0, 0.0), above);
  const double w = 0.01;
  for (double re : {500.0, 989.9, 1010.1, 3000.0})  // outside the window: as printed
    EXPECT_DOUBLE_EQ(schiller_naumann_wake(re, w), schiller_naumann_wake(re, 0.0)) << re;
  for (double end : {990.0, 1010.0}) {
    const J1 smooth = schiller_naumann_wake(J1(end, 0), w);
    const J1 branch = end < 1000.0 ? J1(1.0) + 0.15 * pow(J1(end, 0), 0.687) : 0.44 / 24.0 * J1(end, 0);
    EXPECT_NEAR(smooth.a, branch.a, 1e-12 * branch.a) << end;
    EXPECT_NEAR(smooth.v[0], branch.v[0], 1e-9 * std::abs(branch.v[0])) << end;
  }
  // Inside, the wake lies between the branches and rises with Re (K does not fall as the slip grows).
  double last = 0.0;
  for (double re = 990.0; re <= 1010.0; re += 0.5) {
    const double k = schiller_naumann_wake(re, w);
    EXPECT_GE(k, std::min(1.0 + 0.15 * std::pow(re, 0.687), 0.44 * re / 24.0) - 1e-12);
    EXPECT_LE(k, std::max(1.0 + 0.15 * std::pow(re, 0.687), 0.44 * re / 24.0) + 1e-12);
    EXPECT_GT(k, last);
    last = k;
  }
  // The drag sees it: with the switch, K is continuous through |ΔU| = 1/6 m/s (Re = 1000 at ds = 6 mm).
  DragParams sharp{1000.0, 1e-3, 6e-3}, smooth{1000.0, 1e-3, 6e-3, w};
  const double u = 1.0 / 6.0;
  EXPECT_GT(drag_function(DragModel::paper, 0.1, u * (1 + 1e-9), sharp) / drag_function(DragModel::paper, 0.1, u * (1 - 1e-9), sharp), 1.0035);
  EXPECT_NEAR(drag_function(DragModel::paper, 0.1, u * (1 + 1e-9), smooth) / drag_function(DragModel::paper, 0.1, u * (1 - 1e-9), smooth), 1.0, 1e-6);
}

TEST(FrictionalStress, PressureAndCoulombLimit) {
  FrictionalParams f{0.5, 0.7, 4e-4, 2.0, 5.0, degrees_to_radians(20.0), 0.05};
  // αs = 0.6: 4e-4·2210·9.81·6e-3·0.1²/0.1⁵ = 0.05203368·1000 = 52.03368 Pa
  EXPECT_NEAR(frictional_pressure(FrictionalStressModel::paper, 0.6, f, 2210, 9.81, 6e-3), 4e-4 * 2210 * 9.81 * 6e-3 * 1e3, 1e-9);
  EXPECT_DOUBLE_EQ(frictional_pressure(FrictionalStressModel::paper, 0.5, f, 2210, 9.81, 6e-3), 0.0);  // at α_min
  EXPECT_DOUBLE_EQ(frictional_pressure(FrictionalStressModel::paper, 0.3, f, 2210, 9.81, 6e-3), 0.0);
  EXPECT_GT(frictional_pressure(FrictionalStressModel::paper, 0.7 - 1e-6, f, 2210, 9.81, 6e-3), 1e20);  // → ∞ at α_max
  // JohnsonJackson floors α_max − αs at alphaDeltaMin.
  EXPECT_NEAR(frictional_pressure(FrictionalStressModel::johnson_jackson, 0.69, f, 2210, 9.81, 6e-3),
              4e-4 * 2210 * 9.81 * 6e-3 * 0.19 * 0.19 / std::pow(0.05, 5), 1e-6);
  // Eq. 18 in simple shear, far above the regularisation: μ^f γ̇ = p^f sin φ (Coulomb).
  const double pf = 100.0, rate = 10.0;
  EXPECT_NEAR(frictional_viscosity(FrictionalStressModel::paper, pf, rate, 0.0, f, 1e-3) * rate, pf * std::sin(f.friction_angle), 1e-6);
  // Below it: a viscous creep with μ = p^f sin φ / Ŝ_r.
  EXPECT_NEAR(frictional_viscosity(FrictionalStressModel::paper, pf, 0.0, 0.0, f, 1e-3), pf * std::sin(f.friction_angle) / 1e-3, 1e-6);
  // OpenFOAM's JohnsonJackson viscosity: 0.5 s · p_f sin φ, whatever the rate.
  EXPECT_NEAR(frictional_viscosity(FrictionalStressModel::johnson_jackson, pf, 123.0, 0.0, f, 1e-3), 0.5 * pf * std::sin(f.friction_angle), 1e-12);
  // Eq. 18 with dilatation ∇·U > 0 raises μ above p sinφ/Ŝ (the bracket's b-terms): hand value.
  const double b = 2.0 * std::pow(std::cos(f.friction_angle), 2) / (2 * rate);
  EXPECT_NEAR(frictional_viscosity(FrictionalStressModel::paper, pf, rate, 2.0, f, 0.0),
              pf / rate * (std::sqrt(std::pow(std::sin(f.friction_angle), 2) + b * b) + b), 1e-12);
}

TEST(FluidFluctuation, KochSanganiAndPrintedForm) {
  FluidFluctuationParams p{1e-3, 6e-3, 2210, 0.0};
  const double a = 0.5, th = 0.01, K = 5000, slip = 0.02;
  const double R = radial_distribution_carnahan_starling(a);
  const double source = 81 * a * 1e-6 * slip * slip / (R * 216e-9 * 2210 * std::sqrt(M_PI * th));
  EXPECT_NEAR(fluid_fluctuation_exchange(FluidFluctuationModel::koch_sangani, a, th, K, slip, p), -3 * K * th + source, 1e-12);
  // Printed: √π Θ instead of √(πΘ): the source differs by the factor 1/√Θ.
  EXPECT_NEAR(fluid_fluctuation_exchange(FluidFluctuationModel::paper_printed, a, th, K, slip, p), -3 * K * th + source / std::sqrt(th), 1e-10);
  // Slip → 0: only the drag damping −3KΘ is left.
  EXPECT_DOUBLE_EQ(fluid_fluctuation_exchange(FluidFluctuationModel::koch_sangani, a, th, K, 0.0, p), -3 * K * th);
}

TEST(Wall, JohnsonJacksonLimits) {
  WallParams w{0.9, 0.7, degrees_to_radians(35.0), 0.7, 1540};
  const double a = 0.4, th = 0.05, R = radial_distribution_carnahan_starling(a);
  // Slip → 0: no collisional shear; the frictional part changes sign through the smooth sign.
  EXPECT_NEAR(wall_shear_stress(a, th, 0.0, 0.0, w, 1e-4), 0.0, 1e-15);
  // Slip → 0: the flux is the wall dissipation only, (π√3/4)(1−e_w²) ρs αs R Θ^{3/2}/α_max, out of the flow.
  EXPECT_NEAR(wall_fluctuation_flux(a, th, 0.0, w), -M_PI * std::sqrt(3.0) / 4 * 0.51 * 1540 * a * R * std::pow(th, 1.5) / 0.7, 1e-9);
  // Hand value of the shear stress at u_w = 1 m/s with p_f = 10 Pa.
  const double tau = M_PI * std::sqrt(3.0) / 6 * 0.9 * 1540 * a * R * std::sqrt(th) / 0.7 + 10 * std::tan(w.friction_angle) / std::sqrt(1 + 1e-8);
  EXPECT_NEAR(wall_shear_stress(a, th, 1.0, 10.0, w, 1e-4), tau, 1e-9 * tau);
}

TEST(SolidFractionInversion, RoundTripsFromDiluteToNearPacking) {
  Scene s;
  s.grains = {6e-3, 2210, 0.9, degrees_to_radians(20), 0.4};
  s.friction = {0.5, 0.7, 4e-4, 2, 5, degrees_to_radians(20), 0.05};
  for (double theta : {1e-9, 1e-4, 1e-1})
    for (double a : {1e-200, 1e-6, 0.1, 0.45, 0.55, 0.62, 0.69, 0.6999}) {
      const double eta = 0.8;
      const double lnp = std::log(granular_pressure(s, a, theta, eta));
      EXPECT_NEAR(solid_fraction_from_log_pressure(s, lnp, theta, eta) / a, 1.0, 1e-10) << "a=" << a << " Θ=" << theta;
    }
}

// closures.preset = "openfoam": each model against its form in OpenFOAM v1912's source, written
// here in OpenFOAM's variables (e, not η = (1+e)/2; g0 for R), so the e ↔ η conversion is checked too.
TEST(OpenFoamClosures, GidaspowViscosityAndConductivity) {
  const double rho = 1540, d = 3.7e-3, th = 0.01, e = 0.9, eta = eta_collision(e), sp = std::sqrt(M_PI);
  // αs → 0, g0 = 1: nu = d √Θ · 10√π/(96 (1+e)); kappa = ρ d √Θ · 25√π/(64 (1+e)).
  EXPECT_NEAR(collisional_viscosity_gidaspow(0.0, th, eta, rho, d), rho * d * 0.1 * 10 * sp / (96 * 1.9), 1e-15);
  EXPECT_NEAR(fluctuation_conductivity_gidaspow(0.0, th, eta, rho, d), rho * d * 0.1 * 25 * sp / (64 * 1.9), 1e-14);
  // αs = 0.5, g0 = 6 (CarnahanStarling: 2 + 3 + 1, OpenFOAM's three-term form).
  const double a = 0.5, g0 = 1 / (1 - a) + 3 * a / (2 * (1 - a) * (1 - a)) + a * a / (2 * std::pow(1 - a, 3));
  EXPECT_DOUBLE_EQ(g0, 6.0);
  const double nu = d * 0.1 * (0.8 * a * a * g0 * (1 + e) / sp + sp / 15 * g0 * (1 + e) * a * a + sp / 6 * a +
                               10 * sp / (96 * (1 + e) * g0));
  const double kappa = rho * d * 0.1 * (2 * a * a * g0 * (1 + e) / sp + 9.0 / 8 * sp * g0 * 0.5 * (1 + e) * a * a +
                                        15.0 / 16 * sp * a + 25 * sp / (64 * (1 + e) * g0));
  EXPECT_NEAR(collisional_viscosity(ViscosityModel::gidaspow, a, th, eta, rho, d), rho * nu, 1e-12 * rho * nu);
  EXPECT_NEAR(fluctuation_conductivity(ConductivityModel::gidaspow, a, th, eta, rho, d), kappa, 1e-12 * kappa);
  // The `lun` selection is Eq. 16 / Eq. 13 unchanged.
  EXPECT_DOUBLE_EQ(collisional_viscosity(ViscosityModel::lun, a, th, eta, rho, d), collisional_viscosity(a, th, eta, rho, d));
}

TEST(OpenFoamClosures, DissipationResidualFloor) {
  const double rho = 1540, d = 3.7e-3, th = 0.01, eta = 0.95;
  // Above the floor (αs² = 0.25 > 1e-4) it is αs ρs J_s; below it (αs = 1e-3, αs² = 1e-6) OpenFOAM's
  // max(αs², 1e-4) makes it 100× the paper's.
  EXPECT_NEAR(collisional_dissipation_rate(0.5, th, eta, rho, d, 1e-4), 0.5 * rho * collisional_dissipation(0.5, th, eta, d),
              1e-12 * 0.5 * rho * collisional_dissipation(0.5, th, eta, d));
  const double paper = 1e-3 * rho * collisional_dissipation(1e-3, th, eta, d);
  EXPECT_NEAR(collisional_dissipation_rate(1e-3, th, eta, rho, d, 1e-4), 100 * paper, 1e-9 * paper);
  EXPECT_DOUBLE_EQ(collisional_dissipation_rate(1e-3, th, eta, rho, d, 0.0), paper);
}

TEST(OpenFoamClosures, GidaspowErgunWenYuDrag) {
  const DragParams p{1000.0, 1e-3, 3.7e-3};
  // αs = 0.1, |ΔU| = 0.01 m/s: Re = 37, αf Re = 33.3; Wen & Yu with αf^−2.65:
  // K = 18·1e-3·0.1/3.7e-3² (1 + 0.15·33.3^0.687) 0.9^−2.65.
  const double Res = 0.9 * 37.0;
  const double K = 18e-3 * 0.1 / (3.7e-3 * 3.7e-3) * (1 + 0.15 * std::pow(Res, 0.687)) * std::pow(0.9, -2.65);
  EXPECT_NEAR(drag_function(DragModel::gidaspow_ergun_wen_yu, 0.1, 0.01, p), K, 1e-9 * K);
  // Dense (αf < 0.8): Ergun as in Gidaspow's book, the `gidaspow1994` branch.
  EXPECT_DOUBLE_EQ(drag_function(DragModel::gidaspow_ergun_wen_yu, 0.5, 0.01, p),
                   drag_function(DragModel::gidaspow1994, 0.5, 0.01, p));
  // K = max(αs, 1e-6) Ki: finite at αs = 0, 1e-6 of the unit-fraction coefficient.
  EXPECT_GT(drag_function(DragModel::gidaspow_ergun_wen_yu, 0.0, 0.01, p), 0.0);
}

TEST(OpenFoamClosures, J1MinusJ2) {
  FluidFluctuationParams p{1e-3, 3.7e-3, 1540, 1e-4};
  const double a = 0.4, th = 0.004, K = 2e4, slip = 0.02;
  // J2 = 0.25 K² d |ΔU|²/(αs ρs √π (√Θ + 1e-3)), applied as J2 Θ/(Θ + 1e-6); J1 = 3K.
  const double j2 = 0.25 * K * K * 3.7e-3 * slip * slip / (a * 1540 * std::sqrt(M_PI) * (std::sqrt(th) + 1e-3));
  EXPECT_NEAR(fluid_fluctuation_exchange(FluidFluctuationModel::gidaspow, a, th, K, slip, p),
              -3 * K * th + j2 * th / (th + 1e-6), 1e-9 * 3 * K * th);
}

TEST(OpenFoamClosures, WallConditionsAsCoded) {
  WallParams w{0.9, 0.7, 35 * M_PI / 180, 0.7, 1540};
  const double a = 0.55, th = 0.01, u = 0.3;
  // The slip condition with μ_total = μ_c and no frictional pressure is Johnson–Jackson's.
  EXPECT_NEAR(wall_shear_stress_openfoam(a, th, u, 1.0, w), wall_shear_stress(a, th, u, 0.0, w, 1e-4), 1e-12);
  EXPECT_NEAR(wall_shear_stress_openfoam(a, th, u, 3.0, w), 3 * wall_shear_stress(a, th, u, 0.0, w, 1e-4), 1e-11);
  // The Θ condition is Eq. 21's flux without ρs (at Θ_cell = Θ_wall): ρs times smaller.
  EXPECT_NEAR(wall_fluctuation_flux(a, th, u, w) / wall_fluctuation_flux_openfoam(a, th, th, u, w), 1540.0, 1e-9);
}
