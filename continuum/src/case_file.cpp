#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/numerics/grid.hpp"

#include <fmt/core.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gwflow {
namespace {

constexpr double kInf = INFINITY;


}  // namespace

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = {
      text_key("scene.name", false, "", {}, "case name; default: the file name without .toml"),
      text_key("scene.kind", false, "\"chute\"", {"chute", "plane_shear"}, "a chute (bed below, water surface above, gravity along the slope) | plane shear between two Johnson–Jackson walls moving at ∓U/2 (the [shear] keys; docs/model.md, \"Plane shear\")"),
      KeySpec{"scene.bed", KeySpec::text, true, "", 0, 0, false, false, {"erodible", "rigid"}, "bed type: no slip (erodible) or Johnson–Jackson walls (rigid, Eqs. 20–21); plane shear's walls are rigid", "scene.kind = chute"},
      text_key("scene.fluid", true, "", {"water", "none"}, "`none` is a dry scene: no fluid equation, drag, buoyancy; e = e_d"),
      number_key("scene.slope_deg", true, "", 0, false, 90, true, "θ, bed inclination [°] (0: a column at rest, for gwflow run)", "scene.kind = chute"),
      number_key("scene.depth", true, "", 0, true, kInf, true, "h, flow (water) depth = domain height [m]; plane shear: the gap between the walls"),
      number_key("scene.channel_width", true, "", 0, true, kInf, false, "W, channel width for sidewall friction [m]; inf removes the term", "scene.kind = chute"),
      number_key("scene.mean_solid_fraction", true, "", 0, true, 1, true, "α0: ∫₀ʰ αs dz = α0 h (Table 1)", "shear.control = volume"),
      number_key("scene.gravity", false, "9.81", 0, true, kInf, true, "g [m/s²] (a chute's; plane shear takes shear.normal_gravity)"),
      number_key("shear.wall_speed", true, "", 0, true, kInf, true, "plane shear: U; the lower wall moves at −U/2, the upper at +U/2 along x [m/s]", "scene.kind = plane_shear"),
      text_key("shear.control", false, "\"volume\"", {"volume", "pressure"}, "plane shear: the gap and the inventory α0 h fixed | the upper wall holds the granular pressure shear.normal_stress (steady solve only)"),
      number_key("shear.normal_stress", true, "", 0, true, kInf, true, "plane shear: σ_n, the granular pressure at the upper wall [Pa] (pressure control)", "shear.control = pressure"),
      number_key("shear.normal_gravity", false, "0", 0, false, kInf, true, "plane shear: gravity towards the lower wall [m/s²]; 0: none (Eq. 19's Fr keeps the standard g)"),
      number_key("grains.diameter", true, "", 0, true, kInf, true, "ds [m]"),
      number_key("grains.density", true, "", 0, true, kInf, true, "ρs [kg/m³]"),
      number_key("grains.restitution_dry", true, "", 0, false, 1, false, "e_d, dry restitution coefficient (Eq. 11)"),
      number_key("grains.friction_angle_deg", true, "", 0, true, 90, true, "φ, internal friction angle [°] (Eq. 18)"),
      number_key("grains.contact_friction", true, "", 0, false, kInf, true, "μ, grain–grain sliding friction coefficient (effective restitution of frictional grains)", "closures.frictional_restitution = chialvo_sundaresan"),
      number_key("grains.sidewall_friction", true, "", 0, false, kInf, true, "μw, grain–sidewall friction coefficient (Eq. 4)", "scene.kind = chute"),
      number_key("fluid.density", true, "", 0, true, kInf, true, "ρf [kg/m³]", "scene.fluid = water"),
      number_key("fluid.viscosity", true, "", 0, true, kInf, true, "μf [Pa s]", "scene.fluid = water"),
      number_key("friction.alpha_min", true, "", 0, true, 1, true, "α_min, loose packing (Eq. 19)"),
      number_key("friction.alpha_max", true, "", 0, true, 1, true, "α_max, close packing (Eq. 19)"),
      number_key("friction.coefficient", true, "", 0, false, kInf, true, "η of Eq. 19 (not (1+e)/2)"),
      number_key("friction.exponent_1", true, "", 1, false, kInf, true, "γ1 of Eq. 19 (≥ 1 keeps p_s^f continuous at α_min)"),
      number_key("friction.exponent_2", true, "", 0, true, kInf, true, "γ2 of Eq. 19"),
      number_key("friction.alpha_delta_min", false, "0.05", 0, true, 1, true, "johnson_jackson, johnson_jackson_schaeffer, mu_i: floor of α_max − αs (OpenFOAM alphaDeltaMin)"),
      number_key("friction.mu_i_increase", false, "0.26", 0, true, kInf, true, "mu_i: Δμ = μ_2 − μ_s of μ(I), μ_s = tan φ (Jop et al. 2006's glass beads: 0.26)"),
      number_key("friction.mu_i_reference", false, "0.279", 0, true, kInf, true, "mu_i: I_0 of μ(I) (Jop et al. 2006: 0.279)"),
      text_key("closures.dilatancy", false, "none", {"none", "pailha_pouliquen"}, "mu_i: none | the dilatancy angle tan ψ = K (αs − α_c/(1 + b I)) added to μ(I) (Pailha & Pouliquen 2009; SedFoam's MuIdila)"),
      number_key("friction.dilatancy_coefficient", true, "", 0, true, kInf, true, "K of the dilatancy angle tan ψ = K (αs − α_eq(I))", "closures.dilatancy = pailha_pouliquen"),
      number_key("friction.dilatancy_packing", true, "", 0, true, 1, true, "α_c, the steady-state packing α_eq at I → 0", "closures.dilatancy = pailha_pouliquen"),
      number_key("friction.dilatancy_rate", false, "0.31", 0, false, kInf, true, "b of α_eq = α_c/(1 + b I) (SedFoam's MuIdila: 0.31)"),
      number_key("wall.specularity", true, "", 0, false, 1, false, "ψ, wall roughness / specularity (Eqs. 20–21)", "scene.bed = rigid"),
      number_key("wall.restitution", true, "", 0, false, 1, false, "e_w, particle–wall restitution (Eq. 21)", "scene.bed = rigid"),
      number_key("wall.friction_angle_deg", false, "", 0, false, 90, true, "φ_w, wall friction angle [°]; default φ (the paper's tan φ in Eq. 20)"),
      text_key("closures.preset", false, "paper", {"paper", "openfoam"}, "closure set: each closure by its key below | twoPhaseEulerFoam's, term by term, as gwflow foam writes them (sets every key below; of closures.frictional_stress it takes johnson_jackson, its default, or johnson_jackson_schaeffer; docs/validation.md)"),
      text_key("closures.drag", false, "paper", {"paper", "gidaspow1994", "blended", "gidaspow_ergun_wen_yu"}, "Eq. 6: as printed | textbook Gidaspow | paper's branches blended smoothly at αs = 0.2 | OpenFOAM's GidaspowErgunWenYu"),
      text_key("closures.restitution", false, "stokes", {"stokes", "constant", "legendre"},
               "Eq. 11 e(St) clipped to [0, e_d] | e = e_d | the experiments' e_d exp(−35/St_c), St_c = 4√π St"),
      text_key("closures.frictional_restitution", false, "none", {"none", "chialvo_sundaresan"}, "the e_d that enters Eq. 11: the grains' | e_d − (3/2) μ exp(−3μ) of frictional grains (Chialvo & Sundaresan 2013)"),
      text_key("closures.radial_distribution", false, "carnahan_starling", {"carnahan_starling", "torquato", "chialvo_sundaresan"}, "R of Eqs. 10, 13, 14, 16, 20, 21: the paper's | Torquato 1995, divergent at α_c | Chialvo & Sundaresan 2013, divergent at α_c"),
      number_key("closures.random_close_packing", false, "0.64", 0, true, 1, true, "α_c, where torquato's and chialvo_sundaresan's R diverge"),
      text_key("closures.dissipation", false, "lun", {"lun", "jenkins_extended"}, "collisional dissipation: Eq. 14 | divided by the correlation length L/ds of extended kinetic theory (Jenkins 2007)"),
      number_key("closures.correlation_constant", false, "0.5", 0, true, kInf, true, "jenkins_extended: c of L/ds = c [2J/(15(1−e))]^½ ds γ̇/Θ^½"),
      text_key("closures.frictional_stress", false, "paper", {"paper", "johnson_jackson", "johnson_jackson_schaeffer", "mu_i", "none"}, "Eqs. 18–19 | OpenFOAM's JohnsonJackson (μ = 0.5 s · p_f sin φ) | OpenFOAM's JohnsonJacksonSchaeffer (μ = p_f sin φ/Ŝ) | JohnsonJackson's p_f with μ(I) (Jop et al. 2006) | none (kinetic theory alone)"),
      text_key("closures.fluid_fluctuation", false, "koch_sangani", {"koch_sangani", "paper_printed", "gidaspow"}, "Γ of Eq. 14 with √(πΘ) | as printed (√π Θ) | OpenFOAM's J1 − J2 (Gidaspow 1994)"),
      text_key("closures.viscosity", false, "lun", {"lun", "gidaspow"}, "μs^c: Eq. 16 (Lun et al. 1984) | OpenFOAM's Gidaspow"),
      text_key("closures.conductivity", false, "lun", {"lun", "gidaspow"}, "κs: Eq. 13 (Lun et al. 1984) | OpenFOAM's Gidaspow"),
      text_key("closures.granular_pressure_gradient", false, "full", {"full", "alpha_only"}, "normal balance: ∂p_s/∂z (Eq. 4) | (∂p_s/∂αs) ∂αs/∂z only (OpenFOAM's pPrime; no ∂Θ/∂z part)"),
      text_key("closures.wall", false, "johnson_jackson", {"johnson_jackson", "openfoam"}, "rigid bed: Eqs. 20–21 | OpenFOAM's JohnsonJacksonParticleSlip/Theta as coded (no ρs in the Θ flux, no p_s^f tan φ_w)"),
      number_key("closures.residual_alpha", false, "0", 0, false, 1, true, "floor of αs² in the dissipation and of αs in J2 (OpenFOAM's residualAlpha)"),
      KeySpec{"numerics.cells", KeySpec::integer, false, "200", 4, 1e6, false, false, {}, "N, cells over the depth", ""},
      text_key("numerics.grid", false, "uniform", {"uniform", "bed_refined"}, "cell sizes: uniform, or growing geometrically from the bed"),
      number_key("numerics.bed_refinement", false, "4", 1, false, 1e3, false, "bed_refined: top-cell / bed-cell size ratio"),
      number_key("numerics.strain_rate_regularisation", false, "1e-3", 0, true, kInf, true, "Ŝ_r: Ŝ → √(Ŝ² + Ŝ_r²) in Eq. 18 [1/s]"),
      number_key("numerics.sign_velocity", false, "1e-4", 0, true, kInf, true, "width of the smooth sign(u) of wall friction [m/s]"),
      number_key("numerics.restitution_clip_width", false, "0.02", 0, false, 1, true, "width of the C¹ clip of Eq. 11 (units of e)"),
      number_key("numerics.drag_switch_width", false, "1e-3", 0, false, 0.1, true, "half-width in αs of the C¹ switch between the drag's branches at αs = 0.2 (0: sharp)"),
      number_key("numerics.reynolds_switch_width", false, "0.01", 0, false, 0.5, true, "relative half-width of the C¹ switch of Eq. 7 at Re = 1000, where the drag jumps by 0.4 % (0: sharp)"),
      number_key("numerics.tolerance", false, "1e-10", 0, true, 1, true, "Newton: max scaled residual"),
      KeySpec{"numerics.max_iterations", KeySpec::integer, false, "200", 1, 1e6, false, false, {}, "Newton iterations per solve", ""},
      KeySpec{"numerics.continuation", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "cold starts follow the homotopy from the easy scene", ""},
      number_key("transient.until", false, "10", 0, true, kInf, false, "gwflow run: end time [s]"),
      number_key("transient.output_interval", false, "0.1", 0, true, kInf, false, "gwflow run: profiles and history every … [s]"),
      number_key("transient.tolerance", false, "1e-6", 0, true, 1, true, "gwflow run: IDA's relative tolerance (absolute: × h, √(g h), 1 for V, velocities, ln Θ)"),
      number_key("transient.steady_tolerance", false, "0", 0, false, 1, true, "gwflow run: stop once max |∂y/∂t|·√(h/g)/scale < this; 0 runs to `until`"),
      number_key("transient.initial_temperature", false, "", 0, true, kInf, false, "gwflow run: Θ of the column at rest [m²/s²]; default 1e-4 g ds"),
      number_key("transient.strain_rate_regularisation", false, "0.1", 0, true, kInf, true, "gwflow run / stability: Ŝ_r of Eq. 18 [1/s] (the steady default 1e-3 makes IDA's steps tiny; docs/stability.md)"),
      text_key("domain.model", false, "column", {"column", "plane2d"}, "gwflow run: the 1D depth column | the (x, z) model on PETSc, periodic or between walls along x, under a lid or a free surface (docs/plane2d.md)"),
      number_key("domain.length", true, "", 0, true, kInf, true, "plane2d: L, the box's length along the slope [m]", "domain.model = plane2d"),
      KeySpec{"domain.cells_x", KeySpec::integer, true, "", 3, 1e5, false, false, {}, "plane2d: Nx, columns along x", "domain.model = plane2d"},
      text_key("domain.boundary_x", false, "periodic", {"periodic", "walls"},
               "plane2d: the box's ends along x: periodic | two free-slip walls (a closed box under the lid)"),
      text_key("domain.top", false, "lid", {"lid", "free_surface"},
               "plane2d: the box's top: a fixed lid | the water's free surface, linearised at the lid's height (wet, periodic boxes)"),
      text_key("domain.initial", false, "rest", {"rest", "steady", "column"},
               "plane2d: every column at rest | the steady 1D solution in every column | a granular column against the left wall (a collapse)"),
      number_key("domain.column_length", true, "", 0, true, kInf, true, "plane2d: the granular column's length from the left wall [m]", "domain.initial = column"),
      number_key("domain.column_height", true, "", 0, true, kInf, true, "plane2d: the granular column's height [m], below the lid", "domain.initial = column"),
      number_key("domain.column_solid_fraction", true, "", 0, true, 1, true, "plane2d: αs in the granular column, below the packing limit", "domain.initial = column"),
      number_key("domain.perturbation", false, "0", 0, false, 1, true, "plane2d: A, each column's grain inventory × (1 + A sin(2π m x/L)) at the start"),
      integer_key("domain.perturbation_wavelengths", "1", 1, 1e5, "plane2d: m, the perturbation's wavelengths in the box"),
      text_key("domain.downslope_scheme", false, "van_albada", {"van_albada", "upwind"},
               "plane2d: the downslope fluxes' face values: van Albada-limited linear reconstruction (second order) | the upwind column's (first order)"),
      text_key("domain.linear_solver", false, "krylov", {"krylov", "direct"},
               "plane2d: each Newton step's linear solve: GMRES on the Jacobian's exact action, preconditioned by ILU(0) of the kept Jacobian, "
               "a block per rank | MUMPS's LU of the kept Jacobian (docs/plane2d.md, \"The method\")"),
      text_key("domain.step_controller", false, "basic", {"basic", "h211pi"},
               "plane2d: how TS picks its next step: from the last step's error | from the last two steps' (Söderlind's H211PI filter: "
               "fewer rejected steps; docs/plane2d.md, \"The method\")"),
      text_key("transient.changes", false, "", {}, "gwflow run: parameter changes during the run, \"T: key=value; T2: key=value\" (T in s)"),
      KeySpec{"numerics.grid_sequencing", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "cold starts on N ≥ 100: solve on N/2^k ≥ 50 cells first, then refine by warm starts", ""},
      KeySpec{"numerics.transient_start", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "when every easy start fails: run the transient column from rest and solve from where it settles", ""},
      KeySpec{"numerics.column_steps", KeySpec::integer, false, "160000", 1, 1e9, false, false, {}, "the transient start's column from rest: its IDA steps in all (the first 40,000, and where every other start fails, resumed to this)", ""},
      KeySpec{"numerics.depth_start", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "when the transient start fails too (h > 30 ds): solve the column 20 ds deep and continue it in depth", ""},
      KeySpec{"numerics.coarse_start", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "when every other start fails (N ≥ 50): solve the scene on N/2 cells and carry it to N", ""},
      KeySpec{"numerics.front_following_start", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "wet scenes, when every other start fails: the water's viscosity from 100× on a grid whose cells follow αs's jumps; the answer is on that grid", ""},
      KeySpec{"numerics.front_following_legs", KeySpec::integer, false, "500", 1, 1e6, false, false, {}, "the front-following start: its legs of 20 continuation steps, each followed by a regrid", ""},
      number_key("numerics.front_following_grain_density", false, "2650", 0, false, kInf, true, "the front-following start's second path, where its viscosity path fails on grains lighter than this: from grains this dense [kg/m³] down to the scene's, at the water's viscosity (0: none)"),
  };
  return schema;
}

