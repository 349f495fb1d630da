#include "gwflow/io/result_keys.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <set>
#include <sstream>

namespace gwflow {
namespace {

// The keys every continuum file shares, by meaning.
constexpr const char* kCase = "the case's name (scene.name, or the file's stem)";
constexpr const char* kParameters = "every case key as the run read it, as text (the keys table: `gwflow keys`)";
constexpr const char* kWall = "wall-clock time of the command's work [s]";
constexpr const char* kInterrupted = "false, or the signal that stopped the run (\"SIGINT\", \"SIGTERM\")";
constexpr const char* kResumed = "the time the run resumed from (--resume) [s], or null";

std::vector<ResultFile> make_table() {
  return {
      {"solve", "summary.json", "gwflow solve",
       {
           {"case", kCase},
           {"converged", "the solve met its criterion (converged_to says which)"},
           {"converged_to", "\"tolerance\" (the residual norm at or below numerics.tolerance) or \"round-off floor\" (above it, the "
                            "full Newton step below the state's round-off with the residual below √tolerance: a plug's stiff rows); "
                            "null when not converged"},
           {"tolerance", "numerics.tolerance: the scaled residual norm asked for"},
           {"final_residual_norm", "the scaled residual's norm at the end"},
           {"message", "how the solve went, in words (the starts tried, why one failed)"},
           {"mean_solid_fraction", "Σ αs Δz / h over the column"},
           {"surface_solid_velocity_m_s", "u_s of the top-most cell with αs ≥ 0.01"},
           {"max_granular_temperature_m2_s2", "the largest Θ in the column"},
           {"granular_surface_height_m", "h_s: where αs falls through 0.01"},
           {"half_concentration_height_m", "where αs falls through half its bed value"},
           {"flowing_layer_thickness_m", "h_s less the lowest z where u_s reaches 1 % of its maximum"},
           {"solid_discharge_m2_s", "∫ αs u_s dz per unit width"},
           {"fluid_discharge_m2_s", "∫ αf u_f dz per unit width; null for a dry scene"},
           {"bed_normal_stress_Pa", "the grains' normal stress at the bed, P_0"},
           {"top_granular_pressure_Pa", "the grains' normal stress at the top, P_N"},
           {"restitution_clip_depth_fraction", "the share of the depth where Eq. 11's e is clipped at 0"},
           {"jammed", "the grains only creep (surface u_s below 100 Ŝ_r h, the regularised Coulomb law's creep)"},
           {"inverted_layers", "dense layers lying on dilute ones (bands of kinetic theory's deep wet columns)"},
           {"newton_iterations", "Newton iterations of every stage (starts, continuation, grid sequence)"},
           {"continuation_steps", "continuation steps of every stage"},
           {"warm_start", "the solve began from a given state (the Python module's warm start)"},
           {"wall_time_s", kWall},
           {"cells", "cells of the grid the answer lies on"},
           {"grid", "\"scene\" (the case's grid) or \"front_following\" (the front-following start's own: profiles.csv's z are its centres)"},
           {"regrids", "regrids of the front-following start (grid = front_following only)"},
           {"transient_start_column", "where the transient start ran: what its column from rest was doing (accelerating, unsettled, settled)"},
           {"failed_starts[].start", "a start strategy that was tried and failed"},
           {"failed_starts[].why", "why it failed"},
           {"plane_shear.shear_stress_Pa", "plane shear: τ at the lower wall, grains and water"},
           {"plane_shear.upper_shear_stress_Pa", "plane shear: τ at the upper wall (the lower's to the tolerance)"},
           {"plane_shear.normal_stress_Pa", "plane shear: P_N, the grains' normal stress at the upper wall"},
           {"plane_shear.lower_normal_stress_Pa", "plane shear: P_0 (P_N plus the weight under normal gravity)"},
           {"plane_shear.lower_wall_slip_m_s", "plane shear: u_s less the lower wall's velocity there"},
           {"plane_shear.upper_wall_slip_m_s", "plane shear: u_s less the upper wall's velocity there"},
           {"plane_shear.stress_ratio", "plane shear: τ / P_N"},
           {"plane_shear.bulk_cells", "plane shear: cells in the bulk (0: the gap is under 4 d; the bulk values are null)"},
           {"plane_shear.bulk_solid_fraction", "plane shear: the bulk's αs"},
           {"plane_shear.bulk_granular_temperature_m2_s2", "plane shear: the bulk's Θ"},
           {"plane_shear.bulk_shear_rate_1_s", "plane shear: the bulk's γ̇"},
           {"plane_shear.scaled_pressure", "plane shear: P_N / (ρs d² γ̇²)"},
           {"plane_shear.scaled_temperature", "plane shear: Θ / (d γ̇)²"},
           {"grid_check.cells", "--grid-check: the cells of the finer grid (twice the run's)"},
           {"grid_check.converged", "--grid-check: the flow carried to the finer grid"},
           {"grid_check.message", "--grid-check: how it was carried"},
           {"grid_check.wall_time_s", "--grid-check: its wall time [s]"},
           {"grid_check.surface_solid_velocity_m_s", "--grid-check: the surface u_s on the finer grid"},
           {"grid_check.relative_change", "--grid-check: |Δu_s| / u_s from the run's grid to the finer one"},
           {"grid_check.profile_relative_change", "--grid-check: the largest relative RMS change of a profile"},
           {"grid_check.profile_worst_field", "--grid-check: the profile that changed most"},
           {"continuation_singular_points", "--continue: the folds and branch points found on the branch (empty: none), each as below"},
           {"continuation_singular_points[].kind", "--continue: a fold or a branch point on the branch"},
           {"continuation_singular_points[].parameter_before", "--continue: the key's value on the step before it"},
           {"continuation_singular_points[].parameter_after", "--continue: the key's value on the step after it"},
           {"continuation_singular_points[].step", "--continue: the continuation step it lies in"},
           {"uncarried_flow.cells", "a failure: the coarser grid on which a steady flow was found but not carried to the run's"},
           {"uncarried_flow.surface_solid_velocity_m_s", "a failure: that flow's surface u_s"},
           {"uncarried_flow.depth_verdict", "a failure: that flow's depth-only spectrum: stable, unstable, unresolved or error"},
           {"uncarried_flow.depth_unstable_modes", "a failure: its growing depth modes"},
           {"uncarried_flow.depth_max_growth_rate_1_s", "a failure: its leading depth mode's growth rate"},
           {"uncarried_flow.depth_check_growth_rate_1_s", "a failure: the same from ∂F/∂y differenced at 10× the step"},
           {"uncarried_flow.depth_equilibrium_residual", "a failure: the residual of that flow as the spectrum's equilibrium"},
           {"parameters.*", kParameters},
           {"files", "the files this run wrote (its manifest); any other file in the folder is not this run's"},
       }},
      {"run", "summary.json", "gwflow run (a depth column)",
       {
           {"case", kCase},
           {"completed", "reached transient.until or a steady state"},
           {"reached_steady", "the steady criterion (transient.steady_tolerance) was met"},
           {"steady_time_s", "when it was first met, or null"},
           {"end_time_s", "the time the run ended at"},
           {"steps", "IDA's time steps"},
           {"residual_evaluations", "residual evaluations"},
           {"jacobian_evaluations", "Jacobian evaluations"},
           {"nonlinear_iterations", "IDA's Newton iterations"},
           {"error_test_failures", "steps refused by IDA's error test"},
           {"convergence_failures", "steps whose Newton iteration failed"},
           {"restarts", "fresh starts after a corrector failure (the algebraic unknowns re-solved, IDA's history dropped)"},
           {"restarts_one_step_back", "of those, the ones started from the state one step before the last accepted one"},
           {"wall_time_s", kWall},
           {"cells", "cells of the column"},
           {"message", "why the run stopped where it did, in words (empty when it completed)"},
           {"interrupted", kInterrupted},
           {"resumed_from_s", kResumed},
           {"parameters.*", kParameters},
       }},
      {"plane2d", "summary.json", "gwflow run (an (x, z) box)",
       {
           {"case", kCase},
           {"model", "the box in words: periodic or walled, under a lid or a free surface"},
           {"boundary_x", "domain.boundary_x: periodic or walls"},
           {"top", "domain.top: lid or free_surface"},
           {"completed", "reached transient.until"},
           {"end_time_s", "the time the run ended at"},
           {"columns", "columns along x"},
           {"cells", "cells of each column"},
           {"ranks", "MPI ranks the run used"},
           {"steps", "PETSc TS's accepted time steps"},
           {"rejected_steps", "steps TS rejected (error test or a failed Newton solve)"},
           {"nonlinear_iterations", "SNES iterations"},
           {"nonlinear_failures", "SNES solves that failed (each retried on a shorter step)"},
           {"linear_iterations", "KSP iterations (GMRES's; with domain.linear_solver = direct one per Newton iteration)"},
           {"residual_evaluations", "residual evaluations"},
           {"jacobian_evaluations", "Jacobian assemblies"},
           {"wall_time_s", kWall},
           {"cell_steps_per_second", "columns × cells × steps over the wall time"},
           {"solid_volume_m2", "the grains' volume per unit width, at the start and at the end"},
           {"solid_volume_relative_change", "its change over the run, over its start"},
           {"fluid_volume_relative_change", "the water's volume change over the run, over its start"},
           {"inventory_amplitude_m", "half the range of the columns' grain inventories Σ αs Δz, at the start and at the end"},
           {"surface_amplitude_m", "free surface: half the range of η, at the start and at the end"},
           {"solid_discharge_m2_s", "the grains' mean discharge per unit width at the end"},
           {"collapse.front_position_m", "a column collapse: the front at the start and at the end"},
           {"collapse.column_length_m", "a column collapse: domain.column_length"},
           {"collapse.front_definition", "a column collapse: how the front is found, in words"},
           {"perturbation_mode.wavenumber_1_m", "the box's fundamental wavenumber 2π/L, that of the started perturbation"},
           {"perturbation_mode.measured.growth_rate_1_s", "that mode's growth rate as the run measured it (null where not measurable)"},
           {"perturbation_mode.measured.phase_speed_m_s", "its phase speed as measured"},
           {"perturbation_mode.measured.over_s", "the times [s] the measurement spans"},
           {"perturbation_mode.linear_theory.box.growth_rate_1_s", "linear theory: the box's own least damped mode at k"},
           {"perturbation_mode.linear_theory.box.phase_speed_m_s", "… its phase speed"},
           {"perturbation_mode.linear_theory.box_limit.growth_rate_1_s", "linear theory: its limit as Δx → 0 (the wave analysis under the box's top)"},
           {"perturbation_mode.linear_theory.box_limit.phase_speed_m_s", "… its phase speed"},
           {"perturbation_mode.linear_theory.free_surface_full_model.growth_rate_1_s", "linear theory: the full model under a free surface"},
           {"perturbation_mode.linear_theory.free_surface_full_model.phase_speed_m_s", "… its phase speed"},
           {"perturbation_mode.linear_theory.error", "why linear theory was not computed"},
           {"message", "why the run stopped where it did, in words (empty when it completed)"},
           {"resumed_from_s", kResumed},
           {"interrupted", kInterrupted},
           {"parameters.*", kParameters},
       }},
      {"stability", "stability.json", "gwflow stability",
       {
           {"case", kCase},
           {"cells", "cells of the column"},
           {"strain_rate_regularisation", "numerics.strain_rate_regularisation Ŝ_r [1/s] of the analysed flow"},
           {"equilibrium_residual", "the steady flow's residual as solved"},
           {"polished_residual", "its residual after the extra Newton steps the spectrum takes"},
           {"unstable_modes", "depth modes (k = 0) with Re λ > 0"},
           {"finite_eigenvalues", "finite eigenvalues of the generalised problem"},
           {"leading_growth_rate_1_s", "Re λ of the leading depth mode"},
           {"leading_angular_frequency_1_s", "Im λ of the leading depth mode"},
           {"modes[].growth_rate_1_s", "a depth mode's Re λ, leading first (modes.csv holds its shape)"},
           {"modes[].angular_frequency_1_s", "its Im λ"},
           {"modes[].in_weak_shear", "the share of its norm where γ̇ is below 10 Ŝ_r (the regularised plug)"},
           {"check_jacobian_step", "the step of the check spectrum's differenced ∂F/∂y"},
           {"check_leading_growth_rate_1_s", "the check spectrum's leading Re λ"},
           {"check_unstable", "the check spectrum's growing modes"},
           {"verdict", "the depth modes' verdict from both spectra: stable, unstable or unresolved"},
           {"sharper_regularisation.strain_rate_regularisation", "unstable: the sharper Ŝ_r / √10 [1/s] the flow was analysed at again"},
           {"sharper_regularisation.leading_growth_rate_1_s", "unstable: the leading Re λ there, or null"},
           {"sharper_regularisation.error", "unstable: why it was not computed (empty when it was)"},
           {"long_wave.model", "the long-wave reduction in words"},
           {"long_wave.froude", "the flow's Froude number"},
           {"long_wave.mean_velocity_m_s", "the depth-averaged velocity"},
           {"long_wave.kinematic_speeds_m_s", "the kinematic wave speeds"},
           {"long_wave.characteristic_speeds_m_s", "the characteristic speeds of the reduction"},
           {"long_wave.hyperbolic", "the reduction's characteristics are real"},
           {"long_wave.subcharacteristic", "the kinematic speeds lie between the characteristic ones (Whitham's condition)"},
           {"long_wave.verdict", "stable, unstable, ill-posed or error"},
           {"long_wave.unstable", "some wavenumber grows"},
           {"long_wave.unstable_wavenumbers", "the wavenumbers that grow"},
           {"long_wave.wavenumbers", "the wavenumbers analysed"},
           {"long_wave.max_growth_rate_1_s", "the largest growth rate"},
           {"long_wave.relaxation_rate_1_s", "the rate at which the discharge relaxes to the steady family's"},
           {"long_wave.relative_step", "the relative step of the family's derivatives"},
           {"long_wave.derivatives", "tangent (the steady family's tangent) or differences"},
           {"long_wave.steady_solves", "steady solves the derivatives took"},
           {"long_wave.continued_solves", "of those, the ones continued from a neighbour"},
           {"long_wave.wall_time_s", "its wall time [s]"},
           {"long_wave.error", "why the reduction was not computed"},
           {"waves.model", "the full model's downslope waves in words"},
           {"waves.top", "the top condition of the waves: free_surface or lid"},
           {"waves.verdict", "stable or unstable"},
           {"waves.wavenumbers", "the wavenumbers analysed"},
           {"waves.kh_range", "the smallest and largest kh analysed"},
           {"waves.unstable_wavenumbers", "the wavenumbers that grow"},
           {"waves.unstable_kh", "the kh range that grows"},
           {"waves.max_growth_rate_1_s", "the largest growth rate"},
           {"waves.most_unstable_wavenumber_1_m", "where it is"},
           {"waves.mode.wavenumber_1_m", "the most unstable wave's wavenumber (waves_mode.csv holds its shape)"},
           {"waves.mode.growth_rate_1_s", "its growth rate"},
           {"waves.mode.angular_frequency_1_s", "its Im λ"},
           {"waves.mode.phase_speed_m_s", "its phase speed"},
           {"waves.mode.surface_share", "the surface's share of its norm"},
           {"waves.seconds", "its wall time [s]"},
           {"waves.error", "why the waves were not computed (a dry scene has no free surface)"},
       }},
      {"foam", "foam.json", "gwflow foam",
       {
           {"case", kCase},
           {"steady", "twoPhaseEulerFoam's run met the steady criterion (a column's twin)"},
           {"steady_criterion", "the criterion, in words (a column's twin)"},
           {"end_time_s", "the simulated time it ended at"},
           {"last_change", "the last chunk's max |Δu_s| over max |u_s|, or null (a column's twin)"},
           {"cells", "cells of the OpenFOAM column (over the depth, for an (x, z) box's twin)"},
           {"cells_x", "an (x, z) box's twin: its columns along x"},
           {"time_step_s", "its time step"},
           {"output_interval_s", "an (x, z) box's twin: the interval its fields, history.csv and bed.csv are written at"},
           {"wall_time_s", kWall},
           {"profiles_averaged_over_times", "the written times profiles.csv averages (a column's twin)"},
           {"front_definition", "an (x, z) box's twin: the collapse front's definition, gwflow run's"},
       }},
      {"cg", "summary.json", "gwflow cg",
       {
           {"source", "the run's case name, or the dump glob"},
           {"particle_files", "particle dump files read"},
           {"contact_files", "contact dump files read"},
           {"frames_used", "frames averaged"},
           {"frames_skipped", "frames left out for a problem (listed in problems)"},
           {"frames_outside_window", "frames outside --t0 … --t1"},
           {"frames_without_partner", "particle frames without a contact frame of the same step, or the reverse"},
           {"problems", "each skipped frame's reason"},
           {"kernel", "the coarse-graining kernel: gauss, lucy, heaviside or exact"},
           {"kernel_width_m", "its width w"},
           {"kernel_width_diameters", "its width in mean diameters"},
           {"cells", "cells of the profiles' grid"},
           {"cell_size_m", "their height"},
           {"z_origin_m", "the z the profiles' z are measured from, in the box's coordinates"},
           {"mean_diameter_m", "the flowing particles' mean diameter"},
           {"material_density_kg_m3", "the particles' material density"},
           {"flowing_particles_per_frame", "flowing particles per frame"},
           {"frozen_particles_per_frame", "frozen (base) particles per frame"},
           {"contacts_per_frame", "contacts per frame"},
           {"particles_outside_grid", "particle records outside the grid"},
           {"block_length_frames", "the block length of the standard errors' block averages"},
           {"wall_time_s", kWall},
           {"records_per_s", "particle and contact records read per second"},
           {"bytes_per_s", "dump bytes read per second"},
           {"momentum_balance.from_z_m", "the steady momentum balance's check starts here (above the base's reach)"},
           {"momentum_balance.max_x_residual_over_se", "the largest |τ − ∫ρ g_x dz| over its standard error"},
           {"momentum_balance.max_z_residual_over_se", "the largest |σ_zz − ∫ρ |g_z| dz| over its standard error"},
           {"momentum_balance.max_x_residual_over_base_shear_stress", "the largest x residual over the base's shear stress"},
           {"momentum_balance.max_z_residual_over_base_normal_stress", "the largest z residual over the base's normal stress"},
       }},
      {"calibrate", "calibration.json", "gwflow calibrate",
       {
           {"converged", "Ceres' fit converged"},
           {"message", "Ceres' brief report"},
           {"evaluations", "model solves the fit took"},
           {"cold_starts", "cold solves (the rest were warm)"},
           {"residuals", "data points in the fit"},
           {"final_cost", "½ Σ of the squared normalised residuals at the end"},
           {"fit_costs", "the final cost of each fit started (--start-fits > 1)"},
           {"start_costs", "the cost at each start sampled (null where the model had no solution)"},
           {"wall_time_s", kWall},
           {"parameters.*.initial", "a fitted key's start value"},
           {"parameters.*.value", "its fitted value"},
           {"parameters.*.standard_error", "its standard error from the covariance"},
           {"correlation.*.*", "the fitted keys' correlation coefficients"},
           {"rms_residual_in_sigma.*", "a field's RMS residual in standard errors"},
           {"unusable_points.*", "a field's data points left out (not a finite number, or σ ≤ 0)"},
           {"runs[].data", "a fitted data file"},
           {"runs[].fitted_profiles", "the fit's model profiles for it (fitted.csv, fitted_K.csv)"},
           {"runs[].cold_start_difference", "the largest relative difference of a cold solve of calibrated.toml from them, or null"},
           {"predicted[].data", "a held-out data file (--predict)"},
           {"predicted[].predicted_profiles", "the model's profiles there at the fitted values (predicted_K.csv)"},
           {"predicted[].cold_start_difference", "as for runs, there"},
           {"predicted_rms_residual_in_sigma.*", "a field's RMS residual in standard errors on the held-out data"},
       }},
      {"closures", "closures.json", "gwflow closures",
       {
           {"points", "depths compared"},
           {"z_min_m", "depths below this are left out (the base's reach)"},
           {"closures.*.constant", "the closure's own constant: eta_friction, phi_deg or e"},
           {"closures.*.case_value", "its value in the case"},
           {"closures.*.fitted_value", "its value fitted to these data"},
           {"closures.*.fitted_standard_error", "the fit's standard error (null where the data do not constrain it)"},
           {"closures.*.fit_at_bound", "the fit stopped on a bound: the closure's shape, not its constant, is off"},
           {"closures.*.rms_relative_case", "RMS of (closure − measured) / max |measured| with the case's constant"},
           {"closures.*.rms_relative_fitted", "… with the fitted constant"},
           {"closures.*.chi2_per_point_case", "χ² per point with the case's constant"},
           {"closures.*.chi2_per_point_fitted", "… with the fitted constant"},
       }},
      {"compare", "compare.json", "gwflow compare",
       {
           {"a", "the profiles judged"},
           {"b", "the reference profiles"},
           {"fields.*.points", "B's depths compared"},
           {"fields.*.left_out", "B's depths in range where A or B has no value"},
           {"fields.*.outside_range", "B's depths outside A's z range"},
           {"fields.*.rms", "RMS of A − B, in the field's units"},
           {"fields.*.max", "max |A − B|, in the field's units"},
           {"fields.*.max_at_z_m", "B's depth where |A − B| is largest"},
           {"fields.*.relative_rms", "RMS of A − B over the RMS of B"},
           {"fields.*.relative_max", "max |A − B| over max |B|"},
           {"not_compared", "the fields not in both files, or without values"},
       }},
      {"dem", "run.json", "gwflow dem (a chute or a plane-shear cell)",
       {
           {"gwflow_run", "the manifest's format version (gwflow cg reads it)"},
           {"case", kCase},
           {"kind", "chute or plane_shear"},
           {"units", "si"},
           {"liggghts_version", "the LIGGGHTS the run was made with"},
           {"box.lo", "the box's lower corner [m]"},
           {"box.hi", "the box's upper corner [m]"},
           {"periodic", "periodic in x, y, z"},
           {"gravity", "the gravity vector in the box's axes [m/s²]"},
           {"slope_deg", "the chute's slope [°]"},
           {"timestep", "the DEM time step [s]"},
           {"contact_time", "the binary contact time [s]"},
           {"rayleigh_time", "the Rayleigh time [s]"},
           {"particle_density", "the grains' material density [kg/m³]"},
           {"grains.type", "the grains' LIGGGHTS atom type"},
           {"grains.count", "how many grains"},
           {"grains.diameters", "their diameters [m]"},
           {"grains.density", "their density [kg/m³]"},
           {"base.kind", "rough (frozen spheres) or flat"},
           {"base.type", "the base spheres' atom type"},
           {"base.spheres", "how many base spheres"},
           {"base.diameter", "their diameter [m]"},
           {"base.coverage", "rough base: the spheres' coverage of the floor"},
           {"base.exposed_floor_fraction", "rough base: the share of the floor open to the smallest grains"},
           {"frozen_types", "atom types gwflow cg leaves out of the fields"},
           {"contact.model", "hertz or hooke"},
           {"contact.youngs_modulus", "[Pa]"},
           {"contact.poisson_ratio", "Poisson's ratio"},
           {"contact.restitution", "the contact's coefficient of restitution"},
           {"contact.friction", "the contact's friction coefficient"},
           {"contact.rolling_friction", "the rolling friction coefficient"},
           {"contact.base_restitution", "restitution against the base"},
           {"contact.base_friction", "friction against the base"},
           {"dumps.particles", "the particle dump's file name"},
           {"dumps.format", "text or binary"},
           {"dumps.particle_columns", "the particle dump's columns"},
           {"dumps.contacts", "the contact dump's file name"},
           {"dumps.contact_keywords", "the contact dump's keywords"},
           {"sampling.start", "when sampling began [s]"},
           {"sampling.end", "when it ended [s]"},
           {"sampling.interval", "frames' interval [s]"},
           {"steady.reached", "the spin-up met its steady criterion"},
           {"steady.at_rest", "the pile came to rest (below the angle of flow)"},
           {"steady.at", "when [s]"},
           {"steady.window", "the criterion's window [s]"},
           {"steady.tolerance", "the criterion's relative drift"},
           {"mean_kinetic_energy", "the sampling's mean kinetic energy [J]"},
           {"mean_discharge", "a chute: the sampling's mean discharge per unit width [m²/s]"},
           {"shear.control", "plane shear: pressure or volume control"},
           {"shear.wall_speed", "plane shear: the walls' relative speed [m/s]"},
           {"shear.wall_velocities", "plane shear: the bottom and top walls' velocities [m/s]"},
           {"shear.nominal_gap", "plane shear: the asked gap [m]"},
           {"shear.bottom_wall_top", "plane shear: the bottom wall's top [m]"},
           {"shear.mean_solid_fraction_nominal", "plane shear: the grains' volume over the nominal gap's"},
           {"shear.normal_gravity", "plane shear: gravity normal to the walls [m/s²]"},
           {"shear.wall_shear_stress", "plane shear: the top wall's shear stress [Pa]"},
           {"shear.wall_shear_stress_se", "… its standard error [Pa]"},
           {"shear.wall_normal_stress", "plane shear: the top wall's normal stress [Pa]"},
           {"shear.wall_normal_stress_se", "… its standard error [Pa]"},
           {"shear.gap", "plane shear: the mean gap [m]"},
           {"shear.gap_se", "… its standard error [m]"},
           {"steps", "DEM steps run"},
           {"resumed_from_s", "the checkpoint's time a --resume went on from [s], or null"},
           {"completed", "the run went to its end (false: interrupted)"},
           {"interrupted", kInterrupted},
           {"wall_time_s", "wall-clock time of the run [s], every segment of a resumed one"},
           {"particle_steps_per_second", "particles × steps over the wall time"},
           {"ranks", "MPI ranks the run used"},
           {"fluid.density", "saturated: the fluid's density [kg/m³]"},
           {"fluid.viscosity", "saturated: its viscosity [Pa s]"},
           {"fluid.depth", "saturated: its depth [m]"},
           {"fluid.cells", "saturated: cells of its column"},
           {"fluid.drag", "saturated: the drag law"},
           {"fluid.kernel", "saturated: how the grains are mapped onto its cells"},
           {"fluid.profiles", "saturated: the file of its time-averaged profiles"},
           {"fluid.frames", "saturated: the file of its profiles at the frames' times"},
           {"fluid.coupling_fraction_of_wall_time", "saturated: the coupling's share of the wall time"},
           {"fluid.worst_x_momentum_mismatch_relative", "saturated: the worst relative mismatch of the x-momentum exchanged"},
           {"lubrication.model", "lubricated: normal or normal_tangential"},
           {"lubrication.cutoff_over_reduced_radius", "lubricated: the film's cut-off h_c over R*"},
           {"lubrication.roughness_over_diameter", "lubricated: the roughness h_r over d"},
           {"lubrication.walls", "lubricated: films against the base too"},
           {"lubrication.fraction_of_wall_time", "lubricated: its share of the wall time"},
           {"lubrication.stiffest_film_c_dt_over_m", "lubricated: the stiffest film's damping × Δt over the mass (below 1 for stability)"},
       }},
      {"dem_collision", "run.json", "gwflow dem (a collision scene)",
       {
           {"gwflow_run", "the manifest's format version"},
           {"case", kCase},
           {"kind", "collision"},
           {"target", "wall or sphere"},
           {"diameter", "the grain's diameter [m]"},
           {"density", "its density [kg/m³]"},
           {"impact_speed", "its impact speed [m/s]"},
           {"timestep", "the DEM time step [s]"},
           {"contact_time", "the contact time [s]"},
           {"contact_restitution", "the contact model's restitution"},
           {"dry_restitution", "the restitution measured dry, e_d"},
           {"lubrication.model", "none, normal or normal_tangential"},
           {"lubrication.cutoff_over_reduced_radius", "the film's cut-off h_c over R*"},
           {"lubrication.roughness_over_diameter", "the roughness h_r over d"},
           {"points", "the file of the collisions (collisions.csv)"},
           {"wall_time_s", kWall},
       }},
  };
}

// A path as its members' names: a name may itself hold dots (a case key, "grains.diameter").
using Path = std::vector<std::string>;

Path pattern_path(const std::string& pattern) {
  Path parts;
  std::string part;
  std::istringstream in(pattern);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// "*" matches one whole member name ("*[]" one element's).
bool matches(const Path& pattern, const Path& path) {
  if (pattern.size() != path.size()) return false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const std::string& p = pattern[i];
    const bool element = path[i].size() >= 2 && path[i].compare(path[i].size() - 2, 2, "[]") == 0;
    if (p == "*" ? element : p == "*[]" ? !element : p != path[i]) return false;
  }
  return true;
}

void flatten(const nlohmann::json& v, Path& path, std::vector<Path>& out) {
  if (v.is_object() && !v.empty()) {
    for (const auto& [k, x] : v.items()) {
      path.push_back(k);
      flatten(x, path, out);
      path.pop_back();
    }
  } else if (v.is_array() && !v.empty() && (v.front().is_object() || v.front().is_array()) && !path.empty()) {
    path.back() += "[]";
    for (const auto& x : v) flatten(x, path, out);
    path.back().resize(path.back().size() - 2);
  } else {
    out.push_back(path);
  }
}

}  // namespace

const std::vector<ResultFile>& result_files() {
  static const std::vector<ResultFile> table = make_table();
  return table;
}

const ResultFile* find_result_file(const std::string& kind) {
  for (const auto& f : result_files())
    if (kind == f.kind) return &f;
  return nullptr;
}

std::vector<std::string> undocumented_keys(const ResultFile& file, const nlohmann::json& document) {
  std::vector<Path> paths, patterns;
  Path root;
  flatten(document, root, paths);
  for (const auto& k : file.keys) patterns.push_back(pattern_path(k.key));
  std::set<std::string> out;
  for (const auto& p : paths)
    if (std::none_of(patterns.begin(), patterns.end(), [&](const Path& k) { return matches(k, p); })) {
      std::string joined;
      for (const auto& part : p) joined += (joined.empty() ? "" : ".") + part;
      out.insert(joined);
    }
  return {out.begin(), out.end()};
}

std::string result_keys_markdown() {
  std::string s;
  for (const auto& f : result_files()) {
    s += fmt::format("\n#### `{}` of {} (`--check {}`)\n\n| key | meaning |\n|---|---|\n", f.file, f.command, f.kind);
    for (const auto& k : f.keys) {
      std::string meaning = k.meaning;  // a | would end the table's cell
      for (std::size_t at = meaning.find('|'); at != std::string::npos; at = meaning.find('|', at + 2)) meaning.replace(at, 1, "\\|");
      s += fmt::format("| `{}` | {} |\n", k.key, meaning);
    }
  }
  return s;
}

}  // namespace gwflow
