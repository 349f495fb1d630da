// Thin front end: parse arguments, call the library, write the outputs, report.
#include "solve.hpp"
#include "../../io/cli/common_options.hpp"

#include <fmt/core.h>
#include <fmt/os.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "case_input.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/steady/carry.hpp"
#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/continuum/steady/report_json.hpp"
#include "gwflow/io/output_dir.hpp"
#include "gwflow/io/plot.hpp"
#include "gwflow/io/progress.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {

struct SolveArgs {
  std::string case_path;
  std::string out_dir;
  std::optional<int> cells;  // --cells, where given
  std::vector<std::string> sets;
  std::string continue_spec;
  bool verbose = false;
  bool plot = true;
  bool grid_check = false;
};

int solve_into(const SolveArgs& args, const CaseDocument& doc, const Scene& scene, const std::string& cont_key,
               double cont_from, double cont_to, OutputDir& folder);

int run_solve(const SolveArgs& args) {
  std::optional<CaseDocument> doc = cli::read_case_or_refuse(args.case_path, args.sets, args.cells);
  if (!doc) return 2;
  std::string cont_key;
  double cont_from = 0, cont_to = 0;
  Scene scene;
  try {
    if (!args.continue_spec.empty()) {
      const auto eq = args.continue_spec.find('='), colon = args.continue_spec.find(':');
      if (eq == std::string::npos || colon == std::string::npos || colon < eq)
        throw CaseError(fmt::format("--continue '{}': expected key=a:b, e.g. scene.slope_deg=8:12", args.continue_spec));
      cont_key = args.continue_spec.substr(0, eq);
      try {
        cont_from = std::stod(args.continue_spec.substr(eq + 1, colon - eq - 1));
        cont_to = std::stod(args.continue_spec.substr(colon + 1));
      } catch (const std::exception&) {
        throw CaseError(fmt::format("--continue '{}': a and b must be numbers", args.continue_spec));
      }
      // Both ends must be valid cases.
      doc->with({fmt::format("{}={:.17g}", cont_key, cont_to)});
      scene = doc->with({fmt::format("{}={:.17g}", cont_key, cont_from)});
    } else {
      scene = doc->scene();
    }
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }

  if (refuse_level_chute(scene, args.case_path, "solve")) return 2;
  const fs::path out = args.out_dir.empty() ? fs::path("out") / scene.name : fs::path(args.out_dir);
  std::optional<OutputDir> folder = prepare_output_dir(out);  // checked before any work
  if (!folder) return 2;
  try {
    return solve_into(args, *doc, scene, cont_key, cont_from, cont_to, *folder);
  } catch (const OutputError& e) {
    // Nothing half-written stands: each file is complete or as it was; say what failed.
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}

// Every output this command can write; those a run does not write are an earlier run's, and go.
const std::vector<std::string> kSolveOutputs = {"profiles.csv", "fields.h5", "profiles.png", "branch.csv", "summary.json"};

int solve_into(const SolveArgs& args, const CaseDocument& doc, const Scene& scene, const std::string& cont_key,
               double cont_from, double cont_to, OutputDir& folder) {
  const fs::path out = folder.path();
  SteadyProblem problem(scene, Grid::make(scene.depth, scene.numerics.cells, scene.numerics.grid,
                                          scene.numerics.bed_refinement));
  Vector x;
  SolveOptions options;
  options.verbose = args.verbose;
  // The solve, the continuation and the grid check each say where they are (-v says more); each
  // line ends before anything is printed.
  std::optional<StatusLine> status;
  if (!args.verbose) status.emplace(scene.name);
  SolveReport rep = solve_steady(problem, x, options);
  status.reset();
  nlohmann::json singular_points;  // along --continue's branch
  if (rep.converged && !cont_key.empty()) folder.write("branch.csv", [&](const std::string& branch_path) {
    // Pseudo-arclength continuation in the key, writing the branch.
    // Each member is the case with the key at v: the parsed document with one more override.
    auto fam_scene = [&](double v) { return doc.with({fmt::format("{}={:.17g}", cont_key, v)}); };
    auto branch = fmt::output_file(branch_path);
    branch.print("{},mean_solid_fraction,surface_solid_velocity,max_theta,granular_surface_height,"
                 "flowing_layer_thickness,solid_discharge,corrector_iterations,jacobian_sign,bordered_sign\n", cont_key);
    ParameterFamily family{&problem, [&](double v) {
                             try {
                               problem.set_scene(fam_scene(v));
                             } catch (const CaseError&) {
                               // outside the valid range: keep the last valid member
                             }
                           }};
    ContinuationOptions copt;
    copt.verbose = args.verbose;
    copt.final_tolerance = scene.numerics.tolerance;
    copt.locate_singular_points = true;
    const auto start = std::chrono::steady_clock::now();
    if (!args.verbose) status.emplace(scene.name + ": --continue");
    const ContinuationReport c = arclength_continuation(family, x, cont_from, cont_to, copt, [&](const BranchPoint& b) {
      problem.set_scene(fam_scene(b.parameter));
      const SteadySummary s = summarize(problem, b.state);
      branch.print("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{}\n", b.parameter, s.mean_solid_fraction,
                   s.surface_solid_velocity, s.max_granular_temperature, s.granular_surface_height,
                   s.flowing_layer_thickness, s.solid_discharge, b.corrector_iterations, b.jacobian_sign,
                   b.bordered_sign);
    });
    status.reset();
    problem.set_scene(fam_scene(cont_to));
    rep.newton_iterations += c.total_corrector_iterations;
    rep.continuation_steps += c.steps;
    rep.converged = c.reached;
    rep.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rep.message = c.reached ? fmt::format("continued {} from {} to {} ({} steps, {} folds)", cont_key, cont_from,
                                          cont_to, c.steps, c.folds)
                            : c.message;
    for (const SingularPoint& sp : c.singular_points)
      fmt::print("{} between {} = {:.8g} and {:.8g} (step {})\n", sp.kind, cont_key, sp.parameter_before,
                 sp.parameter_after, sp.step);
    singular_points = nlohmann::json::array();
    for (const SingularPoint& sp : c.singular_points)
      singular_points.push_back({{"kind", sp.kind}, {"parameter_before", sp.parameter_before},
                                 {"parameter_after", sp.parameter_after}, {"step", sp.step}});
    fmt::print("branch: {}\n", (out / "branch.csv").string());
  });
  const SteadySummary s = summarize(problem, x);
  auto summary = steady_report_json(problem, s, rep);
  if (!singular_points.is_null()) summary["continuation_singular_points"] = singular_points;
  if (rep.converged && args.grid_check) {
    // The same branch's state on twice the cells: the grid's error estimate for this flow.
    if (!args.verbose) status.emplace(scene.name + ": grid check");
    const GridCheck g = check_on_grid(problem, x, 2 * problem.grid().cells(), args.verbose);
    status.reset();
    nlohmann::json gj;
    gj["cells"] = g.cells;
    gj["converged"] = g.converged;
    gj["message"] = g.message;
    gj["wall_time_s"] = g.wall_seconds;
    if (g.converged) {
      gj["surface_solid_velocity_m_s"] = g.surface_solid_velocity;
      gj["relative_change"] = g.relative_change;
      gj["profile_relative_change"] = g.profile_relative_change;
      gj["profile_worst_field"] = g.profile_worst_field;
      fmt::print("grid check: on {} cells surface u_s {:.6g} m/s, |Δu_s| / u_s = {:.2e}, profiles {:.2e} ({}); in the "
                 "second-order scheme's asymptotic range the {}-cell flow's own error is 4/3 of that, {:.1f} ms\n",
                 g.cells, g.surface_solid_velocity, g.relative_change, g.profile_relative_change, g.profile_worst_field,
                 problem.grid().cells(), 1e3 * g.wall_seconds);
    } else {
      fmt::print(stderr, "grid check: the flow did not carry to {} cells: {}\n", g.cells, g.message);
    }
    summary["grid_check"] = gj;
  }
  // A failure whose coarse start found a flow on a coarser grid: that flow's depth-only spectrum.
  std::string uncarried;
  if (!rep.converged && rep.uncarried_flow_cells > 0) {
    const auto coarse = steady_problem_on(scene, rep.uncarried_flow_cells);
    const DepthStability d = depth_stability(*coarse, rep.uncarried_flow);
    const double us = summarize(*coarse, rep.uncarried_flow).surface_solid_velocity;
    summary["uncarried_flow"] = {{"cells", d.cells}, {"surface_solid_velocity_m_s", us},
                                 {"depth_verdict", to_string(d.verdict)}, {"depth_unstable_modes", d.unstable_modes},
                                 {"depth_max_growth_rate_1_s", d.max_growth_rate},
                                 {"depth_check_growth_rate_1_s", d.check_growth_rate},
                                 {"depth_equilibrium_residual", d.equilibrium_residual}};
    uncarried = fmt::format("  note: the coarse start found a steady flow on {} cells (surface u_s {:.4g} m/s) that it "
                            "could not carry to {}; its depth-only spectrum: {}\n",
                            d.cells, us, problem.grid().cells(),
                            d.verdict == StabilityVerdict::error        ? "not computed (" + d.message + ")"
                            : d.verdict == StabilityVerdict::unresolved ? "unresolved (" + d.message + ")"
                            : d.verdict == StabilityVerdict::unstable
                                ? fmt::format("unstable, {} growing mode(s), the fastest at {:.3g} 1/s", d.unstable_modes,
                                              d.max_growth_rate)
                                : fmt::format("stable (leading Re λ {:.3g} 1/s)", d.max_growth_rate));
  }
  // summary.json comes last, with the files this run wrote (its manifest), then an earlier run's
  // other outputs go.
  auto write_summary = [&]() {
    nlohmann::json files = folder.written();
    files.push_back("summary.json");
    summary["files"] = files;
    write_text(folder, "summary.json", summary.dump(2) + "\n");
    folder.commit(kSolveOutputs);
  };
  if (!rep.converged) {
    write_summary();
    if (rep.failed_starts.empty()) {
      fmt::print(stderr, "error: {}: {} — no profiles written (summary.json records the attempt)\n", scene.name,
                 rep.message);
    } else {
      // Every start of the cold path failed: a line each, cut short; the whole account (each start's
      // own tries, the coarse start's nested ones) is summary.json's "message".
      fmt::print(stderr, "error: {}: no steady state found on {} cells: {} — no profiles written\n", scene.name,
                 problem.grid().cells(),
                 rep.failed_starts.size() == 1 ? std::string("its only start failed")
                                               : fmt::format("all {} starts failed", rep.failed_starts.size()));
      constexpr size_t kLine = 320;
      for (const auto& f : rep.failed_starts) {
        std::string why = f.why;
        if (why.size() > kLine) {
          size_t cut = kLine;
          while (cut > 0 && (static_cast<unsigned char>(why[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
          why = why.substr(0, cut) + " …";
        }
        fmt::print(stderr, "  {}: {}\n", f.start, why);
      }
      fmt::print(stderr, "  (the whole account: \"message\" in {})\n", (out / "summary.json").string());
    }
    fmt::print(stderr, "{}", uncarried);
    if (dry_column_stands(scene))
      fmt::print(stderr, "  note: this dry column is below yield (tan θ = {:.3f} ≤ sin φ = {:.3f}): it can stand at rest, and "
                 "no steady flow need exist\n", std::tan(scene.slope), std::sin(scene.friction.friction_angle));
    return 1;
  }
  Profiles profiles = steady_profiles(problem, x, true);
  folder.write("fields.h5", [&](const std::string& path) { profiles.write_h5(path); });
  profiles.columns.resize(5);  // profiles.csv: exactly alpha_s, u_s, u_f, theta, p_s
  folder.write("profiles.csv", [&](const std::string& path) { profiles.write_csv(path); });
  if (args.plot)
    write_plot(folder, "profiles.png", "plot_profiles.py", [&](const std::string& png) {
      return std::vector<std::string>{folder.file("profiles.csv"), png, scene.name};
    });
  write_summary();
  fmt::print("{}: converged in {} Newton iterations ({} continuation steps), {:.1f} ms, final residual {:.1e}{}\n",
             scene.name, rep.newton_iterations, rep.continuation_steps, 1e3 * rep.wall_seconds, rep.residual_norm,
             rep.residual_norm <= scene.numerics.tolerance
                 ? ""
                 : fmt::format(" (a round-off floor above numerics.tolerance = {:.0e}, below its square root: "
                               "Newton lowers it no further)", scene.numerics.tolerance));
  if (s.plane_shear) {
    const PlaneShearSummary& p = *s.plane_shear;
    fmt::print("  mean αs {:.4f}, τ {:.4g} Pa, σ_n {:.4g} Pa, τ/σ_n {:.4f}, slip {:.4g} / {:.4g} m/s at the walls\n",
               s.mean_solid_fraction, p.shear_stress, p.normal_stress, p.stress_ratio, p.lower_wall_slip, p.upper_wall_slip);
    if (p.bulk_cells >= 2)
      fmt::print("  bulk (> 2 ds from the walls): αs {:.4f}, γ̇ {:.4g} 1/s, p/(ρs ds² γ̇²) {:.4g}, Θ/(ds γ̇)² {:.4g}\n",
                 p.bulk_solid_fraction, p.bulk_shear_rate, p.scaled_pressure, p.scaled_temperature);
  } else {
    fmt::print("  mean αs {:.4f}, surface u_s {:.4f} m/s, max Θ {:.3e} m²/s², granular surface {:.2f} mm "
               "(αs = ½ αs,bed at {:.2f} mm), flowing layer {:.2f} mm\n", s.mean_solid_fraction, s.surface_solid_velocity,
               s.max_granular_temperature, 1e3 * s.granular_surface_height, 1e3 * s.half_concentration_height,
               1e3 * s.flowing_layer_thickness);
  }
  if (s.jammed)
    fmt::print("  the column is jammed: the grains only creep at the regularisation's rate (no flowing steady state)\n");
  fmt::print("  wrote {}/{{{}}}\n", out.string(), fmt::join(folder.written(), ","));
  return 0;
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  auto* cmd = app.add_subcommand("solve", "steady uniform flow: depth profiles of one case");
  add_quiet(cmd);
  cmd->add_option("case", args->case_path, "case file (TOML)")->required();
  cmd->add_option("--out", args->out_dir, "output folder (default out/<case name>/)");
  cmd->add_option_function<int>(
      "--cells", [args](const int& n) { args->cells = n; }, "number of cells (overrides numerics.cells)");
  cmd->add_option("--set", args->sets, "override a case key: dotted.key=value (repeatable)");
  cmd->add_option("--continue", args->continue_spec,
                  "pseudo-arclength continuation key=a:b: solve at a, follow the branch to b, write branch.csv");
  cmd->add_flag("--verbose,-v", args->verbose, "print Newton and continuation progress");
  cmd->add_flag("--grid-check", args->grid_check,
                "carry the steady flow to twice the cells and report the change of the surface velocity (summary.json: grid_check)");
  add_no_plot(cmd, args->plot, "profiles.png");
  cmd->callback([args]() { throw CLI::RuntimeError(run_solve(*args)); });
}

}  // namespace gwflow::cli