namespace {
Scene scene_from_table(const toml::table& root, const std::string& source);
}  // namespace

Scene parse_case(const std::string& toml_text, const std::string& source, const std::vector<std::string>& overrides) {
  return CaseDocument::parse(toml_text, source, overrides).scene();
}

CaseDocument::CaseDocument(toml::table root, std::string source)
    : root_(std::move(root)), source_(std::move(source)), scene_(scene_from_table(root_, source_)) {}

CaseDocument CaseDocument::read(const std::string& path, const std::vector<std::string>& overrides) {
  return parse(read_case_text(path), path, overrides);
}

CaseDocument CaseDocument::parse(const std::string& toml_text, const std::string& source,
                                 const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(toml_text, source);
  for (const auto& o : overrides) apply_override(root, o);
  return CaseDocument(std::move(root), source);
}

Scene CaseDocument::with(const std::vector<std::string>& more_overrides) const {
  toml::table root = root_;
  for (const auto& o : more_overrides) apply_override(root, o);
  return scene_from_table(root, source_);
}

void CaseDocument::apply(const std::vector<std::string>& more_overrides) {
  toml::table root = root_;
  for (const auto& o : more_overrides) apply_override(root, o);
  scene_ = scene_from_table(root, source_);
  root_ = std::move(root);
}

