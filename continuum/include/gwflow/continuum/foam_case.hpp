#pragma once
// The OpenFOAM twin of a gwflow case (issue 7): a twoPhaseEulerFoam (v1912) case of the same depth
// column, its run to a steady state, and its fields read back as profiles.
//
// The column: one cell down the slope (cyclic), one across (empty), N cells over the depth
// (uniform), gravity tilted by the slope, g = g (sin θ, 0, −cos θ). With tilted gravity a plain
// cyclic p_rgh leaves the mixture no net downslope drive (p_rgh = p − ρ g·x is not periodic);
// a fixedJump on the cyclic with J(z) = −ρ_mix(z) g_x L_x restores it. OpenFOAM cannot update J
// itself, so the run goes in chunks and J is reset from the current αs between them (exact once
// αs is steady).
//
// Closures: kineticTheory with granularPressure Lun, radial CarnahanStarling, viscosity and
// conductivity Gidaspow, frictional JohnsonJackson with Fr = η ρs g ds and the case's γ1, γ2,
// α_min, α_max, φ, constant e = e_d, drag GidaspowErgunWenYu. At a rigid bed
// JohnsonJacksonParticleSlip and JohnsonJacksonParticleTheta with ψ and e_w; at an erodible bed
// no slip for both phases; a slip lid at the top. No sidewall friction (Eq. 4): OpenFOAM has none.
// gwflow's twin of these equations is closures.preset = "openfoam" (scene.hpp, closures/): the
// same models in OpenFOAM's forms, OpenFOAM's pPrime normal balance and its wall conditions.
#include <string>
#include <vector>

#include "gwflow/continuum/model/scene.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow {

struct FoamOptions {
  int cells = 62;
  double time_step = 2e-4;      // [s] fixed (the stable step shrinks with the cell size)
  double chunk = 0.5;           // [s] between resets of the p_rgh jump
  double until = 60.0;          // [s] at most
  double steady_tolerance = 1e-3;  // stop once max |Δu_s| over a chunk < this × max |u_s|
  double write_interval = 0.02;  // [s] the box's fields are written every … (its run goes in one piece to `until`)
};

// Writes the case under `dir` (system/, constant/, 0/). Throws CaseError for a scene the twin
// cannot represent: a dry one (twoPhaseEulerFoam needs its second phase; not done yet).
void write_foam_case(const Scene& scene, const std::string& dir, const FoamOptions& options);

// The internal field of a volScalarField or volVectorField file (components in order).
std::vector<std::vector<double>> read_foam_field(const std::string& path);

// The p_rgh jump from the current αs: J_i = −(ρs αs,i + ρf (1 − αs,i)) g_x L_x.
std::vector<double> pressure_jump(const Scene& scene, const std::vector<double>& solid_fraction);
// Replaces the jump of the inlet patch in a p_rgh file written by OpenFOAM (the field is kept).
void update_pressure_jump(const std::string& path, const std::vector<double>& jump);

// The fields of time directory `time_dir` as the steady profiles.csv columns (alpha_s, u_s, u_f,
// theta, p_s — p_s is left out: OpenFOAM does not write it).
Profiles foam_profiles(const Scene& scene, const std::string& time_dir, int cells);

// The twin of an (x, z) box (docs/plane2d.md, "OpenFOAM's twin of the collapse"): a closed tank of
// the box's Nx × N uniform cells — free-slip, adiabatic walls at both ends, the bed below as the
// column's, the slip lid above — started from `solid_fraction` (the box's own initial αs, one per
// cell, x fastest: PlaneProblem::initial_state's) at rest, run in one piece to options.until with
// its fields written every options.write_interval. Throws CaseError for a box the twin cannot be:
// periodic, under a free surface, dry, or on a graded grid.
void write_foam_box_case(const Scene& scene, const std::vector<double>& solid_fraction, const std::string& dir,
                         const FoamOptions& options);

// One written time of the box's twin, as the box's bed.csv has it: each column's grain inventory
// Σ αs Δz [m] and the bed cell's fluid pressure less its hydrostatic part, relative to the last
// column's (the far wall's) [Pa].
struct FoamBoxFrame {
  std::vector<double> inventory, bed_excess_pressure;
};
FoamBoxFrame read_foam_box(const Scene& scene, const std::string& time_dir);

}  // namespace gwflow
