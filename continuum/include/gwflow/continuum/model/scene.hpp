#pragma once
// A scene: the validated parameters of one case and the list of terms it needs, decided once
// (DESIGN.md). Angles are in radians here; degrees exist only in the case file.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gwflow/continuum/closures/conductivity.hpp"
#include "gwflow/continuum/closures/dissipation.hpp"
#include "gwflow/continuum/closures/drag.hpp"
#include "gwflow/continuum/closures/fluid_fluctuation.hpp"
#include "gwflow/continuum/closures/frictional_stress.hpp"
#include "gwflow/continuum/closures/radial_distribution.hpp"
#include "gwflow/continuum/closures/restitution.hpp"
#include "gwflow/continuum/closures/viscosity.hpp"
#include "gwflow/continuum/model/constants.hpp"

namespace gwflow {

enum class BedType { erodible, rigid };
// What the column is: a chute (a bed below, a free water surface above, driven by gravity along
// the slope), or plane shear (two Johnson–Jackson walls moving at ∓U/2, no slope; docs/model.md,
// "Plane shear").
enum class SceneKind { chute, plane_shear };
enum class FluidType { water, none };
enum class GridKind { uniform, bed_refined };

struct GrainProperties {
  double diameter;           // ds [m]
  double density;            // ρs [kg/m³]
  double restitution_dry;    // e_d
  double friction_angle;     // φ [rad]
  double sidewall_friction;  // μw
  double contact_friction = 0.0;  // μ, grain–grain sliding friction (closures.frictional_restitution)
};

struct FluidProperties {
  double density;    // ρf [kg/m³]
  double viscosity;  // μf [Pa s]
};

struct WallProperties {
  double specularity;     // ψ
  double restitution;     // e_w
  double friction_angle;  // φ_w [rad]
};

// How the normal momentum of the grains takes the granular pressure: `full`, ∂p_s/∂z as Eq. 4
// has it; `alpha_only`, (∂p_s/∂αs)|_Θ ∂αs/∂z, the pPrime term that is all twoPhaseEulerFoam
// applies (it drops (∂p_s/∂Θ) ∂Θ/∂z = (p_s^c/Θ) ∂Θ/∂z).
enum class PressureGradientModel { full, alpha_only };
enum class WallModel { johnson_jackson, openfoam };  // closures/wall.hpp
// A closure set selected as a whole: `paper` (each closure by its own key) or `openfoam`, the
// models gwflow foam writes for twoPhaseEulerFoam, term by term (docs/validation.md, "OpenFOAM twin").
enum class ClosurePreset { paper, openfoam };

struct ClosureChoice {
  ClosurePreset preset = ClosurePreset::paper;
  closures::DragModel drag = closures::DragModel::paper;
  closures::RestitutionModel restitution = closures::RestitutionModel::stokes;
  closures::FrictionalStressModel frictional_stress = closures::FrictionalStressModel::paper;
  closures::FluidFluctuationModel fluid_fluctuation = closures::FluidFluctuationModel::koch_sangani;
  closures::ViscosityModel viscosity = closures::ViscosityModel::lun;
  closures::ConductivityModel conductivity = closures::ConductivityModel::lun;
  closures::RadialDistribution radial_distribution{};  // R of every kinetic-theory closure
  closures::DissipationModel dissipation = closures::DissipationModel::lun;
  double correlation_constant = 0.5;  // c of jenkins_extended's L/ds
  closures::FrictionalRestitutionModel frictional_restitution = closures::FrictionalRestitutionModel::none;
  PressureGradientModel pressure_gradient = PressureGradientModel::full;
  WallModel wall = WallModel::johnson_jackson;
  double residual_alpha = 0.0;  // OpenFOAM's kinetic-theory residualAlpha (floors αs², αs in Eq. 12's sinks)
};

// `closures.preset = "openfoam"`: the models gwflow foam selects in twoPhaseEulerFoam (v1912),
// each in OpenFOAM's form — Lun pressure and Carnahan–Starling R (the paper's own), Gidaspow
// viscosity and conductivity, JohnsonJackson friction, constant e, GidaspowErgunWenYu drag,
// J1 − J2, the pPrime normal balance, OpenFOAM's Johnson–Jackson wall conditions and its
// residualAlpha 1e-4. The parser also removes the sidewall term (the twin has none).
inline ClosureChoice openfoam_closures() {
  ClosureChoice c;
  c.preset = ClosurePreset::openfoam;
  c.drag = closures::DragModel::gidaspow_ergun_wen_yu;
  c.restitution = closures::RestitutionModel::constant;
  c.frictional_stress = closures::FrictionalStressModel::johnson_jackson;
  c.fluid_fluctuation = closures::FluidFluctuationModel::gidaspow;
  c.viscosity = closures::ViscosityModel::gidaspow;
  c.conductivity = closures::ConductivityModel::gidaspow;
  c.pressure_gradient = PressureGradientModel::alpha_only;
  c.wall = WallModel::openfoam;
  c.residual_alpha = 1e-4;
  return c;
}

struct Numerics {
  int cells = 200;
  GridKind grid = GridKind::uniform;
  double bed_refinement = 4.0;               // top-cell / bed-cell size ratio for bed_refined
  double strain_rate_regularisation = 1e-3;  // Ŝ_r of the Coulomb yield stress [1/s]
  double sign_velocity = 1e-4;               // width of the smooth sign(u) of wall friction [m/s]
  double restitution_clip_width = 0.02;      // width of the C¹ clip of Eq. 11 (units of e)
  // Half-width in αs of the C¹ switch between the drag's branches at αs = 0.2 (Eq. 6). Sharp, the
  // discrete problem has no solution when a cell's αs falls on the jump (the erodible case with
  // closures.preset = openfoam at N = 100 has one); the width's effect is tested.
  double drag_switch_width = 1e-3;
  // Relative half-width of the C¹ switch of Eq. 7 at Re = 1000, where K jumps by 0.4 % (0: sharp);
  // closures/drag.hpp says what the sharp one does.
  double reynolds_switch_width = 0.01;
  double tolerance = 1e-10;                  // Newton: max scaled residual
  int max_iterations = 200;                  // Newton iterations per solve
  bool continuation = true;                  // reach the scene from an easy one (docs/solver.md)
  bool grid_sequencing = true;               // cold starts: solve on a coarse grid first, then refine
  bool transient_start = true;               // cold path's last start: the transient column from rest (docs/solver.md)
  long column_steps = 160000;                // … its IDA steps in all: the first 40,000, then resumed to this
  bool depth_start = true;                   // … and after it: a column 20 ds deep continued in depth
  bool coarse_start = true;                  // … and after it: the scene on N/2 cells, carried to N
  bool front_following_start = true;         // … and last (wet): the viscosity path on a grid following αs's jumps
  int front_following_legs = 500;            // … its legs of continuation steps, each followed by a regrid
  // … its second path, where the viscosity path fails on lighter grains: from grains this dense
  // [kg/m³] down to the scene's (0: none)
  double front_following_grain_density = 2650.0;
};

// `gwflow run` (the transient column) and `gwflow stability`.
struct TransientSettings {
  double until = 10.0;                      // end time [s]
  double output_interval = 0.1;             // profiles and history every … [s]
  double tolerance = 1e-6;                  // IDA's relative tolerance (absolute: × each unknown's scale)
  double steady_tolerance = 0.0;            // stop once max |∂y/∂t| √(h/g) / scale < this; 0: never
  double initial_temperature = NAN;         // Θ of the column at rest [m²/s²]; NaN: 1e-4 g ds
  double strain_rate_regularisation = 0.1;  // Ŝ_r of Eq. 18 in the transient and stability runs [1/s]
  std::string changes;                      // "T: key=value; …" parameter changes during the run
};

// `gwflow run` on the (x, z) model (continuum/plane2d/; [domain] in a case file, docs/plane2d.md).
// The (x, z) model's face values of the downslope advective fluxes (plane2d/reconstruction.hpp):
// each column's own value (first order), or a van Albada-limited linear reconstruction from the
// columns either side (second order where the fields are smooth).
enum class DownslopeScheme { upwind, van_albada };

// How each Newton step's linear system is solved (plane2d/integrate.hpp): GMRES on the Jacobian's
// exact action (matrix-free), preconditioned by ILU(0) of the kept coloured Jacobian, one block per
// rank; or MUMPS's LU of the kept Jacobian.
enum class PlaneLinearSolver { krylov, direct };
// How TS picks the next step from the error estimates: its basic controller (the last step's
// error) or Söderlind's H211PI digital filter (the last two steps' errors: a smoother sequence).
enum class PlaneStepController { basic, h211pi };

struct DomainSettings {
  bool plane2d = false;              // false: the 1D depth column
  double length = 0.0;               // L, the periodic box's length along the slope [m]
  int cells_x = 0;                   // Nx, columns along x
  bool start_from_steady = false;    // the steady 1D solution in every column, else the column at rest
  double perturbation = 0.0;         // A: each column's grain inventory × (1 + A sin(2π m x/L))
  int perturbation_wavelengths = 1;  // m
  DownslopeScheme scheme = DownslopeScheme::van_albada;
  PlaneLinearSolver linear_solver = PlaneLinearSolver::krylov;
  PlaneStepController step_controller = PlaneStepController::basic;
  bool walls = false;                // domain.boundary_x = "walls": a closed box, else periodic
  // domain.top = "free_surface": the water's surface moves (a linear free surface at the lid's
  // height, docs/plane2d.md "The free surface"), else the fixed lid.
  bool free_surface = false;
  // domain.initial = "column": a granular column against the left wall at the start (a collapse):
  // αs = column_solid_fraction below column_height in the columns whose centres lie within
  // column_length of x = 0, no grains elsewhere, everything at rest.
  bool start_from_column = false;
  double column_length = 0.0, column_height = 0.0, column_solid_fraction = 0.0;  // [m], [m], αs
};

// Weights that the continuation moves from 0 (easy scene) to 1 (the scene as given).
struct Homotopy {
  double restitution_weight = 1.0;  // e = (1−w) e_d + w e_model(Θ)
  double drag_weight = 1.0;         // K = (1−w) K_blended + w K_model
  double yield_weight = 1.0;        // the Coulomb yield stress (Eq. 18) and wall friction scaled by w
};

// Plane shear: the walls' speed and what holds the gap (scene.kind = plane_shear).
struct PlaneShear {
  double wall_speed = 0.0;       // U [m/s]: the lower wall moves at −U/2, the upper at +U/2
  bool pressure_control = false; // false: the gap and the inventory α0 h are fixed; true: P at the upper wall is
  double normal_stress = 0.0;    // σ_n [Pa], the granular pressure the upper wall holds (pressure control)
};

struct Scene {
  std::string name;
  SceneKind kind = SceneKind::chute;
  PlaneShear shear{};
  BedType bed = BedType::erodible;
  FluidType fluid = FluidType::water;
  double slope = 0.0;                // θ [rad]
  double depth = 0.0;                // h [m], the water depth (domain height)
  double channel_width = INFINITY;   // W [m]; ∞ removes the sidewall term
  double mean_solid_fraction = 0.0;  // α0: ∫₀ʰ αs dz = α0 h
  double gravity = kStandardGravity; // g [m/s²]
  GrainProperties grains{};
  FluidProperties fluid_properties{};
  closures::FrictionalParams friction{};
  WallProperties wall{};
  ClosureChoice closures{};
  Numerics numerics{};
  Homotopy homotopy{};
  TransientSettings transient{};
  DomainSettings domain{};