namespace {
Scene scene_from_table(const toml::table& root, const std::string& source) {
  SchemaReader in(root, source, case_schema());
  in.check_unknown_keys();

  Scene s;
  s.name = in.text("scene.name");
  if (s.name.empty()) s.name = case_stem(source);
  s.kind = in.text("scene.kind") == "plane_shear" ? SceneKind::plane_shear : SceneKind::chute;
  s.fluid = in.text("scene.fluid") == "water" ? FluidType::water : FluidType::none;
  s.depth = in.number("scene.depth");
  s.channel_width = in.number("scene.channel_width");
  if (s.is_plane_shear()) {
    // Two Johnson–Jackson walls, no slope, no sidewalls; the body force normal to the walls.
    for (const char* key : {"scene.bed", "scene.slope_deg", "scene.gravity", "scene.channel_width", "grains.sidewall_friction"})
      if (root.at_path(key))
        throw CaseError(fmt::format("{}: '{}' is a chute's key; scene.kind = \"plane_shear\" has two rigid walls, no slope "
                                    "and no sidewalls, and takes its gravity from 'shear.normal_gravity'", source, key));
    s.bed = BedType::rigid;
    s.slope = 0.0;
    s.channel_width = INFINITY;
    s.gravity = in.number("shear.normal_gravity");
    s.shear.wall_speed = in.number("shear.wall_speed");
    s.shear.pressure_control = in.text("shear.control") == "pressure";
    if (s.shear.pressure_control) {
      if (root.at_path("scene.mean_solid_fraction"))
        throw CaseError(fmt::format("{}: 'scene.mean_solid_fraction' is not a key of a pressure-controlled plane shear "
                                    "('shear.control' = \"pressure\"): the inventory is what 'shear.normal_stress' packs", source));
      s.shear.normal_stress = in.number("shear.normal_stress");
      s.mean_solid_fraction = NAN;
    } else {
      s.mean_solid_fraction = in.number("scene.mean_solid_fraction");
    }
  } else {
    for (const char* key : {"shear.wall_speed", "shear.control", "shear.normal_stress", "shear.normal_gravity"})
      if (root.at_path(key))
        throw CaseError(fmt::format("{}: '{}' is a key of scene.kind = \"plane_shear\", not of a chute", source, key));
    s.bed = in.text("scene.bed") == "rigid" ? BedType::rigid : BedType::erodible;
    s.slope = degrees_to_radians(in.number("scene.slope_deg"));
    s.mean_solid_fraction = in.number("scene.mean_solid_fraction");
    s.gravity = in.number("scene.gravity");
  }
  s.grains.diameter = in.number("grains.diameter");
  // The model is a continuum over the depth: a column thinner than one grain has no cells a grain
  // fits in (and at h ~ 1e-300 m its scales √(g h) underflow). Table 1's columns are 8 and 17 grains deep.
  if (!(s.depth > s.grains.diameter))
    throw CaseError(fmt::format("{}: 'scene.depth' = {:g} m must exceed 'grains.diameter' = {:g} m: the model is a continuum over "
                                "the depth, which a column thinner than one grain is not", source, s.depth, s.grains.diameter));
  s.grains.density = in.number("grains.density");
  s.grains.restitution_dry = in.number("grains.restitution_dry");
  s.grains.friction_angle = degrees_to_radians(in.number("grains.friction_angle_deg"));
  s.grains.sidewall_friction = s.is_plane_shear() ? 0.0 : in.number("grains.sidewall_friction");
  if (s.has_fluid()) {
    s.fluid_properties.density = in.number("fluid.density");
    s.fluid_properties.viscosity = in.number("fluid.viscosity");
    if (!(s.fluid_properties.density < s.grains.density))
      throw CaseError(fmt::format("{}: 'fluid.density' = {} must be below 'grains.density' = {} (grains that float "
                                  "have no bed)", source, s.fluid_properties.density, s.grains.density));
  }
  s.friction.alpha_min = in.number("friction.alpha_min");
  s.friction.alpha_max = in.number("friction.alpha_max");
  s.friction.coefficient = in.number("friction.coefficient");
  s.friction.exponent_1 = in.number("friction.exponent_1");
  s.friction.exponent_2 = in.number("friction.exponent_2");
  s.friction.alpha_delta_min = in.number("friction.alpha_delta_min");
  s.friction.friction_angle = s.grains.friction_angle;
  s.friction.mu_i_increase = in.number("friction.mu_i_increase");
  s.friction.mu_i_reference = in.number("friction.mu_i_reference");
  s.friction.grain_density = s.grains.density;
  s.friction.grain_diameter = s.grains.diameter;
  if (!(s.friction.alpha_min < s.friction.alpha_max))
    throw CaseError(fmt::format("{}: 'friction.alpha_min' = {} must be below 'friction.alpha_max' = {}", source,
                                s.friction.alpha_min, s.friction.alpha_max));
  if (!std::isnan(s.mean_solid_fraction) && !(s.mean_solid_fraction < s.friction.alpha_max))
    throw CaseError(fmt::format("{}: 'scene.mean_solid_fraction' = {} must be below 'friction.alpha_max' = {} "
                                "(the grains must fit in the column)", source, s.mean_solid_fraction, s.friction.alpha_max));
  if (s.bed == BedType::rigid) {
    s.wall.specularity = in.number("wall.specularity");
    s.wall.restitution = in.number("wall.restitution");
    // Plane shear has no scene.bed to make them required: its walls need them all the same.
    for (const auto& [key, value] : {std::pair{"wall.specularity", s.wall.specularity}, std::pair{"wall.restitution", s.wall.restitution}})
      if (std::isnan(value))
        throw CaseError(fmt::format("{}: missing key '{}', required for plane shear's Johnson–Jackson walls (Eqs. 20–21)", source, key));
  }
  const double wall_angle = in.number("wall.friction_angle_deg");
  s.wall.friction_angle = std::isnan(wall_angle) ? s.grains.friction_angle : degrees_to_radians(wall_angle);

  using namespace closures;
  if (in.text("closures.preset") == "openfoam") {
    for (const char* key : {"closures.drag", "closures.restitution",
                            "closures.fluid_fluctuation", "closures.viscosity", "closures.conductivity",
                            "closures.granular_pressure_gradient", "closures.wall", "closures.residual_alpha",
                            "closures.frictional_restitution", "closures.radial_distribution", "closures.random_close_packing",
                            "closures.dissipation", "closures.correlation_constant", "closures.dilatancy"})
      if (root.at_path(key))
        throw CaseError(fmt::format("{}: 'closures.preset' = \"openfoam\" sets '{}' itself; remove one of the two",
                                    source, key));
    s.closures = openfoam_closures();
    // OpenFOAM has two of the frictional models: JohnsonJackson (the preset's) and
    // JohnsonJacksonSchaeffer.
    if (root.at_path("closures.frictional_stress")) {
      const std::string frictional = in.text("closures.frictional_stress");
      if (frictional == "johnson_jackson_schaeffer") s.closures.frictional_stress = FrictionalStressModel::johnson_jackson_schaeffer;
      else if (frictional != "johnson_jackson")
        throw CaseError(fmt::format("{}: 'closures.preset' = \"openfoam\" takes 'closures.frictional_stress' = \"johnson_jackson\" "
                                    "or \"johnson_jackson_schaeffer\" (OpenFOAM's), not \"{}\"", source, frictional));
    }
    // The twin is a one-cell-wide column with empty sides: no sidewall friction.
    s.channel_width = INFINITY;
  } else {
    const std::string drag = in.text("closures.drag");
    s.closures.drag = drag == "paper"          ? DragModel::paper
                      : drag == "gidaspow1994" ? DragModel::gidaspow1994
                      : drag == "blended"      ? DragModel::blended
                                               : DragModel::gidaspow_ergun_wen_yu;
    const std::string restitution = in.text("closures.restitution");
    s.closures.restitution = restitution == "stokes"     ? RestitutionModel::stokes
                             : restitution == "legendre" ? RestitutionModel::legendre
                                                         : RestitutionModel::constant;
    const std::string frictional = in.text("closures.frictional_stress");
    s.closures.frictional_stress = frictional == "paper"                       ? FrictionalStressModel::paper
                                   : frictional == "johnson_jackson"           ? FrictionalStressModel::johnson_jackson
                                   : frictional == "johnson_jackson_schaeffer" ? FrictionalStressModel::johnson_jackson_schaeffer
                                   : frictional == "mu_i"                      ? FrictionalStressModel::mu_i
                                                                               : FrictionalStressModel::none;
    if (in.text("closures.frictional_restitution") == "chialvo_sundaresan") {
      s.closures.frictional_restitution = FrictionalRestitutionModel::chialvo_sundaresan;
      s.grains.contact_friction = in.number("grains.contact_friction");
      if (!(s.restitution_dry() > 0.0))
        throw CaseError(fmt::format("{}: 'grains.restitution_dry' = {} with 'grains.contact_friction' = {} gives an effective "
                                    "restitution e_d − (3/2) μ exp(−3μ) = {:.4g} ≤ 0 ('closures.frictional_restitution')",
                                    source, s.grains.restitution_dry, s.grains.contact_friction, s.restitution_dry()));
    }
    if (in.text("closures.dilatancy") == "pailha_pouliquen") {
      if (s.closures.frictional_stress != FrictionalStressModel::mu_i)
        throw CaseError(fmt::format("{}: 'closures.dilatancy' = \"pailha_pouliquen\" adds to μ(I)'s friction: it needs "
                                    "'closures.frictional_stress' = \"mu_i\", not \"{}\"", source, frictional));
      s.friction.dilatancy = true;
      s.friction.dilatancy_coefficient = in.number("friction.dilatancy_coefficient");
      s.friction.dilatancy_packing = in.number("friction.dilatancy_packing");
      s.friction.dilatancy_rate = in.number("friction.dilatancy_rate");
    }
    const std::string radial = in.text("closures.radial_distribution");
    s.closures.radial_distribution.model = radial == "torquato"             ? RadialDistributionModel::torquato
                                           : radial == "chialvo_sundaresan" ? RadialDistributionModel::chialvo_sundaresan
                                                                            : RadialDistributionModel::carnahan_starling;
    s.closures.radial_distribution.random_close_packing = in.number("closures.random_close_packing");
    const double ac = s.closures.radial_distribution.random_close_packing;
    if (s.closures.radial_distribution.diverges()) {
      if (s.closures.radial_distribution.model == RadialDistributionModel::torquato && !(ac > kTorquatoFreezing))
        throw CaseError(fmt::format("{}: 'closures.random_close_packing' = {} must be above Torquato's freezing point {} "
                                    "('closures.radial_distribution' = \"torquato\")", source, ac, kTorquatoFreezing));
      if (!std::isnan(s.mean_solid_fraction) && !(s.mean_solid_fraction < ac))
        throw CaseError(fmt::format("{}: 'scene.mean_solid_fraction' = {} must be below 'closures.random_close_packing' = {}, "
                                    "where R ('closures.radial_distribution' = \"{}\") diverges", source, s.mean_solid_fraction, ac, radial));
      if (!(s.friction.alpha_min < ac))
        throw CaseError(fmt::format("{}: 'friction.alpha_min' = {} must be below 'closures.random_close_packing' = {}: the "
                                    "grains could never pack to where Eq. 19's contacts begin", source, s.friction.alpha_min, ac));
    }
    s.closures.dissipation = in.text("closures.dissipation") == "jenkins_extended" ? DissipationModel::jenkins_extended
                                                                                   : DissipationModel::lun;
    s.closures.correlation_constant = in.number("closures.correlation_constant");
    const std::string ff = in.text("closures.fluid_fluctuation");
    s.closures.fluid_fluctuation = ff == "koch_sangani"    ? FluidFluctuationModel::koch_sangani
                                   : ff == "paper_printed" ? FluidFluctuationModel::paper_printed
                                                           : FluidFluctuationModel::gidaspow;
    s.closures.viscosity = in.text("closures.viscosity") == "lun" ? ViscosityModel::lun : ViscosityModel::gidaspow;
    s.closures.conductivity = in.text("closures.conductivity") == "lun" ? ConductivityModel::lun : ConductivityModel::gidaspow;
    s.closures.pressure_gradient = in.text("closures.granular_pressure_gradient") == "full"
                                       ? PressureGradientModel::full : PressureGradientModel::alpha_only;
    s.closures.wall = in.text("closures.wall") == "johnson_jackson" ? WallModel::johnson_jackson : WallModel::openfoam;
    s.closures.residual_alpha = in.number("closures.residual_alpha");
  }

  s.numerics.cells = in.integer("numerics.cells");
  s.numerics.grid = in.text("numerics.grid") == "uniform" ? GridKind::uniform : GridKind::bed_refined;
  s.numerics.bed_refinement = in.number("numerics.bed_refinement");
  s.numerics.strain_rate_regularisation = in.number("numerics.strain_rate_regularisation");
  s.numerics.sign_velocity = in.number("numerics.sign_velocity");
  s.numerics.restitution_clip_width = in.number("numerics.restitution_clip_width");
  s.numerics.drag_switch_width = in.number("numerics.drag_switch_width");
  s.numerics.reynolds_switch_width = in.number("numerics.reynolds_switch_width");
  s.numerics.tolerance = in.number("numerics.tolerance");
  s.numerics.max_iterations = in.integer("numerics.max_iterations");
  s.numerics.continuation = in.boolean("numerics.continuation");
  s.numerics.grid_sequencing = in.boolean("numerics.grid_sequencing");
  s.numerics.transient_start = in.boolean("numerics.transient_start");
  s.numerics.column_steps = in.integer("numerics.column_steps");
  s.numerics.depth_start = in.boolean("numerics.depth_start");
  s.numerics.coarse_start = in.boolean("numerics.coarse_start");
  s.numerics.front_following_start = in.boolean("numerics.front_following_start");
  s.numerics.front_following_legs = in.integer("numerics.front_following_legs");
  s.numerics.front_following_grain_density = in.number("numerics.front_following_grain_density");
  s.transient.until = in.number("transient.until");
  s.transient.output_interval = in.number("transient.output_interval");
  s.transient.tolerance = in.number("transient.tolerance");
  s.transient.steady_tolerance = in.number("transient.steady_tolerance");
  s.transient.initial_temperature = in.number("transient.initial_temperature");
  s.transient.strain_rate_regularisation = in.number("transient.strain_rate_regularisation");
  s.transient.changes = in.text("transient.changes");
  s.domain.plane2d = in.text("domain.model") == "plane2d";
  if (s.domain.plane2d) {
    s.domain.length = in.number("domain.length");
    s.domain.cells_x = in.integer("domain.cells_x");
    s.domain.walls = in.text("domain.boundary_x") == "walls";
    s.domain.start_from_steady = in.text("domain.initial") == "steady";
    s.domain.start_from_column = in.text("domain.initial") == "column";
    if (s.domain.start_from_column) {
      s.domain.column_length = in.number("domain.column_length");
      s.domain.column_height = in.number("domain.column_height");
      s.domain.column_solid_fraction = in.number("domain.column_solid_fraction");
      if (!s.domain.walls)
        throw CaseError(fmt::format("{}: 'domain.initial' = \"column\" stands the column against the left wall: it takes "
                                    "'domain.boundary_x' = \"walls\"", source));
      if (!(s.domain.column_length < s.domain.length) || !(s.domain.column_height < s.depth))
        throw CaseError(fmt::format("{}: the granular column ('domain.column_length' = {:g} m, 'domain.column_height' = {:g} m) "
                                    "must fit in the box ('domain.length' = {:g} m, 'scene.depth' = {:g} m)",
                                    source, s.domain.column_length, s.domain.column_height, s.domain.length, s.depth));
      // A column narrower or lower than two cells is not resolved: its front and its top would
      // each be one cell's step (the depth cell its top lies in, on the case's grid).
      const double dx = s.domain.length / s.domain.cells_x;
      const Grid grid = Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement);
      double dz = grid.widths.back();
      for (int k = 0; k < grid.cells(); ++k)
        if (grid.faces[k + 1] >= s.domain.column_height) {
          dz = grid.widths[k];
          break;
        }
      if (!(s.domain.column_length >= 2.0 * dx) || !(s.domain.column_height >= 2.0 * dz))
        throw CaseError(fmt::format("{}: the grid is too coarse for the granular column: 'domain.column_length' = {:g} m needs "
                                    "'domain.cells_x' ≥ {} (two columns of it), 'domain.column_height' = {:g} m needs 'numerics.cells' ≥ {} "
                                    "(two cells of it on a uniform grid)", source, s.domain.column_length,
                                    static_cast<int>(std::ceil(2.0 * s.domain.length / s.domain.column_length - 1e-9)),
                                    s.domain.column_height, static_cast<int>(std::ceil(2.0 * s.depth / s.domain.column_height - 1e-9))));
      if (!(s.domain.column_solid_fraction < s.packing_limit()))
        throw CaseError(fmt::format("{}: 'domain.column_solid_fraction' = {:g} must lie below the packing limit {:g}", source,
                                    s.domain.column_solid_fraction, s.packing_limit()));
    } else {
      for (const char* key : {"domain.column_length", "domain.column_height", "domain.column_solid_fraction"})
        if (root.at_path(key))
          throw CaseError(fmt::format("{}: '{}' is a key of 'domain.initial' = \"column\"", source, key));
    }
    s.domain.free_surface = in.text("domain.top") == "free_surface";
    if (s.domain.free_surface && s.domain.walls)
      throw CaseError(fmt::format("{}: 'domain.top' = \"free_surface\" takes a periodic box ('domain.boundary_x' = \"periodic\"); "
                                  "between walls the box has the lid", source));
    if (s.domain.free_surface && !s.has_fluid())
      throw CaseError(fmt::format("{}: 'domain.top' = \"free_surface\" is the water's surface: a dry scene ('scene.fluid' = "
                                  "\"none\") has the lid", source));
    if (s.domain.walls && s.domain.start_from_steady)
      throw CaseError(fmt::format("{}: 'domain.initial' = \"steady\" takes a periodic box: between walls ('domain.boundary_x' = "
                                  "\"walls\") the chute's steady flow has nowhere to go; start from \"rest\"", source));
    s.domain.perturbation = in.number("domain.perturbation");
    s.domain.perturbation_wavelengths = in.integer("domain.perturbation_wavelengths");
    s.domain.scheme = in.text("domain.downslope_scheme") == "upwind" ? DownslopeScheme::upwind : DownslopeScheme::van_albada;
    s.domain.linear_solver = in.text("domain.linear_solver") == "direct" ? PlaneLinearSolver::direct : PlaneLinearSolver::krylov;
    s.domain.step_controller = in.text("domain.step_controller") == "h211pi" ? PlaneStepController::h211pi : PlaneStepController::basic;
    if (s.domain.scheme == DownslopeScheme::van_albada && s.domain.cells_x < 5)
      throw CaseError(fmt::format("{}: 'domain.downslope_scheme' = \"van_albada\" reads two columns each way and needs 'domain.cells_x' ≥ 5 "
                                  "(got {}); \"upwind\" takes 3", source, s.domain.cells_x));
    if (2 * s.domain.perturbation_wavelengths > s.domain.cells_x)
      throw CaseError(fmt::format("{}: 'domain.perturbation_wavelengths' = {} needs at least {} columns ('domain.cells_x' = {})",
                                  source, s.domain.perturbation_wavelengths, 2 * s.domain.perturbation_wavelengths, s.domain.cells_x));
    if (s.is_plane_shear())
      throw CaseError(fmt::format("{}: 'domain.model' = \"plane2d\" takes a chute; plane shear is a 1D scene", source));
  } else {
    for (const char* key : {"domain.length", "domain.cells_x", "domain.boundary_x", "domain.top", "domain.initial", "domain.perturbation",
                            "domain.column_length", "domain.column_height", "domain.column_solid_fraction",
                            "domain.perturbation_wavelengths", "domain.downslope_scheme", "domain.linear_solver",
                            "domain.step_controller"})
      if (root.at_path(key))
        throw CaseError(fmt::format("{}: '{}' is a key of domain.model = \"plane2d\" (the 1D column has no x)", source, key));
  }
  return s;
}
}  // namespace

