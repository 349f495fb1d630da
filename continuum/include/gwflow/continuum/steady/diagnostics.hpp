#pragma once
// What a steady solution says in the paper's terms: its summary, its depth-integrated budgets,
// the shape of its solid-fraction profile, and whether a dry column can stand at all.
#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "gwflow/continuum/steady/problem.hpp"

namespace gwflow {

// Plane shear's own diagnostics: the walls' stresses and slips, and the bulk — the cells more than
// 2 ds from either wall — in the homogeneous-shear scalings the DEM plane-shear series reports
// (its shear rate the least-squares slope of u_s there, its p the walls' normal stress).
struct PlaneShearSummary {
  double shear_stress;            // τ at the lower wall, grains + water [Pa]
  double upper_shear_stress;      // … at the upper wall (τ at the lower to the solver's tolerance) [Pa]
  double normal_stress;           // P_N, the grains' normal stress at the upper wall [Pa]
  double lower_normal_stress;     // P_0 [Pa] (P_N plus the weight under normal gravity)
  double lower_wall_slip, upper_wall_slip;  // u_s − the wall's velocity at each wall [m/s]
  double bulk_solid_fraction, bulk_granular_temperature, bulk_shear_rate;  // αs, Θ [m²/s²], γ̇ [1/s]
  double scaled_pressure;         // P_N / (ρs ds² γ̇²)
  double stress_ratio;            // τ / P_N
  double scaled_temperature;      // Θ / (ds γ̇)²
  int bulk_cells;                 // cells in the bulk (0: the gap is under 4 ds; the bulk values are NaN)
};

// Diagnostics of a solution, in the paper's terms.
struct SteadySummary {
  double mean_solid_fraction;        // Σ αs Δz / h
  double surface_solid_velocity;     // u_s of the top-most cell with αs ≥ 0.01 [m/s]
  double max_granular_temperature;   // [m²/s²]
  double granular_surface_height;    // h_s: where αs falls through 0.01 [m]
  double half_concentration_height;  // where αs falls through half its bed value [m]
  double flowing_layer_thickness;    // h_s − (lowest z where u_s ≥ 1% of its maximum) [m]
  double solid_discharge;            // ∫ αs u_s dz per unit width [m²/s]
  double fluid_discharge;            // ∫ αf u_f dz per unit width [m²/s]
  double bed_normal_stress;          // P_0 [Pa]
  double top_granular_pressure;      // P_N [Pa]
  double restitution_clip_fraction;  // share of the depth where Eq. 11 is clipped at 0
  int inverted_layers;               // dense layers lying on dilute ones (inverted_layers())
  bool jammed;                       // the grains only creep: surface u_s < 100 Ŝ_r h (the regularised
                                     // Coulomb law's creep), i.e. the column has no flowing state
  std::optional<PlaneShearSummary> plane_shear;  // scene.kind = plane_shear only
};

SteadySummary summarize(const SteadyProblem& problem, const Vector& x);

// How many dense layers of a solid-fraction profile (bed upwards) lie on dilute ones: rises of αs
// by more than `contrast` above the lowest value below them since the last layer ended (by a fall
// of as much from its peak). 0 for a column whose αs falls to its surface; kinetic theory's deep
// wet columns form bands (a few mm apart, the same on 100 and 200 cells), and a dense lid on a hot
// dilute layer counts 1.
int inverted_layers(const std::vector<double>& solid_fraction, double contrast = 0.15);

// What a column from rest was doing where it stopped, from (t, mean u_s) samples in time order:
// over the last third of the run, settled (the range within 1 % of the mean), accelerating
// (the second half's mean above the first's by more than 0.3 of the range: a ramp gives 0.5, a
// swing about a steady mean ~0) or unsettled; unjudged when fewer than 4 samples fall there. With the
// window and the numbers the verdict rests on, for a message.
enum class ColumnMotion { unjudged, settled, accelerating, unsettled };
inline const char* to_string(ColumnMotion m) {
  switch (m) {
    case ColumnMotion::settled: return "settled";
    case ColumnMotion::accelerating: return "accelerating";
    case ColumnMotion::unsettled: return "unsettled";
    case ColumnMotion::unjudged: return "";
  }
  return "";
}
inline std::ostream& operator<<(std::ostream& os, ColumnMotion m) { return os << to_string(m); }

struct ColumnVerdict {
  ColumnMotion verdict = ColumnMotion::unjudged;
  double window_start = NAN, window_end = NAN;  // [s]
  double lowest = NAN, highest = NAN, first = NAN, last = NAN;  // mean u_s in the window [m/s]
};
ColumnVerdict column_verdict(const std::vector<std::pair<double, double>>& mean_velocity_in_time);

// Whether a dry column can stand at rest on its slope: at rest Θ = 0, so the grains carry the
// weight by the frictional pressure alone, and the largest shear stress they can hold is
// p_s^f sin φ (Eq. 18 in simple shear: μs^f Ŝ = p_s^f sin φ) inside, p_s^f tan φ_w at a rigid bed
// (Eq. 20). In a uniform column τ/p_s = tan θ at every depth (the sidewall term, ∝ p_s, adds
// resistance that vanishes at the free surface, where the column yields first), so it stands iff
// tan θ ≤ sin φ, and tan θ ≤ tan φ_w on a rigid bed. Schaeffer's viscosity (johnson_jackson_schaeffer)
// has the same yield; μ(I)'s is μ_s = tan φ. A wet column has no such state in the model: the
// grains settle below a layer of clear water whose shear the bed's surface (p_s → 0) cannot hold.
// False for a wet scene, for a frictional model with no yield stress (Johnson–Jackson's is a
// viscosity), and on a rigid bed with OpenFOAM's wall condition (no friction term). Sweeps use it
// to tell a scene below yield from a numerical failure.
bool dry_column_stands(const Scene& scene);

// Depth-integrated budgets of a solution, per unit bed area, each term from the same discrete
// operators the residual uses (for conservation checks and reports). In plane shear the upper
// wall's stresses and flux close them: Σ sources − bed stress + top stress = 0 for each phase.
struct SteadyBudgets {
  double solid_gravity;        // Σ αs ρs g sinθ Δz [Pa]
  double fluid_gravity;        // Σ αf ρf g sinθ Δz [Pa]
  double drag_on_solid;        // Σ K (uf − us) Δz [Pa]
  double sidewall;             // Σ (2μw/W) p_s sign(us) Δz [Pa]
  double solid_bed_stress;     // τ_s at z = 0 [Pa]
  double fluid_bed_stress;     // αf μf duf/dz at z = 0 [Pa]
  double theta_production;     // Σ μs^c (dus/dz)² (faces) [W/m²]
  double theta_dissipation;    // Σ αs ρs J_s Δz [W/m²]
  double theta_fluid;          // Σ Γ Δz [W/m²]
  double theta_bed_flux;       // flux of fluctuation energy from the bed into the flow [W/m²]
  // Plane shear's upper wall (0 under a chute's water surface): the stresses there, which the
  // wall exerts on each phase [Pa], and the flux of fluctuation energy from it into the flow [W/m²].
  double solid_top_stress = 0.0, fluid_top_stress = 0.0, theta_top_flux = 0.0;
  double solid_fraction_integral;  // Σ αs Δz [m]
  double pressure_drop;            // P_0 − P_N [Pa]
};
SteadyBudgets budgets(const SteadyProblem& problem, const Vector& x);

// The fluxes on each of the N + 1 faces as the residual's cells take them (upward: stresses
// μ du/dz, conduction κ dΘ/dz): the bed's half cell at face 0; at face N nothing under a chute's
// water surface, plane shear's upper wall's half cell. `production_length[f]` is the depth the
// face's shear production stands for (the half cells whole, an interior face its centres' spacing).
struct SteadyFaceFluxes {
  std::vector<FaceFlux<double>> flux;
  std::vector<double> production_length;
};
SteadyFaceFluxes steady_face_fluxes(const SteadyProblem& problem, const Vector& x,
                                    const std::vector<CellState<double>>& cells);

// The worst of the three budgets (solid and fluid x-momentum over the gravity drive, fluctuation
// energy over production + dissipation) as a fraction; closed means below kBudgetTolerance. The
// energy budget's denominator is floored at what the converged residual can leave unbalanced
// (numerics.tolerance × the Θ rows' scale ρs g √(g ds), over h) / kBudgetTolerance, so that
// "closed" reads: to 1e-6 relative, or to the solver's tolerance absolute. Without the floor a
// column whose Θ all but vanishes (a dry column creeping under a frictional viscosity, production
// ~1e-10 W/m²) would be called unbalanced for the solver's round-off.
inline constexpr double kBudgetTolerance = 1e-6;
double budget_residual(const SteadyProblem& problem, const Vector& x);

}  // namespace gwflow