  bool has_fluid() const { return fluid == FluidType::water; }
  bool is_plane_shear() const { return kind == SceneKind::plane_shear; }
  // The walls' velocities along x: the bed at rest under a chute; ∓U/2 in plane shear.
  double lower_wall_velocity() const { return is_plane_shear() ? -0.5 * shear.wall_speed : 0.0; }
  double upper_wall_velocity() const { return 0.5 * shear.wall_speed; }
  // The acceleration that scales the rows (stresses by ρs a ds, Θ by a ds): g, or where a plane
  // shear has no gravity, ds (U/h)², Bagnold's — the same groups with ds γ̇ for √(g ds).
  double acceleration_scale() const {
    if (gravity > 0.0 || !is_plane_shear()) return gravity;
    const double rate = shear.wall_speed / depth;
    return grains.diameter * rate * rate;
  }
  // The velocity that scales a column's unknowns: √(g h) under a chute, the walls' U in plane shear.
  double velocity_scale() const { return is_plane_shear() ? shear.wall_speed : std::sqrt(gravity * depth); }
  // The g of Eq. 19's Fr = η ρs g ds: a material constant, fitted under the lab's gravity. A chute
  // takes its own g (the paper's); plane shear, whatever its body force, the standard gravity, so
  // that its grains are the chute's grains.
  double frictional_gravity() const { return is_plane_shear() ? kStandardGravity : gravity; }
  bool has_sidewall() const {
    return std::isfinite(channel_width) && grains.sidewall_friction > 0.0;
  }
  // 2 μw / W of Eq. 4 [1/m]; 0 when the scene has no sidewall.
  double sidewall_coefficient() const {
    return has_sidewall() ? 2.0 * grains.sidewall_friction / channel_width : 0.0;
  }
  // The dry restitution that enters Eq. 11: e_d, or e_eff of frictional grains.
  double restitution_dry() const {
    return closures::effective_restitution(closures.frictional_restitution, grains.restitution_dry, grains.contact_friction);
  }
  // The largest solid fraction the granular pressure admits: α_max of Eq. 19, or α_c where R diverges first.
  double packing_limit() const {
    return closures.radial_distribution.diverges() ? std::min(friction.alpha_max, closures.radial_distribution.random_close_packing)
                                                   : friction.alpha_max;
  }
  // Buoyant weight per unit volume of grains, normal to the bed [N/m³]: (ρs − ρf) g cos θ.
  double normal_buoyant_weight() const {
    return (grains.density - (has_fluid() ? fluid_properties.density : 0.0)) * gravity * std::cos(slope);
  }
};

// The terms a scene assembles, decided once from the scene.
struct Terms {
  bool fluid_phase;        // fluid x-momentum (Eq. 3); false for a dry scene
  bool drag;               // Eqs. 5–7
  bool fluid_fluctuation;  // Γ of Eq. 12
  bool stokes_restitution; // e depends on St: Eq. 11 or the experiments' fit (else e = e_d)
  bool sidewall;           // sidewall friction of Eq. 4
  bool wall_conditions;    // Johnson–Jackson at a rigid bed (Eqs. 20–21)
  // OpenFOAM's bulk viscosity in the normal stress and in Θ's production, where a column moves
  // normal to the bed (the openfoam preset; the paper's Eq. 15 has none)
  bool bulk_viscosity;
  static Terms of(const Scene& s) {
    const bool wet = s.has_fluid();
    return Terms{wet, wet, wet,
                 wet && s.closures.restitution != closures::RestitutionModel::constant,
                 s.has_sidewall(), s.bed == BedType::rigid, s.closures.preset == ClosurePreset::openfoam};
  }
};

}  // namespace gwflow