std::string case_text_with(const std::string& toml_text, const std::string& source,
                           const std::vector<std::string>& overrides) {
  parse_case(toml_text, source, overrides);  // refuse what parse_case refuses
  toml::table root = toml::parse(toml_text, source);
  for (const auto& o : overrides) apply_override(root, o);
  std::stringstream out;
  out << root << "\n";
  return out.str();
}

Scene load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_case(read_case_text(path), path, overrides);
}

std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& s) {
  using namespace closures;
  auto g = [](double v) { return std::isinf(v) ? std::string("inf") : fmt::format("{}", v); };
  const char* drag[] = {"paper", "gidaspow1994", "blended", "gidaspow_ergun_wen_yu"};
  const char* fluid_fluctuation[] = {"koch_sangani", "paper_printed", "gidaspow"};
  const char* radial[] = {"carnahan_starling", "torquato", "chialvo_sundaresan"};
  const char* frictional[] = {"paper", "johnson_jackson", "johnson_jackson_schaeffer", "mu_i", "none"};
  std::vector<std::pair<std::string, std::string>> out{
      {"scene.name", s.name},
      {"scene.kind", s.is_plane_shear() ? "plane_shear" : "chute"},
      {"scene.bed", s.bed == BedType::rigid ? "rigid" : "erodible"},
      {"scene.fluid", s.has_fluid() ? "water" : "none"},
      {"scene.slope_deg", g(degrees_of(s.slope))},
      {"scene.depth", g(s.depth)},
      {"scene.channel_width", g(s.channel_width)},
      {"scene.mean_solid_fraction", g(s.mean_solid_fraction)},
      {"scene.gravity", g(s.gravity)},
      {"shear.wall_speed", s.is_plane_shear() ? g(s.shear.wall_speed) : ""},
      {"shear.control", s.is_plane_shear() ? (s.shear.pressure_control ? "pressure" : "volume") : ""},
      {"shear.normal_stress", s.is_plane_shear() && s.shear.pressure_control ? g(s.shear.normal_stress) : ""},
      {"shear.normal_gravity", s.is_plane_shear() ? g(s.gravity) : ""},
      {"grains.diameter", g(s.grains.diameter)},
      {"grains.density", g(s.grains.density)},
      {"grains.restitution_dry", g(s.grains.restitution_dry)},
      {"grains.friction_angle_deg", g(degrees_of(s.grains.friction_angle))},
      {"grains.contact_friction", s.closures.frictional_restitution == FrictionalRestitutionModel::chialvo_sundaresan ? g(s.grains.contact_friction) : ""},
      {"grains.sidewall_friction", g(s.grains.sidewall_friction)},
      {"fluid.density", s.has_fluid() ? g(s.fluid_properties.density) : ""},
      {"fluid.viscosity", s.has_fluid() ? g(s.fluid_properties.viscosity) : ""},
      {"friction.alpha_min", g(s.friction.alpha_min)},
      {"friction.alpha_max", g(s.friction.alpha_max)},
      {"friction.coefficient", g(s.friction.coefficient)},
      {"friction.exponent_1", g(s.friction.exponent_1)},
      {"friction.exponent_2", g(s.friction.exponent_2)},
      {"friction.alpha_delta_min", g(s.friction.alpha_delta_min)},
      {"friction.mu_i_increase", g(s.friction.mu_i_increase)},
      {"friction.mu_i_reference", g(s.friction.mu_i_reference)},
      {"wall.specularity", s.bed == BedType::rigid ? g(s.wall.specularity) : ""},
      {"wall.restitution", s.bed == BedType::rigid ? g(s.wall.restitution) : ""},
      {"wall.friction_angle_deg", g(degrees_of(s.wall.friction_angle))},
      {"closures.preset", s.closures.preset == ClosurePreset::openfoam ? "openfoam" : "paper"},
      {"closures.drag", drag[static_cast<int>(s.closures.drag)]},
      {"closures.restitution", s.closures.restitution == RestitutionModel::stokes     ? "stokes"
                               : s.closures.restitution == RestitutionModel::legendre ? "legendre"
                                                                                      : "constant"},
      {"closures.frictional_restitution", s.closures.frictional_restitution == FrictionalRestitutionModel::none ? "none" : "chialvo_sundaresan"},
      {"closures.radial_distribution", radial[static_cast<int>(s.closures.radial_distribution.model)]},
      {"closures.random_close_packing", g(s.closures.radial_distribution.random_close_packing)},
      {"closures.dissipation", s.closures.dissipation == DissipationModel::lun ? "lun" : "jenkins_extended"},
      {"closures.correlation_constant", g(s.closures.correlation_constant)},
      {"closures.frictional_stress", frictional[static_cast<int>(s.closures.frictional_stress)]},
      {"closures.dilatancy", s.friction.dilatancy ? "pailha_pouliquen" : "none"},
      {"friction.dilatancy_coefficient", s.friction.dilatancy ? g(s.friction.dilatancy_coefficient) : ""},
      {"friction.dilatancy_packing", s.friction.dilatancy ? g(s.friction.dilatancy_packing) : ""},
      {"friction.dilatancy_rate", s.friction.dilatancy ? g(s.friction.dilatancy_rate) : ""},
      {"closures.fluid_fluctuation", fluid_fluctuation[static_cast<int>(s.closures.fluid_fluctuation)]},
      {"closures.viscosity", s.closures.viscosity == ViscosityModel::lun ? "lun" : "gidaspow"},
      {"closures.conductivity", s.closures.conductivity == ConductivityModel::lun ? "lun" : "gidaspow"},
      {"closures.granular_pressure_gradient", s.closures.pressure_gradient == PressureGradientModel::full ? "full" : "alpha_only"},
      {"closures.wall", s.closures.wall == WallModel::johnson_jackson ? "johnson_jackson" : "openfoam"},
      {"closures.residual_alpha", g(s.closures.residual_alpha)},
      {"numerics.cells", std::to_string(s.numerics.cells)},
      {"numerics.grid", s.numerics.grid == GridKind::uniform ? "uniform" : "bed_refined"},
      {"numerics.bed_refinement", g(s.numerics.bed_refinement)},
      {"numerics.strain_rate_regularisation", g(s.numerics.strain_rate_regularisation)},
      {"numerics.sign_velocity", g(s.numerics.sign_velocity)},
      {"numerics.restitution_clip_width", g(s.numerics.restitution_clip_width)},
      {"numerics.drag_switch_width", g(s.numerics.drag_switch_width)},
      {"numerics.reynolds_switch_width", g(s.numerics.reynolds_switch_width)},
      {"numerics.tolerance", g(s.numerics.tolerance)},
      {"numerics.max_iterations", std::to_string(s.numerics.max_iterations)},
      {"numerics.continuation", s.numerics.continuation ? "true" : "false"},
      {"numerics.grid_sequencing", s.numerics.grid_sequencing ? "true" : "false"},
      {"numerics.transient_start", s.numerics.transient_start ? "true" : "false"},
      {"numerics.column_steps", std::to_string(s.numerics.column_steps)},
      {"numerics.depth_start", s.numerics.depth_start ? "true" : "false"},
      {"numerics.coarse_start", s.numerics.coarse_start ? "true" : "false"},
      {"numerics.front_following_start", s.numerics.front_following_start ? "true" : "false"},
      {"numerics.front_following_legs", std::to_string(s.numerics.front_following_legs)},
      {"numerics.front_following_grain_density", g(s.numerics.front_following_grain_density)},
      {"transient.until", g(s.transient.until)},
      {"transient.output_interval", g(s.transient.output_interval)},
      {"transient.tolerance", g(s.transient.tolerance)},
      {"transient.steady_tolerance", g(s.transient.steady_tolerance)},
      {"transient.initial_temperature", std::isnan(s.transient.initial_temperature) ? "" : g(s.transient.initial_temperature)},
      {"transient.strain_rate_regularisation", g(s.transient.strain_rate_regularisation)},
      {"transient.changes", s.transient.changes},
  };
  if (s.domain.plane2d)
    for (auto kv : std::vector<std::pair<std::string, std::string>>{
             {"domain.model", "plane2d"},
             {"domain.length", g(s.domain.length)},
             {"domain.cells_x", std::to_string(s.domain.cells_x)},
             {"domain.boundary_x", s.domain.walls ? "walls" : "periodic"},
             {"domain.top", s.domain.free_surface ? "free_surface" : "lid"},
             {"domain.initial", s.domain.start_from_steady ? "steady" : s.domain.start_from_column ? "column" : "rest"},
             {"domain.perturbation", g(s.domain.perturbation)},
             {"domain.perturbation_wavelengths", std::to_string(s.domain.perturbation_wavelengths)},
             {"domain.downslope_scheme", s.domain.scheme == DownslopeScheme::upwind ? "upwind" : "van_albada"},
             {"domain.linear_solver", s.domain.linear_solver == PlaneLinearSolver::direct ? "direct" : "krylov"},
             {"domain.step_controller", s.domain.step_controller == PlaneStepController::h211pi ? "h211pi" : "basic"}})
      out.push_back(std::move(kv));
  if (s.domain.plane2d && s.domain.start_from_column)
    for (auto kv : std::vector<std::pair<std::string, std::string>>{{"domain.column_length", g(s.domain.column_length)},
                                                                   {"domain.column_height", g(s.domain.column_height)},
                                                                   {"domain.column_solid_fraction", g(s.domain.column_solid_fraction)}})
      out.push_back(std::move(kv));
  return out;
}

std::string schema_markdown() { return schema_markdown(case_schema()); }

}  // namespace gwflow
